//! The adapter's state machine: select a contact and its Dubins path
//! (`engine/selection.rs`), approach it without touching the block, then push along the path
//! (`engine/tracking.rs`: probes that identify μ first, then the method's stabiliser, each command
//! converted into a pusher target); re-engage when the contact stops working or the path ends
//! short of the goal. A pusher that starts inside the letter's outline (in a hole) escapes
//! through the nearest outer edge first.

use pushbench_planar::pusher::{PusherModel, PusherState};
use pushbench_sim::geometry::Point;
use pushbench_sim::spec::TaskSpec;

use super::approach::Route;
use super::arena::Arena;
use super::config::AdapterConfig;
use super::frame::ComFrameShape;
use super::goal::GoalSet;
use super::identify::Probe;
use super::sites::{ContactSite, contact_sites};
use crate::ControlError;
use crate::dubins::algorithm::{DubinsPath, FlatPushing, Stabilizer};
use pushbench_planar::geometry::{Pose, norm_hypot, sub, to_body, to_world, wrap_angle};
use pushbench_planar::polygon::closest_on_segment;

mod selection;
mod tracking;

/// Carrot acceleration along an approach route, px per step².
const APPROACH_ACCEL_PX: f64 = 6.0;
/// Steps an approach may take beyond its length at 5 px per step.
const APPROACH_STEPS_BASE: f64 = 20.0;
/// Largest number of phase changes within one control step.
const MAX_TRANSITIONS: usize = 6;

/// One engagement: a contact site, the goal it drives to, its flat model and planned path.
#[derive(Debug, Clone)]
struct Engagement {
    site: usize,
    goal: Pose,
    flat: FlatPushing,
    path: DubinsPath,
}

/// Progress along the current path (and the probes of a fresh engagement).
#[derive(Debug, Clone, Default)]
struct Progress {
    s_px: f64,
    steps: u32,
    lost_steps: u32,
    slip_steps: u32,
    stall_steps: u32,
    /// Probes taken so far when this engagement identifies μ; `None` when it does not.
    probes: Option<Vec<Probe>>,
    /// The command and pose of the step in flight, when it is a probe.
    pending: Option<(f64, Pose)>,
}

impl Progress {
    fn probing() -> Progress {
        Progress {
            probes: Some(Vec::new()),
            ..Progress::default()
        }
    }
}

#[derive(Debug, Clone)]
enum Phase {
    Select,
    Approach(Engagement, Route),
    Track(Engagement, Progress),
    Escape(Point),
}

enum Next {
    Act(Point, Phase),
    Go(Phase),
}

/// The benchmark adapter around the unchanged method.
#[derive(Debug, Clone)]
pub struct Adapter {
    cfg: AdapterConfig,
    shape: ComFrameShape,
    sites: Vec<ContactSite>,
    goals: GoalSet,
    model: PusherModel,
    radius_px: f64,
    arena: Arena,
    stab: Stabilizer,
    /// Identified cone gain per site (`None` until probed).
    gain: Vec<Option<f64>>,
    failures: Vec<u32>,
    phase: Phase,
    /// Previous step: pusher position, its velocity, the action sent (px, px/s, px).
    last: Option<(Point, Point, Point)>,
    /// Block velocity carried into this step by the world's last contact solve (see
    /// [`StepModel::simulate`]), predicted from the previous step.
    block_vel: [f64; 3],
    /// Block pose at the previous step.
    last_pose: Pose,
    theta: Option<f64>,
    seen: (Point, Pose),
}

impl Adapter {
    /// Builds the adapter for one episode from the task specification.
    pub fn new(cfg: AdapterConfig, spec: &TaskSpec) -> Result<Adapter, ControlError> {
        let shape = ComFrameShape::from_spec(spec)?;
        let radius_px = spec
            .pusher_radius
            .ok_or(ControlError::MissingSpec("the pusher radius"))?;
        let sites = contact_sites(&shape, radius_px, cfg.min_half_cone_rad);
        if sites.is_empty() {
            return Err(ControlError::Invalid(
                "no corner of the block can be pushed straight".into(),
            ));
        }
        let goals = GoalSet::new(&shape, shape.com_pose(spec.goal));
        let n = sites.len();
        Ok(Adapter {
            stab: Stabilizer {
                length_px: cfg.feedback_length_px,
            },
            model: crate::pusher::from_spec(spec, radius_px),
            arena: Arena { bounds: spec.arena },
            cfg,
            shape,
            sites,
            goals,
            radius_px,
            gain: vec![None; n],
            failures: vec![0; n],
            phase: Phase::Select,
            last: None,
            block_vel: [0.0; 3],
            last_pose: [0.0; 3],
            theta: None,
            seen: ([0.0, 0.0], [0.0, 0.0, 0.0]),
        })
    }

