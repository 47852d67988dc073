//! The task specification handed to a controller before its first action.
//!
//! It is the only description of the world a controller gets, redacted by a [`Visibility`]
//! level. Every level keeps the task itself (goal, success threshold, step limit, arena);
//! `full` adds geometry and physics, `shape` only the polygon and pusher radius, `blind`
//! nothing about geometry. Its JSON form is what `pushbench spec` prints and what the policy
//! protocol sends on reset.

use serde::{Deserialize, Serialize};

use crate::SimError;
use crate::block;
use crate::env::EnvConfig;
use crate::geometry::Point;
use crate::task::{DEFAULT_GOAL, Task};
use pushbench_planar::constants::{ARENA, DT_S, PD_GAINS, PUSHER_RADIUS_PX, SUBSTEPS};

/// How much of the world a controller is told.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Visibility {
    /// Polygon, pusher radius, mass, inertia, friction, PD gains, time step.
    #[default]
    Full,
    /// Polygon and pusher radius only.
    Shape,
    /// No geometry at all.
    Blind,
}

impl Visibility {
    /// Parses `full`, `shape` or `blind`.
    pub fn parse(s: &str) -> Result<Visibility, SimError> {
        match s {
            "full" => Ok(Visibility::Full),
            "shape" => Ok(Visibility::Shape),
            "blind" => Ok(Visibility::Blind),
            other => Err(SimError::Invalid(format!(
                "unknown visibility {other:?} (expected full, shape or blind)"
            ))),
        }
    }

    /// The lower-case name.
    pub fn name(&self) -> &'static str {
        match self {
            Visibility::Full => "full",
            Visibility::Shape => "shape",
            Visibility::Blind => "blind",
        }
    }
}

/// The block polygon in the body frame (px, y down).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeSpec {
    /// Outer outline.
    pub exterior: Vec<Point>,
    /// Hole outlines.
    pub holes: Vec<Vec<Point>>,
    /// Convex pieces whose union is the polygon.
    pub pieces: Vec<Vec<Point>>,
}

/// The task specification (see the module docs); absent fields are withheld.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskSpec {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letter of an alphabet task; `blind` withholds it (a name is a lookup away from
    /// the shape, which `blind` withholds too).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub letter: Option<String>,
    /// The visibility level this spec was redacted to.
    pub visibility: Visibility,
    /// Goal pose `[x px, y px, θ rad]`.
    pub goal: [f64; 3],
    /// Coverage threshold of success (Push-T: strictly above it; alphabet: at least it).
    pub success_coverage: f64,
    /// Step limit of an episode.
    pub max_steps: u32,
    /// Arena `[x_min, y_min, x_max, y_max]`, px.
    pub arena: [f64; 4],
    /// Block polygon (full, shape).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeSpec>,
    /// Pusher disc radius, px (full, shape).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pusher_radius: Option<f64>,
    /// Block mass (full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Block moment of inertia about its centre of gravity, mass·px² (full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment: Option<f64>,
    /// Centre of gravity in the body frame, px (full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center_of_gravity: Option<Point>,
    /// Contact friction coefficient (full; 0: gym_pusht's shapes are frictionless).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Pusher PD gains `[kp, kv]` (full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pd_gains: Option<[f64; 2]>,
    /// Physics substep, s (full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// Physics substeps per control step (full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub substeps: Option<u32>,
    /// Time constant of the block's velocity decay while it slides on the table, s (full,
    /// perturbed worlds whose block slides; absent: 0, gym_pusht's quasi-static block whose
    /// velocity is gone every substep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block_damping_tau: Option<f64>,
    /// Largest speed of the pusher's drive, px/s (full; arms worlds: the arm's Cartesian
    /// speed limit; absent: unlimited, as gym_pusht's kinematic disc).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pusher_max_speed: Option<f64>,
    /// Who pushes, in an arms world: `franka` or `ur5e` (absent: the planar world).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub embodiment: Option<String>,
    /// Height of the extruded block, mm (arms worlds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block_height: Option<f64>,
    /// Block–table friction coefficient (arms worlds, full).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_friction: Option<f64>,
    /// The calibrated camera of vision observations (arms worlds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraSpec>,
}

