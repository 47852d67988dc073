//! The state machine: plan → approach → push → (retreat / replan), one action per step.
//!
//! *Plan* picks a face and a forward path for the block ([`super::planner`]). *Approach*
//! drives the disc around the block to that face ([`super::approach`]). *Push* tracks the
//! path: every step it replans the rest of the path from the observed pose, slides the disc
//! to the offset whose moment arm gives the path's curvature, and times the push so the
//! block reaches the goal exactly at a step end (the last step maximises the model-predicted
//! coverage). Losing the face, walls, or a stall send it back to *Plan*; when no face has a
//! feasible path, *Recover* pushes the block toward open space first.

use std::cell::Cell;

use pushbench_planar::dubins::Arc;
use pushbench_planar::geometry::{
    Point, add, clamp_to_box, dot, norm, rotate, scale, sub, to_body, to_world, unit, wrap_angle,
};
use pushbench_planar::push_model::Inertia;

use super::approach::{self, MotionLimits};
use super::face_pushes::{ContactLibrary, FaceContact};
use super::model::{ModelState, QuasiStaticModel};
use super::path::{CarPath, CarPose};
use super::planner::{self, Arena, PlannerConfig};
use super::track::{MAX_HORIZON, Problem, TrackWeights};
use crate::model::shape::BlockShape;

/// Tunables of the state machine (beyond the planner's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseConfig {
    /// Free-motion limits of the disc.
    pub motion: MotionLimits,
    /// Penetration the push reference asks for, px (keeps the disc on the face).
    pub press_px: f64,
    /// Largest slide of the disc along the face per step, px.
    pub slide_per_step_px: f64,
    /// Stand-off gap at the end of an approach, px.
    pub standoff_px: f64,
    /// Coverage the final step aims to exceed.
    pub final_coverage: f64,
    /// Deviation from the followed path that triggers a replan, px.
    pub replan_dev_px: f64,
    /// Heading deviation that triggers a replan, rad.
    pub replan_dev_rad: f64,
    /// Share of the nominal advance kept while the disc slides to a new offset.
    pub push_while_sliding: f64,
    /// Pusher speed along the normal while far from the goal, px/s.
    pub cruise_push_speed_px_s: f64,
    /// How far the block may slide on once released, px: caps the push speeds where the
    /// block slides (a table; [`crate::model::identify::SlideId`]).
    pub slide_allow_px: f64,
    /// Remaining path below which the push slows to the planner's speed, px (blended over as
    /// much again).
    pub finish_px: f64,
    /// How much the push speed may grow per step from the disc's current speed, px/s.
    pub ramp_px_s_per_step: f64,
    /// Plans in an episode after which every fourth plan is a push toward open space.
    pub max_plans_before_reset: u32,
    /// Path replans in one push after which it is given up for a staged push (`None`: never;
    /// set where the block slides on a table, see [`LOOPED_PUSH_REPLANS`]).
    pub looped_push_replans: Option<u32>,
    /// Tracking horizon, steps (0: kinematic tracking only).
    pub horizon: usize,
    /// Tracker iterations per step.
    pub track_iterations: usize,
    /// Tracker weights.
    pub track: TrackWeights,
}

impl Default for PhaseConfig {
    fn default() -> Self {
        PhaseConfig {
            motion: MotionLimits {
                v_max_px_s: 600.0,
                a_max_px_s2: 8000.0,
            },
            press_px: 0.3,
            slide_per_step_px: 30.0,
            standoff_px: 1.0,
            final_coverage: 0.975,
            replan_dev_px: 6.0,
            replan_dev_rad: 0.12,
            push_while_sliding: 0.15,
            cruise_push_speed_px_s: 450.0,
            slide_allow_px: SLIDE_ALLOW_PX,
            finish_px: 40.0,
            ramp_px_s_per_step: 200.0,
            max_plans_before_reset: 8,
            looped_push_replans: None,
            horizon: 3,
            track_iterations: 4,
            track: TrackWeights::default(),
        }
    }
}

/// Default [`PhaseConfig::slide_allow_px`], px.
pub const SLIDE_ALLOW_PX: f64 = 2.0;

