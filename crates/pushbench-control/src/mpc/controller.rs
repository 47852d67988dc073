//! The MPC controller: episode setup from the spec, the plan–approach–push cycle, replanning
//! after every push from the observed state.

use pushbench_planar::pusher::{PusherModel, PusherState};
use pushbench_sim::physics::{PhysicsWorld, WorldParts};
use pushbench_sim::spec::{TaskSpec, Visibility};

use super::approach::ApproachGraph;
use super::body::Block;
use super::candidates::{self, Candidate};
use super::executor::{ExecParams, PathFollower, PushCtx, PushState, push_action};
use super::planner::{Plan, PlanParams, Scene};
use super::pusher::PusherTracker;
use super::recovery::ProgressMonitor;
use super::rollout::GoalCheck;
use super::sampler::SamplerCtx;
use super::touches::ContactSet;
use crate::controller::{Action, ControlError, Controller, Observation};
use crate::model::identify::pusher_gains::DRIVE_REFITS_AT;
use crate::model::identify::{InertiaId, PusherId};
use crate::model::shape::BlockShape;
use pushbench_planar::geometry::{Point, clamp_to_box, dist, rotate, sub, to_body};
use pushbench_planar::push_model::Inertia;
use pushbench_planar::symmetry::equivalent_pose;

/// Twin control steps one `act` may simulate in all (plan verification plus escapes): a
/// deterministic cap on planning time (a twin step costs 5–25 µs).
pub const TWIN_STEP_BUDGET: u32 = 600;

/// How close to the end of its approach path an overdue pusher may start its push, px.
pub const APPROACH_SETTLED_PX: f64 = 3.0;

/// Tunables of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MpcConfig {
    /// Executor limits.
    pub exec: ExecParams,
    /// Planner search and cost model.
    pub plan: PlanParams,
    /// Plans verified in the twin per replan.
    pub twin_candidates: usize,
    /// Print a line per plan to stderr.
    pub verbose: bool,
}

/// The receding-horizon MPC controller over push primitives.
pub struct MpcController {
    cfg: MpcConfig,
    ep: Option<Episode>,
}

impl Default for MpcController {
    fn default() -> Self {
        MpcController::new()
    }
}

impl MpcController {
    /// A controller with the default configuration.
    pub fn new() -> MpcController {
        MpcController::with_config(MpcConfig {
            twin_candidates: 4,
            ..MpcConfig::default()
        })
    }

    /// A controller with a given configuration.
    pub fn with_config(cfg: MpcConfig) -> MpcController {
        MpcController { cfg, ep: None }
    }

    /// The controller's current estimate of the block's CoG and ρ² (None before reset): the
    /// spec's values under `full`, identified online under `shape`.
    pub fn inertia_estimate(&self) -> Option<Inertia> {
        self.ep.as_ref().map(|e| e.inertia_id.estimate())
    }

    /// The mass distribution the planner uses now (None before reset).
    pub fn inertia_in_use(&self) -> Option<Inertia> {
        self.ep.as_ref().map(|e| e.inertia)
    }

    /// The pusher model the controller uses now (None before reset).
    pub fn pusher_model(&self) -> Option<PusherModel> {
        self.ep.as_ref().map(|e| e.twin.pusher)
    }

    /// What the controller is doing now (`plan`, `approach`, `push`), for traces.
    pub fn phase_name(&self) -> &'static str {
        match self.ep.as_ref().map(|e| &e.phase) {
            None => "idle",
            Some(Phase::Plan) => "plan",
            Some(Phase::Approach { .. }) => "approach",
            Some(Phase::Push { .. }) => "push",
            Some(Phase::Sweep { .. }) => "sweep",
        }
    }
}

/// What the controller is doing.
#[derive(Debug, Clone)]
enum Phase {
    /// Needs a plan.
    Plan,
    /// Going to a contact.
    Approach {
        follower: PathFollower,
        push: PushState,
        /// Block pose the path was planned for (the block should not move meanwhile).
        planned_pose: [f64; 3],
        /// Steps spent approaching.
        steps: u32,
    },
    /// Pushing.
    Push { push: PushState },
    /// Following a sweep found by the sampler, for a number of steps.
    Sweep {
        follower: PathFollower,
        steps_left: u32,
    },
}

