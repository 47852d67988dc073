//! Turning a plan into actions: following an approach path, and holding a contact while
//! pushing along its arc, both closed-loop on the observed state.
//!
//! Both use the pusher's exact linear dynamics ([`PusherModel::action_for`]) so the disc is
//! where it should be at the end of every step despite the PD lag. While pushing, the
//! executor re-predicts one step of the arc from the *observed* pose and puts the disc on the
//! contact's body point of the predicted pose: a contact held in the body frame, which is
//! what the closed-form arc model assumes, with errors corrected every step. Optionally a
//! small slide along the surface (a neighbouring contact) steers the arc toward the push's
//! target. The same code drives the real environment and the twin rollouts.

use super::touches::ContactSet;
use pushbench_planar::geometry::{Point, add, dist, norm, scale, sub, to_world, unit};
use pushbench_planar::push_model::{
    Inertia, PushTwist, advance, point_rate, point_speed, push_twist,
};
use pushbench_planar::pusher::{PusherModel, PusherState};

/// Speed limits and gains of the executors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExecParams {
    /// Top speed on approach paths, px/step.
    pub free_speed_px: f64,
    /// Acceleration on approach paths, px/step².
    pub free_accel_px: f64,
    /// Top pusher speed while pushing, px/step.
    pub push_speed_px: f64,
    /// Top CoG speed while pushing, px/step.
    pub cog_speed_px: f64,
    /// Depth the disc is commanded into the surface while pushing, px.
    pub press_px: f64,
    /// Whether to steer by sliding to neighbouring clean contacts while pushing (off by
    /// default: replanning after every push already absorbs the errors it would fix).
    pub steer: bool,
}

impl Default for ExecParams {
    fn default() -> Self {
        ExecParams {
            free_speed_px: 30.0,
            free_accel_px: 10.0,
            push_speed_px: 9.0,
            cog_speed_px: 8.0,
            press_px: 0.5,
            steer: false,
        }
    }
}

/// Progress along an approach path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFollower {
    /// Waypoints, world frame, px.
    pub points: Vec<Point>,
    /// Cumulative length at each waypoint, px.
    cum: Vec<f64>,
    /// Reference arc length reached, px.
    pub s_px: f64,
    /// Reference speed, px/step.
    pub v_px: f64,
    /// Top speed, px/step.
    pub v_max_px: f64,
}

impl PathFollower {
    /// Starts following `points` (the first is the pusher's position) at up to `v_max_px`.
    pub fn new(points: Vec<Point>, v_max_px: f64) -> PathFollower {
        let mut cum = vec![0.0];
        for w in points.windows(2) {
            let last = *cum.last().unwrap_or(&0.0);
            cum.push(last + dist(w[0], w[1]));
        }
        PathFollower {
            points,
            cum,
            s_px: 0.0,
            v_px: 0.0,
            v_max_px,
        }
    }

    /// Total length, px.
    pub fn length_px(&self) -> f64 {
        *self.cum.last().unwrap_or(&0.0)
    }

    /// Point and unit direction at arc length `s`.
    fn at(&self, s: f64) -> (Point, Point) {
        let n = self.points.len();
        if n < 2 {
            return (
                self.points.first().copied().unwrap_or([0.0, 0.0]),
                [0.0, 0.0],
            );
        }
        let s = s.clamp(0.0, self.length_px());
        let mut k = 0;
        while k + 2 < n && self.cum[k + 1] < s {
            k += 1;
        }
        let seg = self.cum[k + 1] - self.cum[k];
        let t = if seg > 0.0 {
            (s - self.cum[k]) / seg
        } else {
            1.0
        };
        let d = sub(self.points[k + 1], self.points[k]);
        (add(self.points[k], scale(d, t)), unit(d))
    }

    /// Whether the reference has reached the end.
    pub fn finished(&self) -> bool {
        self.s_px >= self.length_px() - 1e-9
    }

    /// The next action: advances the reference with a trapezoidal speed profile that stops at
    /// the end, then tracks it exactly (position dead-beat, velocity loosely). Whether the
    /// disc clears the letter at this speed is checked beforehand by
    /// [`super::approach::safe_speed`], which slows the whole path down if needed.
    pub fn action(&mut self, p: Point, v: Point, model: &PusherModel, prm: &ExecParams) -> Point {
        let left = (self.length_px() - self.s_px).max(0.0);
        let stop = (2.0 * prm.free_accel_px * left).sqrt();
        self.v_px = (self.v_px + prm.free_accel_px)
            .min(self.v_max_px)
            .min(stop)
            .min(left);
        self.s_px += self.v_px;
        let (p_des, dir) = self.at(self.s_px);
        let step_s = model.step_s();
        let v_des = if self.finished() {
            [0.0, 0.0]
        } else {
            scale(dir, self.v_px / step_s)
        };
        model.action_for(PusherState { p, v }, p_des, v_des, 0.002)
    }
}

/// What a push is for and how it is held.
#[derive(Debug, Clone, PartialEq)]
pub struct PushState {
    /// Contact held (index into `ContactSet::all`).
    pub contact: usize,
    /// Origin pose the push should end at.
    pub target: [f64; 3],
    /// CoG travel the plan expects, px (a cap for the executor: 1.5× this).
    pub planned_px: f64,
    /// CoG travel so far (observed), px.
    pub travelled_px: f64,
    /// Control steps spent pushing.
    pub steps: u32,
    /// Last observed pose (to measure travel).
    pub last_pose: Option<[f64; 3]>,
    /// Set once the executor decided to stop (the next step decelerates).
    pub stopping: bool,
    /// The push is over.
    pub done: bool,
}

