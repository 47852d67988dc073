//! Collision-free approach: the pusher travels to its next contact without touching the block.
//!
//! The pusher's centre must keep `radius + clearance` from the letter, so the free space is the
//! outside of the letter grown by that distance. Shortest paths around a polygon bend only at
//! its convex corners, so the roadmap's nodes sit on small arcs around each convex corner at
//! that distance; edges join mutually visible nodes (a segment is visible when it keeps the
//! clearance from every edge of the letter). One Dijkstra from the pusher serves every
//! candidate contact of a selection: a candidate's approach cost is the best visible node's
//! distance plus the last straight leg.

use pushbench_sim::geometry::Point;

use super::frame::ComFrameShape;
use crate::model::roadmap::{ShortestPaths, in_box, shortest_paths};
use pushbench_planar::geometry::cross;
use pushbench_planar::geometry::{Pose, norm_hypot, sub, to_body, to_world};

/// Gap a touching pusher first backs away to, px.
const RETREAT_PX: f64 = 4.0;
/// Length of one retreat move, px.
const RETREAT_STEP_PX: f64 = 3.0;
/// Retreat moves at most.
const RETREAT_STEPS: usize = 8;
/// Directions tried for each retreat move.
const RETREAT_DIRECTIONS: usize = 24;
/// Largest angular spacing of the nodes around a corner, rad.
const ARC_STEP_RAD: f64 = 35.0 * std::f64::consts::PI / 180.0;

/// The roadmap around the block in one pose, with distances from the pusher.
#[derive(Debug, Clone)]
pub struct ApproachPlanner<'a> {
    shape: &'a ComFrameShape,
    com_pose: Pose,
    clear_px: f64,
    goal_clear_px: f64,
    source_clear_px: f64,
    /// Retreat point first (when the pusher starts too close), then roadmap nodes; world px.
    nodes: Vec<Point>,
    paths: ShortestPaths,
    source: usize,
}

impl<'a> ApproachPlanner<'a> {
    /// Builds the roadmap for the block at `com_pose` and runs Dijkstra from `pusher_world`.
    /// The pusher's centre (touching the letter at `touch_px`, its radius) keeps `clear_px`
    /// from the letter, except on the last leg to the goal, which keeps `goal_clear_px` (the
    /// goal is a standoff close to the letter), and on legs from a start closer than that. Nodes
    /// outside `bounds` (`[x_min, y_min, x_max, y_max]`, px) are dropped.
    pub fn new(
        shape: &'a ComFrameShape,
        com_pose: Pose,
        pusher_world: Point,
        touch_px: f64,
        clear_px: f64,
        goal_clear_px: f64,
        bounds: [f64; 4],
    ) -> ApproachPlanner<'a> {
        // Node 0 is the pusher. When it touches the letter (or is wedged in a notch), the next
        // nodes climb the distance field a few px at a time until it is clear, and are the
        // only way on.
        let mut nodes = vec![pusher_world];
        let start_body = to_body(com_pose, pusher_world);
        let mut source_body = start_body;
        if shape.geometry.closest_feature(start_body).distance_px < touch_px + 1.5 {
            for _ in 0..RETREAT_STEPS {
                let here = shape.geometry.signed_distance_hypot(source_body);
                if here >= touch_px + RETREAT_PX {
                    break;
                }
                let best = (0..RETREAT_DIRECTIONS)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / RETREAT_DIRECTIONS as f64;
                        let q = [
                            source_body[0] + RETREAT_STEP_PX * a.cos(),
                            source_body[1] + RETREAT_STEP_PX * a.sin(),
                        ];
                        (shape.geometry.signed_distance_hypot(q), q)
                    })
                    .max_by(|a, b| a.0.total_cmp(&b.0));
                match best {
                    Some((d, q)) if d > here => {
                        source_body = q;
                        nodes.push(to_world(com_pose, q));
                    }
                    _ => break,
                }
            }
        }
        // Legs leaving the source may keep less clearance than the roadmap when the pusher
        // starts closer than that (never touching, though).
        let source_clear_px = (shape.geometry.signed_distance_hypot(source_body) - 0.5)
            .min(clear_px)
            .max(touch_px + 0.5);
        let source = nodes.len() - 1;
        let ext = shape.geometry.exterior();
        let n = ext.len();
        for i in 0..n {
            let (prev, v, next) = (ext[(i + n - 1) % n], ext[i], ext[(i + 1) % n]);
            let e0 = sub(v, prev);
            let e1 = sub(next, v);
            let turn = cross(e0, e1).atan2(e0[0] * e1[0] + e0[1] * e1[1]);
            if turn <= 1e-6 {
                continue;
            }
            // Outward normal of the incoming edge, turned through the corner's exterior angle.
            let o0 = e0[1].atan2(e0[0]) - std::f64::consts::FRAC_PI_2;
            let k = (turn / ARC_STEP_RAD).ceil().max(1.0);
            let d = clear_px / (turn / (2.0 * k)).cos() + 0.75;
            for j in 0..=(k as usize) {
                let a = o0 + turn * j as f64 / k;
                let b = [v[0] + d * a.cos(), v[1] + d * a.sin()];
                let w = to_world(com_pose, b);
                if in_box(w, bounds) && shape.geometry.signed_distance_hypot(b) >= clear_px - 1e-6 {
                    nodes.push(w);
                }
            }
        }
        let mut planner = ApproachPlanner {
            shape,
            com_pose,
            clear_px,
            goal_clear_px,
            source_clear_px,
            paths: ShortestPaths::from_sources(nodes.len(), [(0, 0.0)]),
            nodes,
            source,
        };
        planner.dijkstra(source);
        planner
    }

    fn visible_with(&self, a: Point, b: Point, clear_px: f64) -> bool {
        let (ab, bb) = (to_body(self.com_pose, a), to_body(self.com_pose, b));
        self.shape
            .geometry
            .segment_is_clear(ab, bb, clear_px - 1e-6)
    }

    /// Dijkstra from the pusher: along the retreat chain (nodes `0..=source`, the only way
    /// on), then over the roadmap.
    fn dijkstra(&mut self, source: usize) {
        let mut paths = ShortestPaths::from_sources(self.nodes.len(), [(0, 0.0)]);
        for i in 1..=source {
            paths.dist_px[i] =
                paths.dist_px[i - 1] + norm_hypot(sub(self.nodes[i], self.nodes[i - 1]));
            paths.prev[i] = i - 1;
        }
        let mut settled = vec![false; self.nodes.len()];
        settled[..source].fill(true);
        let nodes = &self.nodes;
        shortest_paths(
            &mut paths,
            Some(settled),
            None,
            |u, v| norm_hypot(sub(nodes[v], nodes[u])),
            |u, v| {
                let clear = if u == source {
                    self.source_clear_px
                } else {
                    self.clear_px
                };
                self.visible_with(nodes[u], nodes[v], clear)
            },
        );
        self.paths = paths;
    }

    /// The best node to leave from for `goal` (world px) and the total length, px.
    fn best_exit(&self, goal: Point) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for u in self.source..self.nodes.len() {
            let d = self.paths.dist_px[u];
            if !d.is_finite() {
                continue;
            }
            let total = d + norm_hypot(sub(goal, self.nodes[u]));
            let clear = if u == self.source {
                self.goal_clear_px.min(self.source_clear_px)
            } else {
                self.goal_clear_px
            };
            if best.is_none_or(|b| total < b.1) && self.visible_with(self.nodes[u], goal, clear) {
                best = Some((u, total));
            }
        }
        best
    }

    /// Length of the shortest collision-free route from the pusher to `goal`, px.
    pub fn cost_to(&self, goal: Point) -> Option<f64> {
        self.best_exit(goal).map(|b| b.1)
    }

    /// The shortest collision-free route from the pusher to `goal`: waypoints after the start
    /// (the goal last), world px.
    pub fn path_to(&self, goal: Point) -> Option<Vec<Point>> {
        let (u, _) = self.best_exit(goal)?;
        let chain = self.paths.chain(u)?;
        let mut route: Vec<Point> = chain[1..].iter().map(|&k| self.nodes[k]).collect();
        route.push(goal);
        Some(route)
    }
}