/// Everything built for one episode.
struct Episode {
    block: Block,
    contacts: ContactSet,
    graph: ApproachGraph,
    cands: Vec<Candidate>,
    inertia: Inertia,
    /// The twin's make-up; its pusher drive is the controller's model of the real one.
    twin: WorldParts,
    goal: [f64; 3],
    goal_pieces: Vec<Vec<Point>>,
    threshold: f64,
    strict: bool,
    tolerance_px: f64,
    radius_px: f64,
    arena: [f64; 4],
    tracker: Option<PusherTracker>,
    /// See [`crate::pusher::tracking_tolerance_px`], px.
    tracking_tolerance_px: f64,
    phase: Phase,
    steps: u32,
    /// The spec gave the PD gains (else they are identified).
    gains_given: bool,
    /// Whether the drive's latency is identified (planar worlds; see the contact
    /// controller's field of the same name).
    fit_latency: bool,
    /// The spec gave mass, moment and CoG (else they are identified).
    inertia_given: bool,
    pusher_id: PusherId,
    inertia_id: InertiaId,
    last_state: Option<[f64; 5]>,
    monitor: ProgressMonitor,
}

impl Controller for MpcController {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        self.ep = None;
        crate::controller::check_spec(spec)?;
        self.ep = Some(Episode::new(spec)?);
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        let cfg = self.cfg;
        let ep = self.ep.as_mut().ok_or(ControlError::NotReset)?;
        let state = match obs {
            Observation::State(s) => *s,
            Observation::Pixels(_) => return Err(ControlError::WrongObservation("vision")),
        };
        crate::controller::check_state(&state)?;
        ep.act(state, &cfg)
    }
}

/// Pose error (px) at which coverage falls to the success threshold, a conservative
/// percentile over perturbation directions in (x, y, ρθ).
fn calibrate_tolerance(block: &Block, goal: [f64; 3], goal_pieces: &[Vec<Point>], thr: f64) -> f64 {
    let rho = block.metric_rho2_px2().sqrt();
    let mut tols = Vec::new();
    let n = 24;
    for k in 0..n {
        // Fibonacci sphere directions.
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = k as f64 * 2.399_963_229_728_653;
        let u = [r * phi.cos(), r * phi.sin(), z];
        let at = |d: f64| {
            let th = u[2] * d / rho;
            // Rotate about the centroid, then shift.
            let c = block.centroid_world(goal);
            let off = rotate(block.centroid, goal[2] + th);
            let o = sub([c[0] + u[0] * d, c[1] + u[1] * d], off);
            block.coverage([o[0], o[1], goal[2] + th], goal_pieces)
        };
        let (mut lo, mut hi) = (0.0, 60.0);
        for _ in 0..18 {
            let m = 0.5 * (lo + hi);
            if at(m) >= thr { lo = m } else { hi = m }
        }
        tols.push(lo);
    }
    tols.sort_by(f64::total_cmp);
    tols[n / 5]
}