impl PushState {
    /// A push of contact `contact` toward `target` over about `planned_px` of CoG travel.
    pub fn new(contact: usize, target: [f64; 3], planned_px: f64) -> PushState {
        PushState {
            contact,
            target,
            planned_px,
            travelled_px: 0.0,
            steps: 0,
            last_pose: None,
            stopping: false,
            done: false,
        }
    }
}

/// Everything the push executor reads.
pub struct PushCtx<'a> {
    /// Feasible contacts.
    pub contacts: &'a ContactSet,
    /// Mass distribution estimate.
    pub inertia: Inertia,
    /// Pusher dynamics.
    pub model: &'a PusherModel,
    /// Limits.
    pub prm: &'a ExecParams,
    /// Distance used to judge progress toward the target, px².
    pub distance2: &'a dyn Fn([f64; 3], [f64; 3]) -> f64,
}

/// Best CoG travel along `tw` from `pose` toward `target` (within `[0, max_px]`) and the
/// distance² left there.
pub fn best_travel(
    ctx: &PushCtx<'_>,
    pose: [f64; 3],
    tw: &PushTwist,
    target: [f64; 3],
    max_px: f64,
) -> (f64, f64) {
    let cog = ctx.inertia.cog;
    let mut best = (0.0, (ctx.distance2)(pose, target));
    let n = 24;
    for k in 1..=n {
        let l = max_px * k as f64 / n as f64;
        let d = (ctx.distance2)(advance(pose, cog, tw, l), target);
        if d < best.1 {
            best = (l, d);
        }
    }
    // Refine around the grid optimum.
    let h0 = max_px / n as f64;
    let (mut lo, mut hi) = ((best.0 - h0).max(0.0), (best.0 + h0).min(max_px));
    for _ in 0..14 {
        let m1 = lo + (hi - lo) / 3.0;
        let m2 = hi - (hi - lo) / 3.0;
        let d1 = (ctx.distance2)(advance(pose, cog, tw, m1), target);
        let d2 = (ctx.distance2)(advance(pose, cog, tw, m2), target);
        if d1 < d2 {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    let l = 0.5 * (lo + hi);
    let d = (ctx.distance2)(advance(pose, cog, tw, l), target);
    if d < best.1 { (l, d) } else { best }
}

/// One push step: returns the action (and updates `st`).
pub fn push_action(
    ctx: &PushCtx<'_>,
    st: &mut PushState,
    pose: [f64; 3],
    p: Point,
    v: Point,
) -> Point {
    if let Some(last) = st.last_pose {
        let d = sub(
            to_world(pose, ctx.inertia.cog),
            to_world(last, ctx.inertia.cog),
        );
        st.travelled_px += norm(d);
    }
    st.last_pose = Some(pose);
    let c = ctx.contacts.all[st.contact];
    let hold = |c: &super::touches::Contact, pose: [f64; 3]| {
        to_world(pose, sub(c.center, scale(c.normal, ctx.prm.press_px)))
    };
    if st.stopping {
        // Back off along the normal at zero speed: ends the contact cleanly.
        st.done = true;
        let out = to_world(pose, add(c.center, scale(c.normal, 6.0)));
        return ctx
            .model
            .action_for(PusherState { p, v }, out, [0.0, 0.0], 0.0);
    }
    st.steps += 1;
    // Steering: the neighbouring contact (reachable by sliding) with the best single arc.
    let mut tw = push_twist(c.point, c.normal, &ctx.inertia);
    let remaining = (st.planned_px * 1.5 - st.travelled_px).max(4.0) + 10.0;
    let (mut ell, mut d2) = best_travel(ctx, pose, &tw, st.target, remaining);
    if ctx.prm.steer {
        let here = st.contact;
        let lo = here.saturating_sub(4);
        let hi = (here + 4).min(ctx.contacts.all.len() - 1);
        for k in lo..=hi {
            let ck = ctx.contacts.all[k];
            let clean = ck.corner_rad == 0.0 && ck.vertex_px >= 1.5;
            if k == here || !clean || ctx.contacts.slide_length(here, k).is_none() {
                continue;
            }
            let twk = push_twist(ck.point, ck.normal, &ctx.inertia);
            let (lk, dk) = best_travel(ctx, pose, &twk, st.target, remaining);
            if dk < d2 - 0.25 {
                st.contact = k;
                tw = twk;
                ell = lk;
                d2 = dk;
            }
        }
    }
    let _ = d2;
    let c = ctx.contacts.all[st.contact];
    let speed = point_speed(c.center, ctx.inertia.cog, &tw).max(1e-6);
    let dl = ell
        .min(ctx.prm.cog_speed_px)
        .min(ctx.prm.push_speed_px / speed);
    let over = st.travelled_px > st.planned_px * 1.5 + 10.0;
    if ell < 0.5 || over || st.steps > 120 {
        st.stopping = true;
        st.done = false;
        let here = hold(&c, pose);
        return ctx
            .model
            .action_for(PusherState { p, v }, here, [0.0, 0.0], 0.0);
    }
    let next = advance(pose, ctx.inertia.cog, &tw, dl);
    let p_des = hold(&c, next);
    let last_step = ell - dl < 0.5;
    let step_s = ctx.model.step_s();
    let v_des = if last_step {
        [0.0, 0.0]
    } else {
        let r = point_rate(c.center, ctx.inertia.cog, &tw, next[2]);
        scale(r, dl / step_s)
    };
    if last_step {
        st.stopping = true;
    }
    ctx.model
        .action_for(PusherState { p, v }, p_des, v_des, 0.002)
}
