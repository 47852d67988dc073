//! Command conversion: turning the method's per-step command (a force direction at the corner
//! and a travel of the flat output) into a pusher target.
//!
//! The method assumes a sticking contact and a velocity-controlled pusher; here the contact is
//! frictionless and the pusher lags behind its target through a PD. Within one control step the
//! pusher sweeps a curve the block does not follow exactly, and a frictionless corner push is
//! unstable (the pusher slides round the corner), so placing the pusher where the sticking
//! model says it would be drifts off within a few steps. The adapter therefore predicts each
//! step with a quasi-static model of the world as it is (the PD's substeps; the block moved by
//! the smallest limit-surface twist that clears the disc from the polygon) and solves for the
//! target that makes the step end with the commanded force direction and flat-output travel.

use pushbench_sim::geometry::Point;

use super::frame::ComFrameShape;
use crate::dubins::algorithm::FlatPushing;
use pushbench_planar::geometry::cross;
use pushbench_planar::geometry::{Pose, norm_hypot, rotate, sub, to_body, wrap_angle};
use pushbench_planar::pusher::{PusherModel, PusherState};

/// The quasi-static one-step model of pusher and block.
#[derive(Debug, Clone, Copy)]
pub struct StepModel<'a> {
    /// The block.
    pub shape: &'a ComFrameShape,
    /// The pusher's PD.
    pub pusher: &'a PusherModel,
    /// Pusher radius, px.
    pub radius_px: f64,
}

/// State after a simulated step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepState {
    /// Block (centre of mass) pose.
    pub pose: Pose,
    /// Pusher position, px.
    pub p: Point,
    /// Pusher velocity, px/s.
    pub v: Point,
    /// Block velocity left by the last contact solve, `[v_x px/s, v_y px/s, ω rad/s]` (world
    /// frame): the world integrates positions before it solves contacts, so the last solve of a
    /// control step moves the block in the first substep of the next one.
    pub block_vel: [f64; 3],
}

impl StepModel<'_> {
    /// Predicts one control step toward `target` from block `pose` (moving at `block_vel`) and
    /// pusher `p`, `v`.
    ///
    /// Each substep follows the world's order: the PD sets the pusher's velocity; both bodies'
    /// positions advance with their current velocities; contact is detected at the new
    /// positions; the block's velocity (erased by the zero damping) becomes that of the normal
    /// impulse that makes its contact point keep pace with the pusher along the normal. Slow
    /// penetration recovery is neglected (it moves the block by hundredths of a px per step).
    pub fn simulate(
        &self,
        pose: Pose,
        block_vel: [f64; 3],
        p: Point,
        v: Point,
        target: Point,
    ) -> StepState {
        let c2 = self.shape.limit_surface.c2();
        let dt = self.pusher.dt_s();
        let (mut pose, mut bv, mut p, mut v) = (pose, block_vel, p, v);
        for _ in 0..self.pusher.substeps() {
            PusherState { p, v } = self.pusher.substep(PusherState { p, v }, target);
            pose = [
                pose[0] + bv[0] * dt,
                pose[1] + bv[1] * dt,
                pose[2] + bv[2] * dt,
            ];
            bv = [0.0; 3];
            let pb = to_body(pose, p);
            let c = self.shape.geometry.closest_feature(pb);
            let depth = self.radius_px - c.distance_px;
            let d = sub(c.point, pb);
            let len = norm_hypot(d);
            if depth > 0.0 && len > 1e-12 {
                // Normal from the pusher into the block (flipped when the centre is inside).
                let s = if c.distance_px >= 0.0 { 1.0 } else { -1.0 };
                let n = [s * d[0] / len, s * d[1] / len];
                let u = rotate(v, -pose[2]);
                let m = cross(c.point, n);
                let lambda = (u[0] * n[0] + u[1] * n[1]).max(0.0) / (1.0 + m * m / c2);
                let vw = rotate([lambda * n[0], lambda * n[1]], pose[2]);
                bv = [vw[0], vw[1], lambda * m / c2];
            }
        }
        StepState {
            pose,
            p,
            v,
            block_vel: bv,
        }
    }
}

