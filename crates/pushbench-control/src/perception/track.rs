//! Frame-to-frame tracking: the warm start of each fit, and the per-push adaptation of the
//! motion model that produces it.
//!
//! Two small models predict the next frame from the last ones:
//! - the pusher follows its PD toward the commanded target with a lag; the displacement per
//!   control step is modelled as `a·(target − p) + b·(last displacement)` and `(a, b)` are
//!   fitted online by recursive least squares (they converge to the PD's step response, about
//!   0.26 and 0.5 for gym_pusht's gains, whatever the spec tells);
//! - the block is quasi-static (it moves only while pushed), so it is predicted still unless
//!   the pusher touches it, and then to keep its last velocity scaled by a follow gain `f`.
//!   After each push the predicted and observed block motion are compared and the gain is
//!   updated as `f ← f·r^(−η)`, `r` = predicted / observed path length (the paper's rule).
//!
//! The predictions only have to land inside the fit's basin (a few px), so they matter for
//! robustness (fewer global re-searches), not for the accuracy of a converged fit.

use pushbench_sim::geometry::Point;

/// Learning rate `η` of the follow-gain update.
pub const FOLLOW_ETA: f64 = 0.5;
/// Forgetting factor of the pusher-lag least squares.
pub const LAG_FORGETTING: f64 = 0.97;

/// The pusher's lag model, fitted online.
#[derive(Debug, Clone, PartialEq)]
pub struct LagModel {
    /// Coefficients `[a, b]`.
    pub coef: [f64; 2],
    p: [[f64; 2]; 2],
    /// Updates so far.
    pub updates: usize,
}

impl Default for LagModel {
    fn default() -> Self {
        LagModel {
            coef: [0.3, 0.5],
            p: [[10.0, 0.0], [0.0, 10.0]],
            updates: 0,
        }
    }
}

impl LagModel {
    /// Predicted displacement for the features `(target − p, last displacement)` of one axis.
    pub fn predict(&self, to_target: f64, last_disp: f64) -> f64 {
        self.coef[0] * to_target + self.coef[1] * last_disp
    }

    /// One recursive-least-squares update with an observed displacement.
    pub fn update(&mut self, to_target: f64, last_disp: f64, observed: f64) {
        let x = [to_target, last_disp];
        let px = [
            self.p[0][0] * x[0] + self.p[0][1] * x[1],
            self.p[1][0] * x[0] + self.p[1][1] * x[1],
        ];
        let denom = LAG_FORGETTING + x[0] * px[0] + x[1] * px[1];
        if denom.abs() < 1e-12 {
            return;
        }
        let k = [px[0] / denom, px[1] / denom];
        let err = observed - self.predict(to_target, last_disp);
        self.coef[0] += k[0] * err;
        self.coef[1] += k[1] * err;
        for i in 0..2 {
            for j in 0..2 {
                self.p[i][j] = (self.p[i][j] - k[i] * px[j]) / LAG_FORGETTING;
            }
        }
        self.updates += 1;
    }
}

/// State of the tracker between frames.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tracker {
    block: Option<[f64; 3]>,
    block_prev: Option<[f64; 3]>,
    pusher: Option<Point>,
    pusher_prev: Option<Point>,
    action: Option<Point>,
    /// The pusher's lag model.
    pub lag: LagModel,
    /// Follow gain of the block while pushed.
    pub follow_gain: f64,
    in_contact: bool,
    push_predicted_px: f64,
    push_observed_px: f64,
    /// Completed pushes seen (contact segments).
    pub pushes: usize,
    /// Consecutive frames whose fit was not trusted.
    pub lost_frames: usize,
}

impl Tracker {
    /// A fresh tracker (no history).
    pub fn new() -> Tracker {
        Tracker {
            follow_gain: 1.0,
            ..Tracker::default()
        }
    }

    /// Remembers the action sent after the last frame (the target the pusher now follows).
    pub fn note_action(&mut self, action: Point) {
        self.action = Some(action);
    }

