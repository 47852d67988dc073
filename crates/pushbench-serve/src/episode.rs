//! What an episode of the web app is (task, seed, visibility, world, embodiment, and for
//! Watch the controller), how one ends, and the observe → act step of a controller, shared
//! by Watch (live) and Browse (re-simulated replays).
//!
//! The ending rules are the harness's (docs/harness.md), in its order of precedence:
//! success, then escape, then the step limit; a controller that errs, panics or returns an
//! action the simulator rejects ends the episode too.

use std::panic::{AssertUnwindSafe, catch_unwind};

use pushbench_control::{Action, ControlError, Controller, ObsKind, Observation};
use pushbench_sim::env::{Env, EnvConfig, Step, Task};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

/// Camera frame side fed to vision controllers, px (gym_pusht's pixel observation).
pub const CAMERA_SIZE_PX: usize = 96;

/// Who acts: a person with the pointer, or a controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The pointer is the action target.
    Play,
    /// A registered (or allowed external) controller acts.
    Watch,
}

/// Which physics. Only gym_pusht's nominal world exists today; perturbed worlds (drawn per
/// episode) are the next variant, and every place that builds a world goes through
/// [`make_env`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WorldKind {
    /// gym_pusht-faithful.
    Nominal,
}

impl WorldKind {
    /// Parses `nominal`; names the worlds still to come in its error.
    pub fn parse(s: &str) -> Result<WorldKind, String> {
        match s {
            "nominal" => Ok(WorldKind::Nominal),
            "perturbed" => Err("the perturbed world is not available yet".into()),
            other => Err(format!("unknown world {other:?} (expected nominal)")),
        }
    }

    /// `nominal`.
    pub fn name(&self) -> &'static str {
        "nominal"
    }
}

/// Which body pushes. The planar disc today; the 3-D arms get their own variant, their
/// own scene kind ([`crate::scene::Scene`]'s `embodiment`) and their own drawing on the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Embodiment {
    /// gym_pusht's kinematic disc.
    Planar,
}

impl Embodiment {
    /// Parses `planar`; names the arms still to come in its error.
    pub fn parse(s: &str) -> Result<Embodiment, String> {
        match s {
            "planar" => Ok(Embodiment::Planar),
            "franka" | "ur5e" => Err(format!("the {s} embodiment is not available yet")),
            other => Err(format!("unknown embodiment {other:?} (expected planar)")),
        }
    }

    /// `planar`.
    pub fn name(&self) -> &'static str {
        "planar"
    }
}

/// One episode's set-up, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeSettings {
    /// Play or Watch.
    pub mode: Mode,
    /// The task variant.
    pub task: Task,
    /// gym_pusht reset seed.
    pub seed: u64,
    /// What the spec reveals (the controller's in Watch; shown to the player in Play).
    pub visibility: Visibility,
    /// Physics.
    pub world: WorldKind,
    /// Pusher body.
    pub embodiment: Embodiment,
    /// Controller name (Watch).
    pub controller: String,
    /// The controller's observations (Watch).
    pub obs: ObsKind,
    /// Watch speed, ×1–×10 of real time (10 Hz).
    pub speed: u32,
}

/// The environment of an episode: the task's benchmark configuration in the chosen world.
pub fn make_env(task: Task, world: WorldKind, embodiment: Embodiment) -> Result<Env, String> {
    match (world, embodiment) {
        (WorldKind::Nominal, Embodiment::Planar) => {
            Env::new(EnvConfig::benchmark(task)).map_err(|e| e.to_string())
        }
    }
}

/// How an episode ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// The success rule holds.
    Success,
    /// The block left the arena.
    Escaped,
    /// The step limit was reached.
    Timeout,
    /// The controller returned an error.
    ControllerError(String),
    /// The controller panicked.
    ControllerPanic(String),
    /// The simulator rejected the action.
    InvalidAction(String),
}

impl Outcome {
    /// Short kind: `success`, `escaped`, `timeout`, `controller error`, `controller panic`,
    /// `invalid action` (the page picks its banner by it).
    pub fn kind(&self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::Escaped => "escaped",
            Outcome::Timeout => "timeout",
            Outcome::ControllerError(_) => "controller error",
            Outcome::ControllerPanic(_) => "controller panic",
            Outcome::InvalidAction(_) => "invalid action",
        }
    }

    /// The harness's text (`episodes.csv`'s `failure` column; `success` on success).
    pub fn describe(&self) -> String {
        match self {
            Outcome::ControllerError(m)
            | Outcome::ControllerPanic(m)
            | Outcome::InvalidAction(m) => format!("{}: {m}", self.kind()),
            _ => self.kind().to_string(),
        }
    }

    /// Whether it is a success.
    pub fn is_success(&self) -> bool {
        matches!(self, Outcome::Success)
    }
}

