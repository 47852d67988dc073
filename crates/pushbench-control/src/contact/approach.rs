//! Collision-free pusher paths around the block, inside the walls, and a tracker that drives
//! the PD pusher along them.
//!
//! The obstacle is the block's convex hull inflated by the disc radius plus a clearance (the
//! pusher must not knock the block on its way). A path is the shortest route in the
//! visibility graph of the start, the goal and the inflated hull's corners; corners outside
//! the pusher's reachable box (walls) are dropped, so a route along a wall-side is refused.

use crate::model::roadmap::{ShortestPaths, in_box, shortest_paths};
use crate::model::shape::BlockShape;
use pushbench_planar::geometry::{
    Point, add, clamp_to_box, cross, dist, dot, norm, scale, sub, to_world, unit,
};
use pushbench_planar::polygon::{closest_on_segment, point_in_ring, segment_segment_distance};
use pushbench_planar::pusher::{PusherModel, PusherState};

/// Length of the end of a leg, at the block, that needs only the near clearance, px.
pub const NEAR_LEG_PX: f64 = 25.0;

/// The block as an obstacle for the disc centre, world coordinates: every point closer than
/// `clearance_px` to the outline (or inside it) is forbidden.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Candidate waypoints: around every convex corner, just outside the clearance.
    pub nodes: Vec<Point>,
    /// The outline, world.
    pub outline: Vec<Point>,
    /// Required distance from the outline along the route, px.
    pub clearance_px: f64,
    /// Smaller distance allowed on the first and last legs (leaving and reaching the face), px.
    pub near_px: f64,
}

impl Obstacle {
    /// The block at `pose` with clearance `clearance_px` (disc radius plus margin).
    pub fn around(shape: &BlockShape, pose: [f64; 3], clearance_px: f64, near_px: f64) -> Obstacle {
        let outline: Vec<Point> = shape
            .exterior()
            .iter()
            .map(|&v| to_world(pose, v))
            .collect();
        let n = outline.len();
        let mut nodes = Vec::with_capacity(3 * n);
        let off = clearance_px + 1.0;
        for i in 0..n {
            let prev = outline[(i + n - 1) % n];
            let v = outline[i];
            let next = outline[(i + 1) % n];
            let t0 = unit(sub(v, prev));
            let t1 = unit(sub(next, v));
            // Positive signed area: outside is to the right; a convex corner turns left.
            if cross(t0, t1) <= 0.0 {
                continue;
            }
            let n0 = [t0[1], -t0[0]];
            let n1 = [t1[1], -t1[0]];
            let bis = unit(add(n0, n1));
            let half = dot(n0, n1).clamp(-1.0, 1.0).acos() / 2.0;
            nodes.push(add(v, scale(n0, off)));
            nodes.push(add(v, scale(bis, off / half.cos().max(0.3))));
            nodes.push(add(v, scale(n1, off)));
        }
        Obstacle {
            nodes,
            outline,
            clearance_px,
            near_px,
        }
    }

    /// Distance from a point to the outline (0 inside), px.
    pub fn distance(&self, p: Point) -> f64 {
        let n = self.outline.len();
        let mut d = f64::INFINITY;
        for i in 0..n {
            let (q, _) = closest_on_segment(p, self.outline[i], self.outline[(i + 1) % n]);
            d = d.min(dist(p, q));
        }
        if point_in_ring(p, &self.outline) {
            0.0
        } else {
            d
        }
    }

    /// Whether the segment `a`–`b` comes closer than the route clearance (less half a px).
    pub fn blocks(&self, a: Point, b: Point) -> bool {
        self.blocks_within(a, b, self.clearance_px)
    }

    /// Whether the segment `a`–`b` comes closer than `clearance_px` (less half a px).
    pub fn blocks_within(&self, a: Point, b: Point, clearance_px: f64) -> bool {
        let lim = clearance_px - 0.5;
        let n = self.outline.len();
        for i in 0..n {
            let (c, d) = (self.outline[i], self.outline[(i + 1) % n]);
            if segment_segment_distance(a, b, c, d) < lim {
                return true;
            }
        }
        point_in_ring(a, &self.outline) || point_in_ring(b, &self.outline)
    }

    /// Whether a path leg is blocked: the full clearance applies except within
    /// [`NEAR_LEG_PX`] of an end that lies at the block (`near_a`, `near_b`), where the near
    /// clearance suffices. (A long leg hugging the block at the near clearance would be
    /// shaved at speed.)
    pub fn blocks_leg(&self, a: Point, b: Point, near_a: bool, near_b: bool) -> bool {
        if (near_a || near_b) && self.blocks_within(a, b, self.near_px) {
            return true;
        }
        let len = norm(sub(b, a));
        let dir = if len > 0.0 {
            scale(sub(b, a), 1.0 / len)
        } else {
            [0.0, 0.0]
        };
        let cut_a = if near_a { NEAR_LEG_PX } else { 0.0 };
        let cut_b = if near_b { NEAR_LEG_PX } else { 0.0 };
        if len <= cut_a + cut_b {
            return false;
        }
        self.blocks_within(
            add(a, scale(dir, cut_a)),
            sub(b, scale(dir, cut_b)),
            self.clearance_px,
        )
    }

