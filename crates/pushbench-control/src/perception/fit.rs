//! Pose fitting of a known shape to the frame: a coarse search over angles on the unmixed
//! mask, then coarse-to-fine Levenberg–Marquardt on the colour residual.
//!
//! The model renders the template's *expected* anti-aliased colour at each pixel's sample
//! point: the painted fraction across each edge is a ramp of the signed distance (the
//! resize's tent kernel averaged over sub-pixel phase), so face, outline and whatever lies
//! behind mix exactly as the resize mixes them. Wide ramps give a wide basin; the last stage
//! uses the true ramp, where each mixed edge pixel pins its edge to a fraction of a canvas
//! pixel. Pixels that may be hidden by something else (the pusher, a wall, a contact mark)
//! are excused rather than explained.

use super::calibrate::{Camera, to_body};
use super::palette::{
    self, BLOCK_DRAW_SHIFT_PX, BLOCK_FILL, BLOCK_FILL_DEPTH_PX, BLOCK_OUTLINE, BLOCK_REACH_PX,
    GOAL, GOAL_DRAW_SHIFT_PX, GOAL_REACH_PX, Rgb, WHITE,
};
use super::segment::Segmentation;
use super::template::ShapeTemplate;

/// Huber threshold of the colour residual (0–255 units, RMS over channels × √3).
pub const HUBER_COLOUR: f64 = 40.0;
/// Ramp half width of the final stage, world px: the resize's tent (1 canvas px) widened by
/// the jitter that vertex rounding gives each painted edge.
pub const FINE_RAMP_PX: f64 = 1.5;

/// What the fitted shape looks like.
#[derive(Debug, Clone, Copy)]
pub enum Appearance<'a> {
    /// The block: face and outline over a per-pixel background (the goal or white).
    Block {
        /// Expected colour of each pixel without the block, row-major.
        background: &'a [Rgb],
    },
    /// The goal region: flat green over white.
    Goal,
}

/// One fitting problem: a frame, a camera, a template and what may be ignored.
#[derive(Debug, Clone, Copy)]
pub struct FitProblem<'a> {
    /// The segmented frame (its colours are what is fitted).
    pub seg: &'a Segmentation,
    /// Camera of the episode.
    pub camera: &'a Camera,
    /// World x of each column's sample point, px.
    pub xs: &'a [f64],
    /// World y of each row's sample point, px.
    pub ys: &'a [f64],
    /// The shape.
    pub template: &'a ShapeTemplate,
    /// Its look.
    pub appearance: Appearance<'a>,
    /// Pixels to leave out (possibly hidden), row-major.
    pub excused: &'a [bool],
}

/// A fitted pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// Pose `[x px, y px, θ rad]` (θ unwrapped).
    pub pose: [f64; 3],
    /// RMS colour residual over the pixels used (0–255 units, per channel).
    pub rms: f64,
    /// Pixels used in the last stage.
    pub pixels: usize,
}

struct Normal {
    cost: f64,
    sse: f64,
    n: usize,
    h: [[f64; 3]; 3],
    g: [f64; 3],
}

impl<'a> FitProblem<'a> {
    fn reach(&self) -> (f64, f64) {
        match self.appearance {
            Appearance::Block { .. } => (BLOCK_REACH_PX, BLOCK_FILL_DEPTH_PX),
            Appearance::Goal => (GOAL_REACH_PX, 0.0),
        }
    }

    /// The pose at which the shape is *painted* (the rasteriser's shift added): every model
    /// evaluation uses it, so fitted poses come out true.
    #[inline]
    fn painted(&self, pose: [f64; 3]) -> [f64; 3] {
        let s = match self.appearance {
            Appearance::Block { .. } => BLOCK_DRAW_SHIFT_PX,
            Appearance::Goal => GOAL_DRAW_SHIFT_PX,
        };
        [pose[0] + s[0], pose[1] + s[1], pose[2]]
    }

