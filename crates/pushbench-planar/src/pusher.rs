//! The pusher: gym_pusht's kinematic disc, whose velocity a PD law drives toward the action
//! target at every physics substep. One model for the world and every controller.
//!
//! Each substep gym_pusht sets `v ← v + (kp·(target − p) + kv·(0 − v))·dt`, then Chipmunk moves
//! the kinematic disc by `v·dt`; contacts never push back on a kinematic body. So the model is
//! exact, contact or not, in two forms:
//! - **state stepping** ([`PusherModel::substep`], [`PusherModel::step`]): the substeps in the
//!   world's operation order, bit-identical with the simulator (the world's own step uses
//!   [`PusherModel::pd_velocity`]);
//! - **the closed-form per-axis linear map** of one control step, `p' = a₁p + a₂v + a₃·target`,
//!   `v' = b₁p + b₂v + b₃·target` ([`PusherModel::predict`]): the same values to ~1e-13 (its
//!   rounding differs), and invertible, which gives the one-step ("dead-beat") action
//!   ([`PusherModel::action_for`]) and the velocity the pusher must have had
//!   ([`PusherModel::infer_velocity`]), so a controller needs no velocity sensor.

use crate::constants::{DT_S, PD_GAINS, PUSHER_RADIUS_PX, SUBSTEPS};
use crate::geometry::Point;

/// The pusher's state: position (px) and velocity (px/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PusherState {
    /// Position, px.
    pub p: Point,
    /// Velocity, px/s.
    pub v: Point,
}

/// The pusher drive: PD gains, timing and disc radius (plain data; the linear map of one
/// control step is derived once by [`PusherModel::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PusherModel {
    gains: [f64; 2],
    dt_s: f64,
    substeps: u32,
    radius_px: f64,
    /// Position after one control step per axis: `p' = pos[0]·p + pos[1]·v + pos[2]·target`.
    pos: [f64; 3],
    /// Velocity after one control step per axis: `v' = vel[0]·p + vel[1]·v + vel[2]·target`.
    vel: [f64; 3],
}

impl PusherModel {
    /// A drive with gains `[kp 1/s², kv 1/s]`, substep `dt_s` (s), `substeps` per control step
    /// and disc radius `radius_px`.
    pub fn new(gains: [f64; 2], dt_s: f64, substeps: u32, radius_px: f64) -> PusherModel {
        let mut m = PusherModel {
            gains,
            dt_s,
            substeps,
            radius_px,
            pos: [0.0; 3],
            vel: [0.0; 3],
        };
        // The response of one axis to a unit position, velocity and target.
        let response = |p: f64, v: f64, target: f64| {
            let s = PusherState {
                p: [p, 0.0],
                v: [v, 0.0],
            };
            let n = m.step(s, [target, 0.0]);
            (n.p[0], n.v[0])
        };
        let (p1, v1) = response(1.0, 0.0, 0.0);
        let (p2, v2) = response(0.0, 1.0, 0.0);
        let (p3, v3) = response(0.0, 0.0, 1.0);
        m.pos = [p1, p2, p3];
        m.vel = [v1, v2, v3];
        m
    }

    /// gym_pusht's drive (`pushbench_planar::constants`): kp 100, kv 20, dt 0.01 s,
    /// 10 substeps, radius 15 px.
    pub fn gym_pusht() -> PusherModel {
        PusherModel::new(PD_GAINS, DT_S, SUBSTEPS as u32, PUSHER_RADIUS_PX)
    }

    /// PD gains `[kp 1/s², kv 1/s]`.
    pub fn gains(&self) -> [f64; 2] {
        self.gains
    }

    /// Physics substep, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Physics substeps per control step.
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Disc radius, px.
    pub fn radius_px(&self) -> f64 {
        self.radius_px
    }

    /// Duration of one control step, s.
    pub fn step_s(&self) -> f64 {
        self.dt_s * f64::from(self.substeps)
    }

    /// The velocity the PD law sets at the start of a substep from position `p` (px) and
    /// velocity `v` (px/s) toward `target` (px), px/s, with gym_pusht's operation order
    /// (`acc = kp·(target − p) + kv·(0 − v)`, `v + acc·dt`). The world sets exactly this before
    /// each `cpSpaceStep`.
    #[inline]
    pub fn pd_velocity(&self, p: Point, v: Point, target: Point) -> Point {
        let [kp, kv] = self.gains;
        let axis = |i: usize| {
            let acc = kp * (target[i] - p[i]) + kv * (0.0 - v[i]);
            v[i] + acc * self.dt_s
        };
        [axis(0), axis(1)]
    }

    /// One physics substep toward `target` (px): the PD velocity, then the kinematic move
    /// `p + v·dt` (Chipmunk's integration), bit-identical with the world.
    #[inline]
    pub fn substep(&self, s: PusherState, target: Point) -> PusherState {
        let v = self.pd_velocity(s.p, s.v, target);
        PusherState {
            p: [s.p[0] + v[0] * self.dt_s, s.p[1] + v[1] * self.dt_s],
            v,
        }
    }

