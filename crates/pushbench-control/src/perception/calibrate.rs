//! The camera model and its once-per-episode calibration from the arena walls (and the goal
//! when its shape is known).
//!
//! The camera maps world px to image px by an axis-aligned scale and offset,
//! `u = k·x + o`: gym_pusht's cv2 resize of the 512-px canvas to `W` px has `k = W/512` and
//! `o = k/2 − 1/2` (pixel centres sample the canvas at `(u + ½)/k − ½`). Calibration fits
//! `k` and `o` per axis to the painted walls, four 4-px bands at known world positions, and to
//! the goal region at the spec's goal pose, by Gauss–Newton on the colour residual. When the
//! fit is within its own uncertainty of the resize convention the convention is kept (it is
//! exact for this renderer); otherwise the fitted camera is used.

use pushbench_sim::geometry::Point;

use super::palette::{
    self, GOAL, GOAL_DRAW_SHIFT_PX, GOAL_REACH_PX, Rgb, WALL, WALL_REACH_PX, WHITE,
};
use super::segment::Segmentation;
use super::template::ShapeTemplate;
use crate::ControlError;
use pushbench_planar::constants::{ARENA_SIDE_PX, WALL_LINES_PX};

/// Relative scale difference below which the fitted camera counts as the nominal one.
pub const SCALE_TOLERANCE: f64 = 0.004;
/// Offset difference (image px) below which the fitted camera counts as the nominal one.
pub const OFFSET_TOLERANCE_IMG_PX: f64 = 0.25;
/// Mean colour residual (RMS per pixel, 0–255 units) above which the walls are not found.
pub const MAX_WALL_RMS: f64 = 40.0;

/// World → image mapping of one camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// Image px per world px, `[k_x, k_y]`.
    pub scale: [f64; 2],
    /// Image position of the world origin, `[o_x, o_y]` (image px, pixel centres at integers).
    pub offset_img_px: [f64; 2],
}

impl Camera {
    /// The resize convention for a `width × height` frame of the 512-px arena.
    pub fn nominal(width: usize, height: usize) -> Camera {
        let k = [width as f64 / ARENA_SIDE_PX, height as f64 / ARENA_SIDE_PX];
        Camera {
            width,
            height,
            scale: k,
            offset_img_px: [0.5 * k[0] - 0.5, 0.5 * k[1] - 0.5],
        }
    }

    /// Image coordinates of a world point (pixel centres at integers).
    #[inline]
    pub fn to_image(&self, w: Point) -> [f64; 2] {
        [
            self.scale[0] * w[0] + self.offset_img_px[0],
            self.scale[1] * w[1] + self.offset_img_px[1],
        ]
    }

    /// World point sampled by image coordinates `u`.
    #[inline]
    pub fn to_world(&self, u: [f64; 2]) -> Point {
        [
            (u[0] - self.offset_img_px[0]) / self.scale[0],
            (u[1] - self.offset_img_px[1]) / self.scale[1],
        ]
    }

    /// World x of every column's sample point and world y of every row's, px.
    pub fn sample_grid(&self) -> (Vec<f64>, Vec<f64>) {
        let xs = (0..self.width)
            .map(|c| (c as f64 - self.offset_img_px[0]) / self.scale[0])
            .collect();
        let ys = (0..self.height)
            .map(|r| (r as f64 - self.offset_img_px[1]) / self.scale[1])
            .collect();
        (xs, ys)
    }

    /// World px per image px (the larger axis), e.g. 5.33 at 96×96.
    pub fn world_px_per_pixel(&self) -> f64 {
        (1.0 / self.scale[0]).max(1.0 / self.scale[1])
    }

    /// Pixel index range `(c0, r0, c1, r1)` (inclusive) covering a world box, clamped.
    pub fn pixel_box(&self, lo: Point, hi: Point) -> Option<(usize, usize, usize, usize)> {
        let a = self.to_image(lo);
        let b = self.to_image(hi);
        let c0 = a[0].min(b[0]).floor().max(0.0);
        let r0 = a[1].min(b[1]).floor().max(0.0);
        let c1 = a[0].max(b[0]).ceil().min(self.width as f64 - 1.0);
        let r1 = a[1].max(b[1]).ceil().min(self.height as f64 - 1.0);
        (c0 <= c1 && r0 <= r1).then_some((c0 as usize, r0 as usize, c1 as usize, r1 as usize))
    }
}

