//! Collision-free approach paths for the pusher, around concave letters and inside holes.
//!
//! The block does not move while nobody pushes it (damping 0), so approach paths live in
//! the block's body frame. Nodes sit on the letter's outline offset by the disc radius plus a
//! clearance margin (every feasible contact's disc centre, moved out by the margin, thinned);
//! two nodes are joined when the straight segment between them keeps the disc clear of the
//! letter. All-pairs shortest paths are computed once per episode; a query adds the pusher's
//! position as a source and drops nodes that the arena walls make unreachable for the current
//! pose. The last leg runs from the node next to the contact straight down the contact normal.

use super::touches::ContactSet;
use crate::model::roadmap::{ShortestPaths, shortest_paths};
use pushbench_planar::constants::WALL_INNER;
use pushbench_planar::geometry::{Point, add, dist, scale, to_world};
use pushbench_planar::polygon::Polygon;
use pushbench_planar::pusher::{PusherModel, PusherState};

/// Clearance kept between the disc and the letter while approaching, px.
pub const CLEARANCE_PX: f64 = 5.0;
/// Spacing of approach nodes along the offset outline, px.
pub const NODE_SPACING_PX: f64 = 6.0;
/// Slack allowed when checking that a segment keeps its clearance, px (chords of the offset
/// outline cut convex corners by a fraction of a px).
const SLACK_PX: f64 = 1.0;

/// The body-frame visibility graph of approach nodes.
#[derive(Debug, Clone)]
pub struct ApproachGraph {
    /// Node positions (disc centres), body frame, px.
    pub nodes: Vec<Point>,
    /// Free region of each node (0 = outside, `i` = hole `i`).
    pub node_region: Vec<usize>,
    /// Nearest node of each contact in `ContactSet::all`.
    pub contact_node: Vec<usize>,
    /// Pre-contact point of each contact (centre moved out by the clearance), body frame.
    pub pre_contact: Vec<Point>,
    /// Adjacency: `visible[i * n + j]`.
    visible: Vec<bool>,
    /// All-pairs shortest path lengths, px (`f64::INFINITY` if disconnected).
    dist: Vec<f64>,
    radius_px: f64,
}

/// A planned approach: world-frame waypoints from the pusher to the contact.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// Waypoints, world frame, px: starts at the pusher, ends at the disc centre touching
    /// the contact.
    pub points: Vec<Point>,
    /// Total length, px.
    pub length_px: f64,
    /// Top speed at which following it keeps the disc clear of the letter, px/step.
    pub speed_px: f64,
}

/// Finds the fastest top speed (of `speeds`, tried in order) at which the path follower,
/// simulated with the pusher model from `(p, v)`, keeps every substep position at least
/// `radius_px + 0.3` from the letter at `pose` until the last leg (which ends touching).
#[allow(clippy::too_many_arguments)]
pub fn safe_speed(
    points: &[Point],
    polygon: &Polygon,
    pose: [f64; 3],
    radius_px: f64,
    p: Point,
    v: Point,
    model: &PusherModel,
    prm: &super::executor::ExecParams,
    speeds: &[f64],
) -> Option<f64> {
    use super::executor::PathFollower;
    let last_leg = points
        .len()
        .checked_sub(2)
        .map(|k| dist(points[k], points[k + 1]))
        .unwrap_or(0.0);
    'speeds: for &speed in speeds {
        let mut f = PathFollower::new(points.to_vec(), speed);
        let mut s = PusherState { p, v };
        let guard = f.length_px() - last_leg - 0.5;
        let start_clear = polygon.signed_distance(pushbench_planar::geometry::to_body(pose, p));
        for _ in 0..400 {
            if f.finished() {
                return Some(speed);
            }
            let checking = f.s_px < guard;
            let a = f.action(s.p, s.v, model, prm);
            if checking {
                for q in model.substep_states(s, a) {
                    let d = polygon.signed_distance(pushbench_planar::geometry::to_body(pose, q.p));
                    if d < (radius_px + 0.3).min(start_clear - 1.0) {
                        continue 'speeds;
                    }
                }
            }
            s = model.step(s, a);
        }
        return Some(speed);
    }
    None
}

/// Is `p` (world frame) a legal pusher position, with `margin_px` to spare from the walls?
pub fn in_arena(p: Point, radius_px: f64, margin_px: f64) -> bool {
    let lo = WALL_INNER[0] + radius_px + margin_px;
    let hi = WALL_INNER[1] - radius_px - margin_px;
    (lo..=hi).contains(&p[0]) && (lo..=hi).contains(&p[1])
}

