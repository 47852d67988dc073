//! The pusher's position from its painted disc, to a fraction of a pixel.
//!
//! The disc is painted in two blues (an outer ring and a lighter inner disc), so every pixel
//! near it says how much of its footprint each covers. A two-parameter Gauss–Newton fit of
//! the expected ring and core fractions (two concentric ramps) to the observed ones finds the
//! centre; the core's edge lies inside the disc and is never hidden by the block, so the fit
//! holds when the block's outline covers part of the rim. pygame paints a disc centred half a
//! pixel up-left of the rounded position, which is undone at the end.

use pushbench_sim::geometry::Point;

use super::calibrate::Camera;
use super::palette::{self, PUSHER_CORE_RADIUS_PX, PUSHER_DRAW_SHIFT_PX, PUSHER_DRAWN_RADIUS_PX};
use super::segment::Segmentation;
use crate::ControlError;

/// Fewest pusher-coloured pixel equivalents (summed fractions) that count as a visible pusher.
pub const MIN_PUSHER_PIXELS: f32 = 1.5;

/// The pusher seen in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PusherEstimate {
    /// Estimated pusher position (the body's position, as the state reports it), world px.
    pub position_px: Point,
    /// Centre of the painted disc, world px.
    pub drawn_center_px: Point,
    /// RMS fraction residual of the fit.
    pub rms: f64,
    /// Pixels the fit used.
    pub pixels: usize,
}

/// Radii of the painted disc for a pusher of `radius_px` (15 in gym_pusht): outer, inner.
pub fn drawn_radii(radius_px: f64) -> (f64, f64) {
    let scale = radius_px / PUSHER_DRAWN_RADIUS_PX;
    (
        PUSHER_DRAWN_RADIUS_PX * scale,
        radius_px - (PUSHER_DRAWN_RADIUS_PX - PUSHER_CORE_RADIUS_PX),
    )
}

/// Finds the pusher. `prior` (world px) narrows the search to its neighbourhood; without one
/// (or when nothing is found there) the whole frame is searched.
pub fn locate(
    seg: &Segmentation,
    camera: &Camera,
    xs: &[f64],
    ys: &[f64],
    radius_px: f64,
    prior: Option<Point>,
) -> Result<PusherEstimate, ControlError> {
    let (r_out, r_core) = drawn_radii(radius_px);
    let window = |centre: Option<Point>, reach: f64| -> Option<(Point, f32)> {
        let (c0, r0, c1, r1) = match centre {
            Some(p) => {
                camera.pixel_box([p[0] - reach, p[1] - reach], [p[0] + reach, p[1] + reach])?
            }
            None => (0, 0, seg.width - 1, seg.height - 1),
        };
        let (mut sx, mut sy, mut sw) = (0.0f64, 0.0f64, 0.0f32);
        for r in r0..=r1 {
            for c in c0..=c1 {
                let f = seg.pusher[r * seg.width + c];
                if f > 0.05 {
                    sx += f64::from(f) * xs[c];
                    sy += f64::from(f) * ys[r];
                    sw += f;
                }
            }
        }
        (sw >= MIN_PUSHER_PIXELS).then(|| ([sx / f64::from(sw), sy / f64::from(sw)], sw))
    };
    let start = prior
        .and_then(|p| window(Some(p), 4.0 * r_out + 40.0))
        .or_else(|| window(None, 0.0))
        .ok_or_else(|| ControlError::Perception("no pusher visible in the frame".into()))?;
    // Re-centre once on the blob near the start (drops stray blue elsewhere).
    let mut centre = window(Some(start.0), 2.0 * r_out).map_or(start.0, |w| w.0);
    let pitch = camera.world_px_per_pixel();
    let reach = r_out + 2.0 + pitch;
    let (c0, r0, c1, r1) = camera
        .pixel_box(
            [centre[0] - reach - 4.0, centre[1] - reach - 4.0],
            [centre[0] + reach + 4.0, centre[1] + reach + 4.0],
        )
        .ok_or_else(|| ControlError::Perception("pusher outside the frame".into()))?;
    let mut pixels = Vec::new();
    for r in r0..=r1 {
        for c in c0..=c1 {
            let i = r * seg.width + c;
            // A pixel the block (or a wall) may be painted over says nothing about the rim.
            let occluded = (seg.block[i] > 0.02 || seg.wall[i] > 0.02 || seg.contact[i] > 0.02)
                && seg.pusher[i] < 0.98;
            pixels.push((c, r, i, occluded));
        }
    }
    let mut rms = 0.0;
    for &h in &[2.0f64, 1.0] {
        for _ in 0..8 {
            let mut jtj = [[0.0f64; 2]; 2];
            let mut jtr = [0.0f64; 2];
            let mut sse = 0.0;
            let mut n = 0usize;
            for &(c, r, i, occluded) in &pixels {
                let d = [xs[c] - centre[0], ys[r] - centre[1]];
                let dist = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-9);
                if dist > reach + 4.0 {
                    continue;
                }
                let u = [-d[0] / dist, -d[1] / dist]; // d(dist)/d(centre)
                let (core, dcore) = palette::ramp(r_core - dist, h);
                let terms: [(f64, f64, bool); 2] = [
                    {
                        let (ring, dring) = palette::ramp(r_out - dist, h);
                        (f64::from(seg.pusher[i]) - ring, dring, !occluded)
                    },
                    (
                        f64::from(seg.core[i]) - core,
                        dcore,
                        !occluded || seg.core[i] > 0.02,
                    ),
                ];
                for (res, deriv, use_it) in terms {
                    if !use_it {
                        continue;
                    }
                    // d(pred)/d(centre) = ramp' · (−d dist/d centre).
                    let j = [-deriv * u[0], -deriv * u[1]];
                    jtr[0] += j[0] * res;
                    jtr[1] += j[1] * res;
                    jtj[0][0] += j[0] * j[0];
                    jtj[0][1] += j[0] * j[1];
                    jtj[1][1] += j[1] * j[1];
                    sse += res * res;
                    n += 1;
                }
            }
            rms = (sse / n.max(1) as f64).sqrt();
            jtj[1][0] = jtj[0][1];
            let det = (jtj[0][0] + 1e-6) * (jtj[1][1] + 1e-6) - jtj[0][1] * jtj[1][0];
            if det.abs() < 1e-12 {
                break;
            }
            let dx = ((jtj[1][1] + 1e-6) * jtr[0] - jtj[0][1] * jtr[1]) / det;
            let dy = ((jtj[0][0] + 1e-6) * jtr[1] - jtj[1][0] * jtr[0]) / det;
            let (dx, dy) = (dx.clamp(-pitch, pitch), dy.clamp(-pitch, pitch));
            centre = [centre[0] + dx, centre[1] + dy];
            if dx.abs() + dy.abs() < 1e-3 {
                break;
            }
        }
    }
    Ok(PusherEstimate {
        position_px: [
            centre[0] - PUSHER_DRAW_SHIFT_PX,
            centre[1] - PUSHER_DRAW_SHIFT_PX,
        ],
        drawn_center_px: centre,
        rms,
        pixels: pixels.len(),
    })
}
