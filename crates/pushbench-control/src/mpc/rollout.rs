//! Twin rollouts of a planned push: the approach and the push, executed by the same
//! closed-loop code that will drive the real environment, in a fresh twin.
//!
//! The result says where the block will really end up (contacts slipping off corners, the
//! disc catching a second feature, walls: everything the arc model leaves out), whether the
//! approach would disturb the block, and the first step at which the goal would be covered.

use super::body::Block;
use super::executor::{PathFollower, PushCtx, PushState, push_action};
use pushbench_planar::geometry::{Point, clamp_to_box, dist};
use pushbench_planar::pusher::PusherState;
use pushbench_sim::physics::{PhysicsWorld, WorldParts};

/// How a rollout should check for success.
pub struct GoalCheck<'a> {
    /// Block geometry (for coverage).
    pub block: &'a Block,
    /// Goal pieces, world frame.
    pub goal_pieces: &'a [Vec<Point>],
    /// Goal pose.
    pub goal: [f64; 3],
    /// Coverage needed.
    pub threshold: f64,
    /// Strict (`>`, Push-T) or not (`≥`).
    pub strict: bool,
    /// Coverage is only computed when the pose error is below this, px (saves time).
    pub near_px: f64,
}

impl GoalCheck<'_> {
    /// Coverage at `pose` if it is near the goal, else 0.
    pub fn coverage(&self, pose: [f64; 3]) -> f64 {
        if self.block.pose_error2(pose, self.goal).0.sqrt() > self.near_px {
            return 0.0;
        }
        self.block.coverage(pose, self.goal_pieces)
    }

    /// Whether `coverage` is a success.
    pub fn success(&self, coverage: f64) -> bool {
        if self.strict {
            coverage > self.threshold
        } else {
            coverage >= self.threshold
        }
    }
}

/// What a rollout predicts.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Block pose at the end of the push.
    pub end_pose: [f64; 3],
    /// Pusher position and velocity at the end.
    pub pusher: Point,
    /// Pusher velocity at the end, px/s.
    pub pusher_vel: Point,
    /// Control steps used (approach + push).
    pub steps: u32,
    /// First step (1-based) at which the goal is covered, if any.
    pub success_step: Option<u32>,
    /// Coverage at that step (or the best seen).
    pub coverage: f64,
    /// Block displacement during the approach, px (should be 0).
    pub approach_disturbance_px: f64,
    /// The contact finally held.
    pub contact: usize,
}

/// Runs approach `path` (may be empty: already touching) and then `push` in a fresh twin
/// built from `spec` (whose pusher drive the executor also plans with).
#[allow(clippy::too_many_arguments)]
pub fn run(
    spec: &WorldParts,
    ctx: &PushCtx<'_>,
    arena: [f64; 4],
    pose: [f64; 3],
    pusher: Point,
    pusher_vel: Point,
    path: Option<(&[Point], f64)>,
    mut push: PushState,
    check: Option<&GoalCheck<'_>>,
    max_steps: u32,
) -> Outcome {
    let model = &spec.pusher;
    let start = PusherState {
        p: pusher,
        v: pusher_vel,
    };
    let mut twin = PhysicsWorld::build(spec, pose, start);
    let mut steps = 0;
    let mut success_step = None;
    let mut best_cov: f64 = 0.0;
    let mut disturbance: f64 = 0.0;
    if let Some((points, speed)) = path {
        let mut f = PathFollower::new(points.to_vec(), speed);
        while steps < max_steps {
            let PusherState { p, v } = twin.pusher();
            if f.finished() && dist(p, *points.last().unwrap_or(&p)) < 1.0 {
                break;
            }
            twin.step(clamp_to_box(f.action(p, v, model, ctx.prm), arena));
            steps += 1;
            let b = twin.block_pose();
            disturbance = disturbance.max(dist([b[0], b[1]], [pose[0], pose[1]]));
            if let Some(chk) = check {
                let c = chk.coverage(b);
                best_cov = best_cov.max(c);
                if chk.success(c) {
                    success_step = Some(steps);
                    break;
                }
            }
        }
    }
    while success_step.is_none() && !push.done && steps < max_steps {
        let b = twin.block_pose();
        let PusherState { p, v } = twin.pusher();
        let a = push_action(ctx, &mut push, b, p, v);
        twin.step(clamp_to_box(a, arena));
        steps += 1;
        if let Some(chk) = check {
            let c = chk.coverage(twin.block_pose());
            best_cov = best_cov.max(c);
            if chk.success(c) {
                success_step = Some(steps);
            }
        }
    }
    let end = twin.pusher();
    Outcome {
        end_pose: twin.block_pose(),
        pusher: end.p,
        pusher_vel: end.v,
        steps,
        success_step,
        coverage: best_cov,
        approach_disturbance_px: disturbance,
        contact: push.contact,
    }
}