impl Episode {
    fn new(spec: &TaskSpec) -> Result<Episode, ControlError> {
        if spec.visibility == Visibility::Blind {
            return Err(ControlError::MissingSpec(
                "the block's shape (visibility blind)",
            ));
        }
        let shape = spec
            .shape
            .as_ref()
            .ok_or(ControlError::MissingSpec("the block's shape"))?;
        let radius_px = spec
            .pusher_radius
            .ok_or(ControlError::MissingSpec("the pusher radius"))?;
        let finite = |v: &[[f64; 2]]| v.iter().flatten().all(|x| x.is_finite());
        if shape.exterior.len() < 3
            || shape.pieces.is_empty()
            || !finite(&shape.exterior)
            || shape.pieces.iter().any(|p| p.len() < 3 || !finite(p))
            || shape.holes.iter().any(|h| h.len() < 3 || !finite(h))
            || !(radius_px.is_finite() && radius_px > 0.0)
            || spec.goal.iter().any(|v| !v.is_finite())
        {
            return Err(ControlError::Invalid(
                "malformed shape in the task spec".into(),
            ));
        }
        let block = Block::new(BlockShape::from_spec(shape)?);
        let uniform = Inertia {
            cog: block.centroid,
            inertia_ratio_px2: block.rho2_area_px2,
        };
        // Uniform density is the prior; the spec's values win when given.
        let mass = spec
            .mass
            .filter(|m| m.is_finite() && *m > 0.0)
            .unwrap_or(1.0);
        let moment = spec
            .moment
            .filter(|m| m.is_finite() && *m > 0.0)
            .unwrap_or(mass * block.rho2_area_px2);
        let cog = spec
            .center_of_gravity
            .filter(|c| c.iter().all(|v| v.is_finite()))
            .unwrap_or(block.centroid);
        let inertia = Inertia {
            cog,
            inertia_ratio_px2: moment / mass,
        };
        let contacts = ContactSet::new(block.polygon(), radius_px);
        let graph = ApproachGraph::new(block.polygon(), &contacts, radius_px);
        let cands = candidates::select(&contacts, &inertia, radius_px);
        let goal_pieces = block.world_pieces(spec.goal);
        let threshold = spec.success_coverage;
        let strict = spec.task == "push-t";
        let tolerance_px = calibrate_tolerance(&block, spec.goal, &goal_pieces, threshold);
        let mut twin = WorldParts::in_arena(
            shape.pieces.clone(),
            mass,
            moment,
            cog,
            crate::pusher::from_spec(spec, radius_px),
        );
        if spec.embodiment.is_none() {
            // A planar world's stated friction and sliding are the twin's too (a perturbed
            // world under `full`; gym_pusht's are 0). An arm's contacts are MuJoCo's, which
            // the planar twin does not copy.
            twin.pusher_friction = spec
                .friction
                .filter(|m| m.is_finite() && *m > 0.0)
                .unwrap_or(0.0);
            if let Some(tau) = spec.block_damping_tau.filter(|t| t.is_finite() && *t > 0.0) {
                twin.damping = (-1.0 / tau).exp();
            }
        }
        Ok(Episode {
            block,
            contacts,
            graph,
            cands,
            inertia,
            twin,
            goal: spec.goal,
            goal_pieces,
            threshold,
            strict,
            tolerance_px,
            radius_px,
            arena: spec.arena,
            tracker: None,
            tracking_tolerance_px: crate::pusher::tracking_tolerance_px(spec),
            phase: Phase::Plan,
            steps: 0,
            gains_given: spec.pd_gains.is_some() && spec.dt.is_some() && spec.substeps.is_some(),
            fit_latency: spec.embodiment.is_none(),
            inertia_given: spec.moment.is_some() && spec.center_of_gravity.is_some(),
            pusher_id: PusherId::default(),
            inertia_id: InertiaId::new(uniform),
            last_state: None,
            monitor: ProgressMonitor::default(),
        })
    }