/// A calibrated pinhole camera (OpenCV axes: x right, y down, z forward): intrinsics in px
/// and its pose `world_from_camera` in the arms worlds' table frame (metres, z up).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraSpec {
    /// Image width, px.
    pub width: usize,
    /// Image height, px.
    pub height: usize,
    /// Focal length x, px.
    pub fx: f64,
    /// Focal length y, px.
    pub fy: f64,
    /// Principal point x, px.
    pub cx: f64,
    /// Principal point y, px.
    pub cy: f64,
    /// Camera → table transform, row-major 4 × 4, metres.
    pub world_from_camera: [[f64; 4]; 4],
}

impl TaskSpec {
    /// The spec of an environment configuration with a given goal, redacted to `visibility`.
    pub fn new(
        config: &EnvConfig,
        goal: [f64; 3],
        visibility: Visibility,
    ) -> Result<TaskSpec, SimError> {
        let task = config.task;
        let block = block::for_task(task)?;
        let mut spec = TaskSpec {
            task: task.kind_name().to_string(),
            letter: task
                .letter()
                .filter(|_| visibility != Visibility::Blind)
                .map(|c| c.to_string()),
            visibility,
            goal,
            success_coverage: task.success_coverage(),
            max_steps: config.max_steps.unwrap_or(task.default_max_steps()),
            arena: ARENA,
            shape: None,
            pusher_radius: None,
            mass: None,
            moment: None,
            center_of_gravity: None,
            friction: None,
            pd_gains: None,
            dt: None,
            substeps: None,
            block_damping_tau: None,
            pusher_max_speed: None,
            embodiment: None,
            block_height: None,
            table_friction: None,
            camera: None,
        };
        if visibility != Visibility::Blind {
            spec.shape = Some(ShapeSpec {
                exterior: block.exterior.clone(),
                holes: block.holes.clone(),
                pieces: block.pieces.clone(),
            });
            spec.pusher_radius = Some(PUSHER_RADIUS_PX);
        }
        if visibility == Visibility::Full {
            spec.mass = Some(block.mass);
            spec.moment = Some(block.moment);
            spec.center_of_gravity = Some(block.center_of_gravity);
            spec.friction = Some(0.0);
            spec.pd_gains = Some(PD_GAINS);
            spec.dt = Some(DT_S);
            spec.substeps = Some(SUBSTEPS as u32);
        }
        Ok(spec)
    }

    /// The benchmark spec of a task (fixed goal, default step limit).
    pub fn for_task(task: Task, visibility: Visibility) -> Result<TaskSpec, SimError> {
        TaskSpec::new(&EnvConfig::benchmark(task), DEFAULT_GOAL, visibility)
    }

    /// The task this spec describes (an error for a `blind` alphabet spec: it withholds the
    /// letter).
    pub fn task(&self) -> Result<Task, SimError> {
        match self.task.as_str() {
            "push-t" => Ok(Task::PushT),
            "alphabet" => {
                let letter = self
                    .letter
                    .as_deref()
                    .ok_or_else(|| SimError::Invalid("alphabet spec without a letter".into()))?;
                let mut chars = letter.chars();
                match (chars.next(), chars.next()) {
                    (Some(c), None) if c.is_ascii_uppercase() => Ok(Task::Alphabet(c)),
                    _ => Err(SimError::UnknownLetter(letter.to_string())),
                }
            }
            other => Err(SimError::Invalid(format!(
                "unknown task {other:?} (expected push-t or alphabet)"
            ))),
        }
    }

    /// Whether `coverage` meets this spec's success rule.
    pub fn is_success(&self, coverage: f64) -> bool {
        if self.task == "push-t" {
            coverage > self.success_coverage
        } else {
            coverage >= self.success_coverage
        }
    }
}
