//! Choosing the next push: for every face that works as a pushed car, the shortest forward
//! path that brings the block to the goal (ending on a straight lead-in, where feedback
//! settles the last pixels), filtered by the walls and scored by the time it takes to get
//! the disc there plus the time to push it through.

use pushbench_planar::coverage::coverage;
use pushbench_planar::dubins::Arc;
use pushbench_planar::geometry::{
    Point, add, angle_of, dot, norm, rotate, scale, sub, to_body, to_world, unit,
};
use pushbench_planar::push_model::{Inertia, push_arc};

use super::approach::{self, Obstacle};
use super::face_pushes::{ContactLibrary, FaceContact};
use super::path::{self, CarPath, CarPose};
use crate::model::shape::BlockShape;

/// How far the disc may overlap a wall's inner face, px. The kinematic disc passes through
/// walls in this world (Chipmunk does not collide kinematic with static bodies), but a real
/// pusher could not, so plans keep it inside the walls up to this touch tolerance.
pub const DISC_WALL_OVERLAP_PX: f64 = 0.5;

/// Tunables of the planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    /// Moment arm kept in hand when computing a face's turning radii, px.
    pub tau_margin_px: f64,
    /// Straight lead-in before the goal, px.
    pub lead_in_px: f64,
    /// Pusher speed along the contact normal while pushing, px/s.
    pub push_speed_px_s: f64,
    /// Free-motion speed used to cost approaches, px/s.
    pub approach_speed_px_s: f64,
    /// Fixed cost of (re)engaging a face, s.
    pub engage_cost_s: f64,
    /// Extra cost of a plan that changes faces (a second push), s.
    pub switch_cost_s: f64,
    /// Clearance between block outline and walls required along a plan, px.
    pub wall_margin_px: f64,
    /// Pusher–block clearance on approach paths (beyond the disc radius), px.
    pub approach_clearance_px: f64,
    /// Clearance on the legs leaving and reaching the block (beyond the disc radius), px.
    pub near_clearance_px: f64,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            tau_margin_px: 8.0,
            lead_in_px: 30.0,
            push_speed_px_s: 250.0,
            approach_speed_px_s: 450.0,
            engage_cost_s: 0.4,
            switch_cost_s: 1.5,
            wall_margin_px: 1.5,
            approach_clearance_px: 6.0,
            near_clearance_px: 2.0,
        }
    }
}

/// What the planner knows about the world besides the block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arena {
    /// Inner faces of the walls `[x_min, y_min, x_max, y_max]`, px.
    pub inner: [f64; 4],
    /// Disc radius, px.
    pub radius_px: f64,
}

impl Arena {
    /// The box the disc centre can reach, shrunk by `margin_px`.
    pub fn pusher_box(&self, margin_px: f64) -> [f64; 4] {
        let m = self.radius_px + margin_px;
        [
            self.inner[0] + m,
            self.inner[1] + m,
            self.inner[2] - m,
            self.inner[3] - m,
        ]
    }

    /// Whether a world point is at least `margin_px` inside the walls.
    pub fn inside(&self, p: Point, margin_px: f64) -> bool {
        p[0] >= self.inner[0] + margin_px
            && p[1] >= self.inner[1] + margin_px
            && p[0] <= self.inner[2] - margin_px
            && p[1] <= self.inner[3] - margin_px
    }
}

/// The car pose of the block for a face: centre of gravity and push heading.
pub fn car_pose(params: &Inertia, pose: [f64; 3], face: &FaceContact) -> CarPose {
    CarPose {
        p: to_world(pose, params.cog),
        heading_rad: pose[2] + angle_of(face.heading_body),
    }
}

/// The block origin pose of a car pose for a face.
pub fn block_pose(params: &Inertia, car: CarPose, face: &FaceContact) -> [f64; 3] {
    let theta = car.heading_rad - angle_of(face.heading_body);
    let o = sub(car.p, rotate(params.cog, theta));
    [o[0], o[1], theta]
}

