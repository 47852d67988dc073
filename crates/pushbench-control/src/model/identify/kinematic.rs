//! CoG and I/m from the kinematics of single-contact pushes (the `mpc` controller's
//! identification).
//!
//! Uniform density gives the centre of gravity and ρ² = I/m from the polygon, which is exact
//! for the letters but not for Push-T's T (CoG (0, 45), moment 3000, not the area values
//! (0, 40.7) and 1932). In the quasi-static frictionless model the CoG moves along the contact
//! normal `n`, so over one control step with body-frame origin displacement `Δo` and rotation
//! `Δθ`: `Δθ·(n·c) = −Δo·t` (t = n turned by 90°) — linear in the CoG `c`, whatever the push
//! force — and `Δθ·ρ² = λ·τ` with `λ = −Δo·n − Δθ·(c × n)` and the torque arm
//! `τ = (c − q) × n`. [`InertiaId`] accumulates these equations over clean single-contact
//! steps (least squares, regularised toward the uniform-density prior).

use pushbench_planar::geometry::{Point, cross, dot, perp, rotate, sub};
use pushbench_planar::push_model::Inertia;

/// Least-squares estimate of the CoG and ρ² from pushes.
#[derive(Debug, Clone, PartialEq)]
pub struct InertiaId {
    prior: Inertia,
    /// One row per informative step: (Δθ rad, normal n, contact point q, body-frame Δo px).
    rows: Vec<(f64, Point, Point, Point)>,
    /// Informative steps seen.
    pub samples: usize,
}

/// Weight of the prior in the normal equations (as many rad² of rotation as it is worth).
const PRIOR_WEIGHT: f64 = 4e-4;
/// Smallest rotation in a step for it to inform the estimate, rad.
const MIN_ROTATION_RAD: f64 = 2e-3;
/// Steps needed before the estimate leaves the prior.
const MIN_SAMPLES: usize = 4;
/// Largest CoG offset from the area centroid accepted, px (a block of uniform thickness with
/// a few px of extra mass somewhere; anything further is a fit gone wrong).
const MAX_COG_SHIFT_PX: f64 = 15.0;

impl InertiaId {
    /// Starts from a prior (uniform density).
    pub fn new(prior: Inertia) -> InertiaId {
        InertiaId {
            prior,
            rows: Vec::new(),
            samples: 0,
        }
    }

    /// Adds one control step in single contact: origin poses before and after, and the
    /// contact's body-frame point `q` and outward normal `n` during the step.
    pub fn add_step(&mut self, before: [f64; 3], after: [f64; 3], q: Point, n: Point) {
        let dth = pushbench_planar::geometry::wrap_angle(after[2] - before[2]);
        let mid = before[2] + 0.5 * dth;
        let d_o = rotate(sub([after[0], after[1]], [before[0], before[1]]), -mid);
        if dth.abs() < MIN_ROTATION_RAD || !d_o.iter().all(|v| v.is_finite()) {
            return;
        }
        self.rows.push((dth, n, q, d_o));
        self.samples += 1;
    }

    /// Least-squares CoG over the rows with `keep[i]`, prior included.
    fn fit_cog(&self, keep: &[bool]) -> Option<Point> {
        let w = PRIOR_WEIGHT;
        let mut a = [[w, 0.0], [0.0, w]];
        let mut b = [w * self.prior.cog[0], w * self.prior.cog[1]];
        for (&(dth, n, _, d_o), &k) in self.rows.iter().zip(keep) {
            if !k {
                continue;
            }
            // Row: Δθ·nᵀ c = −Δo·t.
            let row = [dth * n[0], dth * n[1]];
            let rhs = -dot(d_o, perp(n));
            for i in 0..2 {
                for j in 0..2 {
                    a[i][j] += row[i] * row[j];
                }
                b[i] += row[i] * rhs;
            }
        }
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if det.abs() < 1e-18 {
            return None;
        }
        Some([
            (a[1][1] * b[0] - a[0][1] * b[1]) / det,
            (a[0][0] * b[1] - a[1][0] * b[0]) / det,
        ])
    }

    /// The current estimate (the prior until enough steps were seen, or when the fit is
    /// implausible). Rows whose CoG residual is far above the median are dropped once
    /// (steps where a second contact or a wall touched the block).
    pub fn estimate(&self) -> Inertia {
        if self.samples < MIN_SAMPLES {
            return self.prior;
        }
        let mut keep = vec![true; self.rows.len()];
        let Some(mut c) = self.fit_cog(&keep) else {
            return self.prior;
        };
        let resid: Vec<f64> = self
            .rows
            .iter()
            .map(|&(dth, n, _, d_o)| (dth * dot(n, c) + dot(d_o, perp(n))).abs())
            .collect();
        let mut sorted = resid.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        for (k, r) in keep.iter_mut().zip(&resid) {
            *k = *r <= 4.0 * median + 0.02;
        }
        if keep.iter().filter(|k| **k).count() < MIN_SAMPLES {
            return self.prior;
        }
        match self.fit_cog(&keep) {
            Some(c2) => c = c2,
            None => return self.prior,
        }
        // ρ²: Δθ·ρ² = λ·τ, λ = −Δo·n − Δθ·(c × n), τ = (c − q) × n; prior-weighted.
        let w = PRIOR_WEIGHT;
        let (mut num, mut den) = (w * self.prior.inertia_ratio_px2, w);
        for (&(dth, n, q, d_o), &k) in self.rows.iter().zip(&keep) {
            if !k {
                continue;
            }
            let lambda = -dot(d_o, n) - dth * cross(c, n);
            let tau = cross(sub(c, q), n);
            num += dth * lambda * tau;
            den += dth * dth;
        }
        let rho2 = num / den;
        let shift = pushbench_planar::geometry::dist(c, self.prior.cog);
        let plausible = rho2.is_finite()
            && rho2 > 0.4 * self.prior.inertia_ratio_px2
            && rho2 < 2.5 * self.prior.inertia_ratio_px2
            && shift <= MAX_COG_SHIFT_PX;
        if !plausible {
            return self.prior;
        }
        Inertia {
            cog: c,
            inertia_ratio_px2: rho2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_planar::push_model::{advance, push_twist};

    #[test]
    fn cog_and_rho2_recovered_from_model_pushes() {
        let truth = Inertia {
            cog: [0.0, 45.0],
            inertia_ratio_px2: 3000.0,
        };
        let prior = Inertia {
            cog: [0.0, 40.7],
            inertia_ratio_px2: 1932.0,
        };
        let mut id = InertiaId::new(prior);
        // Pushes on several faces of a T-like block, small steps of the exact arc.
        let contacts = [
            ([-60.0, 15.0], [-1.0, 0.0]),
            ([30.0, 0.0], [0.0, -1.0]),
            ([15.0, 80.0], [1.0, 0.0]),
            ([-40.0, 30.0], [0.0, 1.0]),
        ];
        let mut pose = [200.0, 200.0, 0.3];
        for (q, n) in contacts {
            let tw = push_twist(q, n, &truth);
            for _ in 0..10 {
                let next = advance(pose, truth.cog, &tw, 3.0);
                id.add_step(pose, next, q, n);
                pose = next;
            }
        }
        let est = id.estimate();
        assert!(
            (est.cog[0] - 0.0).abs() < 0.3 && (est.cog[1] - 45.0).abs() < 0.3,
            "{est:?}"
        );
        assert!((est.inertia_ratio_px2 - 3000.0).abs() < 60.0, "{est:?}");
    }
}