    /// The last tracked block pose.
    pub fn block(&self) -> Option<[f64; 3]> {
        self.block
    }

    /// The last tracked pusher position.
    pub fn pusher(&self) -> Option<Point> {
        self.pusher
    }

    /// Predicted pusher position in the next frame.
    pub fn predict_pusher(&self) -> Option<Point> {
        let p = self.pusher?;
        let last = self
            .pusher_prev
            .map_or([0.0, 0.0], |q| [p[0] - q[0], p[1] - q[1]]);
        let Some(a) = self.action else { return Some(p) };
        Some([
            p[0] + self.lag.predict(a[0] - p[0], last[0]),
            p[1] + self.lag.predict(a[1] - p[1], last[1]),
        ])
    }

    /// Predicted block pose in the next frame.
    pub fn predict_block(&self) -> Option<[f64; 3]> {
        let b = self.block?;
        match (self.in_contact, self.block_prev) {
            (true, Some(q)) => {
                let f = self.follow_gain;
                Some([
                    b[0] + f * (b[0] - q[0]),
                    b[1] + f * (b[1] - q[1]),
                    b[2] + f * (b[2] - q[2]),
                ])
            }
            _ => Some(b),
        }
    }

    /// Takes a new observation: pusher position, block pose and whether they touch.
    pub fn update(&mut self, pusher: Point, block: [f64; 3], in_contact: bool) {
        if let (Some(p), Some(a)) = (self.pusher, self.action) {
            let last = self
                .pusher_prev
                .map_or([0.0, 0.0], |q| [p[0] - q[0], p[1] - q[1]]);
            for k in 0..2 {
                self.lag.update(a[k] - p[k], last[k], pusher[k] - p[k]);
            }
        }
        if let Some(pred) = self.predict_block()
            && self.in_contact
        {
            let b = self.block.unwrap_or(block);
            self.push_predicted_px += (pred[0] - b[0]).hypot(pred[1] - b[1]);
            self.push_observed_px += (block[0] - b[0]).hypot(block[1] - b[1]);
        }
        if self.in_contact && !in_contact {
            self.end_push();
        }
        self.in_contact = in_contact;
        self.pusher_prev = self.pusher;
        self.pusher = Some(pusher);
        self.block_prev = self.block;
        self.block = Some(block);
        self.lost_frames = 0;
    }

    /// Re-expresses the tracked block poses after the body frame changed (a blind shape was
    /// re-anchored): `f` maps a pose in the old frame to the new one.
    pub fn regauge(&mut self, f: impl Fn([f64; 3]) -> [f64; 3]) {
        self.block = self.block.map(&f);
        self.block_prev = self.block_prev.map(&f);
    }

    /// Keeps the prediction when a frame could not be fitted (counts lost frames).
    pub fn coast(&mut self) {
        self.lost_frames += 1;
    }

    fn end_push(&mut self) {
        self.pushes += 1;
        if self.push_observed_px > 1.0 && self.push_predicted_px > 1.0 {
            let r = self.push_predicted_px / self.push_observed_px;
            self.follow_gain = (self.follow_gain * r.powf(-FOLLOW_ETA)).clamp(0.2, 2.0);
        }
        self.push_predicted_px = 0.0;
        self.push_observed_px = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lag_model_learns_a_linear_response() {
        let mut m = LagModel::default();
        let mut last = 0.0;
        let mut p: f64 = 0.0;
        for k in 0..200 {
            let target = if (k / 20) % 2 == 0 { 100.0 } else { -50.0 };
            let d = 0.26 * (target - p) + 0.45 * last;
            m.update(target - p, last, d);
            p += d;
            last = d;
        }
        assert!((m.coef[0] - 0.26).abs() < 1e-3, "{:?}", m.coef);
        assert!((m.coef[1] - 0.45).abs() < 1e-3, "{:?}", m.coef);
    }
}