    /// A one-line description of the current phase (for traces and debugging).
    pub fn status(&self) -> String {
        let eng = |e: &Engagement| {
            // The force angle the pusher's position actually sets (if touching the corner).
            let pb = to_body(self.seen.1, self.seen.0);
            let f = sub(self.sites[e.site].point_px, pb);
            let seen = e.flat.angle_of_force(f).to_degrees();
            format!(
                "alpha_seen {seen:6.1} site {} (corner {}) mu {:.3} r {:.1} {} len {:.1}",
                e.site,
                self.sites[e.site].vertex,
                e.flat.contact().mu,
                e.path.radius_px(),
                e.path.word().name(),
                e.path.length_px()
            )
        };
        match &self.phase {
            Phase::Select => "select".into(),
            Phase::Approach(e, r) => format!("approach {} left {:.1}", eng(e), r.remaining_px()),
            Phase::Track(e, g) => format!(
                "{} {} s {:.1} lost {} slip {} stall {}",
                if g.probes.is_some() { "probe" } else { "track" },
                eng(e),
                g.s_px,
                g.lost_steps,
                g.slip_steps,
                g.stall_steps
            ),
            Phase::Escape(t) => format!("escape to {t:?}"),
        }
    }

    /// The cone gain identified by probing at each site so far (`None` where not yet probed).
    pub fn identified_gains(&self) -> &[Option<f64>] {
        &self.gain
    }

    /// The contact sites found on the letter.
    /// The target that best puts the pusher at `p_des` (px) moving at `v_des` (px/s) after one
    /// step, velocity errors weighted by `vel_weight` px per px/step of error.
    fn target(&self, p: Point, v: Point, p_des: Point, v_des: Point, vel_weight: f64) -> Point {
        let w = vel_weight * self.model.step_s();
        self.model
            .action_for(PusherState { p, v }, p_des, v_des, w * w)
    }

    pub fn sites(&self) -> &[ContactSite] {
        &self.sites
    }

