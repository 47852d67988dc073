//! `pushbench rollout`: replays actions from a seeded reset (or a given state) and prints one
//! JSON line per step, gym_pusht's observation, reward and flags plus coverage and pushes.
//! `--embodiment franka|ur5e` replays them on an arm (lines gain `"failure"`: `tipped`,
//! `off_table`, `off_arena` or null). `--world perturbed` / `--perturb` replay them in the
//! seed's perturbed world through the harness's channel, as `eval` runs an episode: the
//! actions reach the world `latency_steps` late, `obs` is what a controller sees (with the
//! state noise), `state` the world's true observation, and the first line carries the
//! drawn `perturbation` (docs/perturbed.md). The nominal world's lines are unchanged.

use std::io::{BufWriter, Read, Write};
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use pushbench_harness::{Channel, Embodiment, World, WorldInfo, step_through};
use pushbench_sim::env::{EnvConfig, validate_action};
use serde_json::json;

use crate::args::{EmbodimentArg, TaskArgs, WorldArgs, parse_state};

/// Arguments of `pushbench rollout`.
#[derive(Debug, Args)]
pub struct RolloutArgs {
    /// The world.
    #[command(flatten)]
    pub task: TaskArgs,
    /// Reset seed (gym_pusht's `reset(seed=S)`).
    #[arg(long, required_unless_present = "state")]
    pub seed: Option<u64>,
    /// Start from this state instead: ax,ay,bx,by,theta (gym_pusht's reset_to_state).
    #[arg(long, allow_hyphen_values = true)]
    pub state: Option<String>,
    /// JSON file with an array of [x, y] actions (px); `-` reads standard input.
    #[arg(long)]
    pub actions: PathBuf,
    /// Truncate after this many steps (default: none, like the raw PushTEnv).
    #[arg(long)]
    pub max_steps: Option<u32>,
    /// Draw the goal from the seed (randomized-goal mode).
    #[arg(long)]
    pub random_goal: bool,
    /// Who pushes: the planar disc (gym_pusht's world), or a Franka Panda or UR5e with a
    /// stick on a table in 3-D (MuJoCo; docs/arms.md).
    #[arg(long, value_enum, default_value = "planar")]
    pub embodiment: EmbodimentArg,
    /// `--world` and `--perturb` (need `--seed`: the world and the noise are drawn from it).
    #[command(flatten)]
    pub world: WorldArgs,
}

/// Reads and validates a JSON array of `[x, y]` actions, all of it before anything runs.
pub fn read_actions(path: &PathBuf) -> anyhow::Result<Vec<[f64; 2]>> {
    let mut text = String::new();
    if path.as_os_str() == "-" {
        std::io::stdin()
            .read_to_string(&mut text)
            .context("reading actions from standard input")?;
    } else {
        text = std::fs::read_to_string(path)
            .with_context(|| format!("reading actions from {}", path.display()))?;
    }
    let actions: Vec<[f64; 2]> = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: expected a JSON array of [x, y] number pairs",
            path.display()
        )
    })?;
    for (i, a) in actions.iter().enumerate() {
        validate_action(*a).with_context(|| format!("{}: action {i}", path.display()))?;
    }
    Ok(actions)
}

fn line(step: u32, obs: &[f64; 5], info: &WorldInfo, embodiment: Embodiment) -> serde_json::Value {
    let mut l = json!({
        "step": step,
        "obs": obs,
        "coverage": info.coverage,
        "success": info.is_success,
        "pushes": info.pushes,
        "n_contacts": info.n_contacts,
        "escaped": info.failure == Some("escaped"),
    });
    if embodiment != Embodiment::Planar {
        l["failure"] = json!(info.failure);
    }
    l
}

/// In a perturbed world: `obs` becomes what a controller sees of the true observation `obs`
/// (through `channel`, one noise draw per line, as the harness observes), `state` the truth.
fn seen(l: &mut serde_json::Value, channel: &mut Channel, obs: &[f64; 5], perturbed: bool) {
    if perturbed {
        l["obs"] = json!(channel.state(*obs));
        l["state"] = json!(obs);
    }
}

/// Runs the rollout and prints the JSON lines.
pub fn run(args: &RolloutArgs) -> anyhow::Result<()> {
    let task = args.task.task()?;
    let state = args.state.as_deref().map(parse_state).transpose()?;
    let actions = read_actions(&args.actions)?;
    if args.max_steps == Some(0) {
        bail!("--max-steps must be at least 1");
    }
    let embodiment = args.embodiment.embodiment();
    let choice = args.world.choice(embodiment)?;
    let mut env = World::new(
        embodiment,
        EnvConfig {
            task,
            random_goal: args.random_goal,
            max_steps: args.max_steps,
        },
    )?;
    let perturbation = match args.seed {
        Some(seed) => choice.perturbation(seed),
        None if choice.is_nominal() => None,
        None => bail!(
            "--world perturbed and --perturb need --seed (the episode's world and its noise are drawn from it)"
        ),
    };
    env.set_perturbation(perturbation)?;
    let (obs, info) = match (state, args.seed) {
        (Some(s), seed) => env.reset_to_state(s, seed)?,
        (None, Some(seed)) => env.reset(seed)?,
        (None, None) => bail!("--seed or --state is needed"),
    };
    let mut channel = Channel::for_episode(
        perturbation.as_ref(),
        args.seed.unwrap_or(0),
        info.pos_agent,
    );
    let perturbed = perturbation.is_some();
    let out = std::io::stdout();
    let mut out = BufWriter::new(out.lock());
    let mut first = line(0, &obs, &info, embodiment);
    seen(&mut first, &mut channel, &obs, perturbed);
    if let Some(p) = &perturbation {
        first["perturbation"] = json!(p);
    }
    writeln!(out, "{first}")?;
    for (i, &a) in actions.iter().enumerate() {
        let step = step_through(&mut env, &mut channel, a)
            .map_err(|f| anyhow::anyhow!("action {i}: {}", f.describe()))?;
        let mut l = line(i as u32 + 1, &step.obs, &step.info, embodiment);
        seen(&mut l, &mut channel, &step.obs, perturbed);
        l["reward"] = json!(step.reward);
        l["terminated"] = json!(step.terminated());
        l["truncated"] = json!(step.truncated);
        writeln!(out, "{l}")?;
        if step.terminated() || step.truncated {
            break;
        }
    }
    out.flush()?;
    Ok(())
}
