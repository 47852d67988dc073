//! Pixel classes of an arm camera frame (flat Lambert shading, no anti-aliasing).
//!
//! The arms renderer paints every triangle in one colour: its material times a shade
//! `k = ambient + diffuse·max(n·l, 0)` of its normal `n`. So a material keeps its hue on every
//! face and only its brightness changes; every horizontal face (the arena, the goal decal,
//! the block's top, the tip disc's top) shares one shade. That shade is read off the frame
//! (the arena's white, the most common neutral bright colour), never assumed, so the
//! perception needs only the planar look's materials: arena white, goal LightGreen, block
//! LightSlateGray, tip RoyalBlue. A block pixel is its **top face** when its brightness is the
//! horizontal shade (the side faces are darker: a vertical face's `n·l` is at most the light's
//! horizontal share); any colour of none of these materials (the arm, the stick, the rails,
//! the table, the background) is something that may hide what the fits look for.

use pushbench_sim::render::{LIGHT_GREEN, LIGHT_SLATE_GRAY, ROYAL_BLUE, Rgb8Image};

use crate::ControlError;

/// Largest deviation of a pixel from a material's colour at the fitted brightness, per
/// channel (0–255): the renderer rounds each channel once.
pub const HUE_TOLERANCE: f64 = 2.5;
/// Largest brightness difference of the block's top face from the horizontal shade (a
/// slightly tilted block shades a little differently; side faces are ≥ 0.2 darker).
pub const TOP_SHADE_TOLERANCE: f64 = 0.06;
/// Darkest shade a lit material takes (the renderer's ambient share is 0.45; below this no
/// block or tip face is drawn, so darker pixels of a matching hue are something else).
pub const MIN_SHADE: f64 = 0.35;

/// What a pixel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelClass {
    /// The arena's white surface.
    Arena,
    /// The goal decal.
    Goal,
    /// The block's top face.
    BlockTop,
    /// A side face of the block.
    BlockSide,
    /// The tip disc (top or side).
    Tip,
    /// Anything else: the arm, the stick, the rails, the table, the background.
    Other,
}

/// A classified frame.
#[derive(Debug, Clone, Default)]
pub struct ArmSegmentation {
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// Shade of horizontal faces (0..1), read off the arena.
    pub flat_shade: f64,
    /// Class of each pixel, row-major.
    pub class: Vec<PixelClass>,
}

fn unit(c: [u8; 3]) -> [f64; 3] {
    c.map(f64::from)
}

/// The brightness `s` at which `c ≈ s·material` (least squares) and the largest per-channel
/// deviation from it.
fn fit_material(c: [f64; 3], material: [f64; 3]) -> (f64, f64) {
    let mm: f64 = material.iter().map(|v| v * v).sum();
    let s = (c[0] * material[0] + c[1] * material[1] + c[2] * material[2]) / mm;
    let dev = (0..3)
        .map(|k| (c[k] - s * material[k]).abs())
        .fold(0.0, f64::max);
    (s, dev)
}

/// The shade of horizontal faces: the most common bright neutral colour is the arena's white
/// (material 255), whatever else the frame shows.
fn flat_shade(frame: &Rgb8Image) -> Result<f64, ControlError> {
    let mut hist = [0usize; 256];
    for p in frame.data.chunks_exact(3) {
        let (lo, hi) = (p.iter().min().copied(), p.iter().max().copied());
        if let (Some(lo), Some(hi)) = (lo, hi)
            && hi - lo <= 1
            && hi >= 160
        {
            hist[usize::from(hi)] += 1;
        }
    }
    let (value, count) = hist
        .iter()
        .enumerate()
        .max_by_key(|&(v, &n)| (n, v))
        .map(|(v, &n)| (v, n))
        .unwrap_or((0, 0));
    if count * 50 < frame.width * frame.height {
        return Err(ControlError::Perception(
            "no arena surface in the frame (no bright neutral region)".into(),
        ));
    }
    Ok(value as f64 / 255.0)
}

impl ArmSegmentation {
    /// Classifies `frame`'s pixels.
    pub fn update(&mut self, frame: &Rgb8Image) -> Result<(), ControlError> {
        let n = frame.width * frame.height;
        if frame.width == 0 || frame.height == 0 || frame.data.len() != n * 3 {
            return Err(ControlError::Perception(format!(
                "malformed frame: {}×{} with {} bytes",
                frame.width,
                frame.height,
                frame.data.len()
            )));
        }
        let k = flat_shade(frame)?;
        let white = 255.0 * k;
        let goal = unit(LIGHT_GREEN).map(|v| v * k);
        let block = unit(LIGHT_SLATE_GRAY);
        let tip = unit(ROYAL_BLUE);
        self.width = frame.width;
        self.height = frame.height;
        self.flat_shade = k;
        self.class.clear();
        self.class.reserve(n);
        for p in frame.data.chunks_exact(3) {
            let c = unit([p[0], p[1], p[2]]);
            let class = if c.iter().all(|&v| (v - white).abs() < 0.5) {
                PixelClass::Arena
            } else if (0..3).all(|i| (c[i] - goal[i]).abs() <= HUE_TOLERANCE) {
                PixelClass::Goal
            } else {
                let (sb, db) = fit_material(c, block);
                let (st, dt) = fit_material(c, tip);
                if db <= HUE_TOLERANCE && sb >= MIN_SHADE {
                    if (sb - k).abs() <= TOP_SHADE_TOLERANCE {
                        PixelClass::BlockTop
                    } else {
                        PixelClass::BlockSide
                    }
                } else if dt <= HUE_TOLERANCE && st >= MIN_SHADE {
                    PixelClass::Tip
                } else {
                    PixelClass::Other
                }
            };
            self.class.push(class);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shade(c: [u8; 3], k: f64) -> [u8; 3] {
        c.map(|v| (f64::from(v) * k).round() as u8)
    }

    #[test]
    fn faces_are_classified_by_hue_and_the_top_by_the_flat_shade() {
        let k_top = 0.9338;
        let pixels = [
            shade([255, 255, 255], k_top),
            shade(LIGHT_GREEN, k_top),
            shade(LIGHT_SLATE_GRAY, k_top),
            shade(LIGHT_SLATE_GRAY, 0.7116),
            shade(LIGHT_SLATE_GRAY, 0.45),
            shade(ROYAL_BLUE, k_top),
            shade(ROYAL_BLUE, 0.55),
            shade([77, 77, 82], 0.9),     // the stick
            shade([125, 173, 204], 0.8),  // UR blue
            shade([237, 237, 237], 0.95), // a white link
            shade([140, 135, 128], 0.93), // the table
        ];
        let mut data = Vec::new();
        // Mostly arena, so the flat shade is read off it.
        for _ in 0..100 {
            data.extend_from_slice(&pixels[0]);
        }
        for p in &pixels {
            data.extend_from_slice(p);
        }
        let n = data.len() / 3;
        let frame = Rgb8Image::from_raw(n, 1, data).unwrap();
        let mut seg = ArmSegmentation::default();
        seg.update(&frame).unwrap();
        assert!((seg.flat_shade - 238.0 / 255.0).abs() < 1e-12);
        use PixelClass::*;
        let want = [
            Arena, Goal, BlockTop, BlockSide, BlockSide, Tip, Tip, Other, Other, Other, Other,
        ];
        assert_eq!(&seg.class[100..], &want);
    }

    #[test]
    fn a_frame_without_an_arena_is_an_error() {
        let frame = Rgb8Image::from_raw(4, 4, vec![0; 48]).unwrap();
        assert!(ArmSegmentation::default().update(&frame).is_err());
    }
}
