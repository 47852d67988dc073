//! Online identification of what the `shape` visibility level withholds.
//!
//! Two things are estimated from the observation stream alone.
//!
//! **Pusher gains.** The pusher is kinematic, so its trajectory depends only on the actions
//! and the PD law. [`PusherId`] replays the recorded actions from the episode start for a
//! candidate `(kp, kv)` and fits the observed positions by Gauss–Newton. With gym_pusht's
//! defaults as the prior the fit is exact after one step; from a wrong prior it converges in a
//! few iterations.
//!
//! **Mass distribution.** Uniform density gives the centre of gravity and ρ² = I/m from the
//! polygon, which is exact for the letters but not for Push-T's T (CoG (0, 45), moment 3000,
//! not the area values (0, 40.7) and 1932). In the quasi-static frictionless model the CoG
//! moves along the contact normal `n`, so over one control step with body-frame origin
//! displacement `Δo` and rotation `Δθ`: `Δθ·(n·c) = −Δo·t` (t = n turned by 90°) — linear in the
//! CoG `c`, whatever the push force — and `Δθ·ρ² = λ·τ` with `λ = −Δo·n − Δθ·(c × n)` and the
//! torque arm `τ = (c − q) × n`. [`InertiaId`] accumulates these equations over clean
//! single-contact steps (least squares, regularised toward the uniform-density prior).

use super::pusher::PusherModel;
use pushbench_planar::geometry::{Point, cross, dot, perp, rotate, sub};
use pushbench_planar::push_model::Inertia;

/// Replays actions through a candidate pusher model and fits its gains.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PusherId {
    /// Observed positions, px (index 0 = reset).
    positions: Vec<Point>,
    /// Actions sent after each observation.
    actions: Vec<Point>,
}

impl PusherId {
    /// Records an observed pusher position.
    pub fn observe(&mut self, p: Point) {
        self.positions.push(p);
    }

    /// Records the action sent after the last observation.
    pub fn act(&mut self, a: Point) {
        self.actions.push(a);
    }

    /// Sum of squared position errors (px²) of replaying the last `window` steps with `model`,
    /// starting from rest at the first position (the reset state).
    pub fn replay_error(&self, model: &PusherModel) -> f64 {
        let n = self
            .actions
            .len()
            .min(self.positions.len().saturating_sub(1));
        if n == 0 {
            return 0.0;
        }
        let mut p = self.positions[0];
        let mut v = [0.0, 0.0];
        let mut e = 0.0;
        for k in 0..n {
            let (np, nv) = model.step(p, v, self.actions[k]);
            let d = sub(np, self.positions[k + 1]);
            e += dot(d, d);
            p = np;
            v = nv;
        }
        e
    }

    /// The velocity (px/s) the pusher has now according to `model`, replaying everything.
    pub fn velocity(&self, model: &PusherModel) -> Point {
        let n = self
            .actions
            .len()
            .min(self.positions.len().saturating_sub(1));
        let mut p = self.positions.first().copied().unwrap_or([0.0, 0.0]);
        let mut v = [0.0, 0.0];
        for k in 0..n {
            let (np, nv) = model.step(p, v, self.actions[k]);
            // Re-anchor on the observation so position errors do not accumulate.
            p = if k + 1 < self.positions.len() {
                self.positions[k + 1]
            } else {
                np
            };
            v = nv;
        }
        v
    }

    /// Gauss–Newton fit of `(kp, kv)` starting from `prior` (dt and substeps kept).
    pub fn fit(&self, prior: &PusherModel) -> PusherModel {
        let mut kp = prior.kp;
        let mut kv = prior.kv;
        let make = |kp: f64, kv: f64| PusherModel::new(kp, kv, prior.dt_s, prior.substeps);
        let mut err = self.replay_error(&make(kp, kv));
        for _ in 0..30 {
            if err < 1e-12 {
                break;
            }
            let hp = 1e-4 * kp.abs().max(1.0);
            let hv = 1e-4 * kv.abs().max(1.0);
            let residuals = |m: &PusherModel| -> Vec<f64> {
                let n = self
                    .actions
                    .len()
                    .min(self.positions.len().saturating_sub(1));
                let mut out = Vec::with_capacity(2 * n);
                let mut p = self.positions[0];
                let mut v = [0.0, 0.0];
                for k in 0..n {
                    let (np, nv) = m.step(p, v, self.actions[k]);
                    let d = sub(np, self.positions[k + 1]);
                    out.push(d[0]);
                    out.push(d[1]);
                    p = np;
                    v = nv;
                }
                out
            };
            let r0 = residuals(&make(kp, kv));
            let rp = residuals(&make(kp + hp, kv));
            let rv = residuals(&make(kp, kv + hv));
            let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for i in 0..r0.len() {
                let jp = (rp[i] - r0[i]) / hp;
                let jv = (rv[i] - r0[i]) / hv;
                a11 += jp * jp;
                a12 += jp * jv;
                a22 += jv * jv;
                b1 += jp * r0[i];
                b2 += jv * r0[i];
            }
            let det = a11 * a22 - a12 * a12;
            if det.abs() < 1e-18 {
                break;
            }
            let dkp = -(a22 * b1 - a12 * b2) / det;
            let dkv = -(a11 * b2 - a12 * b1) / det;
            // Backtracking keeps the fit stable far from the optimum.
            let mut t = 1.0;
            let mut improved = false;
            for _ in 0..12 {
                let (nkp, nkv) = (kp + t * dkp, kv + t * dkv);
                if nkp > 0.0 && nkv >= 0.0 {
                    let e = self.replay_error(&make(nkp, nkv));
                    if e < err {
                        kp = nkp;
                        kv = nkv;
                        err = e;
                        improved = true;
                        break;
                    }
                }
                t *= 0.5;
            }
            if !improved {
                break;
            }
        }
        make(kp, kv)
    }

    /// Steps recorded.
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    /// Whether nothing was recorded yet.
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }
}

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
    fn pusher_gains_recovered_from_a_wrong_prior() {
        let truth = PusherModel::gym_pusht();
        let mut id = PusherId::default();
        let (mut p, mut v) = ([100.0, 100.0], [0.0, 0.0]);
        id.observe(p);
        for k in 0..15 {
            let a = [
                100.0 + 20.0 * (k as f64 * 0.7).sin(),
                100.0 + 15.0 * k as f64,
            ];
            id.act(a);
            let (np, nv) = truth.step(p, v, a);
            p = np;
            v = nv;
            id.observe(p);
        }
        let fit = id.fit(&PusherModel::new(60.0, 12.0, 0.01, 10));
        assert!((fit.kp - 100.0).abs() < 1e-3, "{fit:?}");
        assert!((fit.kv - 20.0).abs() < 1e-3, "{fit:?}");
        let vel = id.velocity(&fit);
        assert!((vel[0] - v[0]).abs() < 1e-3 && (vel[1] - v[1]).abs() < 1e-3);
    }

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