/// A chosen push: face, forward path of the centre of gravity, and cost.
#[derive(Debug, Clone, PartialEq)]
pub struct PushPlan {
    /// Index into [`ContactLibrary::faces`].
    pub face: usize,
    /// Path from the current car pose to the goal (lead-in included).
    pub path: CarPath,
    /// Contact offset to start with, px along the face.
    pub t_start_px: f64,
    /// Estimated time to execute (approach + push), s.
    pub cost_s: f64,
}

/// Coverage of the goal by the block at `pose`.
pub fn pose_coverage(shape: &BlockShape, pose: [f64; 3], goal_pieces: &[Vec<Point>]) -> f64 {
    let pieces = shape.pieces_world(pose);
    coverage(&pieces, goal_pieces)
}

/// Every candidate path for one face from `pose` to `goal` (with lead-in), shortest first.
pub fn face_paths(
    params: &Inertia,
    face: &FaceContact,
    pose: [f64; 3],
    goal: [f64; 3],
    cfg: &PlannerConfig,
) -> Vec<CarPath> {
    let Some(radii) = face.radii(params, cfg.tau_margin_px) else {
        return Vec::new();
    };
    let start = car_pose(params, pose, face);
    let end = car_pose(params, goal, face);
    let pre = end.advanced(0.0, -cfg.lead_in_px);
    let mut cands = path::candidates(start, pre, radii);
    cands.sort_by(|a, b| a.length_px().total_cmp(&b.length_px()));
    for c in &mut cands {
        c.arcs.push(Arc {
            curvature_per_px: 0.0,
            length_px: cfg.lead_in_px,
        });
    }
    cands
}

/// The shortest path for one face that keeps block and disc inside the walls.
#[allow(clippy::too_many_arguments)]
pub fn feasible_face_path(
    shape: &BlockShape,
    params: &Inertia,
    face: &FaceContact,
    pose: [f64; 3],
    goal: [f64; 3],
    arena: &Arena,
    cfg: &PlannerConfig,
) -> Option<CarPath> {
    face_paths(params, face, pose, goal, cfg)
        .into_iter()
        .find(|p| path_feasible(shape, params, face, pose, p, arena, cfg))
}

/// Whether the block outline and the disc stay inside the walls along a plan.
pub fn path_feasible(
    shape: &BlockShape,
    params: &Inertia,
    face: &FaceContact,
    pose: [f64; 3],
    path: &CarPath,
    arena: &Arena,
    cfg: &PlannerConfig,
) -> bool {
    let start = car_pose(params, pose, face);
    let total = path.length_px();
    let n = (total / 5.0).ceil().max(1.0) as usize;
    let k = params.inertia_ratio_px2;
    for i in 0..=n {
        let s = total * i as f64 / n as f64;
        let car = path.sample(start, s);
        let bp = block_pose(params, car, face);
        if !shape
            .exterior()
            .iter()
            .all(|&v| arena.inside(to_world(bp, v), cfg.wall_margin_px))
        {
            return false;
        }
        let t = face.t_for_tau(path.curvature_at(s) * k);
        let disc = to_world(bp, face.disc_center(t, arena.radius_px, 0.0));
        if !arena.inside(disc, arena.radius_px - DISC_WALL_OVERLAP_PX) {
            return false;
        }
    }
    true
}

/// Time to push along a path, s: pusher travel along the normal (1 + τ²/k per px of centre
/// travel) over the push speed, plus sliding between segments.
pub fn push_time_s(
    params: &Inertia,
    face: &FaceContact,
    path: &CarPath,
    cfg: &PlannerConfig,
) -> f64 {
    let k = params.inertia_ratio_px2;
    let mut t = 0.0;
    let mut prev_t: Option<f64> = None;
    for seg in &path.arcs {
        if seg.length_px <= 0.0 {
            continue;
        }
        let tau = seg.curvature_per_px * k;
        t += seg.length_px * (1.0 + tau * tau / k) / cfg.push_speed_px_s;
        let off = face.t_for_tau(tau);
        if let Some(p) = prev_t {
            t += (off - p).abs() / cfg.push_speed_px_s;
        }
        prev_t = Some(off);
    }
    t
}

