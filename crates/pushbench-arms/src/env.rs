//! The arms environment: the planar task's block, goal, reset draw, coverage, success rule,
//! step limit and push counter, in the 3-D world of a Panda or a UR5e.
//!
//! `reset(seed)` draws exactly what the planar task draws for that seed (its own
//! environment does the draw, `--random-goal` included): the block is placed at the drawn
//! pose, and the tip at the drawn pusher position (moved just clear of the block when the
//! drawn disc overlaps it, since a stick cannot start inside the block); the scene then
//! settles for 0.2 s with the arm holding. `step(action)` drives the tip toward the planar
//! target for 0.1 s. Observations keep the planar layout; a block that tips over, leaves the
//! table or leaves the arena ends the episode with that reason.

use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use pushbench_planar::constants::{PUSHER_RADIUS_PX, WALL_INNER};
use pushbench_planar::geometry::{Point, transform_point};
use pushbench_planar::polygon::point_in_ring;
use pushbench_sim::block::BlockGeometry;
use pushbench_sim::coverage::{overlap_area, pieces_area};
use pushbench_sim::env::{Env, EnvConfig, Task, python_mod, validate_action};
use pushbench_sim::pushes::{PushCounter, surface_gap};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde::Serialize;

use crate::ArmError;
use crate::camera::Camera;
use crate::controller::CartesianParams;
use crate::frames::{MM_PER_M, table_to_planar};
use crate::robot::Robot;
use crate::scene::{SceneParams, TABLE_X_HALF_M, TABLE_Y_NEAR_M, table_far_edge_m};
use crate::view::SceneView;
use crate::world::ArmWorld;

/// Tilt beyond which the block has tipped over, rad (10°).
pub const TIP_OVER_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
/// Scene settling time after a reset, s.
pub const SETTLE_S: f64 = 0.2;
/// Clearance the tip keeps from the block at reset when the drawn disc overlaps it, px.
pub const RESET_CLEARANCE_PX: f64 = 2.0;

/// Why an episode failed before its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The block's tilt exceeded 10°.
    Tipped,
    /// The block fell off the table.
    OffTable,
    /// The block's centre left the arena (over a rail).
    OffArena,
}

impl Failure {
    /// The reason's name (`tipped`, `off_table`, `off_arena`).
    pub fn name(&self) -> &'static str {
        match self {
            Failure::Tipped => "tipped",
            Failure::OffTable => "off_table",
            Failure::OffArena => "off_arena",
        }
    }
}

/// How an arms environment is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmEnvConfig {
    /// The arm.
    pub robot: Robot,
    /// The planar task's configuration (task, random goal, step limit).
    pub planar: EnvConfig,
    /// Scene physics.
    pub scene: SceneParams,
    /// Cartesian controller tuning.
    pub controller: CartesianParams,
}

impl ArmEnvConfig {
    /// The benchmark configuration of a task on `robot`.
    pub fn benchmark(robot: Robot, task: Task) -> ArmEnvConfig {
        ArmEnvConfig {
            robot,
            planar: EnvConfig::benchmark(task),
            scene: SceneParams::default(),
            controller: CartesianParams::default(),
        }
    }
}

/// The state of an episode beyond the observation.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmInfo {
    /// Tip projected on the table, px.
    pub pos_agent: Point,
    /// Block pose projected on the table (px, px, rad unwrapped).
    pub block_pose: [f64; 3],
    /// Goal pose (px, px, rad).
    pub goal_pose: [f64; 3],
    /// Coverage of the goal by the block's footprint, [0, 1].
    pub coverage: f64,
    /// The success rule holds (false at reset).
    pub is_success: bool,
    /// Pushes counted by the simulator on the 3-D stick–block gap.
    pub pushes: u32,
    /// The block's tilt, rad.
    pub tilt_rad: f64,
    /// Why the episode failed, if it did.
    pub failure: Option<Failure>,
}

/// The result of one step.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmStep {
    /// The 5-value state observation.
    pub obs: [f64; 5],
    /// `clip(coverage / success_coverage, 0, 1)`.
    pub reward: f64,
    /// Success, or a failure (see `info.failure`).
    pub terminated: bool,
    /// The step limit was reached.
    pub truncated: bool,
    /// Everything else.
    pub info: ArmInfo,
}