    /// Whether a point is closer than the near clearance (less half a px).
    pub fn contains(&self, p: Point) -> bool {
        self.distance(p) < self.near_px - 0.5
    }
}

/// Shortest path from `start` to `goal` around `obstacle`, with every node inside `bounds`
/// `[x_min, y_min, x_max, y_max]` (the pusher centre's reachable box). Legs leaving `start`
/// or reaching `goal` need only the near clearance (both lie close to the block), the others
/// the full one. `None` if blocked.
pub fn plan(
    start: Point,
    goal: Point,
    obstacle: &Obstacle,
    bounds: [f64; 4],
) -> Option<Vec<Point>> {
    if !obstacle.blocks_leg(start, goal, true, true) {
        return Some(vec![start, goal]);
    }
    let mut nodes = vec![start, goal];
    nodes.extend(
        obstacle
            .nodes
            .iter()
            .copied()
            .filter(|&p| in_box(p, bounds)),
    );
    // Dijkstra over the (small) visibility graph, from the start until the goal settles.
    let mut paths = ShortestPaths::from_sources(nodes.len(), [(0, 0.0)]);
    shortest_paths(
        &mut paths,
        None,
        Some(1),
        |u, v| norm(sub(nodes[v], nodes[u])),
        |u, v| !obstacle.blocks_leg(nodes[u], nodes[v], u == 0, v == 1),
    );
    Some(paths.chain(1)?.into_iter().map(|k| nodes[k]).collect())
}

/// Length of a polyline, px.
pub fn length(path: &[Point]) -> f64 {
    path.windows(2).map(|w| norm(sub(w[1], w[0]))).sum()
}

/// The point `s_px` along a polyline (clamped to its ends) and the unit direction there.
pub fn point_along(path: &[Point], s_px: f64) -> (Point, Point) {
    let mut left = s_px.max(0.0);
    for w in path.windows(2) {
        let seg = sub(w[1], w[0]);
        let l = norm(seg);
        if left <= l && l > 0.0 {
            return (add(w[0], scale(seg, left / l)), scale(seg, 1.0 / l));
        }
        left -= l;
    }
    let last = *path.last().unwrap_or(&[0.0, 0.0]);
    let dir = if path.len() >= 2 {
        unit(sub(path[path.len() - 1], path[path.len() - 2]))
    } else {
        [0.0, 0.0]
    };
    (last, dir)
}

/// Speed limits of free pusher motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// Cruise speed, px/s.
    pub v_max_px_s: f64,
    /// Braking deceleration used to plan the arrival, px/s².
    pub a_max_px_s2: f64,
}

/// The action that moves the pusher along `path` (which starts at its position), arriving at
/// the end at rest; `bounds` clamps the action. With an `obstacle`, the look-ahead point is
/// pulled back to a corner of the path whenever the straight chord to it would cut across
/// the block's clearance (at speed the disc would otherwise shave the corner and knock it).
pub fn follow(
    model: &PusherModel,
    s: PusherState,
    path: &[Point],
    lim: MotionLimits,
    bounds: [f64; 4],
    obstacle: Option<&Obstacle>,
) -> Point {
    let total = length(path);
    let dt = model.step_s();
    let speed_at = |rem: f64| {
        lim.v_max_px_s
            .min((2.0 * lim.a_max_px_s2 * rem.max(0.0)).sqrt())
    };
    let v_now = speed_at(total);
    let mut s1 = (v_now * dt).min(total);
    let mut slow = 1.0;
    if let Some(obs) = obstacle {
        let (p1, _) = point_along(path, s1);
        if obs.blocks_within(s.p, p1, obs.near_px) {
            // The farthest corner before s1 that is still in plain view.
            let mut acc = 0.0;
            let mut best = None;
            for w in path.windows(2) {
                acc += norm(sub(w[1], w[0]));
                if acc >= s1 {
                    break;
                }
                if !obs.blocks_within(s.p, w[1], obs.near_px) {
                    best = Some(acc);
                }
            }
            if let Some(b) = best {
                s1 = b;
                slow = 0.5;
            }
        }
    }
    let (p1, dir1) = point_along(path, s1);
    let v1 = slow * speed_at(total - s1);
    clamp_to_box(model.action_for(s, p1, scale(dir1, v1), 0.002), bounds)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::spec::{TaskSpec, Visibility};

    #[test]
    fn path_goes_around_the_block() {
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Shape).unwrap();
        let shape = BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap();
        let pose = [256.0, 200.0, 0.0];
        let obs = Obstacle::around(&shape, pose, 20.0, 17.0);
        assert!(obs.contains([256.0, 240.0]) && !obs.contains([256.0, 170.0]));
        // From above the bar to below the stem: must detour.
        let path = plan(
            [256.0, 170.0],
            [256.0, 340.0],
            &obs,
            [22.0, 22.0, 490.0, 490.0],
        )
        .unwrap();
        assert!(path.len() > 2);
        for w in path.windows(2) {
            assert!(!obs.blocks(w[0], w[1]));
        }
        // Walls on both sides: no way around.
        assert!(
            plan(
                [256.0, 170.0],
                [256.0, 340.0],
                &obs,
                [250.0, 22.0, 262.0, 490.0]
            )
            .is_none()
        );
    }
}
