//! `pushbench render`: the frame a camera of this world sees after a seeded reset and some
//! actions, or at a given state (gym_pusht's look; 96 px is its pixel observation, 680 its
//! `render()`; with `--embodiment franka|ur5e` the arm's calibrated camera, or `--overview`),
//! written as PNG. `pushbench figure letters` draws the letters contact sheet.

use std::path::PathBuf;

use anyhow::bail;
use clap::{Args, Subcommand};
use pushbench_harness::World;
use pushbench_sim::env::EnvConfig;

use crate::args::{EmbodimentArg, TaskArgs, parse_state};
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
    /// Who pushes: the planar disc, or a Franka Panda / UR5e in 3-D (the calibrated camera's
    /// frame; `--overview` for the camera that shows the whole arm).
    #[arg(long, value_enum, default_value = "planar")]
    pub embodiment: EmbodimentArg,
    /// With an arm: the overview camera (figures) instead of the observation camera.
    #[arg(long)]
    pub overview: bool,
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
    if args.overview && args.embodiment == EmbodimentArg::Planar {
        bail!("--overview only applies to an arm (--embodiment franka|ur5e)");
    }
    let config = EnvConfig {
        task,
        random_goal: args.random_goal,
        max_steps: None,
    };
    let mut world = World::new(args.embodiment.embodiment(), config)?;
    match state {
        Some(s) => {
            world.reset_to_state(s, args.seed)?;
        }
        None => {
            world.reset(args.seed.unwrap_or(0))?;
        }
    }
    for a in actions {
        if world.step(a)?.terminated() {
            break;
        }
    }
    let img = if let World::Planar(env) = &mut world {
        env.render(args.size, args.marker.unwrap_or(args.size == 680))
    } else if args.overview {
        world.figure_frame(args.size)
    } else {
        world.observation_frame(args.size)
    };
    write_image(&args.out, &img)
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
