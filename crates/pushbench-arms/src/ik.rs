//! Damped-least-squares inverse kinematics of a tool point with its axis held to a direction
//! (5 task dimensions: the rotation about the axis is free), with a null-space pull toward
//! the robot's posture for the redundant joints (two on the Panda, one on the UR5e).

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

use crate::kinematics::tool_jacobian;
use crate::robot::RobotModel;

/// Tuning of the IK (defaults: [`IkParams::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct IkParams {
    /// Damping λ of the least-squares solve (m-equivalent; λ² is added to J Jᵀ).
    pub damping: f64,
    /// Gain of the null-space pull toward the posture, 1/s.
    pub posture_gain_per_s: f64,
    /// Margin kept from every joint limit, rad.
    pub limit_margin_rad: f64,
}

impl Default for IkParams {
    fn default() -> Self {
        IkParams {
            damping: 1e-3,
            posture_gain_per_s: 2.0,
            limit_margin_rad: 0.05,
        }
    }
}

/// What the tool should do: be at `position_m` with its z axis along `axis` (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolTarget {
    /// Target tool point, base frame, m.
    pub position_m: Vector3<f64>,
    /// Target direction of the tool's z axis, base frame (unit).
    pub axis: Vector3<f64>,
}

/// The 5-D task error (position m, then the axis error on two directions normal to the target
/// axis, rad) and its Jacobian at `q_rad`.
pub fn task(
    model: &RobotModel,
    q_rad: &[f64],
    flange_to_tool: &Isometry3<f64>,
    target: &ToolTarget,
) -> (DVector<f64>, DMatrix<f64>) {
    let (tool, jac) = tool_jacobian(model, q_rad, flange_to_tool);
    let n = q_rad.len();
    let z = tool.rotation * Vector3::z();
    let a = target.axis.normalize();
    // Two unit vectors normal to the target axis.
    let helper = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = a.cross(&helper).normalize();
    let v = a.cross(&u);
    let ep = target.position_m - tool.translation.vector;
    let eo = z.cross(&a);
    let e = DVector::from_vec(vec![ep.x, ep.y, ep.z, u.dot(&eo), v.dot(&eo)]);
    let mut jt = DMatrix::zeros(5, n);
    for c in 0..n {
        for r in 0..3 {
            jt[(r, c)] = jac[(r, c)];
        }
        let w = Vector3::new(jac[(3, c)], jac[(4, c)], jac[(5, c)]);
        jt[(3, c)] = u.dot(&w);
        jt[(4, c)] = v.dot(&w);
    }
    (e, jt)
}

/// Joint velocities (rad/s) that drive the task at `task_rate` (the 5-D task-space velocity
/// wanted: feed-forward plus error feedback), plus the null-space pull toward the posture.
pub fn dls_rates(
    model: &RobotModel,
    q_rad: &[f64],
    jac: &DMatrix<f64>,
    task_rate: &DVector<f64>,
    params: &IkParams,
) -> DVector<f64> {
    let n = q_rad.len();
    let jjt = jac * jac.transpose() + DMatrix::identity(5, 5) * (params.damping * params.damping);
    let Some(chol) = jjt.cholesky() else {
        return DVector::zeros(n);
    };
    let pinv = jac.transpose() * chol.inverse();
    let primary = &pinv * task_rate;
    let null = DMatrix::identity(n, n) - &pinv * jac;
    let posture = DVector::from_iterator(
        n,
        q_rad
            .iter()
            .zip(&model.posture_rad)
            .map(|(q, p)| params.posture_gain_per_s * (p - q)),
    );
    primary + null * posture
}

/// Clamps `q_rad` into the joint limits less the margin.
pub fn clamp_to_limits(model: &RobotModel, q_rad: &mut [f64], margin_rad: f64) {
    for (q, j) in q_rad.iter_mut().zip(&model.joints) {
        *q = q.clamp(j.range_rad[0] + margin_rad, j.range_rad[1] - margin_rad);
    }
}

/// Result of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint angles, rad.
    pub q_rad: Vec<f64>,
    /// Remaining tool position error, m.
    pub position_error_m: f64,
    /// Remaining tool axis error, rad.
    pub axis_error_rad: f64,
}

/// Iterates the DLS step from `seed` until the tool reaches `target` (or `iterations` pass),
/// keeping the joints within limits less the margin.
pub fn solve(
    model: &RobotModel,
    seed_rad: &[f64],
    flange_to_tool: &Isometry3<f64>,
    target: &ToolTarget,
    params: &IkParams,
    iterations: usize,
) -> IkSolution {
    let mut q = seed_rad.to_vec();
    clamp_to_limits(model, &mut q, params.limit_margin_rad);
    // A unit "time step" per iteration: rates are per-iteration steps; the posture pull is weak.
    let step = IkParams {
        posture_gain_per_s: params.posture_gain_per_s * 0.02,
        ..params.clone()
    };
    for _ in 0..iterations {
        let (e, jac) = task(model, &q, flange_to_tool, target);
        let ep = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        if ep < 1e-10 && e[3].abs() < 1e-10 && e[4].abs() < 1e-10 {
            break;
        }
        let dq = dls_rates(model, &q, &jac, &e, &step);
        // Limit the step so the linearisation holds.
        let max = dq.amax();
        let k = if max > 0.2 { 0.2 / max } else { 1.0 };
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi += k * d;
        }
        clamp_to_limits(model, &mut q, params.limit_margin_rad);
    }
    let (e, _) = task(model, &q, flange_to_tool, target);
    IkSolution {
        position_error_m: (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt(),
        axis_error_rad: (e[3] * e[3] + e[4] * e[4]).sqrt(),
        q_rad: q,
    }
}