/// The contact offset a path starts with (that of its first non-empty segment), px.
pub fn start_offset(params: &Inertia, face: &FaceContact, path: &CarPath) -> f64 {
    let k = params.inertia_ratio_px2;
    let seg = path
        .arcs
        .iter()
        .find(|s| s.length_px > 1.0)
        .or(path.arcs.first());
    face.t_for_tau(seg.map(|s| s.curvature_per_px * k).unwrap_or(0.0))
}

/// The obstacle the disc plans around for a block pose.
pub fn obstacle(
    shape: &BlockShape,
    pose: [f64; 3],
    arena: &Arena,
    cfg: &PlannerConfig,
) -> Obstacle {
    Obstacle::around(
        shape,
        pose,
        arena.radius_px + cfg.approach_clearance_px,
        arena.radius_px + cfg.near_clearance_px,
    )
}

/// The disc's route from `pusher` to the standoff `target` at `face`, offset `t_px`
/// (escape from the block if touching it, around it, then straight in along the normal);
/// `None` if walls block every way.
#[allow(clippy::too_many_arguments)]
pub fn approach_route(
    shape: &BlockShape,
    pose: [f64; 3],
    face: &FaceContact,
    t_px: f64,
    target: Point,
    pusher: Point,
    arena: &Arena,
    cfg: &PlannerConfig,
) -> Option<Vec<Point>> {
    // (The disc touching the face must fit inside the walls; the standoff is 1 px further.)
    let touching = to_world(pose, face.disc_center(t_px, arena.radius_px, 0.0));
    if !arena.inside(touching, arena.radius_px - DISC_WALL_OVERLAP_PX) {
        return None;
    }
    // Already at the face: slide along it.
    let body = to_body(pose, pusher);
    let nd = face.normal_distance(body);
    let tb = face.t_of(body);
    let r = arena.radius_px;
    if nd > r - 2.0
        && nd < r + cfg.approach_clearance_px + 2.0
        && tb > face.t_lo - 3.0
        && tb < face.t_hi + 3.0
    {
        // Slide off the surface (a touching disc would drag the block along), then in.
        let off = to_world(pose, face.disc_center(tb, r, 2.5));
        let over = to_world(pose, face.disc_center(t_px, r, 2.5));
        if nd < r + 2.0 && (tb - t_px).abs() > 2.0 {
            return Some(vec![pusher, off, over, target]);
        }
        return Some(vec![pusher, target]);
    }
    // Full clearance first; in a tight spot (a face close to a wall) a slimmer one.
    let full = obstacle(shape, pose, arena, cfg);
    route_with(shape, pose, face, t_px, target, pusher, arena, &full).or_else(|| {
        let slim = Obstacle::around(
            shape,
            pose,
            r + cfg.near_clearance_px + 1.5,
            r + cfg.near_clearance_px,
        );
        route_with(shape, pose, face, t_px, target, pusher, arena, &slim)
    })
}

/// [`approach_route`] around a given obstacle.
#[allow(clippy::too_many_arguments)]
fn route_with(
    shape: &BlockShape,
    pose: [f64; 3],
    face: &FaceContact,
    t_px: f64,
    target: Point,
    pusher: Point,
    arena: &Arena,
    obs: &Obstacle,
) -> Option<Vec<Point>> {
    let r = arena.radius_px;
    let entry = exit_point(obs, pose, face, t_px, r)?;
    if !arena.inside(entry, r - DISC_WALL_OVERLAP_PX) {
        return None;
    }
    let mut path = vec![pusher];
    let start = if obs.contains(pusher) {
        let e = escape_point(shape, pose, pusher, obs);
        path.push(e);
        e
    } else {
        pusher
    };
    let route = approach::plan(start, entry, obs, arena.pusher_box(-DISC_WALL_OVERLAP_PX))?;
    path.extend(route.into_iter().skip(1));
    path.push(target);
    Some(path)
}

