//! `pushbench bench`: control steps per second on one thread, for random actions, with state
//! observations (coverage computed every step, as gym_pusht does) and with 96×96 pixels.
//!
//! `tools/bench_gym_pusht.py` times gym_pusht the same way; the README shows both.

use std::time::Instant;

use clap::Args;
use pushbench_sim::env::Env;
use pushbench_sim::rng::NumpyRng;
use serde_json::json;

use crate::task_args::{TaskArgs, fixed_goal_env};

/// Arguments of `pushbench bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(flatten)]
    pub task: TaskArgs,
    /// Control steps to time per observation kind.
    #[arg(long, default_value_t = 200_000)]
    pub steps: u64,
    /// Steps per episode before a reset (gym_pusht's limit).
    #[arg(long, default_value_t = 300)]
    pub episode_steps: u64,
    /// Pixel observation size, px (0 skips the pixel benchmark).
    #[arg(long, default_value_t = 96)]
    pub pixels: usize,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Times `steps` random-action steps; `pixels` > 0 also renders a frame of that size each step.
fn time_steps(env: &mut Env, steps: u64, episode_steps: u64, pixels: usize) -> anyhow::Result<f64> {
    let mut rng = NumpyRng::from_seed(12345);
    let mut sink = 0.0f64;
    let start = Instant::now();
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
    let elapsed = start.elapsed().as_secs_f64();
    std::hint::black_box(sink);
    Ok(steps as f64 / elapsed)
}

/// Runs the benchmark and prints steps/s.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let mut env = fixed_goal_env(&args.task, args.steps, args.episode_steps)?;
    let task = env.config().task;
    let state_rate = time_steps(&mut env, args.steps, args.episode_steps, 0)?;
    let pixel_steps = (args.steps / 10).max(1);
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
                   "state_steps_per_s": state_rate, "pixels_steps_per_s": pixel_rate, "pixels_px": args.pixels})
        );
    } else {
        println!(
            "pushbench bench ({}, one thread, random actions)",
            task.kind_name()
        );
        println!(
            "  state observations:  {state_rate:>10.0} control steps/s ({} steps)",
            args.steps
        );
        if let Some(r) = pixel_rate {
            println!(
                "  {0}x{0} pixels:        {r:>10.0} control steps/s ({pixel_steps} steps)",
                args.pixels
            );
        }
    }
    Ok(())
}
