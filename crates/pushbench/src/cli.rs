//! The subcommands and their dispatch.

use clap::{Parser, Subcommand};

use crate::commands::{
    arm, bench, curriculum, demos, eval, perception, policy, render, report, results, rollout,
    serve, soak, spec, sweep,
};

/// Push-T and Push-Alphabet: a faithful, fast gym_pusht world, procedural controllers and
/// the paper's evaluation harness.
#[derive(Debug, Parser)]
#[command(name = "pushbench", version, about, propagate_version = true)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Every subcommand.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Replay a JSON array of [x, y] actions from a seeded reset; print JSON lines.
    Rollout(rollout::RolloutArgs),
    /// Print the task specification JSON handed to controllers.
    Spec(spec::SpecArgs),
    /// Write the camera frame after a reset and actions (or at a state) as PNG.
    Render(render::RenderArgs),
    /// Expert demonstration datasets (LeRobot v3.0 / v2.1, diffusion_policy zarr).
    Demos(demos::DemosArgs),
    /// Perception accuracy (pose error vs. ground truth) and latency on generated frames.
    Perception(perception::PerceptionArgs),
    /// Draw a figure (e.g. `figure letters --out letters.png`).
    #[command(subcommand)]
    Figure(render::FigureCommand),
    /// Control steps per second on one thread (state and pixel observations).
    Bench(bench::BenchArgs),
    /// Long random-action run: no NaN, no panic; counts blocks that escaped the arena.
    Soak(soak::SoakArgs),
    /// Evaluate a controller: the paper's table (with no arguments: Push-T, seeds 0..199).
    Eval(eval::EvalArgs),
    /// One eval per (controller, value) of a perturbation axis: sweep.json, sweep.png and a
    /// table (without --axis: every axis, for contact and mpc).
    Sweep(sweep::SweepArgs),
    /// Redraw the figures of an `eval --out DIR` run and print its table.
    Report(report::ReportArgs),
    /// Quick alphabet run on a few letters, on practice seeds (1000000.., never an exam's);
    /// appends it to the curriculum history.
    Practice(curriculum::PracticeArgs),
    /// Full alphabet run on all 26 letters; appends it to the curriculum history.
    Exam(curriculum::ExamArgs),
    /// List the curriculum history; --plot draws success over runs.
    History(curriculum::HistoryArgs),
    /// Serve a controller over the JSON-lines policy protocol (stdin -> stdout).
    Policy(policy::PolicyArgs),
    /// Re-run every row of the README's results table and print it in the README's format.
    Results(results::ResultsArgs),
    /// The arms' kinematics (`arm fk --robot franka --q ...`).
    #[command(subcommand)]
    Arm(arm::ArmCommand),
    /// The local web app: play with the mouse, record, watch controllers, browse runs.
    Serve(serve::ServeArgs),
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Rollout(args) => rollout::run(&args),
        Command::Spec(args) => spec::run(&args),
        Command::Render(args) => render::run(&args),
        Command::Perception(args) => perception::run(&args),
        Command::Demos(args) => demos::run(&args),
        Command::Serve(args) => serve::run(&args),
        Command::Figure(cmd) => render::figure(&cmd),
        Command::Bench(args) => bench::run(&args),
        Command::Soak(args) => soak::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Practice(args) => curriculum::practice(&args),
        Command::Exam(args) => curriculum::exam(&args),
        Command::History(args) => curriculum::history(&args),
        Command::Policy(args) => policy::run(&args),
        Command::Results(args) => results::run(&args),
        Command::Arm(cmd) => arm::run(&cmd),
    }
}