/// Approach distance from the disc at `pusher` to the standoff of `face` at offset `t_px`
/// (around the block), px; `None` if walls block every way.
pub fn approach_distance(
    shape: &BlockShape,
    pose: [f64; 3],
    face: &FaceContact,
    t_px: f64,
    pusher: Point,
    arena: &Arena,
    cfg: &PlannerConfig,
) -> Option<f64> {
    let target = to_world(pose, face.disc_center(t_px, arena.radius_px, 1.0));
    approach_route(shape, pose, face, t_px, target, pusher, arena, cfg)
        .map(|p| approach::length(&p))
}

/// Where a disc leaving the face at offset `t_px` along its outward normal clears the near
/// obstacle (the last waypoint before moving straight in), world.
pub fn exit_point(
    obstacle: &Obstacle,
    pose: [f64; 3],
    face: &FaceContact,
    t_px: f64,
    radius_px: f64,
) -> Option<Point> {
    for i in 0..400 {
        let d = radius_px + 1.0 + 0.5 * i as f64;
        let p = to_world(pose, face.disc_center(t_px, d, 0.0));
        if !obstacle.contains(p) {
            return Some(p);
        }
    }
    None
}

/// A point outside the near obstacle reached by moving the disc straight away from the block.
pub fn escape_point(
    shape: &BlockShape,
    pose: [f64; 3],
    pusher: Point,
    obstacle: &Obstacle,
) -> Point {
    let body = to_body(pose, pusher);
    let (d, q) = shape.signed_distance(body);
    // Outside: straight away from the nearest boundary point; inside (the disc overlaps the
    // block deeply): toward it, the shortest way out.
    let mut dir = if d >= 0.0 {
        unit(sub(body, q))
    } else {
        unit(sub(q, body))
    };
    if dir == [0.0, 0.0] {
        dir = unit(sub(body, shape.area_centroid));
    }
    let mut p = pusher;
    for i in 0..400 {
        p = to_world(pose, add(body, scale(dir, 0.5 * i as f64)));
        if !obstacle.contains(p) {
            break;
        }
    }
    p
}

/// The best plan over all car faces, or `None` if no face has a feasible path.
#[allow(clippy::too_many_arguments)]
pub fn choose(
    shape: &BlockShape,
    params: &Inertia,
    lib: &ContactLibrary,
    pose: [f64; 3],
    goal: [f64; 3],
    pusher: Point,
    arena: &Arena,
    cfg: &PlannerConfig,
) -> Option<PushPlan> {
    let mut best: Option<PushPlan> = None;
    for (i, face) in lib.faces.iter().enumerate() {
        let Some(path) = feasible_face_path(shape, params, face, pose, goal, arena, cfg) else {
            continue;
        };
        let t0 = start_offset(params, face, &path);
        let Some(dist) = approach_distance(shape, pose, face, t0, pusher, arena, cfg) else {
            continue;
        };
        let cost = dist / cfg.approach_speed_px_s
            + cfg.engage_cost_s
            + push_time_s(params, face, &path, cfg);
        if best.as_ref().is_none_or(|b| cost < b.cost_s) {
            best = Some(PushPlan {
                face: i,
                path,
                t_start_px: t0,
                cost_s: cost,
            });
        }
    }
    best
}

/// The first push of a two-push plan: a fixed-offset push on one face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StagedPush {
    /// Index into [`ContactLibrary::faces`].
    pub face: usize,
    /// Contact offset, px along the face.
    pub t_px: f64,
    /// Centre-of-gravity travel, px.
    pub cog_px: f64,
    /// Estimated time of the whole plan (this push, the switch, the second push), s.
    pub cost_s: f64,
}

