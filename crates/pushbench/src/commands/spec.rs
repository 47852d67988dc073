//! `pushbench spec`: prints the task specification a controller receives.

use clap::Args;
use pushbench_sim::spec::{TaskSpec, Visibility};

use crate::args::TaskArgs;

/// Arguments of `pushbench spec`.
#[derive(Debug, Args)]
pub struct SpecArgs {
    /// The world.
    #[command(flatten)]
    pub task: TaskArgs,
    /// How much the controller is told: full, shape or blind.
    #[arg(long, default_value = "full", value_parser = ["full", "shape", "blind"])]
    pub visibility: String,
}

/// Prints the spec JSON on one line.
pub fn run(args: &SpecArgs) -> anyhow::Result<()> {
    let task = args.task.task()?;
    let visibility = Visibility::parse(&args.visibility)?;
    let spec = TaskSpec::for_task(task, visibility)?;
    println!("{}", serde_json::to_string(&spec)?);
    Ok(())
}