    /// The next pusher target for a state observation.
    pub fn act(&mut self, obs: &[f64; 5]) -> Result<Point, ControlError> {
        if obs.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::Invalid(format!(
                "non-finite observation {obs:?}"
            )));
        }
        let p = [obs[0], obs[1]];
        let theta = match self.theta {
            Some(prev) => prev + wrap_angle(obs[4] - prev),
            None => obs[4],
        };
        self.theta = Some(theta);
        let pose = self.shape.com_pose([obs[2], obs[3], theta]);
        self.seen = (p, pose);
        let (v, block_vel) = match self.last {
            Some((pp, pv, pa)) => {
                let st = self
                    .step_model()
                    .simulate(self.last_pose, self.block_vel, pp, pv, pa);
                (st.v, st.block_vel)
            }
            None => ([0.0, 0.0], [0.0; 3]),
        };
        self.block_vel = block_vel;
        let mut action = None;
        for _ in 0..MAX_TRANSITIONS {
            let phase = std::mem::replace(&mut self.phase, Phase::Select);
            match self.advance(phase, p, v, pose) {
                Next::Act(a, next) => {
                    self.phase = next;
                    action = Some(a);
                    break;
                }
                Next::Go(next) => self.phase = next,
            }
        }
        let a = action.unwrap_or_else(|| self.target(p, v, p, [0.0, 0.0], 1.0));
        let a = self.arena.clamp_action(a);
        if !(a[0].is_finite() && a[1].is_finite()) {
            return Err(ControlError::Invalid(
                "the adapter produced a non-finite target".into(),
            ));
        }
        self.last = Some((p, v, a));
        self.last_pose = pose;
        Ok(a)
    }

    fn advance(&mut self, phase: Phase, p: Point, v: Point, pose: Pose) -> Next {
        match phase {
            Phase::Select => self.on_select(p, v, pose),
            Phase::Approach(eng, route) => self.on_approach(eng, route, p, v),
            Phase::Track(eng, prog) => self.on_track(eng, prog, p, v, pose),
            Phase::Escape(target) => self.on_escape(target, p, v, pose),
        }
    }

    // ---- phases -------------------------------------------------------------------------

    fn on_select(&mut self, p: Point, v: Point, pose: Pose) -> Next {
        let pb = to_body(pose, p);
        if self.shape.geometry.inside_exterior(pb)
            && self.shape.geometry.signed_distance_hypot(pb) > -self.radius_px
        {
            // Inside a hole (or deep in the material): leave through the nearest outer edge.
            let c = self.exterior_exit(pb);
            return Next::Go(Phase::Escape(to_world(pose, c)));
        }
        match self.select(p, pose) {
            Some((eng, None)) => Next::Go(Phase::Track(eng, Progress::default())),
            Some((eng, Some(wps))) => Next::Go(Phase::Approach(eng, Route::new(p, wps))),
            None => Next::Act(self.target(p, v, p, [0.0, 0.0], 1.0), Phase::Select),
        }
    }

    fn on_approach(&mut self, eng: Engagement, mut route: Route, p: Point, v: Point) -> Next {
        let step_s = self.model.step_s();
        let at_end = route.remaining_px() < 1e-9 && norm_hypot(sub(route.end(), p)) < 1.0;
        if at_end && norm_hypot(v) * step_s < 1.5 {
            let prog = if self.cfg.probe && self.gain[eng.site].is_none() {
                Progress::probing()
            } else {
                Progress::default()
            };
            return Next::Go(Phase::Track(eng, prog));
        }
        if f64::from(route.steps()) > APPROACH_STEPS_BASE + route.length_px() / 5.0 {
            return Next::Go(Phase::Select);
        }
        let (p_des, next_px) = route.advance(self.cfg.approach_step_px, APPROACH_ACCEL_PX);
        let dir = route.direction();
        let v_des = [dir[0] * next_px / step_s, dir[1] * next_px / step_s];
        Next::Act(
            self.target(p, v, p_des, v_des, 0.2),
            Phase::Approach(eng, route),
        )
    }

    fn on_escape(&mut self, target: Point, p: Point, v: Point, pose: Pose) -> Next {
        let pb = to_body(pose, p);
        if !self.shape.geometry.inside_exterior(pb)
            && self.shape.geometry.signed_distance_hypot(pb) > self.radius_px + 2.0
        {
            return Next::Go(Phase::Select);
        }
        let d = sub(target, p);
        let n = norm_hypot(d);
        let step = 20.0f64.min(n);
        let p_des = if n > 1e-9 {
            [p[0] + d[0] * step / n, p[1] + d[1] * step / n]
        } else {
            p
        };
        Next::Act(
            self.target(p, v, p_des, [0.0, 0.0], 0.5),
            Phase::Escape(target),
        )
    }

    /// A point outside the exterior ring beyond its nearest edge, body frame.
    fn exterior_exit(&self, pb: Point) -> Point {
        let ext = self.shape.geometry.exterior();
        let n = ext.len();
        let mut best = (f64::INFINITY, pb);
        for i in 0..n {
            let (a, b) = (ext[i], ext[(i + 1) % n]);
            let d = sub(b, a);
            let (q, _) = closest_on_segment(pb, a, b);
            let dist = norm_hypot(sub(q, pb));
            if dist < best.0 {
                // Outward normal of a counter-clockwise ring: right of the edge direction.
                let len = (d[0] * d[0] + d[1] * d[1]).max(1e-12).sqrt();
                let out = [d[1] / len, -d[0] / len];
                let k = self.radius_px + 8.0;
                best = (dist, [q[0] + k * out[0], q[1] + k * out[1]]);
            }
        }
        best.1
    }
}
