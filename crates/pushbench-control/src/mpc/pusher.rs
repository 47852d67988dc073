//! The pusher's own dynamics: a PD-driven kinematic disc, exactly linear.
//!
//! Each substep gym_pusht sets `v ← v + (kp·(a − p) − kv·v)·dt`, then Chipmunk moves the
//! kinematic disc by `v·dt`; contacts never push back on a kinematic body. So the pusher's
//! state (p, v) after a control step is a known linear function of the state before and of
//! the action, per axis. That lets the controller (1) know the pusher's velocity exactly
//! without observing it, and (2) invert the map: pick the action that puts the pusher where
//! it should be at the end of the step ("dead-beat" tracking), which removes the PD lag.

use pushbench_planar::geometry::Point;

/// PD gains and timing of the pusher.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PusherModel {
    /// Proportional gain, 1/s².
    pub kp: f64,
    /// Velocity gain, 1/s.
    pub kv: f64,
    /// Physics substep, s.
    pub dt_s: f64,
    /// Substeps per control step.
    pub substeps: u32,
    /// Per-axis step map: `[p', v'] = a_mat·[p, v] + b_vec·action` (p in px, v in px/s).
    a_mat: [[f64; 2]; 2],
    b_vec: [f64; 2],
}

impl PusherModel {
    /// The model for given gains and timing.
    pub fn new(kp: f64, kv: f64, dt_s: f64, substeps: u32) -> PusherModel {
        let mut m = PusherModel {
            kp,
            kv,
            dt_s,
            substeps,
            a_mat: [[1.0, 0.0], [0.0, 1.0]],
            b_vec: [0.0, 0.0],
        };
        let e_p = m.step_axis(1.0, 0.0, 0.0);
        let e_v = m.step_axis(0.0, 1.0, 0.0);
        let e_a = m.step_axis(0.0, 0.0, 1.0);
        m.a_mat = [[e_p.0, e_v.0], [e_p.1, e_v.1]];
        m.b_vec = [e_a.0, e_a.1];
        m
    }

    /// gym_pusht's pusher: kp 100, kv 20, dt 0.01 s, 10 substeps.
    pub fn gym_pusht() -> PusherModel {
        PusherModel::new(100.0, 20.0, 0.01, 10)
    }

    /// One control step of one axis, with gym_pusht's operation order (so positions match
    /// the simulator to the last bit): returns (p px, v px/s).
    pub fn step_axis(&self, mut p: f64, mut v: f64, a: f64) -> (f64, f64) {
        for _ in 0..self.substeps {
            let acc = self.kp * (a - p) + self.kv * (0.0 - v);
            v += acc * self.dt_s;
            p += v * self.dt_s;
        }
        (p, v)
    }

    /// One control step of the pusher toward `action`: (position px, velocity px/s).
    pub fn step(&self, p: Point, v: Point, action: Point) -> (Point, Point) {
        let x = self.step_axis(p[0], v[0], action[0]);
        let y = self.step_axis(p[1], v[1], action[1]);
        ([x.0, y.0], [x.1, y.1])
    }

    /// Positions after each substep of one control step (to check a path for collisions).
    pub fn substep_positions(&self, p: Point, v: Point, action: Point) -> Vec<Point> {
        let (mut p, mut v) = (p, v);
        let mut out = Vec::with_capacity(self.substeps as usize);
        for _ in 0..self.substeps {
            for i in 0..2 {
                let acc = self.kp * (action[i] - p[i]) + self.kv * (0.0 - v[i]);
                v[i] += acc * self.dt_s;
                p[i] += v[i] * self.dt_s;
            }
            out.push(p);
        }
        out
    }

    /// The action that best reaches position `p_des` (px) and velocity `v_des` (px/s) at the
    /// end of the step, weighting velocity errors by `w_vel` (s²): `w_vel = 0` is dead-beat
    /// on position.
    pub fn action_for(&self, p: Point, v: Point, p_des: Point, v_des: Point, w_vel: f64) -> Point {
        let [[app, apv], [avp, avv]] = self.a_mat;
        let [bp, bv] = self.b_vec;
        let mut out = [0.0; 2];
        for i in 0..2 {
            let free_p = app * p[i] + apv * v[i];
            let free_v = avp * p[i] + avv * v[i];
            let num = bp * (p_des[i] - free_p) + w_vel * bv * (v_des[i] - free_v);
            let den = bp * bp + w_vel * bv * bv;
            out[i] = num / den;
        }
        out
    }
}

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
                let t = model.dt_s * f64::from(model.substeps);
                self.velocity = [(p[0] - prev[0]) / t, (p[1] - prev[1]) / t];
            }
        }
        self.position = p;
        self.last_obs = Some(p);
        self.predicted = None;
    }

    /// Records the action sent: predicts the next position and velocity.
    pub fn act(&mut self, action: Point, model: &PusherModel) {
        let (p, v) = model.step(self.position, self.velocity, action);
        self.predicted = Some(p);
        self.velocity = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_beat_reaches_the_target_position() {
        let m = PusherModel::gym_pusht();
        let (p, v) = ([100.0, 200.0], [30.0, -50.0]);
        let a = m.action_for(p, v, [120.0, 190.0], [0.0, 0.0], 0.0);
        let (p2, _) = m.step(p, v, a);
        assert!((p2[0] - 120.0).abs() < 1e-9 && (p2[1] - 190.0).abs() < 1e-9);
    }

    #[test]
    fn matrix_form_matches_substeps() {
        let m = PusherModel::gym_pusht();
        let (p, v) = m.step([10.0, 20.0], [5.0, 1.0], [50.0, -20.0]);
        let subs = m.substep_positions([10.0, 20.0], [5.0, 1.0], [50.0, -20.0]);
        assert_eq!(subs.last().copied(), Some(p));
        let a = m.action_for([10.0, 20.0], [5.0, 1.0], p, v, 0.0);
        assert!((a[0] - 50.0).abs() < 1e-9 && (a[1] + 20.0).abs() < 1e-9);
    }
}
