//! `pushbench rollout`: replays actions from a seeded reset (or a given state) and prints one
//! JSON line per step, gym_pusht's observation, reward and flags plus coverage and pushes.
//! `--embodiment franka|ur5e` replays them on an arm (lines gain `"failure"`: `tipped`,
//! `off_table`, `off_arena` or null).

use std::io::{BufWriter, Read, Write};
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use pushbench_harness::{Embodiment, World, WorldInfo};
use pushbench_sim::env::{EnvConfig, validate_action};
use serde_json::json;

use crate::args::{EmbodimentArg, TaskArgs, parse_state};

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

/// Runs the rollout and prints the JSON lines.
pub fn run(args: &RolloutArgs) -> anyhow::Result<()> {
    let task = args.task.task()?;
    let state = args.state.as_deref().map(parse_state).transpose()?;
    let actions = read_actions(&args.actions)?;
    if args.max_steps == Some(0) {
        bail!("--max-steps must be at least 1");
    }
    let embodiment = args.embodiment.embodiment();
    let mut env = World::new(
        embodiment,
        EnvConfig {
            task,
            random_goal: args.random_goal,
            max_steps: args.max_steps,
        },
    )?;
    let (obs, info) = match (state, args.seed) {
        (Some(s), seed) => env.reset_to_state(s, seed)?,
        (None, Some(seed)) => env.reset(seed)?,
        (None, None) => bail!("--seed or --state is needed"),
    };
    let out = std::io::stdout();
    let mut out = BufWriter::new(out.lock());
    writeln!(out, "{}", line(0, &obs, &info, embodiment))?;
    for (i, &a) in actions.iter().enumerate() {
        let step = env.step(a)?;
        let mut l = line(i as u32 + 1, &step.obs, &step.info, embodiment);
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