/// What the step should achieve: the force angle (from the straight push) at the end of the
/// step and the flat output's travel along its heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepGoal {
    /// Force angle at the end of the step, rad (the method's `α`).
    pub alpha_rad: f64,
    /// Flat-output travel, px.
    pub travel_px: f64,
}

/// Residual of a simulated step against the goal: `[angle error rad, travel error px]`.
fn residual(
    flat: &FlatPushing,
    corner: Point,
    start: Pose,
    end: &StepState,
    goal: &StepGoal,
) -> [f64; 2] {
    let pb = to_body(end.pose, end.p);
    let alpha = flat.angle_of_force(sub(corner, pb));
    let a = flat.car_pose(start);
    let b = flat.car_pose(end.pose);
    let travel = (b[0] - a[0]) * a[2].cos() + (b[1] - a[1]) * a[2].sin();
    [wrap_angle(alpha - goal.alpha_rad), travel - goal.travel_px]
}

/// Solves for the pusher target that best achieves `goal` in one step (Gauss–Newton on the
/// step model from `guess`), weighting 1 rad of angle error like `angle_weight_px` px of
/// travel error.
#[allow(clippy::too_many_arguments)]
pub fn solve_target(
    model: &StepModel<'_>,
    flat: &FlatPushing,
    corner: Point,
    pose: Pose,
    block_vel: [f64; 3],
    p: Point,
    v: Point,
    goal: &StepGoal,
    guess: Point,
    angle_weight_px: f64,
) -> Point {
    let w = angle_weight_px;
    let eval = |t: Point| {
        let r = residual(
            flat,
            corner,
            pose,
            &model.simulate(pose, block_vel, p, v, t),
            goal,
        );
        [w * r[0], r[1]]
    };
    let mut t = guess;
    let mut r = eval(t);
    let h = 0.25;
    for _ in 0..6 {
        let cost = r[0] * r[0] + r[1] * r[1];
        if cost < 1e-4 {
            break;
        }
        let rx = eval([t[0] + h, t[1]]);
        let ry = eval([t[0], t[1] + h]);
        let j = [
            [(rx[0] - r[0]) / h, (ry[0] - r[0]) / h],
            [(rx[1] - r[1]) / h, (ry[1] - r[1]) / h],
        ];
        // Damped normal equations (JᵀJ + μI) δ = −Jᵀr.
        let jtj = [
            [
                j[0][0] * j[0][0] + j[1][0] * j[1][0],
                j[0][0] * j[0][1] + j[1][0] * j[1][1],
            ],
            [
                j[0][1] * j[0][0] + j[1][1] * j[1][0],
                j[0][1] * j[0][1] + j[1][1] * j[1][1],
            ],
        ];
        let jtr = [
            j[0][0] * r[0] + j[1][0] * r[1],
            j[0][1] * r[0] + j[1][1] * r[1],
        ];
        let damp = 1e-3 * (jtj[0][0] + jtj[1][1]).max(1e-6);
        let a = [[jtj[0][0] + damp, jtj[0][1]], [jtj[1][0], jtj[1][1] + damp]];
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if det.abs() < 1e-12 {
            break;
        }
        let mut d = [
            -(a[1][1] * jtr[0] - a[0][1] * jtr[1]) / det,
            -(-a[1][0] * jtr[0] + a[0][0] * jtr[1]) / det,
        ];
        let dn = norm_hypot(d);
        if dn > 40.0 {
            d = [d[0] * 40.0 / dn, d[1] * 40.0 / dn];
        }
        // Backtrack until the cost drops.
        let mut k = 1.0;
        let mut improved = false;
        for _ in 0..5 {
            let cand = [t[0] + k * d[0], t[1] + k * d[1]];
            let rc = eval(cand);
            if rc[0] * rc[0] + rc[1] * rc[1] < cost {
                t = cand;
                r = rc;
                improved = true;
                break;
            }
            k *= 0.5;
        }
        if !improved {
            break;
        }
    }
    t
}
