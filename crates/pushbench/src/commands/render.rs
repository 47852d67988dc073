//! `pushbench render`: the frame a camera of this world sees after a seeded reset and some
//! actions, or at a given state (gym_pusht's look; 96 px is its pixel observation, 680 its
//! `render()`), written as PNG. `pushbench figure letters` draws the letters contact sheet.

use std::path::PathBuf;

use anyhow::bail;
use clap::{Args, Subcommand};
use pushbench_sim::env::{Env, EnvConfig};

use crate::args::{TaskArgs, parse_state};
use crate::commands::rollout::read_actions;
use crate::figures::letters::letters_sheet;
use crate::output::png::write_image;

/// Arguments of `pushbench render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The world.
    #[command(flatten)]
    pub task: TaskArgs,
    /// Reset seed.
    #[arg(long, required_unless_present = "state")]
    pub seed: Option<u64>,
    /// Actions (JSON array of [x, y], px) to apply after the reset; `-` reads stdin.
    #[arg(long)]
    pub actions: Option<PathBuf>,
    /// Render this state instead: ax,ay,bx,by,theta (gym_pusht's reset_to_state).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "actions")]
    pub state: Option<String>,
    /// Frame size, px (96 = gym_pusht's observation, 680 = its render()).
    #[arg(long, default_value_t = 680)]
    pub size: usize,
    /// Draw the red cross of the last action (gym_pusht's render() does). Default: on at 680.
    #[arg(long)]
    pub marker: Option<bool>,
    /// Output PNG file.
    #[arg(long)]
    pub out: PathBuf,
    /// Draw the goal from the seed (randomized-goal mode).
    #[arg(long)]
    pub random_goal: bool,
}

/// Renders one frame to a PNG.
pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    if !(1..=4096).contains(&args.size) {
        bail!("--size must be between 1 and 4096 px, got {}", args.size);
    }
    let task = args.task.task()?;
    let state = args.state.as_deref().map(parse_state).transpose()?;
    let actions = match &args.actions {
        Some(path) => read_actions(path)?,
        None => Vec::new(),
    };
    let mut env = Env::new(EnvConfig {
        task,
        random_goal: args.random_goal,
        max_steps: None,
    })?;
    match state {
        Some(s) => {
            env.reset_to_state(s, args.seed)?;
        }
        None => {
            env.reset(args.seed);
        }
    }
    for a in actions {
        if env.step(a)?.terminated {
            break;
        }
    }
    let marker = args.marker.unwrap_or(args.size == 680);
    write_image(&args.out, &env.render(args.size, marker))
}

/// `pushbench figure ...`.
#[derive(Debug, Subcommand)]
pub enum FigureCommand {
    /// The 26 letters at the goal pose with name, area and holes.
    Letters {
        /// Output PNG file.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Draws a figure.
pub fn figure(cmd: &FigureCommand) -> anyhow::Result<()> {
    match cmd {
        FigureCommand::Letters { out } => write_image(out, &letters_sheet()?),
    }
}
