//! What an episode of the web app is (task, seed, visibility, world, embodiment, and for
//! Watch the controller) and the controller side of a live step, shared by Watch.
//!
//! Episodes run in the harness's [`World`] (the planar world or an arm's) and end by the
//! harness's rules ([`pushbench_harness::judge`], docs/harness.md): success, then the
//! world's own ending (escape; an arm's `tipped`, `off_table`, `off_arena`), then the step
//! limit; a controller that errs, panics or returns an action the world refuses ends the
//! episode too. The live loops step one step per tick through the harness's step core
//! ([`pushbench_harness::observe`], [`pushbench_harness::step_world`], [`judge`]); Browse's
//! replays run whole episodes through [`pushbench_harness::run_episode`].
//!
//! [`judge`]: pushbench_harness::judge

use pushbench_control::{Action, Controller, ObsKind, Observation};
use pushbench_harness::{Embodiment, Ending, World, guarded, observe};
use pushbench_sim::env::{EnvConfig, Task};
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
/// [`make_world`].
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

/// Parses an embodiment name (`planar`, `franka`, `ur5e`) as the page sends it.
pub fn parse_embodiment(s: &str) -> Result<Embodiment, String> {
    Embodiment::parse(s).map_err(|e| e.to_string())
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
    /// Who pushes: the planar disc or an arm.
    pub embodiment: Embodiment,
    /// Controller name (Watch).
    pub controller: String,
    /// The controller's observations (Watch).
    pub obs: ObsKind,
    /// Watch speed, ×1–×10 of real time (10 Hz).
    pub speed: u32,
}

/// The world of an episode: the task's benchmark configuration in the chosen physics and
/// embodiment.
pub fn make_world(task: Task, world: WorldKind, embodiment: Embodiment) -> Result<World, String> {
    match world {
        WorldKind::Nominal => {
            World::new(embodiment, EnvConfig::benchmark(task)).map_err(|e| e.to_string())
        }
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
    /// and resets it with `spec`; a controller that cannot be built or reset ends the
    /// episode as the harness records it.
    pub fn start(
        name: &str,
        obs: ObsKind,
        camera_size_px: usize,
        spec: &TaskSpec,
    ) -> Result<ControllerRun, Ending> {
        let mut controller =
            guarded(|| pushbench_control::registry::make(name, obs)).map_err(Ending::Failed)?;
        guarded(|| controller.reset(spec)).map_err(Ending::Failed)?;
        Ok(ControllerRun {
            controller,
            obs,
            camera_size_px,
        })
    }

    /// Observes `world` as the harness does (state, or the camera frame) and asks for an
    /// action; returns it with the frame the controller saw (vision only).
    pub fn act(&mut self, world: &mut World) -> Result<(Action, Option<Rgb8Image>), Ending> {
        let obs = observe(world, self.obs, self.camera_size_px);
        let action = guarded(|| self.controller.act(&obs)).map_err(Ending::Failed)?;
        let frame = match obs {
            Observation::Pixels(f) => Some(f),
            Observation::State(_) => None,
        };
        Ok((action, frame))
    }
}

/// The spec of `world` (already reset) under `visibility`.
pub fn spec_of(world: &mut World, visibility: Visibility) -> Result<TaskSpec, String> {
    world.spec(visibility).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_harness::{Failure, judge, step_world};

    #[test]
    fn worlds_and_embodiments_name_what_is_missing() {
        assert_eq!(WorldKind::parse("nominal"), Ok(WorldKind::Nominal));
        assert!(
            WorldKind::parse("perturbed")
                .unwrap_err()
                .contains("not available")
        );
        assert_eq!(parse_embodiment("planar"), Ok(Embodiment::Planar));
        assert_eq!(parse_embodiment("franka"), Ok(Embodiment::Franka));
        assert_eq!(parse_embodiment("ur5e"), Ok(Embodiment::Ur5e));
        assert!(parse_embodiment("x").unwrap_err().contains("unknown"));
    }

    #[test]
    fn a_controller_episode_ends_like_the_harness_says() {
        // `hold` never reaches the goal on seed 0: the step limit ends it.
        let mut world = make_world(Task::PushT, WorldKind::Nominal, Embodiment::Planar).unwrap();
        world.reset(0).unwrap();
        let spec = spec_of(&mut world, Visibility::Full).unwrap();
        let mut run = ControllerRun::start("hold", ObsKind::State, CAMERA_SIZE_PX, &spec).unwrap();
        let mut end = None;
        while end.is_none() {
            let (a, frame) = run.act(&mut world).unwrap();
            assert!(frame.is_none());
            end = judge(&step_world(&mut world, a).unwrap());
        }
        assert_eq!(
            (end, world.steps()),
            (Some(Ending::Failed(Failure::Timeout)), 300)
        );
        assert!(matches!(
            step_world(&mut world, [f64::NAN, 0.0]),
            Err(Failure::InvalidAction(_))
        ));
        assert!(matches!(
            ControllerRun::start("nope", ObsKind::State, CAMERA_SIZE_PX, &spec),
            Err(Ending::Failed(Failure::Controller(_)))
        ));
    }
}