/// Push steps without the block advancing along the path that end a push, steps.
pub const PUSH_IDLE_STEPS: u32 = 15;
/// Advance along the path per step that counts as progress, px.
pub const PUSH_PROGRESS_PX: f64 = 0.2;

/// The phase the controller is in.
#[derive(Debug, Clone, PartialEq)]
pub enum Phase {
    /// Choose a face and path.
    Plan,
    /// Drive the disc to `face` at offset `t_px`, then push (or recover).
    Approach {
        /// Library face index.
        face: usize,
        /// Contact offset, px.
        t_px: f64,
        /// A staged push of this much centre-of-gravity travel at the fixed offset follows
        /// (instead of a path to the goal), px: the first half of a two-push plan, or a
        /// recovery push away from walls.
        then_push_px: Option<f64>,
    },
    /// Follow a path on `face`.
    Push {
        /// Library face index.
        face: usize,
        /// The path being followed (planned on entry, replanned on deviation).
        plan: Option<FollowPlan>,
        /// Steps spent in this push.
        steps: u32,
    },
    /// Nothing is reachable: move the disc to open space, then replan.
    Hover {
        /// Steps hovered so far.
        steps: u32,
    },
}

impl Phase {
    /// A one-line summary for traces.
    pub fn summary(&self) -> String {
        match self {
            Phase::Plan => "plan".to_string(),
            Phase::Approach {
                face,
                t_px,
                then_push_px,
            } => match then_push_px {
                Some(d) => format!("approach f{face} t{t_px:.0} (staged {d:.0})"),
                None => format!("approach f{face} t{t_px:.0}"),
            },
            Phase::Hover { steps } => format!("hover #{steps}"),
            Phase::Push { face, plan, steps } => match plan {
                Some(p) => format!(
                    "push f{face} #{steps} s {:.0}/{:.0} {}{}",
                    p.s_px,
                    p.path.length_px(),
                    p.path.word_name(),
                    if p.staged { " staged" } else { "" }
                ),
                None => format!("push f{face} #{steps}"),
            },
        }
    }
}

/// A path of the block's centre of gravity being followed, with the progress along it.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowPlan {
    /// Car pose the path starts from.
    pub start: CarPose,
    /// The path (ends at the goal).
    pub path: CarPath,
    /// Progress along the path, px.
    pub s_px: f64,
    /// A staged push toward an intermediate pose (ends in a new plan, never at the goal).
    pub staged: bool,
    /// The block parameters the path was planned with (a new estimate replans it).
    pub params: Inertia,
    /// Consecutive push steps in which the block did not advance along the path.
    pub idle_steps: u32,
}

impl FollowPlan {
    /// Arc length of the path point nearest `p`, searched in `[s_px − 10, s_px + 80]`.
    fn project(&self, p: Point) -> f64 {
        let total = self.path.length_px();
        let lo = (self.s_px - 10.0).max(0.0);
        let hi = (self.s_px + 80.0).min(total);
        let dist = |s: f64| norm(sub(self.path.sample(self.start, s).p, p));
        let mut best = (dist(lo), lo);
        let mut x = lo;
        while x < hi {
            x = (x + 1.0).min(hi);
            let d = dist(x);
            if d < best.0 {
                best = (d, x);
            }
        }
        let c = best.1;
        let mut x = (c - 1.0).max(0.0);
        while x < (c + 1.0).min(total) {
            x += 0.05;
            let d = dist(x.min(total));
            if d < best.0 {
                best = (d, x.min(total));
            }
        }
        best.1
    }
}

/// Counters of what the machine did in an episode (diagnostics, docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Plan-phase decisions (face choices).
    pub plans: Cell<u32>,
    /// Paths replanned during a push because the block strayed.
    pub path_replans: Cell<u32>,
    /// Recovery pushes started (no single-push plan existed).
    pub recoveries: Cell<u32>,
    /// Two-push plans chosen over the best single push.
    pub staged: Cell<u32>,
    /// Total length of the paths followed (first plan and replans), px.
    pub planned_px: Cell<f64>,
    /// Paths replanned in the current push.
    pub push_replans: Cell<u32>,
    /// The next plan takes a staged push (the last single push looped, see
    /// [`LOOPED_PUSH_REPLANS`]).
    pub staged_next: Cell<bool>,
}

