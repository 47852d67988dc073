//! The world an episode runs in: the planar Chipmunk world (the default, gym_pusht's) or an
//! arms world (`--embodiment franka|ur5e`, MuJoCo; docs/arms.md), behind one small interface
//! so the episode runner, its hooks (GIF frames, dataset frames, perception measurements),
//! figure tiles and the commands treat both alike.

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use pushbench_arms::env::{ArmEnv, ArmEnvConfig};
use pushbench_arms::robot::Robot;
use pushbench_planar::geometry::Point;
use pushbench_sim::env::{Env, EnvConfig};
use pushbench_sim::perturb::Perturbation;
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

use crate::error::HarnessError;
use crate::frames::{legacy_state, place_state, render_frame};

/// `--embodiment`: who pushes.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Embodiment {
    /// The planar pusher disc (gym_pusht's world).
    #[default]
    Planar,
    /// A Franka Panda with a stick, in 3-D (MuJoCo).
    Franka,
    /// A UR5e with a stick, in 3-D (MuJoCo).
    Ur5e,
}

impl Embodiment {
    /// Every embodiment, the default first.
    pub const ALL: [Embodiment; 3] = [Embodiment::Planar, Embodiment::Franka, Embodiment::Ur5e];

    /// The lower-case name (`planar`, `franka`, `ur5e`), as the command line, the spec and
    /// the summary JSON spell it.
    pub fn name(self) -> &'static str {
        match self {
            Embodiment::Planar => "planar",
            Embodiment::Franka => "franka",
            Embodiment::Ur5e => "ur5e",
        }
    }

    /// The arm, for the 3-D embodiments.
    pub fn robot(self) -> Option<Robot> {
        match self {
            Embodiment::Planar => None,
            Embodiment::Franka => Some(Robot::Franka),
            Embodiment::Ur5e => Some(Robot::Ur5e),
        }
    }

    /// The embodiment named `name` (case-insensitive).
    pub fn parse(name: &str) -> Result<Embodiment, HarnessError> {
        Embodiment::ALL
            .into_iter()
            .find(|e| e.name().eq_ignore_ascii_case(name.trim()))
            .ok_or_else(|| {
                HarnessError::Invalid(format!(
                    "unknown embodiment {name:?} (expected planar, franka or ur5e)"
                ))
            })
    }
}

impl fmt::Display for Embodiment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Embodiment {
    type Err = HarnessError;

    fn from_str(s: &str) -> Result<Embodiment, HarnessError> {
        Embodiment::parse(s)
    }
}

/// The state of an episode beyond the observation, the same for both worlds.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldInfo {
    /// Pusher (planar) or stick tip (arms, projected on the table) position, px.
    pub pos_agent: Point,
    /// Block pose: origin (px, px) and unwrapped angle (rad), as gym_pusht reports it.
    pub block_pose: [f64; 3],
    /// Goal pose (px, px, rad).
    pub goal_pose: [f64; 3],
    /// gym_pusht's `n_contacts` (planar: ceil(contact points over the step's substeps /
    /// 1000)); arms: 1 when the stick touches the block at the end of the step, else 0.
    pub n_contacts: u64,
    /// Coverage of the goal by the block's footprint, [0, 1].
    pub coverage: f64,
    /// The task's success rule holds (false right after a reset, as in gym_pusht).
    pub is_success: bool,
    /// Pushes so far, counted by the simulator's Schmitt trigger.
    pub pushes: u32,
    /// Why the world ends the episode short of success: `escaped` (planar: the block's
    /// centre of gravity left the walls), `tipped`, `off_table` or `off_arena` (arms).
    pub failure: Option<&'static str>,
}

/// One step's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldStep {
    /// The state observation after the step, `[ax, ay, bx, by, θ]` (px, rad).
    pub obs: [f64; 5],
    /// `clip(coverage / success_coverage, 0, 1)`.
    pub reward: f64,
    /// The step limit was reached.
    pub truncated: bool,
    /// Everything else (`info.is_success`, `info.failure`).
    pub info: WorldInfo,
}

impl WorldStep {
    /// gym's `terminated`: success, or a failure that ends the episode in the arms worlds.
    /// (The planar world, like gym_pusht, terminates on success only: an escaped block
    /// ends an episode in the harness, not in the environment.)
    pub fn terminated(&self) -> bool {
        self.info.is_success || self.info.failure.is_some_and(|f| f != "escaped")
    }
}

/// A planar or an arms environment.
pub enum World {
    /// gym_pusht's world.
    Planar(Box<Env>),
    /// An arm on a table.
    Arm(Box<ArmEnv>),
}

impl World {
    /// Builds the world of `embodiment` for `config` (task, random goal, step limit).
    pub fn new(embodiment: Embodiment, config: EnvConfig) -> Result<World, HarnessError> {
        Ok(match embodiment.robot() {
            None => World::Planar(Box::new(Env::new(config)?)),
            Some(robot) => {
                let mut cfg = ArmEnvConfig::benchmark(robot, config.task);
                cfg.planar = config;
                World::Arm(Box::new(ArmEnv::new(cfg)?))
            }
        })
    }

