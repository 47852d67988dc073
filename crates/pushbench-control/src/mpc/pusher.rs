//! The pusher's unobserved velocity, tracked from the actions sent and the positions seen.
//!
//! The pusher's PD drive is exactly known ([`pushbench_planar::pusher`]): as long as its
//! predictions match the observed positions, the model's velocity is the pusher's. When they
//! stop matching (gains other than assumed), a finite difference stands in until
//! identification ([`crate::model::identify`]) refits the gains.

use pushbench_planar::geometry::Point;
use pushbench_planar::pusher::{PusherModel, PusherState};

/// Tracks the pusher's unobserved velocity from the actions sent and the positions seen.
#[derive(Debug, Clone, PartialEq)]
pub struct PusherTracker {
    /// Last known position, px.
    pub position: Point,
    /// Velocity estimate, px/s.
    pub velocity: Point,
    /// Whether the last prediction matched the observation (the model is exact).
    pub in_sync: bool,
    predicted: Option<Point>,
    last_obs: Option<Point>,
}

impl PusherTracker {
    /// A tracker for a pusher at rest at `p` (gym_pusht resets the pusher's velocity to 0).
    pub fn new(p: Point) -> PusherTracker {
        PusherTracker {
            position: p,
            velocity: [0.0, 0.0],
            in_sync: true,
            predicted: None,
            last_obs: None,
        }
    }

    /// Feeds a new observed position: keeps the model's velocity when the prediction matched
    /// (to 1e-6 px), else falls back to a finite-difference estimate.
    pub fn observe(&mut self, p: Point, model: &PusherModel) {
        if let Some(pred) = self.predicted {
            let err = (pred[0] - p[0]).hypot(pred[1] - p[1]);
            self.in_sync = err < 1e-6;
            if let (false, Some(prev)) = (self.in_sync, self.last_obs) {
                let t = model.step_s();
                self.velocity = [(p[0] - prev[0]) / t, (p[1] - prev[1]) / t];
            }
        }
        self.position = p;
        self.last_obs = Some(p);
        self.predicted = None;
    }

    /// Records the action sent: predicts the next position and velocity.
    pub fn act(&mut self, action: Point, model: &PusherModel) {
        let s = PusherState {
            p: self.position,
            v: self.velocity,
        };
        let n = model.step(s, action);
        self.predicted = Some(n.p);
        self.velocity = n.v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tracker_knows_the_velocity_while_in_sync_and_differences_when_not() {
        let m = PusherModel::gym_pusht();
        let mut t = PusherTracker::new([100.0, 100.0]);
        t.act([140.0, 100.0], &m);
        let truth = m.step(
            PusherState {
                p: [100.0, 100.0],
                v: [0.0, 0.0],
            },
            [140.0, 100.0],
        );
        t.observe(truth.p, &m);
        assert!(t.in_sync);
        assert_eq!(t.velocity, truth.v);
        // Observed elsewhere than predicted: the velocity is the mean over the step.
        t.act([180.0, 100.0], &m);
        let seen = [truth.p[0] + 5.0, truth.p[1]];
        t.observe(seen, &m);
        assert!(!t.in_sync);
        assert_eq!(t.velocity, [(seen[0] - truth.p[0]) / 0.1, 0.0]);
    }
}