/// One arms environment.
pub struct ArmEnv {
    config: ArmEnvConfig,
    block: &'static BlockGeometry,
    planar: Env,
    world: ArmWorld,
    view: SceneView,
    goal: [f64; 3],
    goal_pieces: Vec<Vec<Point>>,
    goal_area: f64,
    steps: u32,
    pushes: PushCounter,
    coverage: f64,
    failure: Option<Failure>,
    last_action: Option<Point>,
    cameras: Vec<Camera>,
    gap_mm: f64,
}

/// The stick–block gap beyond which it is not computed exactly, mm (the push counter's
/// release threshold is 3 mm).
pub const GAP_CAP_MM: f64 = 10.0;

impl ArmEnv {
    /// Builds the environment (reset it before use).
    pub fn new(config: ArmEnvConfig) -> Result<ArmEnv, ArmError> {
        let block = pushbench_sim::block::for_task(config.planar.task)?;
        let planar = Env::new(config.planar.clone())?;
        let world = ArmWorld::new(
            config.robot,
            block,
            config.scene.clone(),
            config.controller.clone(),
        )?;
        let block_body = world
            .model()
            .name_to_id(MjtObjBase::mjOBJ_BODY, crate::scene::names::BLOCK)
            .ok_or_else(|| ArmError::Model("no block body".into()))?;
        let view = SceneView::new(world.model(), block, block_body, &config.scene);
        let mut env = ArmEnv {
            config,
            block,
            planar,
            world,
            view,
            goal: pushbench_sim::env::DEFAULT_GOAL,
            goal_pieces: Vec::new(),
            goal_area: 1.0,
            steps: 0,
            pushes: PushCounter::default(),
            coverage: 0.0,
            failure: None,
            last_action: None,
            cameras: Vec::new(),
            gap_mm: GAP_CAP_MM,
        };
        env.reset(Some(0))?;
        Ok(env)
    }

    /// The configuration.
    pub fn config(&self) -> &ArmEnvConfig {
        &self.config
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.config.planar.task
    }

