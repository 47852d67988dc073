//! The pusher's PD gains from the observation stream (the `mpc` controller's
//! identification under visibility `shape`).
//!
//! The pusher is kinematic, so its trajectory depends only on the actions and the PD law.
//! [`PusherId`] replays the recorded actions from the episode start for a candidate
//! `(kp, kv)` and fits the observed positions by Gauss–Newton. With gym_pusht's defaults as
//! the prior the fit is exact after one step; from a wrong prior it converges in a few
//! iterations.

use pushbench_planar::geometry::{Point, dot, sub};
use pushbench_planar::pusher::{PusherModel, PusherState};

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
        let mut s = at_rest(self.positions[0]);
        let mut e = 0.0;
        for k in 0..n {
            s = model.step(s, self.actions[k]);
            let d = sub(s.p, self.positions[k + 1]);
            e += dot(d, d);
        }
        e
    }

    /// The velocity (px/s) the pusher has now according to `model`, replaying everything.
    pub fn velocity(&self, model: &PusherModel) -> Point {
        let n = self
            .actions
            .len()
            .min(self.positions.len().saturating_sub(1));
        let mut s = at_rest(self.positions.first().copied().unwrap_or([0.0, 0.0]));
        for k in 0..n {
            s = model.step(s, self.actions[k]);
            // Re-anchor on the observation so position errors do not accumulate.
            if k + 1 < self.positions.len() {
                s.p = self.positions[k + 1];
            }
        }
        s.v
    }

    /// Gauss–Newton fit of `(kp, kv)` starting from `prior` (dt and substeps kept).
    pub fn fit(&self, prior: &PusherModel) -> PusherModel {
        let [mut kp, mut kv] = prior.gains();
        let make = |kp: f64, kv: f64| {
            PusherModel::new([kp, kv], prior.dt_s(), prior.substeps(), prior.radius_px())
        };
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
                let mut s = at_rest(self.positions[0]);
                for k in 0..n {
                    s = m.step(s, self.actions[k]);
                    let d = sub(s.p, self.positions[k + 1]);
                    out.push(d[0]);
                    out.push(d[1]);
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

/// The pusher at rest at `p` (px): how an episode starts.
fn at_rest(p: Point) -> PusherState {
    PusherState { p, v: [0.0, 0.0] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pusher_gains_recovered_from_a_wrong_prior() {
        let truth = PusherModel::gym_pusht();
        let mut id = PusherId::default();
        let mut s = at_rest([100.0, 100.0]);
        id.observe(s.p);
        for k in 0..15 {
            let a = [
                100.0 + 20.0 * (k as f64 * 0.7).sin(),
                100.0 + 15.0 * k as f64,
            ];
            id.act(a);
            s = truth.step(s, a);
            id.observe(s.p);
        }
        let fit = id.fit(&PusherModel::new([60.0, 12.0], 0.01, 10, 15.0));
        let [kp, kv] = fit.gains();
        assert!((kp - 100.0).abs() < 1e-3, "{fit:?}");
        assert!((kv - 20.0).abs() < 1e-3, "{fit:?}");
        let vel = id.velocity(&fit);
        assert!((vel[0] - s.v[0]).abs() < 1e-3 && (vel[1] - s.v[1]).abs() < 1e-3);
    }
}
