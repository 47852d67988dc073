//! The environment: gym_pusht's `PushTEnv` (and Push-Alphabet) as a plain Rust value.
//!
//! `reset` draws exactly what gym_pusht draws for the same seed, `step` applies exactly its
//! physics and reward, and observations have its layout. On top of gym_pusht it counts
//! pushes from the ground truth and flags a block that escaped the arena.

use crate::SimError;
use crate::block::{self, BlockGeometry};
use crate::chipmunk::DebugDrawCall;
use crate::geometry::{Point, transform_point};
use crate::perturb::{self, Perturbation, WorldChoice};
use crate::pushes::{PushCounter, bounding_radius, surface_gap, trigger_gap};
use crate::render::{DrawOp, Layers, Renderer, Rgb8Image, light_color};
use crate::rng::NumpyRng;
use crate::spec::{TaskSpec, Visibility};
use crate::world::World;
use pushbench_planar::constants::{PUSHER_RADIUS_PX, WALLS};
use pushbench_planar::coverage::{OverlapScratch, overlap_area, overlap_area_with, pieces_area};

pub use crate::task::{DEFAULT_GOAL, Task};
pub use pushbench_planar::constants::{ARENA, WALL_INNER};
/// Largest accepted |action coordinate|, px: far beyond the arena, small enough that
/// Chipmunk never sees a non-finite velocity (its `-DNDEBUG` build does not check, and one
/// would turn the whole state to NaN).
pub const ACTION_LIMIT_PX: f64 = 1.0e6;
/// How far a point of the block's footprint may lie beyond a wall's inner face before the
/// block counts as escaped, px: a block pressed against a wall sinks into it a little
/// (Chipmunk's contacts are soft against a kinematic pusher), one pushed through it much more.
pub const ESCAPE_TOLERANCE_PX: f64 = 2.0;
/// Margin kept between a randomized goal's outline and the walls' inner faces, px: room for
/// the pusher (diameter 30 px) to get behind the block.
pub const RANDOM_GOAL_MARGIN_PX: f64 = 40.0;

/// How an environment is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvConfig {
    /// The task (block and success rule).
    pub task: Task,
    /// Draw the goal pose from the episode's seed instead of gym_pusht's fixed goal.
    pub random_goal: bool,
    /// Truncate after this many steps; `None` never truncates (like the raw `PushTEnv`).
    pub max_steps: Option<u32>,
}

impl EnvConfig {
    /// The benchmark configuration of a task: fixed goal, the task's step limit.
    pub fn benchmark(task: Task) -> EnvConfig {
        EnvConfig {
            task,
            random_goal: false,
            max_steps: Some(task.default_max_steps()),
        }
    }
}

/// gym_pusht's `info` dict plus pushbench's push count and escape flag.
#[derive(Debug, Clone, PartialEq)]
pub struct Info {
    /// Pusher position, px.
    pub pos_agent: Point,
    /// Pusher velocity, px/s.
    pub vel_agent: Point,
    /// Block pose: origin (px) and unwrapped angle (rad), as gym_pusht reports it.
    pub block_pose: [f64; 3],
    /// Goal pose (px, px, rad).
    pub goal_pose: [f64; 3],
    /// gym_pusht's `n_contacts`: ceil(contact points over the step's substeps / 1000).
    pub n_contacts: u64,
    /// Coverage of the goal by the block, [0, 1].
    pub coverage: f64,
    /// Whether the task's success rule holds (false at reset, as in gym_pusht).
    pub is_success: bool,
    /// Pushes so far, counted by the simulator's Schmitt trigger.
    pub pushes: u32,
    /// True once any point of the block's footprint has been more than
    /// [`ESCAPE_TOLERANCE_PX`] beyond a wall's inner face ([`footprint_escaped`]; after a
    /// seeded reset that drew the block overlapping a wall, deeper than it has been since,
    /// see [`Env::reset`]); stays true for the episode. gym_pusht's kinematic pusher can squeeze the block through a wall,
    /// and pushbench reproduces that physics: the flag says when it happened.
    pub escaped: bool,
}