impl ApproachGraph {
    /// Builds the graph for a letter and a disc of `radius_px`.
    pub fn new(polygon: &Polygon, contacts: &ContactSet, radius_px: f64) -> ApproachGraph {
        let mut nodes = Vec::new();
        let mut node_region = Vec::new();
        let mut last: Option<(usize, f64, usize)> = None;
        for c in &contacts.all {
            let take = match last {
                Some((ring, s, seq)) => {
                    c.ring != ring || c.s_px - s >= NODE_SPACING_PX || c.seq != seq + 1
                }
                None => true,
            };
            let p = add(c.center, scale(c.normal, CLEARANCE_PX));
            if take && polygon.closest(p).dist_px >= radius_px + CLEARANCE_PX - SLACK_PX {
                nodes.push(p);
                node_region.push(c.ring);
                last = Some((c.ring, c.s_px, c.seq));
            } else if let Some(l) = last.as_mut() {
                l.2 = c.seq;
            }
        }
        let n = nodes.len();
        let clear = radius_px + CLEARANCE_PX - SLACK_PX;
        let mut visible = vec![false; n * n];
        let mut d = vec![f64::INFINITY; n * n];
        for i in 0..n {
            visible[i * n + i] = true;
            d[i * n + i] = 0.0;
            for j in i + 1..n {
                if node_region[i] != node_region[j] {
                    continue;
                }
                if polygon.segment_distance(nodes[i], nodes[j]) >= clear {
                    visible[i * n + j] = true;
                    visible[j * n + i] = true;
                    let l = dist(nodes[i], nodes[j]);
                    d[i * n + j] = l;
                    d[j * n + i] = l;
                }
            }
        }
        for k in 0..n {
            for i in 0..n {
                let dik = d[i * n + k];
                if !dik.is_finite() {
                    continue;
                }
                for j in 0..n {
                    let v = dik + d[k * n + j];
                    if v < d[i * n + j] {
                        d[i * n + j] = v;
                    }
                }
            }
        }
        let mut contact_node = Vec::with_capacity(contacts.all.len());
        let mut pre_contact = Vec::with_capacity(contacts.all.len());
        for c in &contacts.all {
            let pre = add(c.center, scale(c.normal, CLEARANCE_PX));
            pre_contact.push(pre);
            let best = (0..n)
                .filter(|&k| node_region[k] == c.ring)
                .min_by(|&a, &b| dist(nodes[a], pre).total_cmp(&dist(nodes[b], pre)))
                .unwrap_or(0);
            contact_node.push(best);
        }
        ApproachGraph {
            nodes,
            node_region,
            contact_node,
            pre_contact,
            visible,
            dist: d,
            radius_px,
        }
    }

    /// Body-frame path length between the nodes of two contacts, px (walls ignored): the
    /// planner's estimate of the re-approach between consecutive pushes.
    pub fn contact_to_contact_px(&self, a: usize, b: usize) -> f64 {
        let n = self.nodes.len();
        let (na, nb) = (self.contact_node[a], self.contact_node[b]);
        2.0 * CLEARANCE_PX + self.dist[na * n + nb]
    }

    /// Single-source shortest distances from the body-frame point `start` to every node,
    /// with nodes outside the arena (for block pose `pose`) removed. `start_clear_px` is how
    /// close to the letter the first leg may come (the pusher may start touching it).
    pub fn distances_from(
        &self,
        polygon: &Polygon,
        start: Point,
        pose: [f64; 3],
        start_clear_px: f64,
    ) -> Sources {
        let n = self.nodes.len();
        let ok: Vec<bool> = self
            .nodes
            .iter()
            .map(|&p| in_arena(to_world(pose, p), self.radius_px, 0.5))
            .collect();
        let region = polygon.region(start);
        let need = start_clear_px.min(self.radius_px + CLEARANCE_PX) - SLACK_PX;
        // The start reaches every in-arena node of its region it can see; then Dijkstra on
        // the dense visibility graph restricted to in-arena nodes.
        let first = (0..n).filter(|&k| {
            ok[k]
                && Some(self.node_region[k]) == region
                && polygon.segment_distance(start, self.nodes[k]) >= need
        });
        let mut paths =
            ShortestPaths::from_sources(n, first.map(|k| (k, dist(start, self.nodes[k]))));
        shortest_paths(
            &mut paths,
            None,
            None,
            |u, k| dist(self.nodes[u], self.nodes[k]),
            |u, k| ok[k] && self.visible[u * n + k],
        );
        Sources { start, paths }
    }

    /// Path length from the query's start to contact `c`, px (∞ if unreachable).
    pub fn length_to(&self, src: &Sources, c: usize) -> f64 {
        let k = self.contact_node[c];
        src.paths.dist_px[k] + dist(self.nodes[k], self.pre_contact[c]) + CLEARANCE_PX
    }

    /// World-frame path to contact `c` (ending at the touching disc centre `touch`).
    pub fn path_to(&self, src: &Sources, c: usize, pose: [f64; 3], touch: Point) -> Option<Path> {
        let chain = src.paths.chain(self.contact_node[c])?;
        let mut pts = vec![to_world(pose, src.start)];
        pts.extend(chain.iter().map(|&i| to_world(pose, self.nodes[i])));
        pts.push(to_world(pose, self.pre_contact[c]));
        pts.push(to_world(pose, touch));
        let length = pts.windows(2).map(|w| dist(w[0], w[1])).sum();
        Some(Path {
            points: pts,
            length_px: length,
            speed_px: f64::NAN,
        })
    }
}

/// The result of a single-source query.
#[derive(Debug, Clone)]
pub struct Sources {
    /// The query's start, body frame, px.
    pub start: Point,
    /// Distances (px) and predecessors of the nodes; a node the start reaches directly has no
    /// predecessor.
    pub paths: ShortestPaths,
}