/// The outcome of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The camera used from now on.
    pub camera: Camera,
    /// The camera the fit found (equal to `camera` unless the nominal one was kept).
    pub fitted: Camera,
    /// Whether the nominal resize convention was kept (the fit agreed with it).
    pub nominal: bool,
    /// RMS colour residual of the fitted model over the pixels used (0–255 units).
    pub rms: f64,
    /// Pixels the fit used.
    pub pixels: usize,
}

/// Distance from world point `w` to the nearest wall centre line (segments with ends), px.
pub fn wall_distance(w: Point) -> f64 {
    let [lo, hi] = WALL_LINES_PX;
    let clamp = |v: f64| v.clamp(lo, hi);
    let dl = ((w[0] - lo).powi(2) + (w[1] - clamp(w[1])).powi(2)).sqrt();
    let dr = ((w[0] - hi).powi(2) + (w[1] - clamp(w[1])).powi(2)).sqrt();
    let dt = ((w[1] - lo).powi(2) + (w[0] - clamp(w[0])).powi(2)).sqrt();
    let db = ((w[1] - hi).powi(2) + (w[0] - clamp(w[0])).powi(2)).sqrt();
    dl.min(dr).min(dt).min(db)
}

/// The expected colour of the empty arena (walls, goal, white) at world point `w`, with
/// edge ramps of half width `h` px: the background the block is painted over.
pub fn arena_colour(w: Point, goal: Option<(&ShapeTemplate, [f64; 3])>, h: f64) -> Rgb {
    let (wa, _) = palette::ramp(WALL_REACH_PX - wall_distance(w), h);
    let mut g = 0.0;
    if let Some((t, pose)) = goal {
        let painted = [
            pose[0] + GOAL_DRAW_SHIFT_PX[0],
            pose[1] + GOAL_DRAW_SHIFT_PX[1],
            pose[2],
        ];
        let b = to_body(painted, w);
        g = palette::ramp(GOAL_REACH_PX - t.sd(b), h).0;
    }
    let mut c = [0f32; 3];
    for k in 0..3 {
        let bg = g as f32 * GOAL[k] + (1.0 - g as f32) * WHITE[k];
        c[k] = wa as f32 * WALL[k] + (1.0 - wa as f32) * bg;
    }
    c
}

/// World point `w` in the body frame of `pose`.
pub use pushbench_sim::geometry::to_body;

