//! The search every approach roadmap shares: shortest paths over a small dense visibility
//! graph whose edges are tested lazily, and the box test for nodes the walls make unreachable.
//!
//! The roadmaps themselves differ in where their nodes sit and what clearance a leg needs:
//! `contact` mitres three nodes around each convex corner of the outline in the world frame,
//! `mpc` samples the offset outline (holes included) in the body frame, the Dubins adapter
//! puts arcs around convex corners and prepends a retreat chain. Each builds its nodes and
//! states its legs' visibility; [`shortest_paths`] searches them. Ties break toward the
//! smaller node index, and an edge's visibility is only tested when it would improve a
//! distance (visibility tests dominate the cost).

use pushbench_planar::geometry::Point;

/// Shortest distances and predecessors from a search.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPaths {
    /// Distance of each node from the sources, px (`f64::INFINITY` if unreached).
    pub dist_px: Vec<f64>,
    /// Predecessor of each node (`usize::MAX` for a source or an unreached node).
    pub prev: Vec<usize>,
}

impl ShortestPaths {
    /// Sources: each `(node, distance px)` starts with that distance and no predecessor.
    pub fn from_sources(n: usize, sources: impl IntoIterator<Item = (usize, f64)>) -> Self {
        let mut paths = ShortestPaths {
            dist_px: vec![f64::INFINITY; n],
            prev: vec![usize::MAX; n],
        };
        for (k, d) in sources {
            paths.dist_px[k] = d;
        }
        paths
    }

    /// The nodes from a source to `target` (both included), or `None` if `target` was not
    /// reached.
    pub fn chain(&self, target: usize) -> Option<Vec<usize>> {
        if !self.dist_px.get(target)?.is_finite() {
            return None;
        }
        let mut chain = vec![target];
        let mut u = target;
        while self.prev[u] != usize::MAX {
            u = self.prev[u];
            chain.push(u);
        }
        chain.reverse();
        Some(chain)
    }
}

/// Dijkstra over a dense graph from the state `paths` (see [`ShortestPaths::from_sources`]),
/// with the nodes in `settled` never expanded or relaxed (`None`: none). The leg from `u` to
/// `v` has length `length(u, v)` px and is usable when `open(u, v)`, which is asked only when
/// the leg would shorten `v`'s distance. Stops once `stop_at` is the nearest unsettled node.
pub fn shortest_paths(
    paths: &mut ShortestPaths,
    settled: Option<Vec<bool>>,
    stop_at: Option<usize>,
    length: impl Fn(usize, usize) -> f64,
    mut open: impl FnMut(usize, usize) -> bool,
) {
    let n = paths.dist_px.len();
    let mut done = settled.unwrap_or_else(|| vec![false; n]);
    for _ in 0..n {
        let mut u = usize::MAX;
        let mut best = f64::INFINITY;
        for (k, &d) in paths.dist_px.iter().enumerate() {
            if !done[k] && d < best {
                best = d;
                u = k;
            }
        }
        if u == usize::MAX || Some(u) == stop_at {
            break;
        }
        done[u] = true;
        for (v, _) in done.iter().enumerate().filter(|(_, settled)| !**settled) {
            let d = best + length(u, v);
            if d < paths.dist_px[v] && open(u, v) {
                paths.dist_px[v] = d;
                paths.prev[v] = u;
            }
        }
    }
}

/// Whether `p` lies in the box `[x_min, y_min, x_max, y_max]` (edges included), px.
pub fn in_box(p: Point, bounds: [f64; 4]) -> bool {
    p[0] >= bounds[0] && p[0] <= bounds[2] && p[1] >= bounds[1] && p[1] <= bounds[3]
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_planar::geometry::dist;

    /// Four corners of a square with the diagonal 0–2 walled off: the route goes round.
    #[test]
    fn routes_round_a_closed_leg_and_stops_early() {
        let nodes = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let blocked = |u: usize, v: usize| (u.min(v), u.max(v)) == (0, 2);
        let mut asked = 0;
        let mut p = ShortestPaths::from_sources(4, [(0, 0.0)]);
        shortest_paths(
            &mut p,
            None,
            None,
            |u, v| dist(nodes[u], nodes[v]),
            |u, v| {
                asked += 1;
                !blocked(u, v)
            },
        );
        assert_eq!(p.dist_px, vec![0.0, 10.0, 20.0, 10.0]);
        // Ties break toward the smaller index: 2 is reached through 1.
        assert_eq!(p.chain(2), Some(vec![0, 1, 2]));
        assert!(asked < 6, "visibility asked {asked} times");
        // Stopping at node 1 leaves 2 unreached through it.
        let mut q = ShortestPaths::from_sources(4, [(0, 0.0)]);
        shortest_paths(
            &mut q,
            None,
            Some(1),
            |u, v| dist(nodes[u], nodes[v]),
            |u, v| !blocked(u, v),
        );
        assert_eq!(q.chain(1), Some(vec![0, 1]));
        assert_eq!(q.chain(2), None);
    }

    #[test]
    fn settled_nodes_are_never_entered_and_sources_start_with_their_distance() {
        let nodes = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]];
        let mut p = ShortestPaths::from_sources(3, [(1, 2.0)]);
        shortest_paths(
            &mut p,
            Some(vec![true, false, false]),
            None,
            |u, v| dist(nodes[u], nodes[v]),
            |_, _| true,
        );
        assert_eq!(p.dist_px, vec![f64::INFINITY, 2.0, 7.0]);
        assert_eq!(p.chain(2), Some(vec![1, 2]));
        assert_eq!(p.chain(0), None);
        assert!(
            in_box([1.0, 2.0], [1.0, 0.0, 3.0, 2.0]) && !in_box([0.9, 1.0], [1.0, 0.0, 3.0, 2.0])
        );
    }
}