    /// The block geometry.
    pub fn block(&self) -> &'static BlockGeometry {
        self.block
    }

    /// The world (tests, figures).
    pub fn world(&self) -> &ArmWorld {
        &self.world
    }

    /// Resets to the planar task's draw for `seed` (see the module docs).
    pub fn reset(&mut self, seed: Option<u64>) -> Result<([f64; 5], ArmInfo), ArmError> {
        let (obs, _) = self.planar.reset(seed);
        self.start(obs)
    }

    /// Resets to a planar state `[agent_x, agent_y, block_x, block_y, block_angle]` (the
    /// planar task's `reset_to_state`, whose settling the planar world applies first).
    pub fn reset_to_state(
        &mut self,
        state: [f64; 5],
        seed: Option<u64>,
    ) -> Result<([f64; 5], ArmInfo), ArmError> {
        let (obs, _) = self.planar.reset_to_state(state, seed)?;
        self.start(obs)
    }

    fn start(&mut self, planar_obs: [f64; 5]) -> Result<([f64; 5], ArmInfo), ArmError> {
        self.goal = self.planar.goal();
        self.goal_pieces = self.planar.goal_pieces().to_vec();
        self.goal_area = pieces_area(&self.goal_pieces);
        self.view.set_goal(&self.goal_pieces);
        let pose = [planar_obs[2], planar_obs[3], planar_obs[4]];
        let tip = clear_start(self.block, pose, [planar_obs[0], planar_obs[1]]);
        self.world.place(tip, pose, SETTLE_S)?;
        self.steps = 0;
        self.pushes = PushCounter::default();
        self.failure = None;
        self.last_action = None;
        self.coverage = self.compute_coverage();
        self.gap_mm = self.world.stick_block_gap_mm(GAP_CAP_MM);
        self.update_failure();
        Ok((self.obs(), self.info()))
    }

    fn compute_coverage(&self) -> f64 {
        let pose = self.world.block_pose_px();
        let pieces: Vec<Vec<Point>> = self
            .block
            .pieces
            .iter()
            .map(|p| p.iter().map(|&v| transform_point(pose, v)).collect())
            .collect();
        overlap_area(&self.goal_pieces, &pieces) / self.goal_area
    }

    fn update_failure(&mut self) {
        if self.failure.is_some() {
            return;
        }
        let p = self.world.block_position_m();
        let far = table_far_edge_m(self.config.robot);
        let on_table =
            p[0].abs() <= TABLE_X_HALF_M && (TABLE_Y_NEAR_M..=far).contains(&p[1]) && p[2] > -0.01;
        let cog = self.center_of_gravity_px();
        let in_arena = cog
            .iter()
            .all(|v| (WALL_INNER[0] - 2.0..=WALL_INNER[1] + 2.0).contains(v));
        self.failure = if !on_table {
            Some(Failure::OffTable)
        } else if self.world.block_tilt_rad() > TIP_OVER_RAD {
            Some(Failure::Tipped)
        } else if !in_arena {
            Some(Failure::OffArena)
        } else {
            None
        };
    }

    /// The block's centre of mass projected on the table, px.
    pub fn center_of_gravity_px(&self) -> Point {
        let b = self.world.block_body_id();
        table_to_planar(self.world.data().xipos()[b])
    }

    /// One control step toward `action` (px, arena frame).
    pub fn step(&mut self, action: [f64; 2]) -> Result<ArmStep, ArmError> {
        validate_action(action)?;
        self.world.step(action);
        self.steps += 1;
        self.last_action = Some(action);
        self.coverage = self.compute_coverage();
        self.gap_mm = self.world.stick_block_gap_mm(GAP_CAP_MM);
        self.pushes.update(self.gap_mm);
        self.update_failure();
        let task = self.config.planar.task;
        let success = task.is_success(self.coverage);
        let truncated = self
            .config
            .planar
            .max_steps
            .is_some_and(|m| self.steps >= m);
        let mut info = self.info();
        info.is_success = success;
        Ok(ArmStep {
            obs: self.obs(),
            reward: (self.coverage / task.success_coverage()).clamp(0.0, 1.0),
            terminated: success || self.failure.is_some(),
            truncated,
            info,
        })
    }

    /// The 5-value state `[tip_x, tip_y, block_x, block_y, block_angle]` (px, rad in [0, 2π)),
    /// projected on the table.
    pub fn obs(&self) -> [f64; 5] {
        let t = self.world.tip_px();
        let b = self.world.block_pose_px();
        [
            t[0],
            t[1],
            b[0],
            b[1],
            python_mod(b[2], 2.0 * std::f64::consts::PI),
        ]
    }

    /// The info of the current state.
    pub fn info(&self) -> ArmInfo {
        ArmInfo {
            pos_agent: self.world.tip_px(),
            block_pose: self.world.block_pose_px(),
            goal_pose: self.goal,
            coverage: self.coverage,
            is_success: self.steps > 0 && self.config.planar.task.is_success(self.coverage),
            pushes: self.pushes.pushes(),
            tilt_rad: self.world.block_tilt_rad(),
            failure: self.failure,
        }
    }

    /// Coverage now, [0, 1].
    pub fn coverage(&self) -> f64 {
        self.coverage
    }

    /// The goal pose.
    pub fn goal(&self) -> [f64; 3] {
        self.goal
    }

    /// The goal's convex pieces, planar frame, px.
    pub fn goal_pieces(&self) -> &[Vec<Point>] {
        &self.goal_pieces
    }

    /// Steps since the reset.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// Pushes since the reset.
    pub fn pushes(&self) -> u32 {
        self.pushes.pushes()
    }

    /// The 3-D gap between the stick (tip disc and shaft) and the block after the last reset
    /// or step, mm, capped at [`GAP_CAP_MM`] (≤ 0: touching).
    pub fn gap_mm(&self) -> f64 {
        self.gap_mm
    }

    /// The failure of this episode, if any.
    pub fn failure(&self) -> Option<Failure> {
        self.failure
    }

    /// The last action (None after a reset).
    pub fn last_action(&self) -> Option<Point> {
        self.last_action
    }

    /// Simulated time since the reset (settling included), s.
    pub fn time_s(&self) -> f64 {
        self.world.time_s()
    }

    /// The scene camera at `size` × `size` px.
    pub fn camera(&mut self, size: usize) -> &Camera {
        if let Some(i) = self.cameras.iter().position(|c| c.width == size) {
            return &self.cameras[i];
        }
        self.cameras.push(Camera::scene(size, size));
        self.cameras.last().expect("just pushed")
    }

    /// The camera frame of the current state at `size` × `size` px.
    pub fn render(&mut self, size: usize) -> Rgb8Image {
        let camera = self.camera(size).clone();
        self.view.render(self.world.data(), &camera)
    }

    /// A frame of the overview camera (the whole arm) at `size` × `size` px: figures, videos.
    pub fn render_overview(&mut self, size: usize) -> Rgb8Image {
        self.view
            .render(self.world.data(), &Camera::overview(size, size))
    }

    /// The task specification redacted to `visibility`, with the arms additions:
    /// `embodiment`, `block_height` (mm), `camera` (96 × 96 intrinsics and pose) and, under
    /// `full`, the 3-D block's mass (kg), moment about its centre of mass (kg·mm²), centre of
    /// mass (px), stick–block `friction`, `table_friction` and the physics `dt` (s).
    pub fn task_spec(&mut self, visibility: Visibility) -> Result<TaskSpec, ArmError> {
        let mut spec = TaskSpec::new(&self.config.planar, self.goal, visibility)?;
        spec.embodiment = Some(self.config.robot.name().to_string());
        spec.block_height = Some(self.config.scene.block_height_m * MM_PER_M);
        if visibility == Visibility::Full {
            let (mass, moment, cog) = self.world.block_mass_properties();
            spec.mass = Some(mass);
            spec.moment = Some(moment);
            spec.center_of_gravity = Some(cog);
            spec.friction = Some(self.config.scene.stick_friction);
            spec.table_friction = Some(self.config.scene.table_friction);
            spec.dt = Some(self.config.scene.timestep_s);
        }
        spec.camera = Some(self.camera(96).spec());
        Ok(spec)
    }

    /// The JSON form of [`ArmEnv::task_spec`].
    pub fn spec(&mut self, visibility: Visibility) -> Result<serde_json::Value, ArmError> {
        let spec = self.task_spec(visibility)?;
        serde_json::to_value(&spec).map_err(|e| ArmError::Invalid(e.to_string()))
    }
}

