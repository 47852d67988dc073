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
//!
//! A drive may have a speed limit ([`PusherModel::with_max_speed`]): an arm's Cartesian
//! controller runs the same PD on its reference point and caps the reference's speed after
//! each physics step. gym_pusht's disc has none. Where the limit binds the map is no longer
//! linear: [`PusherModel::predict`] then steps substep by substep, [`PusherModel::action_for`]
//! keeps to the largest part of the linear move that stays under the limit (so predictions stay
//! exact), and [`PusherModel::infer_velocity`] refines its linear guess against the stepped
//! model.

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
    /// Speed limit of the drive, px/s (infinite: none).
    max_speed_px_s: f64,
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
            max_speed_px_s: f64::INFINITY,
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

    /// This drive with its speed capped at `max_speed_px_s` (px/s) after every substep's PD
    /// update, as an arm's Cartesian controller caps its reference point.
    pub fn with_max_speed(mut self, max_speed_px_s: f64) -> PusherModel {
        self.max_speed_px_s = max_speed_px_s;
        self
    }

    /// Speed limit, px/s (infinite: none).
    pub fn max_speed_px_s(&self) -> f64 {
        self.max_speed_px_s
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

    /// The velocity the drive sets at the start of a substep: [`PusherModel::pd_velocity`],
    /// scaled down to the speed limit when it exceeds it. Without a limit, exactly the PD's.
    #[inline]
    pub fn drive_velocity(&self, p: Point, v: Point, target: Point) -> Point {
        let v = self.pd_velocity(p, v, target);
        if self.max_speed_px_s.is_finite() {
            let speed = v[0].hypot(v[1]);
            if speed > self.max_speed_px_s {
                let k = self.max_speed_px_s / speed;
                return [v[0] * k, v[1] * k];
            }
        }
        v
    }

    /// Whether the speed limit binds at some substep of one control step toward `target`.
    pub fn saturates(&self, s: PusherState, target: Point) -> bool {
        if !self.max_speed_px_s.is_finite() {
            return false;
        }
        let mut s = s;
        for _ in 0..self.substeps {
            let v = self.pd_velocity(s.p, s.v, target);
            if v[0].hypot(v[1]) > self.max_speed_px_s {
                return true;
            }
            s = PusherState {
                p: [s.p[0] + v[0] * self.dt_s, s.p[1] + v[1] * self.dt_s],
                v,
            };
        }
        false
    }

    /// One physics substep toward `target` (px): the drive's velocity, then the kinematic
    /// move `p + v·dt` (Chipmunk's integration), bit-identical with the world.
    #[inline]
    pub fn substep(&self, s: PusherState, target: Point) -> PusherState {
        let v = self.drive_velocity(s.p, s.v, target);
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

    /// One control step toward `target` by the closed-form linear map (see the module docs);
    /// substep by substep for a speed-limited drive.
    pub fn predict(&self, s: PusherState, target: Point) -> PusherState {
        if self.max_speed_px_s.is_finite() {
            return self.step(s, target);
        }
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
    /// (s²). `w_vel_s2 = 0` is dead-beat on position. Unclamped. For a speed-limited drive,
    /// the largest part of that move (from the target that holds the current velocity) that
    /// keeps under the limit.
    pub fn action_for(&self, s: PusherState, p_des: Point, v_des: Point, w_vel_s2: f64) -> Point {
        let target = self.linear_action_for(s, p_des, v_des, w_vel_s2);
        if !self.saturates(s, target) {
            return target;
        }
        // The target where the PD's acceleration is zero: kp·(t − p) = kv·v.
        let [kp, kv] = self.gains;
        let hold = [s.p[0] + kv / kp * s.v[0], s.p[1] + kv / kp * s.v[1]];
        let at = |f: f64| {
            [
                hold[0] + f * (target[0] - hold[0]),
                hold[1] + f * (target[1] - hold[1]),
            ]
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..20 {
            let mid = 0.5 * (lo + hi);
            if self.saturates(s, at(mid)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        at(lo)
    }

    /// [`PusherModel::action_for`] on the linear map alone.
    fn linear_action_for(
        &self,
        s: PusherState,
        p_des: Point,
        v_des: Point,
        w_vel_s2: f64,
    ) -> Point {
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
    /// on the velocity (a degenerate drive). A speed-limited drive refines the linear guess
    /// by Newton steps on the stepped model.
    pub fn infer_velocity(&self, p0: Point, p1: Point, target: Point) -> Option<Point> {
        let [pp, pv, pa] = self.pos;
        if pv.abs() < 1e-12 {
            return None;
        }
        let mut v = [
            (p1[0] - pp * p0[0] - pa * target[0]) / pv,
            (p1[1] - pp * p0[1] - pa * target[1]) / pv,
        ];
        if !self.max_speed_px_s.is_finite() {
            return Some(v);
        }
        let end = |v: Point| self.step(PusherState { p: p0, v }, target).p;
        for _ in 0..8 {
            let e = end(v);
            let r = [p1[0] - e[0], p1[1] - e[1]];
            if r[0].hypot(r[1]) < 1e-9 {
                break;
            }
            // Finite-difference Jacobian of the end position in the start velocity.
            let h = 1e-3 * (1.0 + v[0].hypot(v[1]));
            let ex = end([v[0] + h, v[1]]);
            let ey = end([v[0], v[1] + h]);
            let j = [
                [(ex[0] - e[0]) / h, (ey[0] - e[0]) / h],
                [(ex[1] - e[1]) / h, (ey[1] - e[1]) / h],
            ];
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.abs() < 1e-12 {
                break;
            }
            v = [
                v[0] + (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                v[1] + (j[0][0] * r[1] - j[1][0] * r[0]) / det,
            ];
        }
        Some(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::dist;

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

    /// An arm's drive: the planar PD at 2 ms physics steps, 50 to a control step, capped at
    /// 1000 px/s (docs/arms.md).
    fn arm() -> PusherModel {
        PusherModel::new(PD_GAINS, 0.002, 50, 15.0).with_max_speed(1000.0)
    }

    #[test]
    fn an_infinite_limit_is_gym_pushts_drive_bit_for_bit() {
        let m = PusherModel::gym_pusht();
        let u = m.with_max_speed(f64::INFINITY);
        for target in [[300.0, 120.0], [512.0, 0.0], [-4000.0, 9000.0]] {
            assert_eq!(m.step(S, target), u.step(S, target));
            assert_eq!(m.predict(S, target), u.predict(S, target));
            assert_eq!(
                m.action_for(S, target, [0.0, 0.0], 0.002),
                u.action_for(S, target, [0.0, 0.0], 0.002)
            );
            assert!(!u.saturates(S, target));
        }
    }

    #[test]
    fn the_limit_caps_every_substep_and_far_targets_saturate() {
        let m = arm();
        let far = [512.0, 512.0];
        assert!(m.saturates(S, far));
        for s in m.substep_states(S, far) {
            assert!(s.v[0].hypot(s.v[1]) <= 1000.0 * (1.0 + 1e-12));
        }
        // Capped at 1000 px/s, a 0.1 s step covers at most 100 px.
        let n = m.step(S, far);
        assert!(dist(n.p, S.p) <= 100.0 + 1e-9);
        assert_eq!(m.predict(S, far), n);
        // A near target stays linear: the closed form holds.
        let near = [105.0, 195.0];
        assert!(!m.saturates(S, near));
        let lin = PusherModel::new(PD_GAINS, 0.002, 50, 15.0);
        assert_eq!(m.step(S, near), lin.step(S, near));
    }

    #[test]
    fn actions_keep_under_the_limit_and_land_where_predicted() {
        let m = arm();
        // Reachable: dead-beat as without a limit.
        let a = m.action_for(S, [110.0, 195.0], [0.0, 0.0], 0.0);
        assert!(!m.saturates(S, a));
        let n = m.step(S, a);
        assert!(dist(n.p, [110.0, 195.0]) < 1e-9);
        // Too far for one step: the largest share of the move that keeps under the limit,
        // pointing the right way, and its outcome is the model's own prediction.
        let goal = [400.0, 200.0];
        let b = m.action_for(S, goal, [0.0, 0.0], 0.0);
        assert!(!m.saturates(S, b));
        let n = m.step(S, b);
        assert!(n.p[0] > S.p[0] + 20.0 && n.p[0] < goal[0]);
        let top = m
            .substep_states(S, b)
            .map(|s| s.v[0].hypot(s.v[1]))
            .fold(0.0, f64::max);
        assert!(top > 990.0 && top <= 1000.0, "{top}");
    }

    #[test]
    fn velocity_is_inferred_through_the_limit() {
        let m = arm();
        let fast = PusherState {
            p: [100.0, 200.0],
            v: [600.0, -500.0],
        };
        for target in [[150.0, 160.0], [512.0, 0.0]] {
            let n = m.step(fast, target);
            let v = m.infer_velocity(fast.p, n.p, target).unwrap();
            let again = m.step(PusherState { p: fast.p, v }, target);
            assert!(dist(again.p, n.p) < 1e-6, "{target:?}: {v:?}");
        }
    }

    #[test]
    fn a_drive_without_velocity_memory_cannot_infer_velocity() {
        let m = PusherModel::new([100.0, 20.0], 0.01, 0, 15.0);
        assert_eq!(m.step(S, [0.0, 0.0]), S);
        assert_eq!(m.infer_velocity(S.p, S.p, [0.0, 0.0]), None);
    }
}