/// The result of one `step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The 5-value state observation after the step.
    pub obs: [f64; 5],
    /// `clip(coverage / success_coverage, 0, 1)`.
    pub reward: f64,
    /// The success rule holds.
    pub terminated: bool,
    /// The step limit was reached (never when `max_steps` is `None`).
    pub truncated: bool,
    /// Everything else.
    pub info: Info,
}

/// One environment: a world, its seeded generator and the episode's bookkeeping.
pub struct Env {
    config: EnvConfig,
    block: &'static BlockGeometry,
    world: World,
    rng: Option<NumpyRng>,
    goal: [f64; 3],
    goal_pieces: Vec<Vec<Point>>,
    goal_area: f64,
    steps: u32,
    pushes: PushCounter,
    last_action: Option<Point>,
    coverage: f64,
    /// The block pose (bits) `coverage` was computed at.
    coverage_pose: Option<[u64; 3]>,
    /// The block's pieces in world coordinates at `coverage_pose`, px (kept to reuse the
    /// vectors: a step allocates nothing).
    block_pieces: Vec<Vec<Point>>,
    /// The clipping buffers of the coverage.
    overlap: OverlapScratch,
    escaped: bool,
    /// How deep beyond a wall's inner face the footprint may be without counting as
    /// escaped, px: [`ESCAPE_TOLERANCE_PX`], or more while a seeded reset's own overlap
    /// with a wall resolves (see [`Env::reset`]).
    wall_allowance_px: f64,
    n_contacts: u64,
    /// The block's [`bounding_radius`] about its body origin, px.
    block_radius_px: f64,
    renderer: Renderer,
    /// The physics of a perturbed world, from the next reset on (None: gym_pusht's).
    perturbation: Option<Perturbation>,
}

impl Env {
    /// Builds an environment (reset it before use; it starts in gym_pusht's `_setup` state).
    pub fn new(config: EnvConfig) -> Result<Env, SimError> {
        let block = block::for_task(config.task)?;
        let world = World::new(block);
        let mut env = Env {
            config,
            block,
            world,
            rng: None,
            goal: DEFAULT_GOAL,
            goal_pieces: Vec::new(),
            goal_area: 1.0,
            steps: 0,
            pushes: PushCounter::default(),
            last_action: None,
            coverage: 0.0,
            coverage_pose: None,
            block_pieces: Vec::new(),
            overlap: OverlapScratch::default(),
            escaped: false,
            wall_allowance_px: ESCAPE_TOLERANCE_PX,
            n_contacts: 0,
            block_radius_px: bounding_radius(&block.exterior),
            renderer: Renderer::new(),
            perturbation: None,
        };
        env.set_goal(DEFAULT_GOAL);
        env.coverage = env.compute_coverage();
        Ok(env)
    }

    /// The configuration.
    pub fn config(&self) -> &EnvConfig {
        &self.config
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.config.task
    }

