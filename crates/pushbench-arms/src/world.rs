//! The MuJoCo world of an arms task: the compiled scene, its state, and its step under the
//! Cartesian controller. Knows the block and the arm, nothing of tasks or rewards.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use nalgebra::Matrix3;
use pushbench_sim::block::BlockGeometry;

use crate::ArmError;
use crate::controller::{CartesianController, CartesianParams};
use crate::frames::{
    MM_PER_M, planar_angle_to_yaw, planar_to_table, table_to_planar, yaw_to_planar_angle,
};
use crate::ik::{IkParams, solve};
use crate::robot::Robot;
use crate::scene::{SceneParams, base_pose, flange_to_tip, mjcf, names};

/// Physics steps per control step: 10 Hz actions, 2 ms physics.
pub fn physics_steps_per_action(params: &SceneParams) -> usize {
    (0.1 / params.timestep_s).round() as usize
}

/// Element ids the world reads every step.
#[derive(Debug, Clone)]
struct Ids {
    block_body: usize,
    block_qpos: usize,
    block_dof: usize,
    arm_qpos: Vec<usize>,
    arm_dof: Vec<usize>,
    tip_site: usize,
    stick_geoms: Vec<usize>,
    block_geoms: Vec<usize>,
}

/// An arms world: MuJoCo model and data, the block's geometry and the controller.
pub struct ArmWorld {
    robot: Robot,
    params: SceneParams,
    data: MjData<Arc<MjModel>>,
    ids: Ids,
    controller: CartesianController,
    cartesian: CartesianParams,
}

fn id(model: &MjModel, kind: MjtObjBase, name: &str) -> Result<usize, ArmError> {
    model
        .name_to_id(kind, name)
        .ok_or_else(|| ArmError::Model(format!("no element named {name:?}")))
}

impl ArmWorld {
    /// Compiles the scene of `robot` pushing `block` and puts the arm at its posture.
    pub fn new(
        robot: Robot,
        block: &BlockGeometry,
        params: SceneParams,
        cartesian: CartesianParams,
    ) -> Result<ArmWorld, ArmError> {
        let xml = mjcf(robot, block, &params);
        let model = MjModel::from_xml_string(&xml).map_err(|e| ArmError::Model(e.to_string()))?;
        let model = Arc::new(model);
        let m = robot.model();
        let block_body = id(&model, MjtObjBase::mjOBJ_BODY, names::BLOCK)?;
        let block_joint = id(&model, MjtObjBase::mjOBJ_JOINT, "block_free")?;
        let mut arm_qpos = Vec::new();
        let mut arm_dof = Vec::new();
        for j in &m.joints {
            let jid = id(&model, MjtObjBase::mjOBJ_JOINT, j.name)?;
            arm_qpos.push(model.jnt_qposadr()[jid] as usize);
            arm_dof.push(model.jnt_dofadr()[jid] as usize);
        }
        let stick_geoms = vec![
            id(&model, MjtObjBase::mjOBJ_GEOM, names::TIP_GEOM)?,
            id(&model, MjtObjBase::mjOBJ_GEOM, names::SHAFT_GEOM)?,
        ];
        let block_geoms = (0..block.pieces.len())
            .map(|i| id(&model, MjtObjBase::mjOBJ_GEOM, &format!("piece{i}")))
            .collect::<Result<Vec<_>, _>>()?;
        let ids = Ids {
            block_body,
            block_qpos: model.jnt_qposadr()[block_joint] as usize,
            block_dof: model.jnt_dofadr()[block_joint] as usize,
            arm_qpos,
            arm_dof,
            tip_site: id(&model, MjtObjBase::mjOBJ_SITE, names::TIP_SITE)?,
            stick_geoms,
            block_geoms,
        };
        let data = MjData::new(model);
        let controller = CartesianController::new(
            cartesian.clone(),
            base_pose(robot),
            flange_to_tip(&params),
            params.tip_height_m,
            [256.0, 256.0],
            m.posture_rad.clone(),
        );
        Ok(ArmWorld {
            robot,
            params,
            data,
            ids,
            controller,
            cartesian,
        })
    }

    /// The robot.
    pub fn robot(&self) -> Robot {
        self.robot
    }

    /// The scene parameters.
    pub fn params(&self) -> &SceneParams {
        &self.params
    }

