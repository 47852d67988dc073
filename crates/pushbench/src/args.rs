//! Options several commands share: `--task`, `--letter`, `--state`, `--embodiment` and
//! `--world`/`--perturb` (which world), `--obs` and `--visibility` (what a controller is given).

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use pushbench_control::ObsKind;
use pushbench_harness::Embodiment;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::perturb::{Overrides, WorldChoice, WorldKind};
use pushbench_sim::spec::Visibility;

/// `push-t` or `alphabet`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TaskKind {
    /// gym_pusht's Push-T.
    #[value(name = "push-t")]
    PushT,
    /// Push-Alphabet (needs --letter).
    Alphabet,
}

/// `--obs`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObsArg {
    /// gym_pusht's 5-value state.
    State,
    /// RGB camera frames only.
    #[value(alias = "pixels")]
    Vision,
}

impl ObsArg {
    /// As the controller crate's kind.
    pub fn kind(self) -> ObsKind {
        match self {
            ObsArg::State => ObsKind::State,
            ObsArg::Vision => ObsKind::Vision,
        }
    }
}

/// `--visibility`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VisibilityArg {
    /// Polygon, pusher radius, mass, inertia, friction, PD gains, time step.
    Full,
    /// Polygon and pusher radius only.
    Shape,
    /// No geometry.
    Blind,
}

impl VisibilityArg {
    /// As the simulator's visibility.
    pub fn visibility(self) -> Visibility {
        match self {
            VisibilityArg::Full => Visibility::Full,
            VisibilityArg::Shape => Visibility::Shape,
            VisibilityArg::Blind => Visibility::Blind,
        }
    }
}

/// `--world`: the base of every episode's world (docs/perturbed.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum WorldArg {
    /// gym_pusht's world.
    #[default]
    Nominal,
    /// Physics, latency and observation noise drawn per episode from its seed.
    Perturbed,
}

impl WorldArg {
    /// As the simulator's world kind.
    pub fn kind(self) -> WorldKind {
        match self {
            WorldArg::Nominal => WorldKind::Nominal,
            WorldArg::Perturbed => WorldKind::Perturbed,
        }
    }
}

/// Parses `--perturb NAME=VALUE[,NAME=VALUE]` (the axes of docs/perturbed.md).
pub fn parse_overrides(s: &str) -> Result<Overrides, String> {
    Overrides::parse(s).map_err(|e| e.to_string())
}

/// `--world` and `--perturb`, the options of every command that runs episodes (eval,
/// practice, exam, rollout, demos): one parser and one check for all of them.
#[derive(Debug, Clone, Default, Args)]
pub struct WorldArgs {
    /// The world: gym_pusht's (nominal), or one drawn per episode from its seed (perturbed:
    /// block centre of gravity and moment, pusher friction, sliding, PD gains, latency,
    /// state noise; docs/perturbed.md).
    #[arg(long, value_enum, default_value = "nominal")]
    pub world: WorldArg,
    /// Fix perturbation axes, NAME=VALUE[,NAME=VALUE] (e.g. pusher_friction=0.3,latency_steps=0):
    /// in a perturbed world the rest stay drawn; in the nominal world only these change.
    #[arg(long, value_parser = parse_overrides)]
    pub perturb: Option<Overrides>,
}

impl WorldArgs {
    /// The choice of every episode's world, checked against `embodiment` (perturbed worlds
    /// are planar only so far).
    pub fn choice(&self, embodiment: Embodiment) -> anyhow::Result<WorldChoice> {
        let choice = WorldChoice {
            kind: self.world.kind(),
            overrides: self.perturb.clone().unwrap_or_default(),
        };
        if !choice.is_nominal() && embodiment != Embodiment::Planar {
            bail!("--world perturbed and --perturb are planar only so far (--embodiment planar)");
        }
        Ok(choice)
    }
}

/// `--embodiment`: who pushes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum EmbodimentArg {
    /// The planar pusher disc (gym_pusht's world).
    #[default]
    Planar,
    /// A Franka Panda with a stick on a table, in 3-D (MuJoCo; docs/arms.md).
    Franka,
    /// A UR5e with a stick on a table, in 3-D (MuJoCo; docs/arms.md).
    Ur5e,
}

impl EmbodimentArg {
    /// As the harness's embodiment.
    pub fn embodiment(self) -> Embodiment {
        match self {
            EmbodimentArg::Planar => Embodiment::Planar,
            EmbodimentArg::Franka => Embodiment::Franka,
            EmbodimentArg::Ur5e => Embodiment::Ur5e,
        }
    }
}

/// The world a single-episode command runs in.
#[derive(Debug, Clone, Args)]
pub struct TaskArgs {
    /// The task.
    #[arg(long, value_enum, default_value = "push-t")]
    pub task: TaskKind,
    /// The letter A–Z (alphabet only).
    #[arg(long)]
    pub letter: Option<String>,
}

impl TaskArgs {
    /// The selected task, with a clear error for a missing or unknown letter.
    pub fn task(&self) -> anyhow::Result<Task> {
        match (self.task, &self.letter) {
            (TaskKind::PushT, None) => Ok(Task::PushT),
            (TaskKind::PushT, Some(_)) => bail!("--letter only applies to --task alphabet"),
            (TaskKind::Alphabet, None) => bail!("--task alphabet needs --letter A..Z"),
            (TaskKind::Alphabet, Some(l)) => Ok(Task::Alphabet(parse_letter(l)?)),
        }
    }
}

/// The environment a run of `steps` steps in episodes of `episode_steps` uses (bench and
/// soak): the selected task with its fixed goal and no step limit (the runs reset
/// themselves). Errors on zero counts and bad task arguments.
pub fn fixed_goal_env(task: &TaskArgs, steps: u64, episode_steps: u64) -> anyhow::Result<Env> {
    anyhow::ensure!(
        steps > 0 && episode_steps > 0,
        "--steps and --episode-steps must be positive"
    );
    Ok(Env::new(EnvConfig {
        task: task.task()?,
        random_goal: false,
        max_steps: None,
    })?)
}

/// Parses one capital letter A–Z.
pub fn parse_letter(s: &str) -> anyhow::Result<char> {
    let mut chars = s.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) if c.is_ascii_uppercase() => Ok(c),
        _ => bail!("unknown letter {s:?}: Push-Alphabet has the capitals A to Z"),
    }
}

/// Parses `--state ax,ay,bx,by,theta` (px, px, px, px, rad).
pub fn parse_state(s: &str) -> anyhow::Result<[f64; 5]> {
    let values: Vec<f64> = s
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .with_context(|| format!("--state: {v:?} is not a number"))
        })
        .collect::<anyhow::Result<_>>()?;
    let state: [f64; 5] = values.try_into().map_err(|v: Vec<f64>| {
        anyhow::anyhow!(
            "--state needs 5 comma-separated values ax,ay,bx,by,theta, got {}",
            v.len()
        )
    })?;
    if let Some(bad) = state.iter().find(|v| !v.is_finite()) {
        bail!("--state values must be finite, got {bad}");
    }
    Ok(state)
}
