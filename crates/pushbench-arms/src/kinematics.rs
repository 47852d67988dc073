//! Forward kinematics and the geometric Jacobian of a robot's joint chain (base frame, m).

use nalgebra::{DMatrix, Isometry3, UnitQuaternion, Vector3};

use crate::robot::RobotModel;

/// The body frames (base → body `i`, after its joint's rotation) at `q_rad`, then the flange.
pub fn frames(model: &RobotModel, q_rad: &[f64]) -> Vec<Isometry3<f64>> {
    let mut t = Isometry3::identity();
    let mut out = Vec::with_capacity(model.joints.len() + 1);
    for (j, &q) in model.joints.iter().zip(q_rad) {
        t = t * j.origin * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q);
        out.push(t);
    }
    out.push(t * model.flange);
    out
}

/// Base → flange at `q_rad`.
pub fn flange(model: &RobotModel, q_rad: &[f64]) -> Isometry3<f64> {
    let mut t = Isometry3::identity();
    for (j, &q) in model.joints.iter().zip(q_rad) {
        t = t * j.origin * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q);
    }
    t * model.flange
}

/// The pose of a tool frame (`flange_to_tool`, fixed on the flange) and its geometric
/// Jacobian at `q_rad`: 6 × n, rows 0–2 linear velocity (m/s per rad/s), rows 3–5 angular
/// velocity (rad/s per rad/s), both in the base frame.
pub fn tool_jacobian(
    model: &RobotModel,
    q_rad: &[f64],
    flange_to_tool: &Isometry3<f64>,
) -> (Isometry3<f64>, DMatrix<f64>) {
    let fr = frames(model, q_rad);
    let n = model.joints.len();
    let tool = fr[n] * flange_to_tool;
    let p = tool.translation.vector;
    let mut jac = DMatrix::zeros(6, n);
    for (i, f) in fr.iter().take(n).enumerate() {
        let z = f.rotation * Vector3::z();
        let v = z.cross(&(p - f.translation.vector));
        for r in 0..3 {
            jac[(r, i)] = v[r];
            jac[(r + 3, i)] = z[r];
        }
    }
    (tool, jac)
}

/// The flange pose at `q_rad` as `pushbench arm fk` prints it: `{"robot", "flange": [x, y, z]
/// (m), "rotation": 3 × 3 rows}` in the robot's base frame.
pub fn fk_json(model: &RobotModel, q_rad: &[f64]) -> serde_json::Value {
    let t = flange(model, q_rad);
    let r = t.rotation.to_rotation_matrix();
    let m = r.matrix();
    let p = t.translation.vector;
    serde_json::json!({
        "robot": model.robot.name(),
        "flange": [p.x, p.y, p.z],
        "rotation": [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ],
    })
}
