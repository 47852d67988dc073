//! `pushbench demos`: expert demonstration datasets from a controller's episodes, in the
//! formats LeRobot (v3.0, v2.1) and diffusion_policy (zarr) load as they are.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use pushbench_control::registry;
use pushbench_demos::{DemosConfig, Format, Keep, TaskKind, registry_factory, run_demos};
use pushbench_sim::env::Task;

use crate::args::{EmbodimentArg, WorldArgs};
use crate::eval::selection::{SeedRange, parse_letters};

/// Arguments of `pushbench demos`.
#[derive(Debug, Args)]
pub struct DemosArgs {
    /// The task.
    #[arg(long, default_value = "push-t", value_parser = ["push-t", "alphabet"])]
    pub task: String,
    /// Letters for the alphabet (comma-separated; default all 26).
    #[arg(long)]
    pub letters: Option<String>,
    /// Expert controller (default: the best state controller for the task).
    #[arg(long)]
    pub controller: Option<String>,
    /// Episodes to keep per task variant (per letter for the alphabet); default: every kept seed.
    #[arg(long)]
    pub episodes: Option<usize>,
    /// Seeds to try, in order, both ends included.
    #[arg(long, default_value = "0..999")]
    pub seeds: String,
    /// lerobot (= v3.0), lerobot-v2.1 or zarr.
    #[arg(long, default_value = "lerobot")]
    pub format: String,
    /// Output directory (written into a temporary sibling, renamed when complete).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace --out if it exists.
    #[arg(long)]
    pub overwrite: bool,
    /// Worker threads (default: all cores); the dataset does not depend on it.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Keep failed episodes too (each with its success flag).
    #[arg(long)]
    pub keep_all: bool,
    /// Also record the block pose (`observation.environment_state`; becomes a policy input).
    #[arg(long)]
    pub env_state: bool,
    /// Step limit per episode (default: the task's, 300 or 720).
    #[arg(long)]
    pub max_steps: Option<u32>,
    /// Who pushes: the planar disc (gym_pusht's world), or a Franka Panda or UR5e with a
    /// stick on a table in 3-D (frames from its calibrated camera; docs/arms.md).
    #[arg(long, value_enum, default_value = "planar")]
    pub embodiment: EmbodimentArg,
    /// `--world` and `--perturb`: the frames and states recorded are the world's truth, the
    /// drawn perturbation of each episode goes into the manifest (docs/perturbed.md).
    #[command(flatten)]
    pub world: WorldArgs,
}

/// Writes the dataset and prints a one-line report.
pub fn run(args: &DemosArgs) -> anyhow::Result<()> {
    let task = TaskKind::parse(&args.task)?;
    let name = args.controller.clone().unwrap_or_else(|| {
        let t = if task == TaskKind::PushT {
            Task::PushT
        } else {
            Task::Alphabet('A')
        };
        registry::best_state_controller(t).to_string()
    });
    let factory = registry_factory(&name)?;
    let mut cfg = DemosConfig::new(task, name, factory, &args.out);
    if let Some(l) = &args.letters {
        anyhow::ensure!(
            task == TaskKind::Alphabet,
            "--letters only applies to --task alphabet"
        );
        cfg.letters = parse_letters(l)
            .map_err(anyhow::Error::msg)
            .context("--letters")?;
    }
    let seeds = SeedRange::parse(&args.seeds)
        .map_err(anyhow::Error::msg)
        .context("--seeds")?;
    cfg.seeds = (seeds.first, seeds.last);
    cfg.episodes = args.episodes;
    cfg.format = Format::parse(&args.format)?;
    cfg.overwrite = args.overwrite;
    cfg.jobs = args.jobs.unwrap_or(0);
    cfg.keep = if args.keep_all {
        Keep::All
    } else {
        Keep::Successful
    };
    cfg.environment_state = args.env_state;
    cfg.max_steps = args.max_steps;
    cfg.embodiment = args.embodiment.embodiment();
    cfg.world = args.world.choice(cfg.embodiment)?;
    let bar = if std::io::stdout().is_terminal() {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} episodes  {elapsed} (eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let progress = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let report = run_demos(&cfg, &progress)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    println!(
        "wrote {} ({:?}): {} episodes, {} frames; {} of {} seeds succeeded; {:.1} s",
        report.out.display(),
        report.format,
        report.episodes,
        report.frames,
        report.successes,
        report.seeds_tried,
        report.wall.as_secs_f64()
    );
    Ok(())
}
