//! Sampling MPC in the twin (cross-entropy method), for when the arc planner is stuck.
//!
//! The arc planner needs a clean single contact that it can reach around the letter. When
//! there is none worth taking (the pusher caged in a hole, a block pinned at a wall, a
//! livelock of pushes that keep failing), this module searches pusher motions directly:
//! sweeps through two waypoints, scored by twin rollouts on the best pose error reached (or
//! the first step of success). A few cross-entropy iterations refine the waypoint
//! distribution; sampling is seeded from the episode's step count, so runs are
//! deterministic.

use super::body::Block;
use super::executor::{ExecParams, PathFollower};
use super::rollout::GoalCheck;
use pushbench_planar::geometry::{Point, add, clamp_to_box, dist, scale};
use pushbench_planar::pusher::PusherState;
use pushbench_sim::physics::{PhysicsWorld, WorldParts};

/// Pusher speed of a sweep, px/step.
pub const SWEEP_SPEED_PX: f64 = 7.0;
/// Longest sweep rollout, control steps.
pub const MAX_SWEEP_STEPS: u32 = 20;

/// A small deterministic generator (SplitMix64) for the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitMix(u64);

impl SplitMix {
    /// Seeded generator.
    pub fn new(seed: u64) -> SplitMix {
        SplitMix(seed)
    }

    /// Next value in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-12);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// A sweep found by the sampler.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Waypoints (world, px), starting at the pusher.
    pub points: Vec<Point>,
    /// Steps to execute before replanning (where the best pose was reached).
    pub steps: u32,
    /// Best pose error reached, px.
    pub best_error_px: f64,
    /// Whether the goal is covered at some step.
    pub success: bool,
}

/// What the sampler works with.
pub struct SamplerCtx<'a> {
    /// Block geometry.
    pub block: &'a Block,
    /// The twin's make-up (its pusher drive is the one the sweeps are planned with).
    pub twin: &'a WorldParts,
    /// Executor limits (the sweep speed replaces the free speed).
    pub exec: &'a ExecParams,
    /// Success check.
    pub check: &'a GoalCheck<'a>,
    /// Arena for action clamping.
    pub arena: [f64; 4],
}

/// Rolls a sweep out; returns (cost, steps to the best pose, success, twin steps used).
fn rollout(
    ctx: &SamplerCtx<'_>,
    pose: [f64; 3],
    p: Point,
    v: Point,
    points: &[Point],
) -> (f64, u32, bool, u32) {
    let mut prm = *ctx.exec;
    prm.free_accel_px = 3.0;
    let mut f = PathFollower::new(points.to_vec(), SWEEP_SPEED_PX);
    let mut twin = PhysicsWorld::build(ctx.twin, pose, PusherState { p, v });
    let goal = ctx.check.goal;
    let mut best = (ctx.block.pose_error2(pose, goal).0.sqrt(), 0u32);
    let mut used = 0;
    for k in 1..=MAX_SWEEP_STEPS {
        if f.finished() {
            break;
        }
        used = k;
        let s = twin.pusher();
        let a = f.action(s.p, s.v, &ctx.twin.pusher, &prm);
        twin.step(clamp_to_box(a, ctx.arena));
        let b = twin.block_pose();
        let c = ctx.check.coverage(b);
        if ctx.check.success(c) {
            return (-100.0 + f64::from(k), k, true, k);
        }
        let e = ctx.block.pose_error2(b, goal).0.sqrt();
        if e < best.0 {
            best = (e, k);
        }
    }
    (best.0, best.1, false, used)
}

/// Cross-entropy search over two-waypoint sweeps from pusher `(p, v)` with the block at
/// `pose`: `samples` rollouts per iteration, `iterations` iterations, seeded by `seed`, and
/// at most `budget_steps` twin control steps in all (a deterministic cap on planning time).
#[allow(clippy::too_many_arguments)]
pub fn search(
    ctx: &SamplerCtx<'_>,
    pose: [f64; 3],
    p: Point,
    v: Point,
    samples: usize,
    iterations: usize,
    seed: u64,
    budget_steps: u32,
) -> Option<Sweep> {
    let mut budget = budget_steps;
    let mut rng = SplitMix::new(seed ^ 0x5EED_5A3F);
    // Distribution over (dx1, dy1, dx2, dy2): first leg toward the block's centroid.
    let c = ctx.block.centroid_world(pose);
    let toward = scale(
        pushbench_planar::geometry::unit(pushbench_planar::geometry::sub(c, p)),
        30.0,
    );
    let mut mean = [toward[0], toward[1], toward[0], toward[1]];
    let mut sd = [40.0, 40.0, 40.0, 40.0];
    let mut best: Option<(f64, Sweep)> = None;
    let elite = (samples / 4).max(2);
    for _ in 0..iterations {
        let mut scored: Vec<(f64, [f64; 4])> = Vec::with_capacity(samples);
        for _ in 0..samples {
            if budget < MAX_SWEEP_STEPS {
                break;
            }
            let x: [f64; 4] = std::array::from_fn(|i| mean[i] + sd[i] * rng.normal());
            let w1 = add(p, [x[0], x[1]]);
            let w2 = add(w1, [x[2], x[3]]);
            if dist(p, w1) < 2.0 {
                continue;
            }
            let pts = vec![p, w1, w2];
            let (cost, steps, success, used) = rollout(ctx, pose, p, v, &pts);
            budget = budget.saturating_sub(used.max(1));
            scored.push((cost, x));
            if best.as_ref().is_none_or(|b| cost < b.0) && steps > 0 {
                best = Some((
                    cost,
                    Sweep {
                        points: pts,
                        steps,
                        best_error_px: cost.max(0.0),
                        success,
                    },
                ));
            }
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        let top = &scored[..elite.min(scored.len())];
        if top.is_empty() {
            break;
        }
        for i in 0..4 {
            let m = top.iter().map(|s| s.1[i]).sum::<f64>() / top.len() as f64;
            let var = top.iter().map(|s| (s.1[i] - m).powi(2)).sum::<f64>() / top.len() as f64;
            mean[i] = m;
            sd[i] = var.sqrt().max(4.0);
        }
    }
    best.map(|b| b.1)
}
