//! Rings (closed vertex lists): the even–odd inside test and orientation.

use super::area::signed_area;
use crate::geometry::Point;

/// The edges `(v_k, v_{k+1})` of a ring, the last one back to the first vertex.
pub fn edges(ring: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let n = ring.len();
    (0..n).map(move |k| (ring[k], ring[(k + 1) % n]))
}

/// Even–odd point-in-ring test (a point exactly on the boundary may go either way).
///
/// The one ring test of the workspace: the world's push counter, the letters' simplification,
/// every controller's polygon and perception all call it, so a point near an edge falls on
/// the same side everywhere. Edge `k` runs from vertex `k` to `k + 1`; its crossing with the
/// horizontal through `p` is `a_x + (p_y − a_y)/(b_y − a_y)·(b_x − a_x)`.
pub fn point_in_ring(p: Point, ring: &[Point]) -> bool {
    let mut inside = false;
    for (a, b) in edges(ring) {
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether `p` is inside the material of a polygon with holes: inside the exterior and
/// outside every hole (even–odd, see [`point_in_ring`]).
pub fn point_in_polygon(p: Point, exterior: &[Point], holes: &[Vec<Point>]) -> bool {
    point_in_ring(p, exterior) && !holes.iter().any(|h| point_in_ring(p, h))
}

/// `ring` listed with positive signed area (reversed if it was negative).
pub fn with_positive_area(ring: &[Point]) -> Vec<Point> {
    let mut out = ring.to_vec();
    if signed_area(ring) < 0.0 {
        out.reverse();
    }
    out
}

/// `ring` listed with negative signed area (reversed if it was positive): the orientation of
/// holes when the exterior is positive, so that the material is always on the same side.
pub fn with_negative_area(ring: &[Point]) -> Vec<Point> {
    let mut out = ring.to_vec();
    if signed_area(ring) > 0.0 {
        out.reverse();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_triangle_with_hole() {
        let tri = [[0.0, 0.0], [12.0, 0.0], [0.0, 12.0]];
        let hole = [vec![[2.0, 2.0], [4.0, 2.0], [2.0, 4.0]]];
        assert!(point_in_ring([1.0, 1.0], &tri));
        assert!(!point_in_ring([7.0, 7.0], &tri));
        assert!(point_in_polygon([1.0, 5.0], &tri, &hole));
        assert!(!point_in_polygon([2.5, 2.5], &tri, &hole));
        assert_eq!(edges(&tri).count(), 3);
        let rev: Vec<Point> = tri.iter().rev().copied().collect();
        assert!(signed_area(&with_positive_area(&rev)) > 0.0);
        assert!(signed_area(&with_negative_area(&tri)) < 0.0);
        assert_eq!(with_positive_area(&tri), tri.to_vec());
    }
}
