//! The subcommands and their dispatch.

use clap::{Parser, Subcommand};

use crate::{
    bench, curriculum, demos_cmd, eval, perception_cmd, policy, render_cmd, report, rollout, soak,
    spec_cmd,
};

/// Push-T and Push-Alphabet: a faithful, fast gym_pusht world, procedural controllers and
/// the paper's evaluation harness.
#[derive(Debug, Parser)]
#[command(name = "pushbench", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Every subcommand.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Replay a JSON array of [x, y] actions from a seeded reset; print JSON lines.
    Rollout(rollout::RolloutArgs),
    /// Print the task specification JSON handed to controllers.
    Spec(spec_cmd::SpecArgs),
    /// Write the camera frame after a reset and actions (or at a state) as PNG.
    Render(render_cmd::RenderArgs),
    /// Expert demonstration datasets (LeRobot v3.0 / v2.1, diffusion_policy zarr).
    Demos(demos_cmd::DemosArgs),
    /// Perception accuracy (pose error vs. ground truth) and latency on generated frames.
    Perception(perception_cmd::PerceptionArgs),
    /// Draw a figure (e.g. `figure letters --out letters.png`).
    #[command(subcommand)]
    Figure(render_cmd::FigureCommand),
    /// Control steps per second on one thread (state and pixel observations).
    Bench(bench::BenchArgs),
    /// Long random-action run: no NaN, no panic; counts blocks that escaped the arena.
    Soak(soak::SoakArgs),
    /// Evaluate a controller: the paper's table (with no arguments: Push-T, seeds 0..199).
    Eval(eval::EvalArgs),
    /// Redraw the figures of an `eval --out DIR` run and print its table.
    Report(report::ReportArgs),
    /// Quick alphabet run on a few letters; appends it to the curriculum history.
    Practice(curriculum::PracticeArgs),
    /// Full alphabet run on all 26 letters; appends it to the curriculum history.
    Exam(curriculum::ExamArgs),
    /// List the curriculum history; --plot draws success over runs.
    History(curriculum::HistoryArgs),
    /// Serve a controller over the JSON-lines policy protocol (stdin -> stdout).
    Policy(policy::PolicyArgs),
    /// The local web app: play with the mouse, record, watch controllers, browse runs.
    Serve(crate::serve_cmd::ServeArgs),
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Rollout(args) => rollout::run(&args),
        Command::Spec(args) => spec_cmd::run(&args),
        Command::Render(args) => render_cmd::run(&args),
        Command::Perception(args) => perception_cmd::run(&args),
        Command::Demos(args) => demos_cmd::run(&args),
        Command::Serve(args) => crate::serve_cmd::run(&args),
        Command::Figure(cmd) => render_cmd::figure(&cmd),
        Command::Bench(args) => bench::run(&args),
        Command::Soak(args) => soak::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Practice(args) => curriculum::practice(&args),
        Command::Exam(args) => curriculum::exam(&args),
        Command::History(args) => curriculum::history(&args),
        Command::Policy(args) => policy::run(&args),
    }
}