/// Path replans in one push after which it is given up for a staged push, on a table: each
/// replan of a single push that strays is a whole new Dubins word (a loop of 200–400 px when
/// the block is near the goal). On a table the slide-capped push strays again and again, and
/// circles the goal until the step limit (the Franka's camera, Push-T seeds 40, 68, 74, 115,
/// 179). gym_pusht's pushes keep to their paths, and the planar episodes keep their plans.
pub const LOOPED_PUSH_REPLANS: u32 = 3;

fn bump(c: &Cell<u32>) {
    c.set(c.get() + 1);
}

/// Everything the state machine reads each step.
pub struct Context<'a> {
    /// Block geometry.
    pub shape: &'a BlockShape,
    /// World model (params are the current estimate).
    pub model: &'a QuasiStaticModel,
    /// Contact library for the current estimate.
    pub lib: &'a ContactLibrary,
    /// Goal pose.
    pub goal: [f64; 3],
    /// Goal pieces, world.
    pub goal_pieces: &'a [Vec<Point>],
    /// Walls and disc.
    pub arena: &'a Arena,
    /// Planner tunables.
    pub plan_cfg: &'a PlannerConfig,
    /// Phase tunables.
    pub cfg: &'a PhaseConfig,
    /// Action bounds `[x_min, y_min, x_max, y_max]`, px.
    pub action_bounds: [f64; 4],
    /// Counters.
    pub stats: &'a Stats,
    /// Print decisions to stderr (the `CONTACT_DEBUG` environment variable, read at reset).
    pub debug: bool,
}

/// Outcome of one step of a phase.
enum Step {
    /// Act with this target.
    Act(Point),
    /// Act with this target and move to this phase for the next step.
    ActThen(Point, Phase),
    /// Switch to this phase and run it this same step.
    Goto(Phase),
}

impl Step {
    fn then_phase(self, next: Phase) -> Step {
        match self {
            Step::Act(a) | Step::ActThen(a, _) => Step::ActThen(a, next),
            other => other,
        }
    }
}

/// Runs the machine for one step; returns the action and leaves `phase` updated.
pub fn act(ctx: &Context, phase: &mut Phase, s: &ModelState) -> Point {
    let debug = ctx.debug;
    if debug {
        eprintln!(
            "state pusher {:.1?} v {:.1?} pose {:.2?} gap {:.2}",
            s.pusher.p,
            s.pusher.v,
            s.pose,
            ctx.model.gap(s)
        );
    }
    for _ in 0..4 {
        if debug {
            eprintln!("  phase {}", phase.summary());
        }
        let out = match phase.clone() {
            Phase::Plan => Step::Goto(plan(ctx, s)),
            Phase::Approach {
                face,
                t_px,
                then_push_px,
            } => approach_step(ctx, s, face, t_px, then_push_px),
            Phase::Hover { steps } => hover_step(ctx, s, steps),
            Phase::Push { face, plan, steps } => push_step(ctx, s, face, plan, steps, phase),
        };
        match out {
            Step::Act(a) => return a,
            Step::ActThen(a, next) => {
                *phase = next;
                return a;
            }
            Step::Goto(p) => *phase = p,
        }
    }
    // Could not settle on a phase this step: hold the disc where it is.
    s.pusher.p
}

fn plan(ctx: &Context, s: &ModelState) -> Phase {
    bump(&ctx.stats.plans);
    // Livelock guard: replanning over and over without getting anywhere — push the block
    // toward open space, where every face has room to turn.
    if ctx.stats.plans.get() > ctx.cfg.max_plans_before_reset
        && ctx.stats.plans.get().is_multiple_of(4)
    {
        return last_resort(ctx, s);
    }
    let params = &ctx.model.params;
    let single = planner::choose(
        ctx.shape,
        params,
        ctx.lib,
        s.pose,
        ctx.goal,
        s.pusher.p,
        ctx.arena,
        ctx.plan_cfg,
    );
    let single = if ctx.stats.staged_next.replace(false) {
        None
    } else {
        single
    };
    let bound = single.as_ref().map(|p| p.cost_s).unwrap_or(f64::INFINITY);
    let staged = planner::staged(
        ctx.shape,
        params,
        ctx.lib,
        s.pose,
        ctx.goal,
        s.pusher.p,
        ctx.arena,
        ctx.plan_cfg,
        bound,
    );
    if ctx.debug {
        eprintln!(
            "  plan: pusher {:?} pose {:?} single {:?} staged {:?}",
            s.pusher.p,
            s.pose,
            single.as_ref().map(|p| (p.face, p.cost_s)),
            staged
        );
    }
    if let Some(st) = staged {
        if single.is_none() {
            bump(&ctx.stats.recoveries);
        } else {
            bump(&ctx.stats.staged);
        }
        return Phase::Approach {
            face: st.face,
            t_px: st.t_px,
            then_push_px: Some(st.cog_px),
        };
    }
    match single {
        Some(p) => Phase::Approach {
            face: p.face,
            t_px: p.t_start_px,
            then_push_px: None,
        },
        None => last_resort(ctx, s),
    }
}

