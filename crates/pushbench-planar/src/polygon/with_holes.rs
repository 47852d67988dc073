//! A polygon with holes as a distance field: inside tests, closest boundary points, signed
//! distances and clearances of segments, in its own (body) frame, px.

use super::ring::{edges, point_in_ring, with_negative_area, with_positive_area};
use super::segment::{closest_on_segment, segment_segment_distance};
use crate::geometry::{Point, norm, norm_hypot, sub};

/// The closest boundary feature of a polygon to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Closest boundary point, px.
    pub point: Point,
    /// Unsigned distance to it, px.
    pub dist_px: f64,
    /// Ring index (0 = exterior, 1.. = holes).
    pub ring: usize,
    /// Edge index within the ring (edge `k` runs from vertex `k` to `k + 1`).
    pub edge: usize,
    /// Where on the edge, in [0, 1] (0: at vertex `k`, 1: at vertex `k + 1`).
    pub t: f64,
}

/// A polygon with holes: the exterior (positive signed area) and the holes (negative), so the
/// material is always on the left of every ring.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Ring 0 is the exterior, then the holes.
    pub rings: Vec<Vec<Point>>,
}

impl Polygon {
    /// Builds the polygon, re-orienting rings so that the material is always on the left.
    pub fn new(exterior: &[Point], holes: &[Vec<Point>]) -> Polygon {
        let mut rings = Vec::with_capacity(1 + holes.len());
        rings.push(with_positive_area(exterior));
        rings.extend(holes.iter().map(|h| with_negative_area(h)));
        Polygon { rings }
    }

    /// The exterior ring.
    pub fn exterior(&self) -> &[Point] {
        &self.rings[0]
    }

    /// The hole rings.
    pub fn holes(&self) -> &[Vec<Point>] {
        &self.rings[1..]
    }

    /// Whether `p` is inside the material (inside the exterior, outside every hole).
    pub fn contains(&self, p: Point) -> bool {
        point_in_ring(p, &self.rings[0]) && !self.rings[1..].iter().any(|h| point_in_ring(p, h))
    }

    /// Whether `p` is inside the exterior ring (material or a hole).
    pub fn inside_exterior(&self, p: Point) -> bool {
        point_in_ring(p, &self.rings[0])
    }

    /// The closest boundary point to `p` (the first of equally close ones, rings and edges in
    /// order).
    pub fn closest(&self, p: Point) -> Closest {
        self.closest_by(p, norm)
    }

    /// [`Polygon::closest`] with distances by [`norm_hypot`] (the Dubins method's rounding).
    pub fn closest_hypot(&self, p: Point) -> Closest {
        self.closest_by(p, norm_hypot)
    }

    fn closest_by(&self, p: Point, length: fn(Point) -> f64) -> Closest {
        let mut best = Closest {
            point: p,
            dist_px: f64::INFINITY,
            ring: 0,
            edge: 0,
            t: 0.0,
        };
        for (r, ring) in self.rings.iter().enumerate() {
            for (k, (a, b)) in edges(ring).enumerate() {
                let (q, t) = closest_on_segment(p, a, b);
                let d = length(sub(p, q));
                if d < best.dist_px {
                    best = Closest {
                        point: q,
                        dist_px: d,
                        ring: r,
                        edge: k,
                        t,
                    };
                }
            }
        }
        best
    }

    /// Signed distance from `p` to the boundary, px (negative inside the material).
    pub fn signed_distance(&self, p: Point) -> f64 {
        let d = self.closest(p).dist_px;
        if self.contains(p) { -d } else { d }
    }

    /// Unsigned distance from segment `a`–`b` to the boundary, px (0 if it crosses it).
    pub fn segment_distance(&self, a: Point, b: Point) -> f64 {
        let mut d = f64::INFINITY;
        for ring in &self.rings {
            for (c, e) in edges(ring) {
                d = d.min(segment_segment_distance(a, b, c, e));
            }
        }
        d
    }

    /// Which free region `p` lies in: `Some(0)` outside the exterior, `Some(i)` inside hole
    /// `i` (1-based ring index), `None` inside the material.
    pub fn region(&self, p: Point) -> Option<usize> {
        if !point_in_ring(p, &self.rings[0]) {
            return Some(0);
        }
        (1..self.rings.len()).find(|&i| point_in_ring(p, &self.rings[i]))
    }

    /// Vertices of every ring.
    pub fn vertices(&self) -> impl Iterator<Item = Point> + '_ {
        self.rings.iter().flatten().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::signed_area;

    #[test]
    fn square_with_hole_distances() {
        let sq = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let hole = vec![[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]];
        let p = Polygon::new(&sq, &[hole]);
        assert_eq!(p.signed_distance([5.0, 5.0]), 1.0);
        assert_eq!(p.signed_distance([13.0, 5.0]), 3.0);
        assert_eq!(p.signed_distance([2.0, 5.0]), -2.0);
        assert_eq!(p.region([5.0, 5.0]), Some(1));
        assert_eq!(p.region([20.0, 5.0]), Some(0));
        assert_eq!(p.region([1.0, 1.0]), None);
        assert!(signed_area(&p.rings[1]) < 0.0);
        assert!(p.inside_exterior([5.0, 5.0]) && !p.contains([5.0, 5.0]));
        let c = p.closest_hypot([12.0, 12.0]);
        assert_eq!((c.point, c.ring, c.t), ([10.0, 10.0], 0, 1.0));
        assert!((c.dist_px - 8f64.sqrt()).abs() < 1e-15);
        assert_eq!(p.segment_distance([12.0, 0.0], [12.0, 10.0]), 2.0);
        assert_eq!(p.segment_distance([5.0, 5.0], [5.0, 15.0]), 0.0);
        assert_eq!(p.vertices().count(), 8);
        assert_eq!(p.holes().len(), 1);
    }
}