/// Calibrates the camera of an episode from its first frame.
///
/// `goal` is the goal's template and pose when the spec gives the shape (a strong landmark
/// near the middle of the arena); the walls alone are used otherwise. Pixels showing the
/// block or the pusher are left out. Errors when the walls are not where a camera of this
/// frame size would see them (a blank or foreign frame).
pub fn calibrate(
    seg: &Segmentation,
    goal: Option<(&ShapeTemplate, [f64; 3])>,
) -> Result<Calibration, ControlError> {
    let nominal = Camera::nominal(seg.width, seg.height);
    // Pixels: wall strips and the goal's neighbourhood, minus occluders.
    let strip = 14.0;
    let mut used: Vec<usize> = Vec::new();
    let goal_box = goal.map(|(t, pose)| {
        let r = t.radius_px + 6.0;
        ([pose[0] - r, pose[1] - r], [pose[0] + r, pose[1] + r])
    });
    let step = (seg.width.max(seg.height) / 160).max(1);
    for r in (0..seg.height).step_by(step) {
        for c in (0..seg.width).step_by(step) {
            let i = r * seg.width + c;
            if seg.block[i] > 0.01 || seg.pusher[i] > 0.01 || seg.contact[i] > 0.01 {
                continue;
            }
            if seg.unexplained[i] {
                continue;
            }
            let w = nominal.to_world([c as f64, r as f64]);
            let near_wall = wall_distance(w) < strip;
            let near_goal = goal_box.is_some_and(|(lo, hi)| {
                w[0] >= lo[0] && w[0] <= hi[0] && w[1] >= lo[1] && w[1] <= hi[1]
            });
            if near_wall || near_goal {
                used.push(i);
            }
        }
    }
    let wall_pixels = used.iter().filter(|&&i| seg.wall[i] > 0.2).count();
    if wall_pixels < 8 {
        return Err(ControlError::Perception(
            "calibration: the arena walls are not visible in the frame".into(),
        ));
    }
    let h = 1.0f64;
    let cost = |cam: &Camera| -> f64 {
        let mut s = 0.0;
        for &i in &used {
            let (c, r) = (i % seg.width, i / seg.width);
            let w = cam.to_world([c as f64, r as f64]);
            let p = arena_colour(w, goal, h);
            let o = seg.rgb[i];
            s += f64::from(palette::dist2(o, p));
        }
        s
    };
    let pack = |cam: &Camera| {
        [
            cam.scale[0],
            cam.scale[1],
            cam.offset_img_px[0],
            cam.offset_img_px[1],
        ]
    };
    let unpack = |p: [f64; 4]| Camera {
        width: seg.width,
        height: seg.height,
        scale: [p[0], p[1]],
        offset_img_px: [p[2], p[3]],
    };
    // Gauss–Newton with numeric Jacobians of the per-pixel residual (once per episode).
    let mut params = pack(&nominal);
    let mut best = cost(&nominal);
    let steps = [params[0] * 1e-4, params[1] * 1e-4, 0.01, 0.01];
    let mut lambda = 1e-3;
    for _ in 0..12 {
        let cam = unpack(params);
        let mut jtj = [[0.0f64; 4]; 4];
        let mut jtr = [0.0f64; 4];
        let perturbed: Vec<Camera> = (0..4)
            .map(|k| {
                let mut p = params;
                p[k] += steps[k];
                unpack(p)
            })
            .collect();
        for &i in &used {
            let (c, r) = (i % seg.width, i / seg.width);
            let u = [c as f64, r as f64];
            let p0 = arena_colour(cam.to_world(u), goal, h);
            let o = seg.rgb[i];
            let res = [o[0] - p0[0], o[1] - p0[1], o[2] - p0[2]];
            let mut j = [[0.0f64; 4]; 3];
            for k in 0..4 {
                let pk = arena_colour(perturbed[k].to_world(u), goal, h);
                for ch in 0..3 {
                    j[ch][k] = f64::from(pk[ch] - p0[ch]) / steps[k];
                }
            }
            for ch in 0..3 {
                for a in 0..4 {
                    jtr[a] += j[ch][a] * f64::from(res[ch]);
                    for b in 0..4 {
                        jtj[a][b] += j[ch][a] * j[ch][b];
                    }
                }
            }
        }
        let mut improved = false;
        for _ in 0..6 {
            let mut m = jtj;
            for (a, row) in m.iter_mut().enumerate() {
                row[a] += lambda * jtj[a][a].max(1e-9);
            }
            let Some(delta) = solve4(m, jtr) else { break };
            let mut cand = params;
            for k in 0..4 {
                cand[k] += delta[k];
            }
            let c = cost(&unpack(cand));
            if c < best {
                best = c;
                params = cand;
                lambda = (lambda * 0.3).max(1e-7);
                improved = true;
                break;
            }
            lambda *= 8.0;
        }
        if !improved {
            break;
        }
    }
    let fitted = unpack(params);
    let rms = (best / used.len().max(1) as f64).sqrt();
    if rms > MAX_WALL_RMS {
        return Err(ControlError::Perception(format!(
            "calibration: the frame does not match the arena (RMS colour residual {rms:.1})"
        )));
    }
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    let agrees = rel(fitted.scale[0], nominal.scale[0]) < SCALE_TOLERANCE
        && rel(fitted.scale[1], nominal.scale[1]) < SCALE_TOLERANCE
        && (fitted.offset_img_px[0] - nominal.offset_img_px[0]).abs() < OFFSET_TOLERANCE_IMG_PX
        && (fitted.offset_img_px[1] - nominal.offset_img_px[1]).abs() < OFFSET_TOLERANCE_IMG_PX;
    Ok(Calibration {
        camera: if agrees { nominal } else { fitted },
        fitted,
        nominal: agrees,
        rms,
        pixels: used.len(),
    })
}

/// Solves a 4×4 system by Gaussian elimination with partial pivoting.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let piv = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..4 {
            let f = a[row][col] / a[col][col];
            for k in col..4 {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let mut s = b[row];
        for k in row + 1..4 {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_camera_matches_the_resize() {
        let cam = Camera::nominal(96, 96);
        // cv2 samples the canvas at (u + 0.5)·512/96 − 0.5.
        let w = cam.to_world([0.0, 95.0]);
        assert!((w[0] - (0.5 * 512.0 / 96.0 - 0.5)).abs() < 1e-12);
        assert!((w[1] - (95.5 * 512.0 / 96.0 - 0.5)).abs() < 1e-12);
        let u = cam.to_image(w);
        assert!((u[1] - 95.0).abs() < 1e-12);
        let same = Camera::nominal(512, 512);
        assert_eq!(same.to_world([10.0, 20.0]), [10.0, 20.0]);
    }
}