/// No plan and no safe recovery: push from the reachable face that points most toward open
/// space, through the centre of gravity as far as the face allows; hover if none is reachable.
fn last_resort(ctx: &Context, s: &ModelState) -> Phase {
    bump(&ctx.stats.recoveries);
    let params = &ctx.model.params;
    let cog = to_world(s.pose, params.cog);
    let b = ctx.arena.inner;
    let towards = unit(sub([(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0], cog));
    let mut best: Option<(f64, usize, f64)> = None;
    for (i, f) in ctx.lib.faces.iter().enumerate() {
        let align = dot(rotate(f.heading_body, s.pose[2]), towards);
        if align <= 0.05 {
            continue;
        }
        // Through the centre of gravity if the face allows, else as near to it as reachable.
        let (lo, hi) = f.tau_range();
        for tau in [
            0.0,
            lo + ctx.plan_cfg.tau_margin_px,
            hi - ctx.plan_cfg.tau_margin_px,
        ] {
            let t = f.t_for_tau(tau);
            let Some(d) = planner::approach_distance(
                ctx.shape,
                s.pose,
                f,
                t,
                s.pusher.p,
                ctx.arena,
                ctx.plan_cfg,
            ) else {
                continue;
            };
            let score = 2.0 * align - d / 300.0 - f.tau(t).abs() / 60.0;
            if best.is_none_or(|bb| score > bb.0) {
                best = Some((score, i, t));
            }
        }
    }
    match best {
        Some((_, face, t_px)) => Phase::Approach {
            face,
            t_px,
            then_push_px: Some(60.0),
        },
        None => Phase::Hover { steps: 0 },
    }
}

/// Moves the disc away from the block toward open space for a few steps, then replans.
fn hover_step(ctx: &Context, s: &ModelState, steps: u32) -> Step {
    if steps >= 3 {
        return Step::Goto(Phase::Plan);
    }
    let obs = planner::obstacle(ctx.shape, s.pose, ctx.arena, ctx.plan_cfg);
    let b = ctx.arena.pusher_box(2.0);
    let centre = [(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0];
    let p = s.pusher.p;
    let target = if obs.contains(p) {
        planner::escape_point(ctx.shape, s.pose, p, &obs)
    } else {
        add(p, scale(unit(sub(centre, p)), 20.0))
    };
    let target = clamp_to_box(target, b);
    Step::Act(clamp_to_box(
        ctx.model
            .pusher
            .action_for(s.pusher, target, [0.0, 0.0], 0.002),
        ctx.action_bounds,
    ))
    .then_phase(Phase::Hover { steps: steps + 1 })
}

fn approach_step(
    ctx: &Context,
    s: &ModelState,
    face_idx: usize,
    t_px: f64,
    then_push_px: Option<f64>,
) -> Step {
    let Some(face) = ctx.lib.faces.get(face_idx) else {
        return Step::Goto(Phase::Plan);
    };
    let r = ctx.arena.radius_px;
    let target = to_world(s.pose, face.disc_center(t_px, r, ctx.cfg.standoff_px));
    let p = s.pusher.p;
    let (tb, nd) = face_coords(face, s.pose, p);
    let tangential = dot(s.pusher.v, rotate(face.tangent, s.pose[2])).abs();
    let at_face = (tb - t_px).abs() < 2.0
        && nd > r - 1.5
        && nd < r + ctx.cfg.standoff_px + 1.5
        && tangential < 80.0;
    if at_face || (norm(sub(p, target)) < 1.5 && norm(s.pusher.v) < 40.0) {
        let plan = then_push_px.map(|len| {
            let k = ctx.model.params.inertia_ratio_px2;
            let tau = face.tau(t_px);
            // Curvature of radius k/τ (the contact's radius form: `1/(k/τ)`, not `τ/k`).
            let curvature = if tau.abs() > 1e-9 {
                1.0 / (k / tau)
            } else {
                0.0
            };
            FollowPlan {
                start: planner::car_pose(&ctx.model.params, s.pose, face),
                path: CarPath {
                    arcs: vec![Arc {
                        curvature_per_px: curvature,
                        length_px: len,
                    }],
                    word: None,
                },
                s_px: 0.0,
                staged: true,
                params: ctx.model.params,
                idle_steps: 0,
            }
        });
        return Step::Goto(Phase::Push {
            face: face_idx,
            plan,
            steps: 0,
        });
    }
    if let Some(a) = separate(ctx, s) {
        return Step::Act(a);
    }
    // No safe route (walls moved in the way, or the block moved): choose again rather than
    // push through the block.
    let Some(path) = planner::approach_route(
        ctx.shape,
        s.pose,
        face,
        t_px,
        target,
        s.pusher.p,
        ctx.arena,
        ctx.plan_cfg,
    ) else {
        return Step::Goto(Phase::Hover { steps: 0 });
    };
    let obstacle = planner::obstacle(ctx.shape, s.pose, ctx.arena, ctx.plan_cfg);
    if ctx.debug {
        eprintln!("  approach path {path:.1?}");
    }
    Step::Act(approach::follow(
        &ctx.model.pusher,
        s.pusher,
        &path,
        ctx.cfg.motion,
        ctx.action_bounds,
        Some(&obstacle),
    ))
}

/// Gap below which a disc leaving a block with friction first steps straight off it, px.
pub const SEPARATION_GAP_PX: f64 = 1.0;

/// With friction between the disc and the block, a disc touching the block that moves along
/// it drags it (sticking contact carries the block round with the disc): before a route
/// around the block, the disc steps straight off (to [`planner::escape_point`], just outside
/// the near clearance) and stops there. `None` without friction (the disc slides along the
/// block) or when it is clear.
fn separate(ctx: &Context, s: &ModelState) -> Option<Point> {
    if ctx.model.friction <= 0.0 || ctx.model.gap(s) >= SEPARATION_GAP_PX {
        return None;
    }
    let obs = planner::obstacle(ctx.shape, s.pose, ctx.arena, ctx.plan_cfg);
    let target = planner::escape_point(ctx.shape, s.pose, s.pusher.p, &obs);
    Some(clamp_to_box(
        ctx.model
            .pusher
            .action_for(s.pusher, target, [0.0, 0.0], 0.002),
        ctx.action_bounds,
    ))
}

/// Where the disc is relative to a face: offset along it and distance off its line, px.
fn face_coords(face: &FaceContact, pose: [f64; 3], p: Point) -> (f64, f64) {
    let b = to_body(pose, p);
    (face.t_of(b), face.normal_distance(b))
}

fn lost_face(ctx: &Context, face: &FaceContact, t_now: f64, nd: f64) -> bool {
    let r = ctx.arena.radius_px;
    nd > r + 8.0 || nd < r - 10.0 || t_now < face.t_lo - 4.0 || t_now > face.t_hi + 4.0
}

fn push_step(
    ctx: &Context,
    s: &ModelState,
    face_idx: usize,
    plan: Option<FollowPlan>,
    steps: u32,
    phase: &mut Phase,
) -> Step {
    let Some(face) = ctx.lib.faces.get(face_idx) else {
        return Step::Goto(Phase::Plan);
    };
    let params = &ctx.model.params;
    let k = params.inertia_ratio_px2;
    let dt = ctx.model.pusher.step_s();
    let r = ctx.arena.radius_px;
    let (t_now, nd) = face_coords(face, s.pose, s.pusher.p);
    if lost_face(ctx, face, t_now, nd) || steps > 200 {
        return Step::Goto(Phase::Plan);
    }
    let car = planner::car_pose(params, s.pose, face);
    // Follow the current plan unless the block has strayed from it.
    let mut plan = match plan {
        Some(mut p) => {
            let sp = p.project(car.p);
            let on = p.path.sample(p.start, sp);
            let dev = norm(sub(on.p, car.p));
            let dpsi = wrap_angle(on.heading_rad - car.heading_rad).abs();
            p.idle_steps = if sp > p.s_px + PUSH_PROGRESS_PX {
                0
            } else {
                p.idle_steps + 1
            };
            if p.idle_steps > PUSH_IDLE_STEPS {
                // The disc pushes and nothing moves: it is not where the model says (a
                // perceived outline a pixel off leaves it short of the face). Choose again.
                return Step::Goto(Phase::Plan);
            }
            p.s_px = sp;
            // Identification moved the estimate enough to change the turning radii.
            let stale = (p.params.inertia_ratio_px2 / params.inertia_ratio_px2 - 1.0).abs() > 0.04
                || norm(sub(p.params.cog, params.cog)) > 1.5;
            if stale && !p.staged {
                None
            } else if dev > ctx.cfg.replan_dev_px || dpsi > ctx.cfg.replan_dev_rad {
                if p.staged {
                    // A staged push that went astray: its purpose is moot, choose again.
                    return Step::Goto(Phase::Plan);
                }
                None
            } else {
                Some(p)
            }
        }
        None => None,
    };
    if plan.is_none() {
        let Some(path) = planner::feasible_face_path(
            ctx.shape,
            params,
            face,
            s.pose,
            ctx.goal,
            ctx.arena,
            ctx.plan_cfg,
        ) else {
            return Step::Goto(Phase::Plan);
        };
        if steps > 0 {
            bump(&ctx.stats.path_replans);
            bump(&ctx.stats.push_replans);
            if ctx
                .cfg
                .looped_push_replans
                .is_some_and(|n| ctx.stats.push_replans.get() >= n)
            {
                ctx.stats.staged_next.set(true);
                return Step::Goto(Phase::Plan);
            }
        } else {
            ctx.stats.push_replans.set(0);
        }
        ctx.stats
            .planned_px
            .set(ctx.stats.planned_px.get() + path.length_px());
        plan = Some(FollowPlan {
            start: car,
            path,
            s_px: 0.0,
            staged: false,
            params: *params,
            idle_steps: 0,
        });
    }
    let plan = plan.unwrap_or_else(|| unreachable!());
    let total = plan.path.length_px();
    let remaining = (total - plan.s_px).max(0.0);
    // The path is done but the goal is not reached: start over from the plan phase (another
    // face may fix the residual error far sooner than this face's loop).
    if remaining < 0.5 && (steps > 0 || plan.staged) {
        return Step::Goto(Phase::Plan);
    }
    // Nominal centre-of-gravity advance per step at the current moment arm.
    let tau_now = face.tau(t_now.clamp(face.t_lo, face.t_hi));
    // Faster far from the goal, the planner's speed over the final stretch.
    let blend = ((remaining - ctx.cfg.finish_px) / ctx.cfg.finish_px).clamp(0.0, 1.0);
    let speed = ctx.plan_cfg.push_speed_px_s
        + blend * (ctx.cfg.cruise_push_speed_px_s - ctx.plan_cfg.push_speed_px_s).max(0.0);
    let step_nom = speed * dt / (1.0 + tau_now * tau_now / k);
    // Offset wanted at arc length x.
    let t_at =
        |x: f64| face.t_for_tau(plan.path.curvature_at((x + 0.5).min(total - 1e-6).max(0.0)) * k);
    // Quantise the advance so that the goal is reached exactly at a step end, once no more
    // slides lie ahead.
    let slides_ahead = (t_at(plan.s_px) - t_now).abs() > 2.0
        || plan
            .path
            .arcs
            .iter()
            .scan(0.0, |acc, seg| {
                *acc += seg.length_px;
                Some(*acc)
            })
            .any(|end| {
                end > plan.s_px + 1.0
                    && end < total - 1.0
                    && (t_at(end - 0.6) - t_at(end + 0.6)).abs() > 2.0
            });
    let n_steps = (remaining / step_nom).ceil().max(1.0);
    let step_len = if slides_ahead {
        step_nom
    } else {
        remaining / n_steps
    };
    // Reference poses and disc offsets for the horizon.
    let h = ctx.cfg.horizon.clamp(1, MAX_HORIZON);
    let mut refs = Vec::with_capacity(h);
    let mut t_refs = Vec::with_capacity(h);
    let (mut x, mut t) = (plan.s_px, t_now);
    // The disc cannot jump to full speed: ramp the reference up from its speed along the push.
    let dir_now = rotate(face.heading_body, s.pose[2]);
    let v_push = dot(s.pusher.v, dir_now).max(0.0);
    let arm = 1.0 + tau_now * tau_now / k;
    for i in 0..h {
        let ramp = (v_push + ctx.cfg.ramp_px_s_per_step * (i as f64 + 1.0)) * dt / arm;
        let step_len = step_len.min(ramp);
        let want = t_at(x);
        let off = want - t;
        let slide = ctx.cfg.slide_per_step_px;
        let adv = if off.abs() > slide {
            t += slide * off.signum();
            step_len * ctx.cfg.push_while_sliding
        } else {
            t = want;
            step_len * (1.0 - (1.0 - ctx.cfg.push_while_sliding) * off.abs() / slide)
        };
        x = (x + adv).min(total);
        refs.push(planner::block_pose(
            params,
            plan.path.sample(plan.start, x),
            face,
        ));
        t_refs.push(t);
    }
    // Kinematic first guess: the disc where the reference wants it.
    let mut acts = Vec::with_capacity(h);
    let mut prev = s.pusher.p;
    for i in 0..h {
        let disc = to_world(refs[i], face.disc_center(t_refs[i], r, -ctx.cfg.press_px));
        let a = if i == 0 {
            clamp_to_box(
                ctx.model.pusher.action_for(
                    s.pusher,
                    disc,
                    scale(sub(disc, prev), 1.0 / dt),
                    0.002,
                ),
                ctx.action_bounds,
            )
        } else {
            add(disc, scale(sub(disc, prev), 2.0))
        };
        acts.push(a);
        prev = disc;
    }
    let final_now = remaining <= step_len + 1e-6 && !slides_ahead && !plan.staged;
    let new_s = plan.s_px;
    *phase = Phase::Push {
        face: face_idx,
        plan: Some(FollowPlan {
            s_px: new_s,
            ..plan
        }),
        steps: steps + 1,
    };
    if final_now {
        return Step::Act(final_step(ctx, s, acts[0]));
    }
    if ctx.cfg.horizon > 0 {
        let problem = Problem {
            model: ctx.model,
            start: *s,
            refs: &refs,
            face: Some((face, &t_refs)),
            w: ctx.cfg.track,
            bounds: ctx.action_bounds,
        };
        let before = acts.clone();
        let cost = problem.solve(&mut acts, ctx.cfg.track_iterations);
        // Never trade the contact for a cheaper-looking miss: if the guess keeps the disc on
        // the block after the first step and the solution does not, keep the guess.
        let gap_after = |a: Point| ctx.model.gap(&ctx.model.step(s, a).0);
        if gap_after(acts[0]) > 1.0 && gap_after(before[0]) <= 1.0 {
            acts = before.clone();
        }
        if ctx.debug {
            eprintln!(
                "  mpc t_now {t_now:.1} t_refs {t_refs:.1?} refs {refs:.1?} guess {before:.1?} -> {acts:.1?} cost {cost:.2}"
            );
        }
    }
    Step::Act(acts[0])
}

/// The action near `a0` whose modelled outcome covers the goal best.
fn final_step(ctx: &Context, s: &ModelState, a0: Point) -> Point {
    let score = |a: Point| {
        let (n, _) = ctx.model.step(s, a);
        planner::pose_coverage(ctx.shape, n.pose, ctx.goal_pieces)
    };
    let mut best = (score(a0), a0);
    for span in [8.0, 3.0, 1.0] {
        let c = best.1;
        for i in -2..=2 {
            for j in -2..=2 {
                if i == 0 && j == 0 {
                    continue;
                }
                let a = [c[0] + span * i as f64 / 2.0, c[1] + span * j as f64 / 2.0];
                let a = clamp_to_box(a, ctx.action_bounds);
                let sc = score(a);
                if sc > best.0 {
                    best = (sc, a);
                }
            }
        }
    }
    best.1
}
