//! The arms benchmark: simulated seconds per wall second on one thread with state
//! observations (random planar targets, a reset every 300 steps), and the mean time of a
//! 96 × 96 vision frame.

use std::time::Instant;

use pushbench_sim::env::Task;
use pushbench_sim::rng::NumpyRng;
use serde::Serialize;

use crate::ArmError;
use crate::env::{ArmEnv, ArmEnvConfig};
use crate::robot::Robot;

/// What [`run`] measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArmBench {
    /// `franka` or `ur5e`.
    pub embodiment: String,
    /// Simulated seconds per wall-clock second, state observations, one thread.
    pub realtime_factor: f64,
    /// Simulated seconds per second of this thread's CPU time: the same figure free of other
    /// processes' load on a shared machine.
    pub cpu_realtime_factor: f64,
    /// Mean wall time of one 96 × 96 frame, ms.
    pub frame_ms: f64,
    /// Mean CPU time of one 96 × 96 frame, ms.
    pub frame_cpu_ms: f64,
    /// Control steps timed (0.1 s each).
    pub steps: u64,
}

/// CPU time of the calling thread, s (`CLOCK_THREAD_CPUTIME_ID`, through `cpu-time`); 0 where
/// the clock is unavailable.
pub fn thread_cpu_s() -> f64 {
    cpu_time::ThreadTime::try_now().map_or(0.0, |t| t.as_duration().as_secs_f64())
}

/// Times `steps` control steps of random targets on `robot` pushing the `task` block, then
/// `frames` renders at 96 × 96.
pub fn run(robot: Robot, task: Task, steps: u64, frames: u64) -> Result<ArmBench, ArmError> {
    let mut env = ArmEnv::new(ArmEnvConfig::benchmark(robot, task))?;
    let mut rng = NumpyRng::from_seed(12345);
    let mut seed = 0;
    let mut sink = 0.0;
    let mut simulated = 0.0;
    let (mut wall, mut cpu) = (0.0, 0.0);
    for i in 0..steps {
        if i % 300 == 0 {
            env.reset(Some(seed))?;
            seed += 1;
        }
        let a = [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)];
        let (t, c) = (Instant::now(), thread_cpu_s());
        let s = env.step(a)?;
        cpu += thread_cpu_s() - c;
        wall += t.elapsed().as_secs_f64();
        simulated += 0.1;
        sink += s.obs[0] + s.reward;
        if s.terminated {
            env.reset(Some(seed))?;
            seed += 1;
        }
    }
    let (t, c) = (Instant::now(), thread_cpu_s());
    for _ in 0..frames {
        sink += f64::from(env.render(96).as_raw()[0]);
    }
    let frame_cpu = thread_cpu_s() - c;
    let frame_wall = t.elapsed().as_secs_f64();
    std::hint::black_box(sink);
    let n = frames.max(1) as f64;
    Ok(ArmBench {
        embodiment: robot.name().to_string(),
        realtime_factor: simulated / wall,
        cpu_realtime_factor: simulated / cpu.max(1e-12),
        frame_ms: frame_wall / n * 1e3,
        frame_cpu_ms: frame_cpu / n * 1e3,
        steps,
    })
}
