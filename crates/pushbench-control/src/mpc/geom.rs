//! Plain 2-D vector and polygon helpers in px (y down, angles in rad, Chipmunk's sense).
//!
//! The planner needs signed distances and closest points between the pusher disc and the
//! letter many thousand times per plan, so these are small allocation-free functions.

pub use pushbench_sim::geometry::{
    Point, add, clamp_to_box, cross, dist, dot, norm, perp, rotate, scale, sub, to_body, to_world,
    unit, wrap_angle,
};

/// Closest point on segment `a`–`b` to `p` and its parameter in [0, 1].
pub fn closest_on_segment(p: Point, a: Point, b: Point) -> (Point, f64) {
    let d = sub(b, a);
    let len2 = dot(d, d);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (add(a, scale(d, t)), t)
}

/// Whether the open segments `p0`–`p1` and `q0`–`q1` cross (touching at ends does not count).
pub fn segments_cross(p0: Point, p1: Point, q0: Point, q1: Point) -> bool {
    let d1 = cross(sub(q1, q0), sub(p0, q0));
    let d2 = cross(sub(q1, q0), sub(p1, q0));
    let d3 = cross(sub(p1, p0), sub(q0, p0));
    let d4 = cross(sub(p1, p0), sub(q1, p0));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// Distance between segments `p0`–`p1` and `q0`–`q1`, px.
pub fn segment_segment_distance(p0: Point, p1: Point, q0: Point, q1: Point) -> f64 {
    if segments_cross(p0, p1, q0, q1) {
        return 0.0;
    }
    let a = dist(closest_on_segment(p0, q0, q1).0, p0);
    let b = dist(closest_on_segment(p1, q0, q1).0, p1);
    let c = dist(closest_on_segment(q0, p0, p1).0, q0);
    let d = dist(closest_on_segment(q1, p0, p1).0, q1);
    a.min(b).min(c).min(d)
}

/// Even–odd point-in-ring test.
pub fn ring_contains(ring: &[Point], p: Point) -> bool {
    let n = ring.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (ring[i], ring[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Signed area (shoelace), px².
pub fn signed_area(ring: &[Point]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| cross(ring[i], ring[(i + 1) % n]))
        .sum::<f64>()
        * 0.5
}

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
}

/// A polygon with holes, body frame: the letter's outline as the pusher sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Ring 0 is the exterior (positive signed area), then the holes (negative).
    pub rings: Vec<Vec<Point>>,
}

impl Polygon {
    /// Builds the polygon, re-orienting rings so that the material is always on the left.
    pub fn new(exterior: &[Point], holes: &[Vec<Point>]) -> Polygon {
        let mut rings = Vec::with_capacity(1 + holes.len());
        let mut ext = exterior.to_vec();
        if signed_area(&ext) < 0.0 {
            ext.reverse();
        }
        rings.push(ext);
        for h in holes {
            let mut h = h.clone();
            if signed_area(&h) > 0.0 {
                h.reverse();
            }
            rings.push(h);
        }
        Polygon { rings }
    }

    /// Whether `p` is inside the material (inside the exterior, outside every hole).
    pub fn contains(&self, p: Point) -> bool {
        ring_contains(&self.rings[0], p) && !self.rings[1..].iter().any(|h| ring_contains(h, p))
    }

    /// The closest boundary point to `p`.
    pub fn closest(&self, p: Point) -> Closest {
        let mut best = Closest {
            point: p,
            dist_px: f64::INFINITY,
            ring: 0,
            edge: 0,
        };
        for (r, ring) in self.rings.iter().enumerate() {
            let n = ring.len();
            for k in 0..n {
                let (q, _) = closest_on_segment(p, ring[k], ring[(k + 1) % n]);
                let d = dist(p, q);
                if d < best.dist_px {
                    best = Closest {
                        point: q,
                        dist_px: d,
                        ring: r,
                        edge: k,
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
            let n = ring.len();
            for k in 0..n {
                d = d.min(segment_segment_distance(a, b, ring[k], ring[(k + 1) % n]));
            }
        }
        d
    }

    /// Which free region `p` lies in: `Some(0)` outside the exterior, `Some(i)` inside hole
    /// `i` (1-based ring index), `None` inside the material.
    pub fn region(&self, p: Point) -> Option<usize> {
        if !ring_contains(&self.rings[0], p) {
            return Some(0);
        }
        (1..self.rings.len()).find(|&i| ring_contains(&self.rings[i], p))
    }

    /// Vertices of every ring.
    pub fn vertices(&self) -> impl Iterator<Item = Point> + '_ {
        self.rings.iter().flatten().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }

    #[test]
    fn rotation_and_wrap() {
        let v = rotate([1.0, 0.0], std::f64::consts::FRAC_PI_2);
        assert!((v[0]).abs() < 1e-15 && (v[1] - 1.0).abs() < 1e-15);
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        let pose = [10.0, 20.0, 0.7];
        let b = to_body(pose, to_world(pose, [3.0, -4.0]));
        assert!((b[0] - 3.0).abs() < 1e-12 && (b[1] + 4.0).abs() < 1e-12);
    }
}
