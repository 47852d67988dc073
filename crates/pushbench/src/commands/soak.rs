//! `pushbench soak`: long random-action runs that must never produce NaN or panic, and that
//! report how often the block escaped through a wall (gym_pusht lets the kinematic pusher
//! squeeze it through; pushbench reproduces that and flags it).

use clap::Args;
use pushbench_sim::env::Env;
use pushbench_sim::rng::NumpyRng;
use serde_json::json;

use crate::args::{TaskArgs, fixed_goal_env};

/// Arguments of `pushbench soak`.
#[derive(Debug, Args)]
pub struct SoakArgs {
    /// The world.
    #[command(flatten)]
    pub task: TaskArgs,
    /// Total control steps.
    #[arg(long, default_value_t = 1_000_000)]
    pub steps: u64,
    /// Steps per soak episode (one reset each).
    #[arg(long, default_value_t = 10_000)]
    pub episode_steps: u64,
    /// Seed of the first episode and of the action generator.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Result of a soak run.
#[derive(Debug, Clone, PartialEq)]
pub struct SoakReport {
    /// Control steps taken.
    pub steps: u64,
    /// Episodes run.
    pub episodes: u64,
    /// Episodes whose block escaped the arena.
    pub escaped_episodes: u64,
    /// Steps whose observation or coverage was not finite (must be 0).
    pub non_finite_steps: u64,
}

/// Runs `steps` uniformly random in-range actions, resetting every `episode_steps`.
pub fn soak(
    env: &mut Env,
    steps: u64,
    episode_steps: u64,
    seed: u64,
) -> anyhow::Result<SoakReport> {
    let mut rng = NumpyRng::from_seed(u128::from(seed));
    let mut report = SoakReport {
        steps: 0,
        episodes: 0,
        escaped_episodes: 0,
        non_finite_steps: 0,
    };
    let mut escaped = false;
    for i in 0..steps {
        if i % episode_steps == 0 {
            report.escaped_episodes += u64::from(escaped);
            escaped = false;
            env.reset(Some(seed + report.episodes));
            report.episodes += 1;
        }
        let step = env.step([rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)])?;
        if !step.obs.iter().all(|v| v.is_finite()) || !step.info.coverage.is_finite() {
            report.non_finite_steps += 1;
        }
        escaped |= step.info.escaped;
        report.steps += 1;
    }
    report.escaped_episodes += u64::from(escaped);
    Ok(report)
}

/// Runs the soak and prints a JSON report; fails if anything was not finite.
pub fn run(args: &SoakArgs) -> anyhow::Result<()> {
    let mut env = fixed_goal_env(&args.task, args.steps, args.episode_steps)?;
    let r = soak(&mut env, args.steps, args.episode_steps, args.seed)?;
    println!(
        "{}",
        json!({"steps": r.steps, "episodes": r.episodes, "escaped_episodes": r.escaped_episodes,
               "non_finite_steps": r.non_finite_steps})
    );
    anyhow::ensure!(
        r.non_finite_steps == 0,
        "{} steps had non-finite values",
        r.non_finite_steps
    );
    Ok(())
}