    /// The MuJoCo model.
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The MuJoCo data (positions, geoms' poses, contacts).
    pub fn data(&self) -> &MjData<Arc<MjModel>> {
        &self.data
    }

    /// Joint angles that put the tip at `tip_px` (pushing height, tool vertical), by IK from
    /// the robot's posture.
    pub fn ik_for_tip(&self, tip_px: [f64; 2]) -> Result<Vec<f64>, ArmError> {
        let m = self.robot.model();
        let target = self.controller.tool_target(tip_px);
        let s = solve(
            m,
            &m.posture_rad,
            &flange_to_tip(&self.params),
            &target,
            &IkParams::default(),
            2000,
        );
        if s.position_error_m > 1e-5 || s.axis_error_rad > 1e-4 {
            return Err(ArmError::Invalid(format!(
                "the tip cannot reach ({:.1}, {:.1}) px with the stick vertical (error {:.2} mm)",
                tip_px[0],
                tip_px[1],
                s.position_error_m * MM_PER_M
            )));
        }
        Ok(s.q_rad)
    }

    /// Places the arm (tip at `tip_px`, at rest, controller holding there) and the block
    /// (planar pose `block_pose` px/rad, resting on the table), then lets the scene settle
    /// for `settle_s` seconds with the controller holding the tip.
    pub fn place(
        &mut self,
        tip_px: [f64; 2],
        block_pose: [f64; 3],
        settle_s: f64,
    ) -> Result<(), ArmError> {
        let q = self.ik_for_tip(tip_px)?;
        self.data.reset();
        {
            let qpos = self.data.qpos_mut();
            for (i, &a) in self.ids.arm_qpos.iter().enumerate() {
                qpos[a] = q[i];
            }
            let p = planar_to_table([block_pose[0], block_pose[1]]);
            let yaw = planar_angle_to_yaw(block_pose[2]);
            let b = self.ids.block_qpos;
            qpos[b] = p[0];
            qpos[b + 1] = p[1];
            qpos[b + 2] = 0.0;
            qpos[b + 3] = (yaw / 2.0).cos();
            qpos[b + 4] = 0.0;
            qpos[b + 5] = 0.0;
            qpos[b + 6] = (yaw / 2.0).sin();
        }
        self.controller = CartesianController::new(
            self.cartesian.clone(),
            base_pose(self.robot),
            flange_to_tip(&self.params),
            self.params.tip_height_m,
            tip_px,
            q.clone(),
        );
        {
            let ctrl = self.data.ctrl_mut();
            ctrl.copy_from_slice(&q);
        }
        self.data.forward();
        let steps = (settle_s / self.params.timestep_s).round() as usize;
        for _ in 0..steps {
            self.physics_step(tip_px);
        }
        Ok(())
    }

    fn physics_step(&mut self, target_px: [f64; 2]) {
        let ctrl = self
            .controller
            .tick(self.robot.model(), target_px, self.params.timestep_s);
        self.data.ctrl_mut().copy_from_slice(&ctrl);
        self.data.step();
    }

    /// One control step (0.1 s) toward `target_px`: the controller runs at every physics step.
    pub fn step(&mut self, target_px: [f64; 2]) {
        for _ in 0..physics_steps_per_action(&self.params) {
            self.physics_step(target_px);
        }
    }

    /// Runs `n` physics steps toward `target_px`, calling `each` after every one (tests,
    /// tracking measurements).
    pub fn step_physics_with(
        &mut self,
        target_px: [f64; 2],
        n: usize,
        mut each: impl FnMut(&ArmWorld),
    ) {
        for _ in 0..n {
            self.physics_step(target_px);
            each(self);
        }
    }

    /// Simulated time since the last placement, s.
    pub fn time_s(&self) -> f64 {
        self.data.time()
    }

    /// The tip's bottom-face centre in the table frame, m.
    pub fn tip_m(&self) -> [f64; 3] {
        self.data.site_xpos()[self.ids.tip_site]
    }

    /// The tip projected on the table, px.
    pub fn tip_px(&self) -> [f64; 2] {
        table_to_planar(self.tip_m())
    }

    /// The controller's reference point, px.
    pub fn reference_px(&self) -> [f64; 2] {
        self.controller.reference_px()
    }

    /// The block body's origin in the table frame, m.
    pub fn block_position_m(&self) -> [f64; 3] {
        self.data.xpos()[self.ids.block_body]
    }

    /// The block body's rotation (table frame).
    pub fn block_rotation(&self) -> Matrix3<f64> {
        let m = self.data.xmat()[self.ids.block_body];
        Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8])
    }

    /// The block pose projected on the table: origin (px) and planar angle (rad, unwrapped
    /// to (−π, π]), from the body's x axis in the table plane.
    pub fn block_pose_px(&self) -> [f64; 3] {
        let p = table_to_planar(self.block_position_m());
        let r = self.block_rotation();
        let yaw = r[(1, 0)].atan2(r[(0, 0)]);
        [p[0], p[1], yaw_to_planar_angle(yaw)]
    }

    /// The block's tilt: angle between its z axis and the table normal, rad.
    pub fn block_tilt_rad(&self) -> f64 {
        self.block_rotation()[(2, 2)].clamp(-1.0, 1.0).acos()
    }

    /// The block's linear (m/s) and angular (rad/s) velocity, table frame.
    pub fn block_velocity(&self) -> ([f64; 3], [f64; 3]) {
        let d = self.ids.block_dof;
        let v = self.data.qvel();
        ([v[d], v[d + 1], v[d + 2]], [v[d + 3], v[d + 4], v[d + 5]])
    }

    /// The arm's joint angles, rad.
    pub fn joint_angles(&self) -> Vec<f64> {
        let q = self.data.qpos();
        self.ids.arm_qpos.iter().map(|&a| q[a]).collect()
    }

    /// The arm's joint velocities, rad/s.
    pub fn joint_velocities(&self) -> Vec<f64> {
        let v = self.data.qvel();
        self.ids.arm_dof.iter().map(|&a| v[a]).collect()
    }

    /// The smallest 3-D distance between the stick (tip disc and shaft) and the block, mm
    /// (negative when they interpenetrate; capped at `cap_mm`).
    pub fn stick_block_gap_mm(&mut self, cap_mm: f64) -> f64 {
        let mut gap = cap_mm;
        let cap_m = cap_mm / MM_PER_M;
        for &s in &self.ids.stick_geoms.clone() {
            for &b in &self.ids.block_geoms.clone() {
                let d = self.data.geom_distance(s, b, cap_m, None) * MM_PER_M;
                gap = gap.min(d);
            }
        }
        gap
    }

    /// Total mass of the block, kg (uniform density over the prism).
    pub fn block_mass_kg(&self) -> f64 {
        self.data.model().body_mass()[self.ids.block_body]
    }

    /// The block body's geoms (ids).
    pub fn block_geom_ids(&self) -> &[usize] {
        &self.ids.block_geoms
    }
}

impl ArmWorld {
    /// The controller's joint reference, rad.
    pub fn q_ref(&self) -> &[f64] {
        self.controller.q_ref()
    }
}

impl ArmWorld {
    /// The block body's id.
    pub fn block_body_id(&self) -> usize {
        self.ids.block_body
    }
}