/// How a step ended the episode, if it did: success, then escape, then the step limit.
pub fn step_outcome(step: &Step) -> Option<Outcome> {
    if step.terminated {
        Some(Outcome::Success)
    } else if step.info.escaped {
        Some(Outcome::Escaped)
    } else if step.truncated {
        Some(Outcome::Timeout)
    } else {
        None
    }
}

/// A controller driving one episode: built, reset with the spec, then asked each step.
pub struct ControllerRun {
    controller: Box<dyn Controller>,
    obs: ObsKind,
    camera_size_px: usize,
}

impl ControllerRun {
    /// Builds controller `name` for `obs` observations (camera frames of `camera_size_px`)
    /// and resets it with `spec`.
    pub fn start(
        name: &str,
        obs: ObsKind,
        camera_size_px: usize,
        spec: &TaskSpec,
    ) -> Result<ControllerRun, Outcome> {
        let mut controller =
            guarded(|| pushbench_control::registry::make(name, obs)).map_err(into_outcome)?;
        guarded(|| controller.reset(spec)).map_err(into_outcome)?;
        Ok(ControllerRun {
            controller,
            obs,
            camera_size_px,
        })
    }

    /// Observes `env` (state, or the camera frame) and asks for an
    /// action; returns it with the frame the controller saw (vision only).
    pub fn act(&mut self, env: &mut Env) -> Result<(Action, Option<Rgb8Image>), Outcome> {
        let (obs, frame) = match self.obs {
            ObsKind::State => (Observation::State(env.obs()), None),
            ObsKind::Vision => {
                let f = env.render(self.camera_size_px, false);
                (Observation::Pixels(f.clone()), Some(f))
            }
        };
        let action = guarded(|| self.controller.act(&obs)).map_err(into_outcome)?;
        Ok((action, frame))
    }
}

/// Steps `env` with `action`, turning a rejected action into [`Outcome::InvalidAction`].
pub fn step_env(env: &mut Env, action: Action) -> Result<Step, Outcome> {
    env.step(action)
        .map_err(|e| Outcome::InvalidAction(e.to_string()))
}

enum Broke {
    Error(String),
    Panic(String),
}

fn into_outcome(b: Broke) -> Outcome {
    match b {
        Broke::Error(m) => Outcome::ControllerError(m),
        Broke::Panic(m) => Outcome::ControllerPanic(m),
    }
}

fn guarded<T>(f: impl FnOnce() -> Result<T, ControlError>) -> Result<T, Broke> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(Broke::Error(e.to_string())),
        Err(payload) => Err(Broke::Panic(
            payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into()),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worlds_and_embodiments_name_what_is_missing() {
        assert_eq!(WorldKind::parse("nominal"), Ok(WorldKind::Nominal));
        assert!(
            WorldKind::parse("perturbed")
                .unwrap_err()
                .contains("not available")
        );
        assert_eq!(Embodiment::parse("planar"), Ok(Embodiment::Planar));
        assert!(
            Embodiment::parse("franka")
                .unwrap_err()
                .contains("not available")
        );
        assert!(Embodiment::parse("x").unwrap_err().contains("unknown"));
    }

    #[test]
    fn a_controller_episode_ends_like_the_harness_says() {
        // `hold` never reaches the goal on seed 0: the step limit ends it.
        let mut env = make_env(Task::PushT, WorldKind::Nominal, Embodiment::Planar).unwrap();
        env.reset(Some(0));
        let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full).unwrap();
        let mut run = ControllerRun::start("hold", ObsKind::State, CAMERA_SIZE_PX, &spec).unwrap();
        let mut end = None;
        while end.is_none() {
            let (a, frame) = run.act(&mut env).unwrap();
            assert!(frame.is_none());
            end = step_outcome(&step_env(&mut env, a).unwrap());
        }
        assert_eq!((end, env.steps()), (Some(Outcome::Timeout), 300));
        assert!(matches!(
            step_env(&mut env, [f64::NAN, 0.0]),
            Err(Outcome::InvalidAction(_))
        ));
        assert!(matches!(
            ControllerRun::start("nope", ObsKind::State, CAMERA_SIZE_PX, &spec),
            Err(Outcome::ControllerError(_))
        ));
    }
}