    fn distance2(&self) -> impl Fn([f64; 3], [f64; 3]) -> f64 + '_ {
        |a, b| self.block.pose_distance2(a, b)
    }

    fn act(&mut self, state: [f64; 5], cfg: &MpcConfig) -> Result<Action, ControlError> {
        let pusher = [state[0], state[1]];
        let pose = [state[2], state[3], state[4]];
        self.pusher_id.observe(pusher);
        match self.tracker.as_mut() {
            Some(t) => t.observe(pusher, &self.twin.pusher),
            None => self.tracker = Some(PusherTracker::new(pusher, self.tracking_tolerance_px)),
        }
        self.identify(state);
        self.adopt_inertia();
        let (p, v) = {
            let t = self.tracker.as_ref().ok_or(ControlError::NotReset)?;
            (t.position, t.velocity)
        };
        // Under latency the action sent now is applied after those still in flight: plan
        // from the state the twin says they will make.
        let in_flight = self.pusher_id.in_flight();
        let (pose, p, v) = if in_flight.is_empty() {
            (pose, p, v)
        } else {
            let mut ahead = PhysicsWorld::build(&self.twin, pose, PusherState { p, v });
            for &target in &in_flight {
                ahead.step(target);
            }
            let s = ahead.pusher();
            (ahead.block_pose(), s.p, s.v)
        };
        let mut action = None;
        for _ in 0..3 {
            let phase = std::mem::replace(&mut self.phase, Phase::Plan);
            match phase {
                Phase::Plan => {
                    self.phase = self.plan(pose, p, v, cfg);
                    if matches!(self.phase, Phase::Sweep { .. }) {
                        self.monitor.reset();
                    }
                    if matches!(self.phase, Phase::Plan) {
                        // Nothing feasible from here: back off and plan again next step.
                        action = Some(super::recovery::back_off(
                            self.block.polygon(),
                            pose,
                            p,
                            self.radius_px,
                            8.0,
                        ));
                        break;
                    }
                }
                Phase::Approach {
                    mut follower,
                    push,
                    planned_pose,
                    steps,
                } => {
                    let end = *follower.points.last().unwrap_or(&p);
                    let expected_steps = follower.length_px() / follower.v_max_px.max(1.0);
                    // At the contact: within 1 px, or within a few px once the path is
                    // overdue (a perceived pusher position jitters by a pixel or so from
                    // frame to frame and may never settle within 1 px).
                    let arrived = dist(p, end) < 1.0
                        || (dist(p, end) < APPROACH_SETTLED_PX
                            && f64::from(steps) > expected_steps + 5.0);
                    if follower.finished() && arrived {
                        self.phase = Phase::Push { push };
                        continue;
                    }
                    // The path is only valid for the pose it was planned for, and should
                    // take about its length over the speed: otherwise plan again.
                    let moved = self.block.pose_distance2(pose, planned_pose) > 1.0;
                    let late = f64::from(steps) > expected_steps + 30.0;
                    if moved || late {
                        self.phase = Phase::Plan;
                        continue;
                    }
                    action = Some(follower.action(p, v, &self.twin.pusher, &cfg.exec));
                    self.phase = Phase::Approach {
                        follower,
                        push,
                        planned_pose,
                        steps: steps + 1,
                    };
                    break;
                }
                Phase::Sweep {
                    mut follower,
                    steps_left,
                } => {
                    if steps_left == 0 || follower.finished() {
                        continue;
                    }
                    let mut prm = cfg.exec;
                    prm.free_accel_px = 3.0;
                    action = Some(follower.action(p, v, &self.twin.pusher, &prm));
                    self.phase = Phase::Sweep {
                        follower,
                        steps_left: steps_left - 1,
                    };
                    break;
                }
                Phase::Push { mut push } => {
                    let d2 = self.distance2();
                    let ctx = PushCtx {
                        contacts: &self.contacts,
                        inertia: self.inertia,
                        model: &self.twin.pusher,
                        prm: &cfg.exec,
                        distance2: &d2,
                    };
                    let a = push_action(&ctx, &mut push, pose, p, v);
                    action = Some(a);
                    drop(d2);
                    if push.done {
                        let err = self.block.pose_error2(pose, self.goal).0.sqrt();
                        self.monitor.record(err, push.contact);
                    }
                    self.phase = if push.done {
                        Phase::Plan
                    } else {
                        Phase::Push { push }
                    };
                    break;
                }
            }
        }
        let a = clamp_to_box(action.unwrap_or(p), self.arena);
        let applied = in_flight.first().copied().unwrap_or(a);
        if let Some(t) = self.tracker.as_mut() {
            t.act(applied, &self.twin.pusher);
        }
        self.pusher_id.act(a);
        self.last_state = Some(state);
        self.steps += 1;
        Ok(a)
    }

    /// Online identification (see [`crate::model::identify`]): refits the pusher gains when the
    /// pusher model stops predicting the observed positions, and feeds clean single-contact
    /// steps to the mass-distribution estimate, which replaces the uniform-density prior
    /// between pushes when the spec withheld mass, moment and CoG.
    fn identify(&mut self, state: [f64; 5]) {
        let in_sync = self.tracker.as_ref().is_none_or(|t| t.in_sync);
        if !in_sync && self.fit_latency && DRIVE_REFITS_AT.contains(&self.steps) {
            // The latency (never stated) and, where withheld, the gains.
            let fitted = self
                .pusher_id
                .fit_delay(&self.twin.pusher, !self.gains_given);
            if self.pusher_id.replay_error(&fitted) < self.pusher_id.replay_error(&self.twin.pusher)
            {
                self.twin.pusher = fitted;
            }
            let v = self.pusher_id.velocity(&self.twin.pusher);
            if let Some(t) = self.tracker.as_mut() {
                t.velocity = v;
            }
        }
        if !in_sync && !self.gains_given && self.pusher_id.len() >= 2 {
            let fit = self.pusher_id.fit(&self.twin.pusher);
            if self.pusher_id.replay_error(&fit) < self.pusher_id.replay_error(&self.twin.pusher) {
                self.twin.pusher = fit;
                let v = self.pusher_id.velocity(&self.twin.pusher);
                if let Some(t) = self.tracker.as_mut() {
                    t.velocity = v;
                }
            }
        }
        let Some(prev) = self.last_state else { return };
        let before = [prev[2], prev[3], prev[4]];
        let after = [state[2], state[3], state[4]];
        let hull_ok = |pose| super::planner::block_in_arena(&self.block.shape.hull, pose, 3.0);
        if !hull_ok(before) || !hull_ok(after) {
            return;
        }
        let b0 = to_body(before, [prev[0], prev[1]]);
        let b1 = to_body(after, [state[0], state[1]]);
        let poly = self.block.polygon();
        let touching = |b| poly.signed_distance(b) < self.radius_px + 0.3;
        if !touching(b0) || !touching(b1) {
            return;
        }
        let mid = [0.5 * (b0[0] + b1[0]), 0.5 * (b0[1] + b1[1])];
        let ring = poly.region(mid).unwrap_or(0);
        let Some(k) = self.contacts.nearest(mid, ring) else {
            return;
        };
        let c = self.contacts.all[k];
        let clean = c.corner_rad == 0.0
            && c.vertex_px >= 2.0
            && c.clearance_px >= self.radius_px + 3.0
            && dist(c.center, mid) < 2.5;
        if clean {
            let q = poly.closest(mid).point;
            self.inertia_id.add_step(before, after, q, c.normal);
        }
    }

    /// Adopts the identified mass distribution (between pushes, when the spec withheld it).
    fn adopt_inertia(&mut self) {
        if self.inertia_given {
            return;
        }
        let est = self.inertia_id.estimate();
        if est != self.inertia {
            self.inertia = est;
            candidates::reweigh(&mut self.cands, &self.contacts, &self.inertia);
            self.twin.center_of_gravity = est.cog;
            self.twin.moment = est.inertia_ratio_px2 * self.twin.mass;
        }
    }

    /// Finds a safe approach to `contact` and rolls the approach and the push toward
    /// `target` out in a fresh twin.
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        pose: [f64; 3],
        p: Point,
        v: Point,
        contact: usize,
        target: [f64; 3],
        planned_px: f64,
        src: &super::approach::Sources,
        ctx: &PushCtx<'_>,
        check: &GoalCheck<'_>,
        cfg: &MpcConfig,
    ) -> Option<(super::approach::Path, super::rollout::Outcome)> {
        let c = self.contacts.all[contact];
        let mut path = self.graph.path_to(src, contact, pose, c.center)?;
        let f = cfg.exec.free_speed_px;
        path.speed_px = super::approach::safe_speed(
            &path.points,
            self.block.polygon(),
            pose,
            self.radius_px,
            p,
            v,
            &self.twin.pusher,
            &cfg.exec,
            &[f, 0.6 * f, 0.35 * f, 0.2 * f],
        )?;
        let push = PushState::new(contact, target, planned_px);
        let out = super::rollout::run(
            &self.twin,
            ctx,
            self.arena,
            pose,
            p,
            v,
            Some((&path.points, path.speed_px)),
            push,
            Some(check),
            200,
        );
        Some((path, out))
    }

    /// Asks the sampler for a sweep that improves on the pose error `now_err` (px).
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        &self,
        pose: [f64; 3],
        p: Point,
        v: Point,
        now_err: f64,
        check: &GoalCheck<'_>,
        cfg: &MpcConfig,
        used_steps: u32,
    ) -> Option<Phase> {
        let ctx = SamplerCtx {
            block: &self.block,
            twin: &self.twin,
            exec: &cfg.exec,
            check,
            arena: self.arena,
        };
        let seed = u64::from(self.steps).wrapping_mul(0x9E37_79B9) ^ self.monitor.pushes() as u64;
        let budget = TWIN_STEP_BUDGET.saturating_sub(used_steps);
        let sw = super::sampler::search(&ctx, pose, p, v, 12, 2, seed, budget)?;
        if cfg.verbose {
            eprintln!(
                "step {} sweep: best error {:.1} px (now {:.1}) in {} steps, success {}",
                self.steps, sw.best_error_px, now_err, sw.steps, sw.success
            );
        }
        if !(sw.success || sw.best_error_px < super::recovery::progress_target(now_err)) {
            return None;
        }
        Some(Phase::Sweep {
            follower: PathFollower::new(sw.points, super::sampler::SWEEP_SPEED_PX),
            steps_left: sw.steps,
        })
    }

    /// Plans from the observed state; returns the phase to enter.
    fn plan(&self, pose: [f64; 3], p: Point, v: Point, cfg: &MpcConfig) -> Phase {
        let body_p = to_body(pose, p);
        let clear = self.block.polygon().signed_distance(body_p) - self.radius_px;
        let src =
            self.graph
                .distances_from(self.block.polygon(), body_p, pose, clear + self.radius_px);
        let scene = Scene {
            block: &self.block,
            contacts: &self.contacts,
            graph: &self.graph,
            cands: &self.cands,
            inertia: self.inertia,
            goal: self.goal,
            tolerance_px: self.tolerance_px,
            radius_px: self.radius_px,
            exec: &cfg.exec,
            prm: &cfg.plan,
        };
        let t0 = std::time::Instant::now();
        let plans = scene.plan(
            &self.block.shape.hull,
            pose,
            &src,
            2 * cfg.twin_candidates.max(1),
        );
        if cfg.verbose {
            eprintln!(
                "plan at step {}: {} plans, reachable nodes {}, search {:.1} ms",
                self.steps,
                plans.len(),
                src.paths.dist_px.iter().filter(|d| d.is_finite()).count(),
                t0.elapsed().as_secs_f64() * 1e3
            );
        }
        let d2 = self.distance2();
        let ctx = PushCtx {
            contacts: &self.contacts,
            inertia: self.inertia,
            model: &self.twin.pusher,
            prm: &cfg.exec,
            distance2: &d2,
        };
        let check = GoalCheck {
            block: &self.block,
            goal_pieces: &self.goal_pieces,
            goal: self.goal,
            threshold: self.threshold,
            strict: self.strict,
            near_px: 2.5 * self.tolerance_px,
        };
        let mut best: Option<(f64, Plan, super::approach::Path, f64)> = None;
        let now_err = self.block.pose_error2(pose, self.goal).0.sqrt();
        let now_cov = check.coverage(pose);
        let lam = cfg.plan.push_cost_steps;
        let mut used_steps = 0u32;
        for (verified, plan) in plans.into_iter().enumerate() {
            // The second half of the list is a reserve, used only while nothing verified
            // makes progress (and the twin budget lasts).
            if verified >= cfg.twin_candidates.max(1)
                && (best.is_some() || used_steps > TWIN_STEP_BUDGET / 2)
            {
                break;
            }
            let target1 = match plan.second {
                Some(_) => plan.first.end,
                None => equivalent_pose(self.goal, &self.block.symmetries[plan.equivalent]),
            };
            let Some((path, out)) = self.simulate(
                pose,
                p,
                v,
                plan.first.contact,
                target1,
                plan.first.ell_px,
                &src,
                &ctx,
                &check,
                cfg,
            ) else {
                continue;
            };
            used_steps += out.steps;
            let mut cost = if let Some(s) = out.success_step {
                f64::from(s) + lam
            } else {
                f64::from(out.steps) + lam + 2.0 * out.approach_disturbance_px
            };
            let mut second_out = None;
            let mut end_err = 0.0;
            if out.success_step.is_none() {
                match plan.second {
                    None => {
                        let d = self.block.pose_error2(out.end_pose, self.goal).0.sqrt();
                        cost += scene.final_penalty(d);
                        end_err = d;
                    }
                    Some(second) => {
                        // Roll the second push out from where the twin left the first.
                        let g = equivalent_pose(self.goal, &self.block.symmetries[plan.equivalent]);
                        let bp = to_body(out.end_pose, out.pusher);
                        let clear2 = self.block.polygon().signed_distance(bp);
                        let src2 = self.graph.distances_from(
                            self.block.polygon(),
                            bp,
                            out.end_pose,
                            clear2,
                        );
                        let sim2 = self.simulate(
                            out.end_pose,
                            out.pusher,
                            out.pusher_vel,
                            second.contact,
                            g,
                            second.ell_px,
                            &src2,
                            &ctx,
                            &check,
                            cfg,
                        );
                        match sim2 {
                            Some((_, o2)) => {
                                used_steps += o2.steps;
                                cost += lam;
                                if let Some(s) = o2.success_step {
                                    cost += f64::from(s);
                                } else {
                                    let d = self.block.pose_error2(o2.end_pose, self.goal).0.sqrt();
                                    cost += f64::from(o2.steps)
                                        + 2.0 * o2.approach_disturbance_px
                                        + scene.final_penalty(d);
                                    end_err = d;
                                }
                                second_out = Some(o2);
                            }
                            None => {
                                cost += 2.0 * lam + 60.0;
                                end_err = self.block.pose_error2(out.end_pose, self.goal).0.sqrt();
                            }
                        }
                    }
                }
            }
            if cfg.verbose {
                eprintln!(
                    "  cand contact {} ell {:.0} second {:?} model cost {:.1} res {:.1} -> twin cost {:.1} steps {} succ {:?} cov {:.3} end {:?} second {:?}",
                    plan.first.contact,
                    plan.first.ell_px,
                    plan.second.map(|s| (s.contact, s.ell_px.round())),
                    plan.cost,
                    plan.residual_px,
                    cost,
                    out.steps,
                    out.success_step,
                    out.coverage,
                    out.end_pose,
                    second_out
                        .as_ref()
                        .map(|o| (o.steps, o.success_step, o.coverage, o.end_pose))
                );
            }
            // A plan that would not reduce the error is no plan (it only costs a push).
            let progress = out.success_step.is_some()
                || second_out
                    .as_ref()
                    .is_some_and(|o| o.success_step.is_some())
                || end_err < super::recovery::progress_target(now_err)
                || out.coverage > now_cov + 0.005
                || second_out
                    .as_ref()
                    .is_some_and(|o| o.coverage > now_cov + 0.005);
            if progress && best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, plan, path, end_err));
            }
        }
        let stuck = best.is_none();
        if (stuck || self.monitor.livelocked())
            && let Some(phase) = self.sweep(pose, p, v, now_err, &check, cfg, used_steps)
        {
            return phase;
        }
        let Some((cost, plan, path, _)) = best else {
            return Phase::Plan;
        };
        if cfg.verbose {
            eprintln!(
                "step {} plan ({:.1} ms): contact {} ell {:.0} two={} cost {:.1} err {:.1}px",
                self.steps,
                t0.elapsed().as_secs_f64() * 1e3,
                plan.first.contact,
                plan.first.ell_px,
                plan.second.is_some(),
                cost,
                self.block.pose_error2(pose, self.goal).0.sqrt()
            );
        }
        let target = match plan.second {
            Some(_) => plan.first.end,
            None => equivalent_pose(self.goal, &self.block.symmetries[plan.equivalent]),
        };
        let push = PushState::new(plan.first.contact, target, plan.first.ell_px);
        Phase::Approach {
            follower: PathFollower::new(path.points, path.speed_px),
            push,
            planned_pose: pose,
            steps: 0,
        }
    }
}