    /// Who pushes in this world.
    pub fn embodiment(&self) -> Embodiment {
        match self {
            World::Planar(_) => Embodiment::Planar,
            World::Arm(e) => match e.config().robot {
                Robot::Franka => Embodiment::Franka,
                Robot::Ur5e => Embodiment::Ur5e,
            },
        }
    }

    /// The planar configuration (task, random goal, step limit).
    pub fn config(&self) -> &EnvConfig {
        match self {
            World::Planar(e) => e.config(),
            World::Arm(e) => &e.config().planar,
        }
    }

    /// Runs the next resets in the perturbed world `p` (None: the nominal world). Perturbed
    /// worlds are planar so far: an arms world refuses one.
    pub fn set_perturbation(&mut self, p: Option<Perturbation>) -> Result<(), HarnessError> {
        match self {
            World::Planar(e) => e.set_perturbation(p),
            World::Arm(_) if p.is_some() => {
                return Err(HarnessError::Invalid(
                    "perturbed worlds are planar only so far (--embodiment planar)".into(),
                ));
            }
            World::Arm(_) => {}
        }
        Ok(())
    }

    /// Resets to the seed's draw (gym_pusht's, in both worlds); returns the observation and
    /// the info.
    pub fn reset(&mut self, seed: u64) -> Result<([f64; 5], WorldInfo), HarnessError> {
        match self {
            World::Planar(e) => {
                e.reset(Some(seed));
            }
            World::Arm(e) => {
                e.reset(Some(seed))?;
            }
        }
        Ok((self.obs(), self.info()))
    }

    /// gym_pusht's `reset_to_state` with `state = [ax, ay, bx, by, θ]` (px, rad; the legacy
    /// position-then-angle semantics); `seed` draws a randomized goal.
    pub fn reset_to_state(
        &mut self,
        state: [f64; 5],
        seed: Option<u64>,
    ) -> Result<([f64; 5], WorldInfo), HarnessError> {
        match self {
            World::Planar(e) => {
                e.reset_to_state(state, seed)?;
            }
            World::Arm(e) => {
                e.reset_to_state(state, seed)?;
            }
        }
        Ok((self.obs(), self.info()))
    }

    /// Puts the world into an observed state `obs = [ax, ay, bx, by, θ]` (px, rad; figures
    /// redrawn from `final_states.json`): the block ends at exactly `obs`'s pose; `seed`
    /// reproduces a randomized goal.
    pub fn place(&mut self, obs: [f64; 5], seed: u64) -> Result<(), HarnessError> {
        match self {
            World::Planar(e) => place_state(e, obs, Some(seed))?,
            World::Arm(e) => {
                let state = legacy_state(e.block().center_of_gravity, obs);
                e.reset_to_state(state, Some(seed))?;
            }
        }
        Ok(())
    }

    /// One control step toward `action` (px, arena frame): 0.1 s of physics.
    pub fn step(&mut self, action: [f64; 2]) -> Result<WorldStep, HarnessError> {
        Ok(match self {
            World::Planar(e) => {
                let s = e.step(action)?;
                WorldStep {
                    obs: s.obs,
                    reward: s.reward,
                    truncated: s.truncated,
                    info: planar_info(&s.info),
                }
            }
            World::Arm(e) => {
                let s = e.step(action)?;
                let mut info = arm_info(e);
                info.is_success = s.info.is_success;
                WorldStep {
                    obs: s.obs,
                    reward: s.reward,
                    truncated: s.truncated,
                    info,
                }
            }
        })
    }

    /// The state observation now, `[ax, ay, bx, by, θ]` (px, rad in [0, 2π)).
    pub fn obs(&self) -> [f64; 5] {
        match self {
            World::Planar(e) => e.obs(),
            World::Arm(e) => e.obs(),
        }
    }

    /// The info of the current state.
    pub fn info(&self) -> WorldInfo {
        match self {
            World::Planar(e) => planar_info(&e.info()),
            World::Arm(e) => arm_info(e),
        }
    }

    /// Coverage now, [0, 1].
    pub fn coverage(&self) -> f64 {
        match self {
            World::Planar(e) => e.coverage(),
            World::Arm(e) => e.coverage(),
        }
    }

    /// Pushes since the reset.
    pub fn pushes(&self) -> u32 {
        match self {
            World::Planar(e) => e.pushes(),
            World::Arm(e) => e.pushes(),
        }
    }

    /// Control steps since the reset.
    pub fn steps(&self) -> u32 {
        match self {
            World::Planar(e) => e.steps(),
            World::Arm(e) => e.steps(),
        }
    }

    /// The goal pose (px, px, rad).
    pub fn goal(&self) -> [f64; 3] {
        match self {
            World::Planar(e) => e.goal(),
            World::Arm(e) => e.goal(),
        }
    }

