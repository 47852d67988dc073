//! `pushbench bench`: control steps per second on one thread, for random actions, with state
//! observations (coverage computed every step, as gym_pusht does) and with 96×96 pixels, per
//! wall-clock second and per CPU second of the thread (which other jobs on a shared machine do
//! not inflate).
//!
//! `tools/bench_gym_pusht.py` times gym_pusht the same way; the README shows both.

use std::time::Instant;

use clap::Args;
use pushbench_sim::env::Env;
use pushbench_sim::rng::NumpyRng;
use serde_json::json;

use crate::args::{EmbodimentArg, TaskArgs, fixed_goal_env};
use pushbench_arms::bench::thread_cpu_s;

/// Control steps timed in the planar world by default.
pub const PLANAR_DEFAULT_STEPS: u64 = 200_000;
/// Control steps (0.1 s each) timed in an arms world by default: 300 simulated seconds.
pub const ARM_DEFAULT_STEPS: u64 = 3_000;
/// 96 × 96 frames timed in an arms world.
const ARM_FRAMES: u64 = 500;

/// `pushbench bench --embodiment franka|ur5e`: `{"embodiment", "realtime_factor",
/// "cpu_realtime_factor", "frame_ms", "frame_cpu_ms", "steps"}` (docs/arms.md).
fn bench_arm(args: &BenchArgs, robot: pushbench_arms::Robot) -> anyhow::Result<()> {
    let steps = args.steps.unwrap_or(ARM_DEFAULT_STEPS);
    anyhow::ensure!(steps > 0, "--steps must be positive");
    let frames = if args.pixels > 0 { ARM_FRAMES } else { 0 };
    let b = pushbench_arms::bench::run(robot, args.task.task()?, steps, frames)?;
    if args.json {
        println!("{}", serde_json::to_string(&b)?);
    } else {
        println!(
            "pushbench bench ({}, one thread, random targets, state observations)",
            b.embodiment
        );
        println!(
            "  simulated s per wall s: {:>8.1} (per CPU s of the thread: {:.1}; {} steps)",
            b.realtime_factor, b.cpu_realtime_factor, b.steps
        );
        if frames > 0 {
            println!(
                "  96x96 frame:            {:>8.2} ms (CPU {:.2} ms; {frames} frames)",
                b.frame_ms, b.frame_cpu_ms
            );
        }
    }
    Ok(())
}

/// Arguments of `pushbench bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The world.
    #[command(flatten)]
    pub task: TaskArgs,
    /// Control steps to time per observation kind [default: 200000 planar, 3000 (300
    /// simulated s) with an arm].
    #[arg(long)]
    pub steps: Option<u64>,
    /// Steps per episode before a reset (gym_pusht's limit).
    #[arg(long, default_value_t = 300)]
    pub episode_steps: u64,
    /// Pixel observation size, px (0 skips the pixel benchmark; an arm times 96 × 96 frames
    /// unless it is 0).
    #[arg(long, default_value_t = 96)]
    pub pixels: usize,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Who pushes: with an arm, times simulated seconds per wall second (state observations)
    /// and the 96 × 96 frame instead (`--steps` control steps of 0.1 s).
    #[arg(long, value_enum, default_value = "planar")]
    pub embodiment: EmbodimentArg,
}

/// Steps per second of one timed run.
#[derive(Debug, Clone, Copy)]
struct Rate {
    /// Per wall-clock second.
    wall: f64,
    /// Per CPU second of the timing thread.
    cpu: f64,
}

/// Times `steps` random-action steps; `pixels` > 0 also renders a frame of that size each step.
fn time_steps(
    env: &mut Env,
    steps: u64,
    episode_steps: u64,
    pixels: usize,
) -> anyhow::Result<Rate> {
    let mut rng = NumpyRng::from_seed(12345);
    let mut sink = 0.0f64;
    let (start, start_cpu) = (Instant::now(), thread_cpu_s());
    let mut seed = 0;
    for i in 0..steps {
        if i % episode_steps == 0 {
            env.reset(Some(seed));
            seed += 1;
        }
        let a = [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)];
        let step = env.step(a)?;
        sink += step.obs[0] + step.reward;
        if pixels > 0 {
            let frame = env.frame(pixels, None);
            sink += f64::from(frame.data[0]);
        }
    }
    let (elapsed, cpu) = (start.elapsed().as_secs_f64(), thread_cpu_s() - start_cpu);
    std::hint::black_box(sink);
    Ok(Rate {
        wall: steps as f64 / elapsed,
        cpu: steps as f64 / cpu,
    })
}

/// Runs the benchmark and prints steps/s.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if let Some(robot) = args.embodiment.embodiment().robot() {
        return bench_arm(args, robot);
    }
    let steps = args.steps.unwrap_or(PLANAR_DEFAULT_STEPS);
    let mut env = fixed_goal_env(&args.task, steps, args.episode_steps)?;
    let task = env.config().task;
    let state_rate = time_steps(&mut env, steps, args.episode_steps, 0)?;
    let pixel_steps = (steps / 10).max(1);
    let pixel_rate = if args.pixels > 0 {
        Some(time_steps(
            &mut env,
            pixel_steps,
            args.episode_steps,
            args.pixels,
        )?)
    } else {
        None
    };
    if args.json {
        println!(
            "{}",
            json!({"task": task.kind_name(), "letter": task.letter().map(String::from),
                   "state_steps_per_s": state_rate.wall, "pixels_steps_per_s": pixel_rate.map(|r| r.wall),
                   "state_steps_per_cpu_s": state_rate.cpu, "pixels_steps_per_cpu_s": pixel_rate.map(|r| r.cpu),
                   "pixels_px": args.pixels})
        );
    } else {
        println!(
            "pushbench bench ({}, one thread, random actions)",
            task.kind_name()
        );
        println!(
            "  state observations:  {:>10.0} control steps/s ({:.0} per CPU s; {steps} steps)",
            state_rate.wall, state_rate.cpu
        );
        if let Some(r) = pixel_rate {
            println!(
                "  {0}x{0} pixels:        {1:>10.0} control steps/s ({2:.0} per CPU s; {pixel_steps} steps)",
                args.pixels, r.wall, r.cpu
            );
        }
    }
    Ok(())
}
