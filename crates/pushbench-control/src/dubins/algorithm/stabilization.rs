//! Stabilisation of the flat output along a planned Dubins path (the "stabilization" part of
//! Zhou, Hou and Mason 2019): a feedback on the car's curvature that drives its lateral and
//! heading errors to zero while it travels the path, saturated at the cone's curvature bounds.
//!
//! With arc length `s` as the independent variable the error dynamics of a unicycle about a
//! reference path are `e_y' = sin e_ψ`, `e_ψ' = κ − κ_ref`; the law
//! `κ = κ_ref − k_y e_y − k_ψ sin e_ψ` makes them a critically damped second-order system in
//! `s` with characteristic length `L` (`k_y = 1/L²`, `k_ψ = 2/L`).

use pushbench_planar::dubins::DubinsPath;
use pushbench_planar::geometry::{Pose, wrap_angle};

/// Where the car is relative to its path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathError {
    /// Arc length of the closest path point, px.
    pub s_px: f64,
    /// Signed lateral offset of the car from that point (positive = to the path's left), px.
    pub lateral_px: f64,
    /// Car heading minus path heading, rad in (−π, π].
    pub heading_rad: f64,
    /// Path curvature at that point, 1/px.
    pub kappa_ref: f64,
    /// Distance left to the end of the path, px.
    pub remaining_px: f64,
}

/// The path-following feedback with characteristic length `length_px`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stabilizer {
    /// Distance over which errors decay (critically damped), px.
    pub length_px: f64,
}

impl Stabilizer {
    /// The projection of `car` on `path`, searching arc lengths in `[s_min, s_max]` px.
    pub fn error(&self, path: &DubinsPath, car: Pose, s_min: f64, s_max: f64) -> PathError {
        let len = path.length_px();
        let (lo, hi) = (s_min.clamp(0.0, len), s_max.clamp(0.0, len));
        let dist2 = |s: f64| {
            let p = path.sample(s);
            (p[0] - car[0]).powi(2) + (p[1] - car[1]).powi(2)
        };
        // Coarse scan, then golden-section refinement around the best sample.
        let n = (((hi - lo) / 1.0).ceil() as usize).clamp(1, 2000);
        let mut best = (lo, dist2(lo));
        for i in 1..=n {
            let s = lo + (hi - lo) * i as f64 / n as f64;
            let d = dist2(s);
            if d < best.1 {
                best = (s, d);
            }
        }
        let h = (hi - lo) / n as f64;
        let (mut a, mut b) = ((best.0 - h).max(lo), (best.0 + h).min(hi));
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..40 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if dist2(c) < dist2(d) {
                b = d;
            } else {
                a = c;
            }
        }
        let s = 0.5 * (a + b);
        let p = path.sample(s);
        let (sh, ch) = p[2].sin_cos();
        let dx = [car[0] - p[0], car[1] - p[1]];
        PathError {
            s_px: s,
            lateral_px: -sh * dx[0] + ch * dx[1],
            heading_rad: wrap_angle(car[2] - p[2]),
            kappa_ref: path.curvature_at(s),
            remaining_px: len - s,
        }
    }

    /// The curvature command for `err`, clamped to `[kappa_min, kappa_max]` (1/px).
    pub fn curvature(&self, err: &PathError, kappa_min: f64, kappa_max: f64) -> f64 {
        let l = self.length_px.max(1e-6);
        let k = err.kappa_ref - err.lateral_px / (l * l) - 2.0 * err.heading_rad.sin() / l;
        k.clamp(kappa_min, kappa_max)
    }
}