    /// The ground-truth gap between the pusher (the stick) and the block's surface, px (=
    /// mm in the arms worlds; arms: as of the last reset or step, capped at 10 mm).
    pub fn surface_gap_px(&self) -> f64 {
        match self {
            World::Planar(e) => e.surface_gap(),
            World::Arm(e) => e.gap_mm(),
        }
    }

    /// The task specification handed to a controller, redacted to `visibility`: the
    /// planar task's, or the arms world's (its `embodiment`, `block_height`, `camera` and,
    /// under `full`, the 3-D block's physics; docs/arms.md).
    pub fn spec(&mut self, visibility: Visibility) -> Result<TaskSpec, HarnessError> {
        match self {
            World::Planar(e) => Ok(e.task_spec(visibility)?),
            World::Arm(e) => Ok(e.task_spec(visibility)?),
        }
    }

    /// The observation frame, `size` × `size` px: gym_pusht's look, or the arm's calibrated
    /// camera (what `--obs vision` controllers see).
    pub fn observation_frame(&mut self, size: usize) -> Rgb8Image {
        match self {
            World::Planar(e) => render_frame(e, size, false),
            World::Arm(e) => e.render(size),
        }
    }

    /// The observation frame, borrowed from the planar renderer where it can be (dataset
    /// frames read it without a copy).
    pub fn camera_frame(&mut self, size: usize) -> Cow<'_, Rgb8Image> {
        match self {
            World::Planar(e) => Cow::Borrowed(crate::frames::camera_frame(e, size)),
            World::Arm(e) => Cow::Owned(e.render(size)),
        }
    }

    /// A frame for videos, `size` × `size` px: gym_pusht's look with the action marker, or
    /// the overview camera that shows the whole arm.
    pub fn figure_frame(&mut self, size: usize) -> Rgb8Image {
        match self {
            World::Planar(e) => render_frame(e, size, true),
            World::Arm(e) => e.render_overview(size),
        }
    }

    /// A figure tile, `size` × `size` px: the planar look, or the arm's calibrated camera
    /// (the stick, the block and the goal from above the arena, the arm where it occludes).
    pub fn tile_frame(&mut self, size: usize) -> Rgb8Image {
        self.observation_frame(size)
    }
}

/// The planar world's info in the shared form.
fn planar_info(i: &pushbench_sim::env::Info) -> WorldInfo {
    WorldInfo {
        pos_agent: i.pos_agent,
        block_pose: i.block_pose,
        goal_pose: i.goal_pose,
        n_contacts: i.n_contacts,
        coverage: i.coverage,
        is_success: i.is_success,
        pushes: i.pushes,
        failure: i.escaped.then_some("escaped"),
    }
}

/// An arms world's info in the shared form.
fn arm_info(e: &ArmEnv) -> WorldInfo {
    let i = e.info();
    WorldInfo {
        pos_agent: i.pos_agent,
        block_pose: i.block_pose,
        goal_pose: i.goal_pose,
        n_contacts: u64::from(e.gap_mm() <= 0.0),
        coverage: i.coverage,
        is_success: i.is_success,
        pushes: i.pushes,
        failure: i.failure.map(|f| f.name()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;

    #[test]
    fn embodiment_names_round_trip_and_bad_names_are_errors() {
        for e in Embodiment::ALL {
            assert_eq!(Embodiment::parse(e.name()).unwrap(), e);
            assert_eq!(e.to_string().parse::<Embodiment>().unwrap(), e);
        }
        assert_eq!(Embodiment::parse("UR5E").unwrap(), Embodiment::Ur5e);
        let err = Embodiment::parse("kuka").unwrap_err().to_string();
        assert!(err.contains("kuka") && err.contains("franka"), "{err}");
    }

    #[test]
    fn both_worlds_reset_to_the_same_planar_draw() {
        // The arms world places the block at the planar draw's pose and settles; the block
        // stays within a fraction of a px of it (the T drawn at seed 0 does not touch the
        // stick or a rail).
        let cfg = EnvConfig::benchmark(Task::PushT);
        let mut planar = World::new(Embodiment::Planar, cfg.clone()).unwrap();
        let mut arm = World::new(Embodiment::Ur5e, cfg).unwrap();
        assert_eq!(arm.embodiment(), Embodiment::Ur5e);
        let (p, _) = planar.reset(0).unwrap();
        let (a, info) = arm.reset(0).unwrap();
        for k in 2..4 {
            assert!((p[k] - a[k]).abs() < 0.5, "{p:?} vs {a:?}");
        }
        assert!((p[4] - a[4]).abs() < 1e-2, "{p:?} vs {a:?}");
        assert_eq!(info.failure, None);
        assert_eq!(arm.steps(), 0);
        let spec = arm.spec(Visibility::Full).unwrap();
        assert_eq!(spec.embodiment.as_deref(), Some("ur5e"));
        assert!(spec.camera.is_some() && spec.block_height.is_some());
        let planar_spec = planar.spec(Visibility::Full).unwrap();
        assert_eq!(planar_spec.embodiment, None);
    }
}