/// Whether the block and the disc stay inside the walls along a fixed-offset push. With
/// `relaxed`, a block already near a wall may stay as near as it starts (it must not be
/// pushed deeper), which is what a recovery push needs.
#[allow(clippy::too_many_arguments)]
fn arc_feasible(
    shape: &BlockShape,
    params: &Inertia,
    face: &FaceContact,
    pose: [f64; 3],
    t_px: f64,
    travel_px: f64,
    arena: &Arena,
    cfg: &PlannerConfig,
    relaxed: bool,
) -> bool {
    let c = face.point(t_px);
    let disc = face.disc_center(t_px, arena.radius_px, 0.0);
    let need = if relaxed {
        (wall_clearance(shape, pose, arena) - 0.5).min(cfg.wall_margin_px)
    } else {
        cfg.wall_margin_px
    };
    (1..=6).all(|i| {
        let p = push_arc(
            params,
            pose,
            c,
            face.heading_body,
            travel_px * i as f64 / 6.0,
        );
        wall_clearance(shape, p, arena) >= need
            && arena.inside(to_world(p, disc), arena.radius_px - DISC_WALL_OVERLAP_PX)
    })
}

/// Room the block lacks for turning: how far its centre of gravity `g` lies outside the box
/// that keeps the block's farthest point plus a turning radius off every wall, px.
fn room_deficit(g: Point, arena: &Arena, shape: &BlockShape) -> f64 {
    let m = shape.max_radius_px + 40.0;
    let lo = [arena.inner[0] + m, arena.inner[1] + m];
    let hi = [arena.inner[2] - m, arena.inner[3] - m];
    (0..2)
        .map(|i| (lo[i] - g[i]).max(0.0) + (g[i] - hi[i]).max(0.0))
        .sum()
}

/// Smallest distance from the block's outline to the walls at `pose`, px.
fn wall_clearance(shape: &BlockShape, pose: [f64; 3], arena: &Arena) -> f64 {
    shape
        .exterior()
        .iter()
        .map(|&v| {
            let w = to_world(pose, v);
            (w[0] - arena.inner[0])
                .min(w[1] - arena.inner[1])
                .min(arena.inner[2] - w[0])
                .min(arena.inner[3] - w[1])
        })
        .fold(f64::INFINITY, f64::min)
}