    /// Pixels whose sample point lies within `margin_px` of any painted edge of the shape at
    /// `pose` (pixels deep inside or far outside carry no gradient).
    fn pixel_set(&self, pose: [f64; 3], h: f64, margin_px: f64, out: &mut Vec<u32>) {
        out.clear();
        let (reach, depth) = self.reach();
        let t = self.template;
        let pose = self.painted(pose);
        let r = t.radius_px + reach + h + margin_px;
        let Some((c0, r0, c1, r1)) = self
            .camera
            .pixel_box([pose[0] - r, pose[1] - r], [pose[0] + r, pose[1] + r])
        else {
            return;
        };
        let lo = -(depth + h + margin_px);
        let hi = reach + h + margin_px;
        let w = self.seg.width;
        // Above about half a world px per image px, every other row and column is plenty.
        let stride = (2.0 / self.camera.world_px_per_pixel()).round().max(1.0) as usize;
        for row in (r0..=r1).step_by(stride) {
            for col in (c0..=c1).step_by(stride) {
                let i = row * w + col;
                if self.excused[i] {
                    continue;
                }
                let sd = t.sd(to_body(pose, [self.xs[col], self.ys[row]]));
                if sd >= lo && sd <= hi {
                    out.push(i as u32);
                }
            }
        }
    }

    #[inline]
    fn predict(
        &self,
        i: usize,
        pose: [f64; 3],
        sc: (f64, f64),
        h: f64,
        jac: bool,
    ) -> (Rgb, [[f64; 3]; 3]) {
        let w = self.seg.width;
        let (col, row) = (i % w, i / w);
        let (s, c) = sc;
        let d = [self.xs[col] - pose[0], self.ys[row] - pose[1]];
        let b = [c * d[0] + s * d[1], -s * d[0] + c * d[1]];
        let ts = self.template.sample(b);
        let mut j = [[0.0; 3]; 3];
        // d(field)/d(pose) for a body-frame gradient g: position −R(θ)g, angle g·(b_y, −b_x).
        let dpose = |g: [f64; 2]| -> [f64; 3] {
            [
                -(c * g[0] - s * g[1]),
                -(s * g[0] + c * g[1]),
                g[0] * b[1] - g[1] * b[0],
            ]
        };
        match self.appearance {
            Appearance::Block { background } => {
                let bg = background[i];
                let (alpha, da) = palette::ramp(BLOCK_REACH_PX - ts.sd_px, h);
                let (mut beta, mut db) = palette::ramp(ts.depth_px - BLOCK_FILL_DEPTH_PX, h);
                if beta > alpha {
                    beta = alpha;
                    db = 0.0;
                }
                let (a32, b32) = (alpha as f32, beta as f32);
                let mut p = [0f32; 3];
                for k in 0..3 {
                    p[k] =
                        b32 * BLOCK_FILL[k] + (a32 - b32) * BLOCK_OUTLINE[k] + (1.0 - a32) * bg[k];
                }
                if jac {
                    let dsd = dpose(ts.grad_sd);
                    let ddp = dpose(ts.grad_depth);
                    for k in 0..3 {
                        let dp_da = f64::from(BLOCK_OUTLINE[k] - bg[k]);
                        let dp_db = f64::from(BLOCK_FILL[k] - BLOCK_OUTLINE[k]);
                        for m in 0..3 {
                            j[k][m] = dp_da * (-da * dsd[m]) + dp_db * (db * ddp[m]);
                        }
                    }
                }
                (p, j)
            }
            Appearance::Goal => {
                let (g, dg) = palette::ramp(GOAL_REACH_PX - ts.sd_px, h);
                let g32 = g as f32;
                let mut p = [0f32; 3];
                for k in 0..3 {
                    p[k] = g32 * GOAL[k] + (1.0 - g32) * WHITE[k];
                }
                if jac {
                    let dsd = dpose(ts.grad_sd);
                    for k in 0..3 {
                        let dp_dg = f64::from(GOAL[k] - WHITE[k]);
                        for m in 0..3 {
                            j[k][m] = dp_dg * (-dg * dsd[m]);
                        }
                    }
                }
                (p, j)
            }
        }
    }

