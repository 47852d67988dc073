//! Segments: closest points, distances, orientation and intersection predicates, px.

use crate::geometry::{Point, add, dot, norm, norm_hypot, scale, sub};

/// Closest point on the closed segment `a`–`b` to `p`, and its parameter `t` in [0, 1]
/// (`q = a + t·(b − a)`; a degenerate segment gives `a`, `t = 0`).
#[inline]
pub fn closest_on_segment(p: Point, a: Point, b: Point) -> (Point, f64) {
    let d = sub(b, a);
    let t = segment_parameter(p, a, d);
    (add(a, scale(d, t)), t)
}

/// Parameter of the projection of `p` on the segment from `a` along `d`, clamped to [0, 1].
#[inline]
fn segment_parameter(p: Point, a: Point, d: Point) -> f64 {
    let len2 = dot(d, d);
    if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Distance from `p` to the closed segment `a`–`b`, px, as `|(p − a) − t·(b − a)|` by `hypot`:
/// the form the world's push counter and the letters' simplification were recorded with
/// (`norm(p − closest)` can differ in the last bit, which would move a letter's vertices).
pub fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = sub(b, a);
    let t = segment_parameter(p, a, d);
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

/// `(b − a) × (c − a)`: twice the signed area of triangle `a b c` (positive: `c` lies to the
/// left of `a → b` in the shoelace sense).
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Sine of the turn at `b` on the path a → b → c (positive = left turn in the shoelace sense).
pub fn turn_sine(a: Point, b: Point, c: Point) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1]];
    let v = [c[0] - b[0], c[1] - b[1]];
    let cross = u[0] * v[1] - u[1] * v[0];
    cross / (u[0].hypot(u[1]) * v[0].hypot(v[1]))
}

/// Cosine of the turn at `b` on the path a → b → c (1 = straight on, −1 = doubling back).
pub fn turn_cosine(a: Point, b: Point, c: Point) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1]];
    let v = [c[0] - b[0], c[1] - b[1]];
    (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]))
}

/// Whether the segments `p0`–`p1` and `q0`–`q1` properly cross: each strictly separates the
/// other's ends (touching, or a shared end, does not count).
pub fn segments_cross(p0: Point, p1: Point, q0: Point, q1: Point) -> bool {
    let d1 = orient(q0, q1, p0);
    let d2 = orient(q0, q1, p1);
    let d3 = orient(p0, p1, q0);
    let d4 = orient(p0, p1, q1);
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// Whether `p` lies on the closed segment `ab`, given that it is collinear with it.
fn within(a: Point, b: Point, p: Point) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Whether the closed segments `ab` and `cd` share any point (crossing or touching).
pub fn segments_touch(a: Point, b: Point, c: Point, d: Point) -> bool {
    if segments_cross(a, b, c, d) {
        return true;
    }
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    (d1 == 0.0 && within(c, d, a))
        || (d2 == 0.0 && within(c, d, b))
        || (d3 == 0.0 && within(a, b, c))
        || (d4 == 0.0 && within(a, b, d))
}

/// Distance between the segments `p0`–`p1` and `q0`–`q1`, px (0 when they cross).
pub fn segment_segment_distance(p0: Point, p1: Point, q0: Point, q1: Point) -> f64 {
    segment_segment_distance_by(p0, p1, q0, q1, norm)
}

/// [`segment_segment_distance`] with the end-point distances taken by [`norm_hypot`] (the
/// Dubins method's rounding).
pub fn segment_segment_distance_hypot(p0: Point, p1: Point, q0: Point, q1: Point) -> f64 {
    segment_segment_distance_by(p0, p1, q0, q1, norm_hypot)
}

fn segment_segment_distance_by(
    p0: Point,
    p1: Point,
    q0: Point,
    q1: Point,
    length: fn(Point) -> f64,
) -> f64 {
    if segments_cross(p0, p1, q0, q1) {
        return 0.0;
    }
    let to = |p: Point, a: Point, b: Point| length(sub(p, closest_on_segment(p, a, b).0));
    to(p0, q0, q1)
        .min(to(p1, q0, q1))
        .min(to(q0, p0, p1))
        .min(to(q1, p0, p1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_and_distances() {
        let (q, t) = closest_on_segment([5.0, 3.0], [0.0, 0.0], [10.0, 0.0]);
        assert_eq!((q, t), ([5.0, 0.0], 0.5));
        assert_eq!(
            closest_on_segment([-4.0, 3.0], [0.0, 0.0], [10.0, 0.0]).1,
            0.0
        );
        assert_eq!(segment_distance([-3.0, 4.0], [0.0, 0.0], [10.0, 0.0]), 5.0);
        assert_eq!(
            segment_distance([1.0, 1.0], [2.0, 2.0], [2.0, 2.0]),
            2f64.sqrt()
        );
        let d = segment_segment_distance([0.0, 1.0], [10.0, 1.0], [0.0, 4.0], [10.0, 5.0]);
        assert!((d - 3.0).abs() < 1e-12);
        assert_eq!(
            segment_segment_distance_hypot([0.0, -1.0], [0.0, 1.0], [-1.0, 0.0], [1.0, 0.0]),
            0.0
        );
    }

    #[test]
    fn crossing_and_touching() {
        let (a, b) = ([0.0, 0.0], [2.0, 2.0]);
        assert!(segments_cross(a, b, [0.0, 2.0], [2.0, 0.0]));
        // Sharing an end touches but does not cross.
        assert!(!segments_cross(a, b, [2.0, 2.0], [3.0, 0.0]));
        assert!(segments_touch(a, b, [2.0, 2.0], [3.0, 0.0]));
        assert!(!segments_touch(a, b, [3.0, 3.0], [4.0, 0.0]));
        assert!(orient(a, [1.0, 0.0], [1.0, 1.0]) > 0.0);
        assert!((turn_sine([0.0, 0.0], [1.0, 0.0], [1.0, 1.0]) - 1.0).abs() < 1e-15);
        assert!((turn_cosine([0.0, 0.0], [1.0, 0.0], [0.0, 0.0]) + 1.0).abs() < 1e-15);
    }
}