/// The best two-push plan cheaper than `bound_s`: a fixed-offset push on any face (a turn or
/// a push through the centre of gravity), then a single-face path to the goal. With no
/// single-push plan at all (`bound_s` infinite) and no two-push plan either, it returns the
/// reachable push that gains the most clearance from the walls (the recovery push).
#[allow(clippy::too_many_arguments)]
pub fn staged(
    shape: &BlockShape,
    params: &Inertia,
    lib: &ContactLibrary,
    pose: [f64; 3],
    goal: [f64; 3],
    pusher: Point,
    arena: &Arena,
    cfg: &PlannerConfig,
    bound_s: f64,
) -> Option<StagedPush> {
    let k = params.inertia_ratio_px2;
    let r = arena.radius_px;
    let mut best: Option<StagedPush> = None;
    let mut best_clear: Option<(f64, StagedPush)> = None;
    let here = wall_clearance(shape, pose, arena);
    let recovering = !bound_s.is_finite();
    let centre = [
        (arena.inner[0] + arena.inner[2]) / 2.0,
        (arena.inner[1] + arena.inner[3]) / 2.0,
    ];
    let g0 = to_world(pose, params.cog);
    let towards = unit(sub(centre, g0));
    for (ai, a) in lib.faces.iter().enumerate() {
        let (lo, hi) = a.tau_range();
        let mut taus = vec![lo + cfg.tau_margin_px, hi - cfg.tau_margin_px];
        if a.has_straight() {
            taus.push(0.0);
        }
        for tau in taus {
            let t = a.t_for_tau(tau);
            let target = to_world(pose, a.disc_center(t, r, 1.0));
            // Cheapest conceivable cost of reaching this contact.
            // (plus the second engagement, which every two-push plan pays).
            let lb_app = norm(sub(target, pusher)) / cfg.approach_speed_px_s
                + 2.0 * cfg.engage_cost_s
                + cfg.switch_cost_s;
            if lb_app >= bound_s.min(best.map(|b| b.cost_s).unwrap_or(f64::INFINITY)) {
                continue;
            }
            let mut app: Option<Option<f64>> = None;
            let tau_t = a.tau(t);
            for cog_px in [10.0, 25.0, 50.0, 80.0, 120.0] {
                let travel = cog_px * (1.0 + tau_t * tau_t / k);
                let push_s = travel / cfg.push_speed_px_s;
                let limit = bound_s.min(best.map(|b| b.cost_s).unwrap_or(f64::INFINITY));
                if lb_app + push_s >= limit && bound_s.is_finite() {
                    continue;
                }
                let feasible =
                    arc_feasible(shape, params, a, pose, t, travel, arena, cfg, recovering);
                if !feasible {
                    continue;
                }
                let d_app = *app.get_or_insert_with(|| {
                    approach_distance(shape, pose, a, t, pusher, arena, cfg)
                });
                let Some(d_app) = d_app else { break };
                let first_s = d_app / cfg.approach_speed_px_s + cfg.engage_cost_s + push_s;
                let p = push_arc(params, pose, a.point(t), a.heading_body, travel);
                let disc_end = to_world(p, a.disc_center(t, r, 1.0));
                let cand = StagedPush {
                    face: ai,
                    t_px: t,
                    cog_px,
                    cost_s: f64::INFINITY,
                };
                // Recovery score: room gained for turning (the centre of gravity's distance
                // outside the box where every face can turn), progress toward open space and
                // clearance from the walls, less a little for time. (Absolute, not per
                // second: per-second scoring favours many tiny pushes, a livelock.)
                let g1 = to_world(p, params.cog);
                let moved = dot(sub(g1, g0), towards);
                let dclear = wall_clearance(shape, p, arena) - here;
                let gain = (room_deficit(g0, arena, shape) - room_deficit(g1, arena, shape))
                    + 0.3 * moved
                    + 0.5 * dclear.clamp(-10.0, 30.0)
                    - 2.0 * first_s;
                if dclear > -1.0 && best_clear.is_none_or(|(g, _)| gain > g) {
                    best_clear = Some((gain, cand));
                }
                // The second push: the best single-face path from the pushed pose.
                for b in lib.faces.iter() {
                    // Cheap bound first (the shortest word, walls ignored): most second
                    // pushes cannot beat the plan in hand, and checking walls is the cost.
                    let cands = face_paths(params, b, p, goal, cfg);
                    let Some(shortest) = cands.first() else {
                        continue;
                    };
                    let lb = first_s
                        + cfg.engage_cost_s
                        + cfg.switch_cost_s
                        + push_time_s(params, b, shortest, cfg);
                    if lb >= limit.min(best.map(|bb| bb.cost_s).unwrap_or(f64::INFINITY)) {
                        continue;
                    }
                    let Some(path) = cands
                        .into_iter()
                        .find(|c| path_feasible(shape, params, b, p, c, arena, cfg))
                    else {
                        continue;
                    };
                    let tb = start_offset(params, b, &path);
                    let rest_s =
                        cfg.engage_cost_s + cfg.switch_cost_s + push_time_s(params, b, &path, cfg);
                    let straight = norm(sub(to_world(p, b.disc_center(tb, r, 1.0)), disc_end));
                    if first_s + straight / cfg.approach_speed_px_s + rest_s
                        >= limit.min(best.map(|bb| bb.cost_s).unwrap_or(f64::INFINITY))
                    {
                        continue;
                    }
                    // The disc must be able to get there from where the first push leaves it.
                    let Some(switch_px) = approach_distance(shape, p, b, tb, disc_end, arena, cfg)
                    else {
                        continue;
                    };
                    let cost = first_s + switch_px / cfg.approach_speed_px_s + rest_s;
                    if cost < limit && best.is_none_or(|bb| cost < bb.cost_s) {
                        best = Some(StagedPush {
                            cost_s: cost,
                            ..cand
                        });
                    }
                }
            }
        }
    }
    if best.is_none() && recovering {
        // Even a push that gains nothing is better than standing still (the livelock guard
        // takes over if it keeps happening).
        return best_clear.map(|(_, c)| c);
    }
    best
}