    fn normal(&self, pixels: &[u32], pose: [f64; 3], h: f64, jac: bool) -> Normal {
        let pose = self.painted(pose);
        let sc = pose[2].sin_cos();
        let mut nm = Normal {
            cost: 0.0,
            sse: 0.0,
            n: pixels.len(),
            h: [[0.0; 3]; 3],
            g: [0.0; 3],
        };
        for &i in pixels {
            let i = i as usize;
            let (p, j) = self.predict(i, pose, sc, h, jac);
            let o = self.seg.rgb[i];
            let r = [
                f64::from(o[0] - p[0]),
                f64::from(o[1] - p[1]),
                f64::from(o[2] - p[2]),
            ];
            let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            nm.sse += r2;
            let norm = r2.sqrt();
            let (rho, wgt) = if norm <= HUBER_COLOUR {
                (r2, 1.0)
            } else {
                (
                    2.0 * HUBER_COLOUR * norm - HUBER_COLOUR * HUBER_COLOUR,
                    HUBER_COLOUR / norm,
                )
            };
            nm.cost += rho;
            if jac {
                for k in 0..3 {
                    for a in 0..3 {
                        nm.g[a] += wgt * j[k][a] * r[k];
                        for b in a..3 {
                            nm.h[a][b] += wgt * j[k][a] * j[k][b];
                        }
                    }
                }
            }
        }
        for a in 0..3 {
            for b in 0..a {
                nm.h[a][b] = nm.h[b][a];
            }
        }
        nm
    }

    /// Refines `pose` through ramps of the given half widths (world px, widest first).
    pub fn refine(&self, pose0: [f64; 3], stages: &[f64]) -> Fit {
        let pitch = self.camera.world_px_per_pixel();
        let margin = pitch.max(1.0) + 1.5;
        let mut pose = pose0;
        let mut pixels = Vec::new();
        let mut last = Fit {
            pose,
            rms: f64::INFINITY,
            pixels: 0,
        };
        for &h in stages {
            for _repeat in 0..3 {
                let start = pose;
                self.pixel_set(pose, h, margin, &mut pixels);
                if pixels.len() < 6 {
                    return Fit {
                        pose,
                        rms: f64::INFINITY,
                        pixels: pixels.len(),
                    };
                }
                let mut nm = self.normal(&pixels, pose, h, true);
                let mut lambda = 1e-3;
                for _ in 0..8 {
                    let mut accepted = false;
                    for _ in 0..6 {
                        let mut m = nm.h;
                        for (a, row) in m.iter_mut().enumerate() {
                            row[a] += lambda * nm.h[a][a].max(1e-6) + 1e-9;
                        }
                        let Some(delta) = solve3(m, nm.g) else { break };
                        let cand = [pose[0] + delta[0], pose[1] + delta[1], pose[2] + delta[2]];
                        let cn = self.normal(&pixels, cand, h, true);
                        if cn.cost <= nm.cost {
                            let small = delta[0].abs() + delta[1].abs() < 0.01
                                && delta[2].abs() * self.template.radius_px < 0.01;
                            pose = cand;
                            nm = cn;
                            lambda = (lambda * 0.3).max(1e-6);
                            accepted = !small;
                            break;
                        }
                        lambda *= 6.0;
                    }
                    if !accepted {
                        break;
                    }
                }
                last = Fit {
                    pose,
                    rms: (nm.sse / (3.0 * nm.n.max(1) as f64)).sqrt(),
                    pixels: nm.n,
                };
                let moved = ((pose[0] - start[0]).powi(2) + (pose[1] - start[1]).powi(2)).sqrt()
                    + (pose[2] - start[2]).abs() * self.template.radius_px;
                if moved < 0.5 * margin {
                    break;
                }
            }
        }
        last
    }

    /// Mean squared mismatch between an observed fraction mask and the shape's expected
    /// painted fraction at `pose`, over `pixels` (coarse search score).
    pub fn mask_score(&self, observed: &[f32], pixels: &[u32], pose: [f64; 3], h: f64) -> f64 {
        let (reach, _) = self.reach();
        let pose = self.painted(pose);
        let mut s = 0.0;
        for &i in pixels {
            let i = i as usize;
            let w = self.seg.width;
            let b = to_body(pose, [self.xs[i % w], self.ys[i / w]]);
            let (a, _) = palette::ramp(reach - self.template.sd(b), h);
            let d = f64::from(observed[i]) - a;
            s += d * d;
        }
        s / pixels.len().max(1) as f64
    }