    /// The block geometry.
    pub fn block(&self) -> &'static BlockGeometry {
        self.block
    }

    /// Runs the next resets in the perturbed world `p` (None: gym_pusht's, the default). The
    /// world applies its physical axes (mass properties, friction, damping, gains); latency
    /// and observation noise are the harness's. The reset draws are the nominal ones.
    pub fn set_perturbation(&mut self, p: Option<Perturbation>) {
        self.perturbation = p;
    }

    /// The perturbed world the resets build (None: gym_pusht's).
    pub fn perturbation(&self) -> Option<&Perturbation> {
        self.perturbation.as_ref()
    }

    /// The task spec of the current episode redacted to `visibility`: under `full` it states
    /// this world's physics (a perturbed world's drawn values).
    pub fn task_spec(&self, visibility: Visibility) -> Result<TaskSpec, SimError> {
        let mut spec = TaskSpec::new(&self.config, self.goal, visibility)?;
        if let Some(p) = &self.perturbation {
            p.state_in_spec(self.block, &mut spec);
        }
        Ok(spec)
    }

    /// gym_pusht's `reset(seed=seed)`: reseeds when `seed` is given (otherwise continues the
    /// generator, seeding it from OS entropy the first time), rebuilds the world and draws the
    /// initial state: agent integers in [50, 450), block integers in [100, 400), angle uniform
    /// in [−π, π). Returns the observation and info.
    ///
    /// gym_pusht's draw can place the T partly inside a wall (origin ≥ 100 px from it, the
    /// stem 120 px long: e.g. seed 63); Chipmunk then pushes it out over the first steps.
    /// That overlap is the benchmark's, not an escape: until the block is out of it, the
    /// escape test allows the shallowest depth seen since the reset (never less than
    /// [`ESCAPE_TOLERANCE_PX`]), so only pushing it deeper counts. `reset_to_state` has no
    /// such allowance: a state given through a wall is escaped at once.
    pub fn reset(&mut self, seed: Option<u64>) -> ([f64; 5], Info) {
        self.reset_drawing(seed, None);
        (self.obs(), self.info())
    }

    /// [`Env::reset`] into the world `choice` picks for the episode (the vector
    /// environment's path, where seedless resets continue the generator): the episode's seed
    /// is `seed`, or seedless the generator's next value after the initial state (the
    /// randomized goal's rule, one value for both); the world of that seed is set for this
    /// and the next resets. Returns the observation, the info, and the episode's seed and
    /// perturbation (None for gym_pusht's world, where this is exactly `reset(seed)`).
    pub fn reset_in(
        &mut self,
        seed: Option<u64>,
        choice: &WorldChoice,
    ) -> ([f64; 5], Info, Option<(u64, Perturbation)>) {
        let drawn = self.reset_drawing(seed, Some(choice));
        (self.obs(), self.info(), drawn)
    }

    /// The draws of a seeded reset: the initial state, then (for a randomized goal or a
    /// perturbed `choice`) the episode's seed; `choice` (when given) replaces the world.
    fn reset_drawing(
        &mut self,
        seed: Option<u64>,
        choice: Option<&WorldChoice>,
    ) -> Option<(u64, Perturbation)> {
        self.reseed(seed);
        let rng = self.rng.as_mut().expect("seeded above");
        let state = draw_initial_state(rng);
        let perturbed = choice.filter(|c| !c.is_nominal());
        let episode_seed =
            (self.config.random_goal || perturbed.is_some()).then(|| seed_or_stream(seed, rng));
        let goal = match episode_seed {
            Some(s) if self.config.random_goal => random_goal(self.block, s),
            _ => DEFAULT_GOAL,
        };
        // A stream value is below 2^63 and an explicit seed is a u64: both fit.
        let drawn = perturbed
            .zip(episode_seed)
            .and_then(|(c, s)| c.perturbation(s as u64).map(|p| (s as u64, p)));
        if choice.is_some() {
            self.perturbation = drawn.map(|(_, p)| p);
        }
        self.start_episode(state, goal, true);
        drawn
    }

    /// gym_pusht's `reset(seed=seed, options={"reset_to_state": state})`: rebuilds the world
    /// and sets `[agent_x, agent_y, block_x, block_y, block_angle]` (legacy order: position,
    /// then angle about the centre of gravity), then one settling substep.
    pub fn reset_to_state(
        &mut self,
        state: [f64; 5],
        seed: Option<u64>,
    ) -> Result<([f64; 5], Info), SimError> {
        if let Some(bad) = state
            .iter()
            .find(|v| !v.is_finite() || v.abs() > ACTION_LIMIT_PX)
        {
            return Err(SimError::InvalidState(format!(
                "every value must be finite and within ±{ACTION_LIMIT_PX} (got {bad})"
            )));
        }
        self.reseed(seed);
        let goal = if self.config.random_goal {
            let rng = self.rng.as_mut().expect("seeded above");
            random_goal(self.block, seed_or_stream(seed, rng))
        } else {
            DEFAULT_GOAL
        };
        self.start_episode(state, goal, false);
        Ok((self.obs(), self.info()))
    }

    fn reseed(&mut self, seed: Option<u64>) {
        match seed {
            Some(s) => self.rng = Some(NumpyRng::from_seed(u128::from(s))),
            None if self.rng.is_none() => self.rng = Some(NumpyRng::from_seed(os_entropy())),
            None => {}
        }
    }

    /// `allow_reset_overlap`: a seeded draw's overlap with a wall is not an escape.
    fn start_episode(&mut self, state: [f64; 5], goal: [f64; 3], allow_reset_overlap: bool) {
        self.world = perturb::world_at(self.block, self.perturbation.as_ref(), state);
        self.set_goal(goal);
        self.steps = 0;
        self.pushes = PushCounter::default();
        self.last_action = None;
        self.escaped = false;
        self.wall_allowance_px = ESCAPE_TOLERANCE_PX;
        if allow_reset_overlap {
            let depth = wall_penetration_px(&self.world.block_world_pieces());
            self.wall_allowance_px = depth.max(ESCAPE_TOLERANCE_PX);
        }
        self.n_contacts = self.world.contact_points().div_ceil(1000);
        self.coverage_pose = None;
        self.refresh_coverage();
    }

    fn set_goal(&mut self, goal: [f64; 3]) {
        self.goal = goal;
        self.goal_pieces = self.world.goal_pieces(goal);
        self.goal_area = pieces_area(&self.goal_pieces);
    }

    /// Recomputes the coverage and the escape flag unless the block has not moved since they
    /// were computed (both are functions of the block pose alone).
    ///
    /// Exact: the block's world pieces come from its Chipmunk transform, which is a function
    /// of its angle and origin alone (`cpBodyGetPosition` is the transform's translation),
    /// so the same pose bits give the same pieces and the same coverage.
    fn refresh_coverage(&mut self) {
        let pose = self.world.block_pose().map(f64::to_bits);
        if self.coverage_pose != Some(pose) {
            self.world.block_world_pieces_into(&mut self.block_pieces);
            let pieces = &self.block_pieces;
            self.coverage =
                overlap_area_with(&self.goal_pieces, pieces, &mut self.overlap) / self.goal_area;
            let depth = wall_penetration_px(pieces);
            self.escaped |= depth > self.wall_allowance_px;
            self.wall_allowance_px = depth.clamp(ESCAPE_TOLERANCE_PX, self.wall_allowance_px);
            self.coverage_pose = Some(pose);
        }
    }

    fn compute_coverage(&self) -> f64 {
        overlap_area(&self.goal_pieces, &self.world.block_world_pieces()) / self.goal_area
    }

    /// One control step toward the target `action` (px), as gym_pusht's `step`.
    ///
    /// A non-finite or absurdly large action is an error and leaves the state untouched.
    pub fn step(&mut self, action: [f64; 2]) -> Result<Step, SimError> {
        validate_action(action)?;
        self.world.step(action);
        self.steps += 1;
        self.last_action = Some(action);
        self.n_contacts = self.world.contact_points().div_ceil(1000);
        self.refresh_coverage();
        let [bx, by, _] = self.world.block_pose();
        let a = self.world.agent_position();
        let gap = trigger_gap(
            ((a[0] - bx).powi(2) + (a[1] - by).powi(2)).sqrt(),
            self.block_radius_px,
            PUSHER_RADIUS_PX,
            || self.surface_gap(),
        );
        self.pushes.update(gap);
        let task = self.config.task;
        let terminated = task.is_success(self.coverage);
        let truncated = self.config.max_steps.is_some_and(|m| self.steps >= m);
        let reward = (self.coverage / task.success_coverage()).clamp(0.0, 1.0);
        let mut info = self.info();
        info.is_success = terminated;
        Ok(Step {
            obs: self.obs(),
            reward,
            terminated,
            truncated,
            info,
        })
    }

    /// The true surface gap between pusher disc and block, px (negative when overlapping).
    pub fn surface_gap(&self) -> f64 {
        let [bx, by, angle] = self.world.block_pose();
        let a = self.world.agent_position();
        // Into the body frame: R(−θ)·(a − p).
        let (s, c) = angle.sin_cos();
        let d = [a[0] - bx, a[1] - by];
        let local = [c * d[0] + s * d[1], -s * d[0] + c * d[1]];
        surface_gap(
            &self.block.exterior,
            &self.block.holes,
            local,
            PUSHER_RADIUS_PX,
        )
    }

    /// gym_pusht's state observation `[agent_x, agent_y, block_x, block_y, block_angle]`,
    /// angle wrapped to [0, 2π) with Python's `%`.
    pub fn obs(&self) -> [f64; 5] {
        let a = self.world.agent_position();
        let [bx, by, angle] = self.world.block_pose();
        [
            a[0],
            a[1],
            bx,
            by,
            python_mod(angle, 2.0 * std::f64::consts::PI),
        ]
    }

    /// gym_pusht's `environment_state` keypoints (8 for the T: 16 values) followed by nothing:
    /// pair it with [`Env::obs`]'s first two values for `environment_state_agent_pos`.
    pub fn keypoints(&self) -> Vec<Point> {
        self.world.keypoints()
    }

    /// The info of the current state (`is_success` as of the last step).
    pub fn info(&self) -> Info {
        Info {
            pos_agent: self.world.agent_position(),
            vel_agent: self.world.agent_velocity(),
            block_pose: self.world.block_pose(),
            goal_pose: self.goal,
            n_contacts: self.n_contacts,
            coverage: self.coverage,
            is_success: self.steps > 0 && self.config.task.is_success(self.coverage),
            pushes: self.pushes.pushes(),
            escaped: self.escaped,
        }
    }

    /// Coverage of the goal by the block now, [0, 1].
    pub fn coverage(&self) -> f64 {
        self.coverage
    }

    /// The goal pose (px, px, rad).
    pub fn goal(&self) -> [f64; 3] {
        self.goal
    }

    /// The goal's convex pieces in world coordinates, px.
    pub fn goal_pieces(&self) -> &[Vec<Point>] {
        &self.goal_pieces
    }

    /// Control steps taken since the last reset.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// Pushes counted since the last reset.
    pub fn pushes(&self) -> u32 {
        self.pushes.pushes()
    }

    /// Whether the block has escaped the arena during this episode.
    pub fn escaped(&self) -> bool {
        self.escaped
    }

    /// The last action taken (None right after a reset), px.
    pub fn last_action(&self) -> Option<Point> {
        self.last_action
    }

    /// Block velocity: centre of gravity (px/s) and angular (rad/s).
    pub fn block_velocity(&self) -> [f64; 3] {
        self.world.block_velocity()
    }

    /// Direct access to the world (rendering, tests).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The world, read-only.
    pub fn world(&self) -> &World {
        &self.world
    }
}