/// The tip's start: the drawn pusher position, or, when the drawn disc overlaps the block
/// (or comes within the clearance), the nearest point along the way out of it.
pub fn clear_start(block: &BlockGeometry, pose: [f64; 3], tip: Point) -> Point {
    let (s, c) = pose[2].sin_cos();
    let to_body = |w: Point| {
        let d = [w[0] - pose[0], w[1] - pose[1]];
        [c * d[0] + s * d[1], -s * d[0] + c * d[1]]
    };
    let mut local = to_body(tip);
    let need = PUSHER_RADIUS_PX + RESET_CLEARANCE_PX;
    for _ in 0..16 {
        let gap = surface_gap(&block.exterior, &block.holes, local, 0.0);
        if gap >= need {
            break;
        }
        let (q, _) = closest_boundary_point(block, local);
        let inside = gap < 0.0;
        let d = [local[0] - q[0], local[1] - q[1]];
        let n = d[0].hypot(d[1]).max(1e-9);
        let out = if inside {
            [-d[0] / n, -d[1] / n]
        } else {
            [d[0] / n, d[1] / n]
        };
        local = [q[0] + out[0] * (need + 0.5), q[1] + out[1] * (need + 0.5)];
    }
    transform_point(pose, local)
}

fn closest_boundary_point(block: &BlockGeometry, p: Point) -> (Point, f64) {
    let mut best = (p, f64::INFINITY);
    for ring in std::iter::once(&block.exterior).chain(&block.holes) {
        for i in 0..ring.len() {
            let a = ring[i];
            let b = ring[(i + 1) % ring.len()];
            let ab = [b[0] - a[0], b[1] - a[1]];
            let t = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1])
                / (ab[0] * ab[0] + ab[1] * ab[1]))
                .clamp(0.0, 1.0);
            let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
            let d = (p[0] - q[0]).hypot(p[1] - q[1]);
            if d < best.1 {
                best = (q, d);
            }
        }
    }
    let _ = point_in_ring;
    best
}

impl ArmWorld {
    /// The block's mass (kg), moment of inertia about the vertical through its centre of mass
    /// (kg·mm²) and centre of mass in the planar body frame (px).
    pub fn block_mass_properties(&self) -> (f64, f64, Point) {
        let m = self.model();
        let b = self.block_body_id();
        let i = m.body_inertia()[b];
        let q = m.body_iquat()[b];
        let r = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
            .to_rotation_matrix();
        let world = r.matrix()
            * Matrix3::from_diagonal(&nalgebra::Vector3::from(i))
            * r.matrix().transpose();
        let c = m.body_ipos()[b];
        (
            m.body_mass()[b],
            world[(2, 2)] * MM_PER_M * MM_PER_M,
            [c[0] * MM_PER_M, -c[1] * MM_PER_M],
        )
    }
}
