//! The Cartesian tip controller: turns the planar target (px, arena frame, updated at 10 Hz)
//! into joint targets for the arm's position servos, every physics step (500 Hz).
//!
//! 1. A reference tip point follows the target with the planar task's pusher dynamics (the
//!    gym_pusht PD: acceleration = kp (target − p) − kv v, kp 100 1/s², kv 20 1/s), its speed
//!    capped at [`CartesianParams::max_speed_mm_s`]: the arm pushes the way the planar
//!    pusher does, so planar controllers carry over.
//! 2. Closed-loop damped-least-squares IK integrates the joint reference `q_ref` so that the
//!    tool (the tip's bottom-face centre) follows the reference point at the pushing height
//!    with the stick vertical: `q̇ = J⁺ (v_ref + K e) + N (posture pull)`, joint velocities
//!    scaled into their limits, angles kept inside the limits with a margin.
//! 3. Each servo gets `q_ref + (kv / kp) q̇_ref`: a PD servo on position with the velocity
//!    reference folded in, as joint-impedance controllers take a desired velocity.
//!
//! The tip is driven through the arm's dynamics, never placed.

use nalgebra::{DVector, Isometry3, Vector3};
use pushbench_planar::constants::PD_GAINS;

use crate::frames::{MM_PER_M, planar_to_table};
use crate::ik::{IkParams, ToolTarget, clamp_to_limits, dls_rates, task};
use crate::robot::RobotModel;

/// Tuning of the Cartesian controller (defaults: [`CartesianParams::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianParams {
    /// PD gains of the reference point `[kp 1/s², kv 1/s]` (the planar pusher's).
    pub pd_gains: [f64; 2],
    /// Speed cap of the reference point, mm/s.
    pub max_speed_mm_s: f64,
    /// Feedback gain of the closed-loop IK on the task error, 1/s.
    pub task_gain_per_s: f64,
    /// Share of each joint's velocity limit the reference may use.
    pub velocity_share: f64,
    /// IK damping, posture pull and limit margin.
    pub ik: IkParams,
}

impl Default for CartesianParams {
    fn default() -> Self {
        CartesianParams {
            pd_gains: PD_GAINS,
            max_speed_mm_s: 1000.0,
            task_gain_per_s: 50.0,
            velocity_share: 0.9,
            ik: IkParams::default(),
        }
    }
}

/// The controller's state: the reference point and the joint reference.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianController {
    params: CartesianParams,
    /// Robot base pose in the table frame.
    base: Isometry3<f64>,
    /// Flange → tool (tip bottom-face centre).
    tool: Isometry3<f64>,
    /// Pushing height of the tool above the table, m.
    height_m: f64,
    /// Reference point, px (arena frame).
    ref_px: [f64; 2],
    /// Reference velocity, px/s.
    ref_vel_px_s: [f64; 2],
    /// Joint reference, rad.
    q_ref: Vec<f64>,
    /// Joint reference velocity, rad/s.
    qd_ref: Vec<f64>,
}

impl CartesianController {
    /// A controller at rest with the reference at `start_px` and the joints at `q_rad`.
    pub fn new(
        params: CartesianParams,
        base: Isometry3<f64>,
        tool: Isometry3<f64>,
        height_m: f64,
        start_px: [f64; 2],
        q_rad: Vec<f64>,
    ) -> CartesianController {
        let n = q_rad.len();
        CartesianController {
            params,
            base,
            tool,
            height_m,
            ref_px: start_px,
            ref_vel_px_s: [0.0; 2],
            q_ref: q_rad,
            qd_ref: vec![0.0; n],
        }
    }

    /// The reference point, px.
    pub fn reference_px(&self) -> [f64; 2] {
        self.ref_px
    }

    /// The joint reference, rad.
    pub fn q_ref(&self) -> &[f64] {
        &self.q_ref
    }

    /// The tool target (base frame) for a table-frame point at the pushing height.
    pub fn tool_target(&self, p_px: [f64; 2]) -> ToolTarget {
        let p = planar_to_table(p_px);
        let world = nalgebra::Point3::new(p[0], p[1], self.height_m);
        ToolTarget {
            position_m: self.base.inverse_transform_point(&world).coords,
            axis: self
                .base
                .inverse_transform_vector(&Vector3::new(0.0, 0.0, -1.0)),
        }
    }

    /// Advances the reference point toward `target_px` by `dt_s` with the planar PD.
    pub fn advance_reference(&mut self, target_px: [f64; 2], dt_s: f64) {
        let [kp, kv] = self.params.pd_gains;
        let mut v = [0.0; 2];
        for (k, vk) in v.iter_mut().enumerate() {
            let acc = kp * (target_px[k] - self.ref_px[k]) + kv * (0.0 - self.ref_vel_px_s[k]);
            *vk = self.ref_vel_px_s[k] + acc * dt_s;
        }
        let speed = v[0].hypot(v[1]);
        if speed > self.params.max_speed_mm_s {
            let k = self.params.max_speed_mm_s / speed;
            v = [v[0] * k, v[1] * k];
        }
        self.ref_vel_px_s = v;
        self.ref_px = [self.ref_px[0] + v[0] * dt_s, self.ref_px[1] + v[1] * dt_s];
    }

    /// One control tick of `dt_s` toward `target_px`: updates the references and returns the
    /// servo commands (rad), one per joint.
    pub fn tick(&mut self, model: &RobotModel, target_px: [f64; 2], dt_s: f64) -> Vec<f64> {
        self.advance_reference(target_px, dt_s);
        let target = self.tool_target(self.ref_px);
        let (e, jac) = task(model, &self.q_ref, &self.tool, &target);
        // Feed-forward: the reference velocity in the base frame (m/s; the planar y is −y).
        let v_table = Vector3::new(
            self.ref_vel_px_s[0] / MM_PER_M,
            -self.ref_vel_px_s[1] / MM_PER_M,
            0.0,
        );
        let v_base = self.base.inverse_transform_vector(&v_table);
        let k = self.params.task_gain_per_s;
        let rate = DVector::from_vec(vec![
            v_base.x + k * e[0],
            v_base.y + k * e[1],
            v_base.z + k * e[2],
            k * e[3],
            k * e[4],
        ]);
        let mut qd = dls_rates(model, &self.q_ref, &jac, &rate, &self.params.ik);
        // Scale the whole joint velocity uniformly into the limits (keeps the tool's path).
        let mut scale: f64 = 1.0;
        for (d, j) in qd.iter().zip(&model.joints) {
            let lim = self.params.velocity_share * j.velocity_limit_rad_s;
            if d.abs() > lim {
                scale = scale.min(lim / d.abs());
            }
        }
        qd *= scale;
        let before = self.q_ref.clone();
        for (q, d) in self.q_ref.iter_mut().zip(qd.iter()) {
            *q += d * dt_s;
        }
        clamp_to_limits(model, &mut self.q_ref, self.params.ik.limit_margin_rad);
        for (i, d) in self.qd_ref.iter_mut().enumerate() {
            *d = (self.q_ref[i] - before[i]) / dt_s;
        }
        model
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| self.q_ref[i] + j.kv_nm_s_per_rad / j.kp_nm_per_rad * self.qd_ref[i])
            .collect()
    }
}