/// Whether a footprint (its convex pieces in world coordinates, px) has a point more than
/// [`ESCAPE_TOLERANCE_PX`] beyond a wall's inner face ([`WALL_INNER`]: 7 px and 504 px on
/// both axes), i.e. outside [5, 506]² px. Checking the vertices is exact: a polygon's extreme
/// along an axis is at a vertex. A non-finite vertex counts as escaped.
pub fn footprint_escaped(pieces: &[Vec<Point>]) -> bool {
    let range = WALL_INNER[0] - ESCAPE_TOLERANCE_PX..=WALL_INNER[1] + ESCAPE_TOLERANCE_PX;
    pieces
        .iter()
        .flatten()
        .flatten()
        .any(|v| !range.contains(v))
}

/// How far the footprint's deepest point lies beyond a wall's inner face, px (0 when the
/// whole footprint is inside; infinite for a non-finite vertex).
pub fn wall_penetration_px(pieces: &[Vec<Point>]) -> f64 {
    pieces
        .iter()
        .flatten()
        .flatten()
        .map(|&c| {
            if c.is_finite() {
                (WALL_INNER[0] - c).max(c - WALL_INNER[1]).max(0.0)
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

/// Rejects actions Chipmunk cannot take: non-finite or beyond [`ACTION_LIMIT_PX`].
pub fn validate_action(action: [f64; 2]) -> Result<(), SimError> {
    if !action.iter().all(|v| v.is_finite()) {
        return Err(SimError::NonFiniteAction(action[0], action[1]));
    }
    if action.iter().any(|v| v.abs() > ACTION_LIMIT_PX) {
        return Err(SimError::ActionOutOfRange(
            action[0],
            action[1],
            ACTION_LIMIT_PX,
        ));
    }
    Ok(())
}

/// gym_pusht's reset draw, in its order, from the environment's generator.
pub fn draw_initial_state(rng: &mut NumpyRng) -> [f64; 5] {
    // The ranges are valid constants, so `integers` cannot fail.
    let mut int = |lo, hi| rng.integers(lo, hi).map(|v| v as f64).unwrap_or(lo as f64);
    let ax = int(50, 450);
    let ay = int(50, 450);
    let bx = int(100, 400);
    let by = int(100, 400);
    let angle = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
    [ax, ay, bx, by, angle]
}

/// The seed the randomized goal is drawn from: the episode seed when given, else the next
/// value of the environment's stream (so seedless resets stay reproducible from the first seed).
fn seed_or_stream(seed: Option<u64>, rng: &mut NumpyRng) -> u128 {
    match seed {
        Some(s) => u128::from(s),
        None => rng.integers(0, i64::MAX).map(|v| v as u128).unwrap_or(0),
    }
}

/// A randomized goal pose, drawn from its own generator (seeded from the episode seed with a
/// fixed tag, so gym_pusht's reset draws are unchanged): angle uniform in [−π, π), position
/// uniform in the arena, redrawn until the whole outline keeps [`RANDOM_GOAL_MARGIN_PX`] from
/// the walls' inner faces.
pub fn random_goal(block: &BlockGeometry, seed: u128) -> [f64; 3] {
    const GOAL_TAG: u128 = 0x676f_616c << 64; // "goal"
    let mut rng = NumpyRng::from_seed(seed ^ GOAL_TAG);
    let lo = WALL_INNER[0] + RANDOM_GOAL_MARGIN_PX;
    let hi = WALL_INNER[1] - RANDOM_GOAL_MARGIN_PX;
    for _ in 0..10_000 {
        let pose = [
            rng.uniform(lo, hi),
            rng.uniform(lo, hi),
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
        ];
        let inside = block.exterior.iter().all(|&v| {
            let p = transform_point(pose, v);
            (lo..=hi).contains(&p[0]) && (lo..=hi).contains(&p[1])
        });
        if inside {
            return pose;
        }
    }
    DEFAULT_GOAL
}

/// Python's float `%` (result takes the sign of the divisor), as numpy's `remainder`.
pub fn python_mod(a: f64, b: f64) -> f64 {
    let m = a % b;
    if m != 0.0 && ((m < 0.0) != (b < 0.0)) {
        m + b
    } else if m == 0.0 {
        0.0f64.copysign(b)
    } else {
        m
    }
}

/// A seed from the OS (for a first reset without a seed, as gymnasium does).
fn os_entropy() -> u128 {
    use std::hash::{BuildHasher, Hasher};
    let s = std::collections::hash_map::RandomState::new();
    let mut h = s.build_hasher();
    h.write_u64(0x5eed);
    u128::from(h.finish())
}

impl Env {
    /// The ordered drawing operations of the current state: gym_pusht's goal polygons, then
    /// what Chipmunk's debug draw reports (block, pusher, walls, contact points), in its order.
    ///
    /// Letters are filled piece by piece and outlined along their true boundary (exterior and
    /// holes) only, so the convex decomposition does not show; the T is drawn exactly as
    /// gym_pusht draws it (each box outlined).
    pub fn draw_ops(&mut self) -> Vec<DrawOp> {
        let mut ops: Vec<DrawOp> = self
            .goal_pieces
            .iter()
            .map(|p| DrawOp::GoalPolygon { verts: p.clone() })
            .collect();
        let outline_letters = matches!(self.config.task, Task::Alphabet(_));
        let calls = self.world.debug_draw();
        let polygons = calls
            .iter()
            .filter(|c| matches!(c, DebugDrawCall::Polygon { .. }))
            .count();
        let mut seen_polygons = 0;
        for call in calls {
            match call {
                DebugDrawCall::Circle {
                    center,
                    angle,
                    radius,
                    fill,
                    ..
                } => ops.push(DrawOp::Circle {
                    center,
                    angle,
                    radius,
                    fill: debug_rgba(fill),
                }),
                DebugDrawCall::Polygon {
                    verts,
                    radius,
                    fill,
                    ..
                } => {
                    seen_polygons += 1;
                    if outline_letters {
                        ops.push(DrawOp::FilledPolygon {
                            verts,
                            fill: light_color(debug_rgba(fill)),
                        });
                        if seen_polygons == polygons {
                            self.push_block_outline(&mut ops, debug_rgba(fill));
                        }
                    } else {
                        ops.push(DrawOp::Polygon {
                            verts,
                            radius,
                            fill: debug_rgba(fill),
                        });
                    }
                }
                DebugDrawCall::FatSegment {
                    a, b, radius, fill, ..
                } => ops.push(DrawOp::FatSegment {
                    a,
                    b,
                    radius,
                    fill: debug_rgba(fill),
                }),
                DebugDrawCall::Segment { a, b, color } => ops.push(DrawOp::Segment {
                    a,
                    b,
                    color: debug_rgba(color),
                }),
                DebugDrawCall::Dot { size, pos, color } => ops.push(DrawOp::Dot {
                    size,
                    pos,
                    color: debug_rgba(color),
                }),
            }
        }
        ops
    }

    fn push_block_outline(&self, ops: &mut Vec<DrawOp>, fill: [u8; 4]) {
        for ring in std::iter::once(&self.block.exterior).chain(&self.block.holes) {
            let world: Vec<Point> = ring
                .iter()
                .map(|&v| self.world.block_local_to_world(v))
                .collect();
            for i in 0..world.len() {
                ops.push(DrawOp::FatSegment {
                    a: world[i],
                    b: world[(i + 1) % world.len()],
                    radius: 2.0,
                    fill,
                });
            }
        }
    }

    /// The camera frame of the current state at `size_px`×`size_px` (gym_pusht's look: its
    /// 96×96 pixel observation, or its 680×680 `render()`), with the red action cross of the
    /// last action when `action_marker` is set (gym_pusht's `render()` draws it).
    pub fn render(&mut self, size_px: usize, action_marker: bool) -> Rgb8Image {
        let marker = if action_marker {
            self.last_action
        } else {
            None
        };
        self.frame(size_px, marker).clone()
    }

    /// [`Env::render`] without the copy, with the action cross at `marker` (px) if given:
    /// the frame lives in the environment's renderer until the next one. Consecutive
    /// frames redraw only what moved (the goal and walls are drawn once per episode).
    pub fn frame(&mut self, size_px: usize, marker: Option<Point>) -> &Rgb8Image {
        let ops = self.draw_ops();
        let layers = Layers::split(&ops, self.goal_pieces.len(), WALLS.len());
        self.renderer.frame_layers(&layers, size_px, marker)
    }
}

/// pymunk's `SpaceDebugColor.as_int()`: components rounded to integers.
fn debug_rgba(c: [f32; 4]) -> [u8; 4] {
    c.map(|v| v.round().clamp(0.0, 255.0) as u8)
}
