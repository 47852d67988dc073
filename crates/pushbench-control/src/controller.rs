//! The one controller trait, and the observation and action types it speaks.
//!
//! A controller is built fresh for each episode, told the task once through a
//! [`TaskSpec`] (redacted by visibility), then asked for one action per observation. The
//! observation is either the privileged state or camera frames, never both: the harness
//! builds exactly one kind per run, so a vision controller has no way to read the state.

use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::TaskSpec;
use thiserror::Error;

/// What a controller observes each control step.
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    /// gym_pusht's state `[agent_x px, agent_y px, block_x px, block_y px, block_angle rad]`,
    /// angle in [0, 2π).
    State([f64; 5]),
    /// One RGB camera frame (the renderer's look at the camera size), nothing else.
    Pixels(Rgb8Image),
}

/// Which kind of observation a run feeds its controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ObsKind {
    /// [`Observation::State`].
    State,
    /// [`Observation::Pixels`].
    Vision,
}

impl ObsKind {
    /// Parses `state` or `vision`.
    pub fn parse(s: &str) -> Result<ObsKind, ControlError> {
        match s {
            "state" => Ok(ObsKind::State),
            "vision" | "pixels" => Ok(ObsKind::Vision),
            other => Err(ControlError::Invalid(format!(
                "unknown observation kind {other:?} (expected state or vision)"
            ))),
        }
    }

    /// `state` or `vision`.
    pub fn name(&self) -> &'static str {
        match self {
            ObsKind::State => "state",
            ObsKind::Vision => "vision",
        }
    }
}

/// A pusher target `[x px, y px]` (gym_pusht's action).
pub type Action = [f64; 2];

/// Why a controller could not act.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControlError {
    /// The controller was given an observation kind it does not take.
    #[error("this controller does not take {0} observations")]
    WrongObservation(&'static str),
    /// `act` with no episode: before any reset, or after a reset that failed (a failed
    /// reset clears the previous episode, so the old goal and shape are never played).
    #[error("no episode: act called before a successful reset")]
    NotReset,
    /// The task specification fails [`TaskSpec::validate`] (the message names the field).
    #[error("{0}")]
    InvalidSpec(String),
    /// The spec lacks something this controller needs (e.g. geometry under `blind`).
    #[error("the task specification lacks {0}")]
    MissingSpec(&'static str),
    /// Perception could not make sense of a frame.
    #[error("perception failed: {0}")]
    Perception(String),
    /// An external controller failed (crash, timeout, malformed reply).
    #[error("external controller: {0}")]
    External(String),
    /// Anything else, e.g. an unknown controller name.
    #[error("{0}")]
    Invalid(String),
}

/// [`TaskSpec::validate`] as a controller error: every controller's `reset` clears its
/// previous episode, then calls this before building anything from the spec.
pub fn check_spec(spec: &TaskSpec) -> Result<(), ControlError> {
    spec.validate()
        .map_err(|e| ControlError::InvalidSpec(e.to_string()))
}

/// Largest |value| of a state observation a controller takes, px (and rad for the angle):
/// the environment's own bound on states (`reset_to_state`) and actions. Beyond it a
/// controller's twin would hand Chipmunk a non-finite velocity (its debug build aborts).
pub const STATE_LIMIT: f64 = 1.0e6;

/// Checks a state observation: five finite values within ±[`STATE_LIMIT`].
pub fn check_state(state: &[f64; 5]) -> Result<(), ControlError> {
    if state
        .iter()
        .all(|v| v.is_finite() && v.abs() <= STATE_LIMIT)
    {
        Ok(())
    } else {
        Err(ControlError::Invalid(format!(
            "state observation must be finite and within ±{STATE_LIMIT}, got {state:?}"
        )))
    }
}

/// A procedural controller: `reset` once per episode, then `act` once per control step.
pub trait Controller: Send {
    /// Starts an episode with the (redacted) task specification. On error the controller
    /// holds no episode: `act` answers [`ControlError::NotReset`] until a reset succeeds.
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError>;
    /// The next pusher target for this observation.
    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError>;
}