/// A planned route followed by a carrot: the pusher is sent each step to a point that moves
/// along the route at a bounded speed, slowing to a stop at its end (so it never overshoots a
/// corner of the route or runs into the letter at the standoff).
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    points: Vec<Point>,
    cum_px: Vec<f64>,
    s_px: f64,
    speed_px: f64,
    steps: u32,
}

impl Route {
    /// The route from `start` through `waypoints` (world px).
    pub fn new(start: Point, waypoints: Vec<Point>) -> Route {
        let mut points = vec![start];
        points.extend(waypoints);
        let mut cum_px = vec![0.0];
        for w in points.windows(2) {
            let last = cum_px[cum_px.len() - 1];
            cum_px.push(last + norm_hypot(sub(w[1], w[0])));
        }
        Route {
            points,
            cum_px,
            s_px: 0.0,
            speed_px: 0.0,
            steps: 0,
        }
    }

    /// Total length, px.
    pub fn length_px(&self) -> f64 {
        self.cum_px[self.cum_px.len() - 1]
    }

    /// Length left ahead of the carrot, px.
    pub fn remaining_px(&self) -> f64 {
        self.length_px() - self.s_px
    }

    /// The route's end (the standoff), world px.
    pub fn end(&self) -> Point {
        self.points[self.points.len() - 1]
    }

    /// Control steps spent on this route.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The point at arc length `s_px`.
    pub fn point_at(&self, s_px: f64) -> Point {
        let s = s_px.clamp(0.0, self.length_px());
        for i in 1..self.points.len() {
            if s <= self.cum_px[i] || i + 1 == self.points.len() {
                let seg = self.cum_px[i] - self.cum_px[i - 1];
                let t = if seg > 1e-12 {
                    (s - self.cum_px[i - 1]) / seg
                } else {
                    1.0
                };
                let (a, b) = (self.points[i - 1], self.points[i]);
                return [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            }
        }
        self.end()
    }

    /// Moves the carrot one control step (speed at most `max_px` per step, changing by at most
    /// `accel_px` per step, and low enough to stop at the end); returns its new position and
    /// the carrot's speed for the next step (px per step).
    pub fn advance(&mut self, max_px: f64, accel_px: f64) -> (Point, f64) {
        self.steps += 1;
        let rem = self.remaining_px();
        let stop = (2.0 * accel_px * rem).sqrt();
        self.speed_px = (self.speed_px + accel_px).min(max_px).min(stop).min(rem);
        self.s_px += self.speed_px;
        let rem = self.remaining_px();
        let next = (self.speed_px + accel_px)
            .min(max_px)
            .min((2.0 * accel_px * rem).sqrt())
            .min(rem);
        (self.point_at(self.s_px), next)
    }

    /// Unit direction of the route at the carrot.
    pub fn direction(&self) -> Point {
        let a = self.point_at(self.s_px - 0.5);
        let b = self.point_at(self.s_px + 0.5);
        let d = sub(b, a);
        let n = norm_hypot(d);
        if n < 1e-12 {
            [0.0, 0.0]
        } else {
            [d[0] / n, d[1] / n]
        }
    }
}