    /// Global search: for every angle on a grid, the position that aligns the template's
    /// centroid with the mask's; the best few local minima of the mask score, each refined.
    /// Returns fits sorted by RMS (best first), at most `keep`.
    pub fn global_search(&self, observed: &[f32], keep: usize) -> Vec<Fit> {
        let w = self.seg.width;
        let (mut sx, mut sy, mut sw) = (0.0f64, 0.0f64, 0.0f64);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (i, &f) in observed.iter().enumerate() {
            if f > 0.1 && !self.excused[i] {
                let p = [self.xs[i % w], self.ys[i / w]];
                sx += f64::from(f) * p[0];
                sy += f64::from(f) * p[1];
                sw += f64::from(f);
                lo = [lo[0].min(p[0]), lo[1].min(p[1])];
                hi = [hi[0].max(p[0]), hi[1].max(p[1])];
            }
        }
        if sw <= 0.0 {
            return Vec::new();
        }
        let m = [sx / sw, sy / sw];
        let t = self.template;
        let pad = t.radius_px * 0.5 + 10.0;
        let Some((c0, r0, c1, r1)) = self
            .camera
            .pixel_box([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad])
        else {
            return Vec::new();
        };
        let area = (c1 - c0 + 1) * (r1 - r0 + 1);
        let stride = ((area as f64 / 1600.0).sqrt().ceil() as usize).max(1);
        let mut pixels = Vec::new();
        for row in (r0..=r1).step_by(stride) {
            for col in (c0..=c1).step_by(stride) {
                let i = row * w + col;
                if !self.excused[i] {
                    pixels.push(i as u32);
                }
            }
        }
        let h = (1.5 * self.camera.world_px_per_pixel()).max(3.0);
        const STEPS: usize = 72;
        let scores: Vec<(f64, [f64; 3])> = (0..STEPS)
            .map(|k| {
                let th = k as f64 * 2.0 * std::f64::consts::PI / STEPS as f64;
                let (s, c) = th.sin_cos();
                let cc = t.centroid_px;
                let pose = [
                    m[0] - (c * cc[0] - s * cc[1]),
                    m[1] - (s * cc[0] + c * cc[1]),
                    th,
                ];
                (self.mask_score(observed, &pixels, pose, h), pose)
            })
            .collect();
        let mut minima: Vec<(f64, [f64; 3])> = (0..STEPS)
            .filter(|&k| {
                let prev = scores[(k + STEPS - 1) % STEPS].0;
                let next = scores[(k + 1) % STEPS].0;
                scores[k].0 <= prev && scores[k].0 <= next
            })
            .map(|k| scores[k])
            .collect();
        minima.sort_by(|a, b| a.0.total_cmp(&b.0));
        minima.truncate(keep.max(1) + 1);
        let pitch = self.camera.world_px_per_pixel();
        let stages = coarse_to_fine(pitch);
        let mut fits: Vec<Fit> = minima
            .iter()
            .map(|&(_, p)| self.refine(p, &stages))
            .collect();
        fits.sort_by(|a, b| a.rms.total_cmp(&b.rms));
        fits.truncate(keep.max(1));
        fits
    }
}

/// The ramp schedule from a cold start: about two pixels wide down to the true ramp.
pub fn coarse_to_fine(pitch_px: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut h = (2.0 * pitch_px).max(4.0);
    while h > 2.0 * FINE_RAMP_PX {
        v.push(h);
        h *= 0.5;
    }
    v.push(2.0 * FINE_RAMP_PX);
    v.push(FINE_RAMP_PX);
    v
}

/// The ramp schedule from a warm start (the previous frame's pose).
pub fn warm_schedule(pitch_px: f64) -> Vec<f64> {
    vec![(0.75 * pitch_px).max(2.0 * FINE_RAMP_PX), FINE_RAMP_PX]
}

/// Solves a symmetric 3×3 system (Cramer's rule; `None` when singular).
pub fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if det.abs() < 1e-300 || !det.is_finite() {
        return None;
    }
    let col = |k: usize| {
        let mut a = m;
        for r in 0..3 {
            a[r][k] = b[r];
        }
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let x = [col(0) / det, col(1) / det, col(2) / det];
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// World point of a body point under `pose`.
pub use pushbench_sim::geometry::transform_point as to_world;
