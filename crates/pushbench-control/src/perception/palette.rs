//! The render palette and the drawing model: which colour each object is painted in, and
//! how far each painted region reaches relative to the true geometry.
//!
//! The numbers describe gym_pusht's look (pygame rasterisation of integer-rounded vertices,
//! 2-px block outlines, the pusher's two concentric discs). The reach constants were measured
//! on canvases at many poses: a canvas pixel whose centre has signed distance `d` to the
//! polygon is painted when `d < reach` (up to one pixel of jitter from vertex rounding).

use pushbench_planar::constants::PUSHER_RADIUS_PX;
use pushbench_sim::render::{
    CONTACT_RED, LIGHT_GRAY, LIGHT_GREEN, LIGHT_SLATE_GRAY, ROYAL_BLUE, light_color,
};

/// An RGB colour as floats (0–255), the unit of every colour residual.
pub type Rgb = [f32; 3];

const fn rgb(c: [u8; 3]) -> Rgb {
    [c[0] as f32, c[1] as f32, c[2] as f32]
}

const fn light(c: [u8; 3]) -> Rgb {
    let l = light_color_const(c);
    rgb(l)
}

/// `light_color` at compile time: `min(1.2·c, 255)`, rounded half to even (no channel of
/// the palette lands on a half, so plain rounding matches).
const fn light_color_const(c: [u8; 3]) -> [u8; 3] {
    let mut out = [0u8; 3];
    let mut i = 0;
    while i < 3 {
        let v = c[i] as u32 * 12;
        // v / 10 rounded to nearest.
        let r = (v + 5) / 10;
        out[i] = if r > 255 { 255 } else { r as u8 };
        i += 1;
    }
    out
}

/// The canvas background.
pub const WHITE: Rgb = [255.0, 255.0, 255.0];
/// The goal region (`LightGreen`).
pub const GOAL: Rgb = rgb(LIGHT_GREEN);
/// The walls (`LightGray`).
pub const WALL: Rgb = rgb(LIGHT_GRAY);
/// The block's face (`light_color(LightSlateGray)`).
pub const BLOCK_FILL: Rgb = light(LIGHT_SLATE_GRAY);
/// The block's 2-px outline (`LightSlateGray`).
pub const BLOCK_OUTLINE: Rgb = rgb(LIGHT_SLATE_GRAY);
/// The pusher's outer ring (`RoyalBlue`).
pub const PUSHER_RING: Rgb = rgb(ROYAL_BLUE);
/// The pusher's inner disc (`light_color(RoyalBlue)`).
pub const PUSHER_CORE: Rgb = light(ROYAL_BLUE);
/// Chipmunk's contact-point marks.
pub const CONTACT: Rgb = rgb(CONTACT_RED);

/// How far outside the polygon the painted block reaches (the outline's half width plus
/// rasterisation), px.
pub const BLOCK_REACH_PX: f64 = 2.3;
/// How far inside the polygon the outline colour reaches before the face colour starts, px.
pub const BLOCK_FILL_DEPTH_PX: f64 = 2.25;
/// How far outside the goal polygon its green reaches (filled without an outline), px.
pub const GOAL_REACH_PX: f64 = 0.3;
/// Radius of the pusher's painted disc about its drawn centre, px (pygame's filled circle of
/// the pusher's radius, 15, measured between pixel centres).
pub const PUSHER_DRAWN_RADIUS_PX: f64 = PUSHER_RADIUS_PX;
/// Radius of the pusher's inner disc (drawn with radius 15 − 4), px.
pub const PUSHER_CORE_RADIUS_PX: f64 = PUSHER_RADIUS_PX - 4.0;
/// pygame's filled circle covers `[x0 − r, x0 + r − 1]` for an integer centre `x0`: the
/// painted disc is centred half a pixel up-left of the rounded position, px.
pub const PUSHER_DRAW_SHIFT_PX: f64 = -0.5;
/// Where the painted block sits relative to the true pose, world px: pygame's polygon fill
/// truncates span ends toward −x, so left-facing edges reach further than right-facing ones
/// and the painting looks shifted (measured over all shapes at 96 and 512 px).
pub const BLOCK_DRAW_SHIFT_PX: [f64; 2] = [-0.30, 0.05];
/// The same shift for the goal's plain fill (theory: −0.5 px in x; measured −0.45).
pub const GOAL_DRAW_SHIFT_PX: [f64; 2] = [-0.45, 0.0];
/// How far from its centre line a wall is painted, px.
pub const WALL_REACH_PX: f64 = 2.5;

/// Whether the palette values still match the simulator's `light_color` (checked in tests;
/// the constants above are evaluated at compile time).
pub fn palette_matches_renderer() -> bool {
    let f = light_color([
        LIGHT_SLATE_GRAY[0],
        LIGHT_SLATE_GRAY[1],
        LIGHT_SLATE_GRAY[2],
        255,
    ]);
    let p = light_color([ROYAL_BLUE[0], ROYAL_BLUE[1], ROYAL_BLUE[2], 255]);
    BLOCK_FILL == [f[0] as f32, f[1] as f32, f[2] as f32]
        && PUSHER_CORE == [p[0] as f32, p[1] as f32, p[2] as f32]
}

/// The expected painted fraction across an edge: the CDF of a triangle of half width `h_px`,
/// evaluated at `z_px` (positive = inside). Returns the value and its derivative.
///
/// Why a triangle: bilinear resampling of a binary canvas, averaged over the edge's sub-pixel
/// phase, is the step convolved with the tent kernel of the resize; widening `h_px` gives the
/// coarse, wide-basin stages of the fit.
#[inline]
pub fn ramp(z_px: f64, h_px: f64) -> (f64, f64) {
    if z_px <= -h_px {
        (0.0, 0.0)
    } else if z_px >= h_px {
        (1.0, 0.0)
    } else if z_px < 0.0 {
        let t = z_px + h_px;
        (t * t / (2.0 * h_px * h_px), t / (h_px * h_px))
    } else {
        let t = h_px - z_px;
        (1.0 - t * t / (2.0 * h_px * h_px), t / (h_px * h_px))
    }
}

/// Squared distance between two colours.
#[inline]
pub fn dist2(a: Rgb, b: Rgb) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_matches() {
        assert!(palette_matches_renderer());
        assert_eq!(BLOCK_FILL, [143.0, 163.0, 184.0]);
        assert_eq!(PUSHER_CORE, [78.0, 126.0, 255.0]);
    }

    #[test]
    fn ramp_is_a_cdf() {
        let h = 1.5;
        assert_eq!(ramp(-2.0, h).0, 0.0);
        assert_eq!(ramp(2.0, h).0, 1.0);
        assert!((ramp(0.0, h).0 - 0.5).abs() < 1e-12);
        let (a, da) = ramp(0.3, h);
        let (b, _) = ramp(0.3 + 1e-6, h);
        assert!(((b - a) / 1e-6 - da).abs() < 1e-4);
    }
}