    /// One control step toward `target` (px), substep by substep (bit-identical with the world).
    pub fn step(&self, s: PusherState, target: Point) -> PusherState {
        self.substep_states(s, target).last().unwrap_or(s)
    }

    /// The state after each substep of one control step toward `target` (to check the disc's
    /// path for collisions).
    pub fn substep_states(
        &self,
        s: PusherState,
        target: Point,
    ) -> impl Iterator<Item = PusherState> + '_ {
        let mut s = s;
        (0..self.substeps).map(move |_| {
            s = self.substep(s, target);
            s
        })
    }

    /// One control step toward `target` by the closed-form linear map (see the module docs).
    pub fn predict(&self, s: PusherState, target: Point) -> PusherState {
        let [pp, pv, pa] = self.pos;
        let [vp, vv, va] = self.vel;
        let axis = |i: usize| {
            (
                pp * s.p[i] + pv * s.v[i] + pa * target[i],
                vp * s.p[i] + vv * s.v[i] + va * target[i],
            )
        };
        let (x, y) = (axis(0), axis(1));
        PusherState {
            p: [x.0, y.0],
            v: [x.1, y.1],
        }
    }

    /// The target that best puts the pusher at `p_des` (px) moving at `v_des` (px/s) after one
    /// control step: least squares on the linear map, velocity errors weighted by `w_vel_s2`
    /// (s²). `w_vel_s2 = 0` is dead-beat on position. Unclamped.
    pub fn action_for(&self, s: PusherState, p_des: Point, v_des: Point, w_vel_s2: f64) -> Point {
        let [pp, pv, pa] = self.pos;
        let [vp, vv, va] = self.vel;
        let axis = |i: usize| {
            let free_p = pp * s.p[i] + pv * s.v[i];
            let free_v = vp * s.p[i] + vv * s.v[i];
            let num = pa * (p_des[i] - free_p) + w_vel_s2 * va * (v_des[i] - free_v);
            let den = pa * pa + w_vel_s2 * va * va;
            num / den
        };
        [axis(0), axis(1)]
    }

    /// The velocity (px/s) the pusher had at `p0` (px) when one control step toward `target`
    /// brought it to `p1` (px): the linear map inverted; `None` when the map does not depend
    /// on the velocity (a degenerate drive).
    pub fn infer_velocity(&self, p0: Point, p1: Point, target: Point) -> Option<Point> {
        let [pp, pv, pa] = self.pos;
        if pv.abs() < 1e-12 {
            return None;
        }
        Some([
            (p1[0] - pp * p0[0] - pa * target[0]) / pv,
            (p1[1] - pp * p0[1] - pa * target[1]) / pv,
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: PusherState = PusherState {
        p: [100.0, 200.0],
        v: [30.0, -50.0],
    };

    #[test]
    fn linear_map_matches_the_substeps() {
        let m = PusherModel::gym_pusht();
        let a = [300.0, 120.0];
        let n = m.step(S, a);
        let l = m.predict(S, a);
        for i in 0..2 {
            assert!((n.p[i] - l.p[i]).abs() < 1e-9 && (n.v[i] - l.v[i]).abs() < 1e-9);
        }
        assert_eq!(m.substep_states(S, a).last(), Some(n));
        assert_eq!(m.substep_states(S, a).count(), 10);
        let v0 = m.infer_velocity(S.p, n.p, a).unwrap();
        assert!((v0[0] - 30.0).abs() < 1e-6 && (v0[1] + 50.0).abs() < 1e-6);
    }

    #[test]
    fn substep_is_the_pd_law_then_the_kinematic_move() {
        let m = PusherModel::gym_pusht();
        let a = [300.0, 120.0];
        let n = m.substep(S, a);
        // v + (100·(a − p) − 20·v)·0.01, then p + v·0.01, computed by hand.
        assert_eq!(
            n.v,
            [
                30.0 + (100.0 * 200.0 - 600.0) * 0.01,
                -50.0 + (100.0 * -80.0 + 1000.0) * 0.01
            ]
        );
        assert_eq!(n.p, [100.0 + n.v[0] * 0.01, 200.0 + n.v[1] * 0.01]);
    }

    #[test]
    fn dead_beat_reaches_the_target_position() {
        let m = PusherModel::gym_pusht();
        let a = m.action_for(S, [120.0, 190.0], [0.0, 0.0], 0.0);
        let n = m.step(S, a);
        assert!((n.p[0] - 120.0).abs() < 1e-9 && (n.p[1] - 190.0).abs() < 1e-9);
        // With both targets reachable only in position, the weighted fit recovers the action.
        let b = m.action_for(S, n.p, n.v, 1.0);
        assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
    }

    #[test]
    fn a_drive_without_velocity_memory_cannot_infer_velocity() {
        let m = PusherModel::new([100.0, 20.0], 0.01, 0, 15.0);
        assert_eq!(m.step(S, [0.0, 0.0]), S);
        assert_eq!(m.infer_velocity(S.p, S.p, [0.0, 0.0]), None);
    }
}
