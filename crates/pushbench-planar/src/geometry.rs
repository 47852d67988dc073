//! Plain polygon geometry in body or world coordinates (px, y down).
//!
//! Polygons are vertex lists without a repeated closing vertex. Signed areas follow the
//! usual formula, so a polygon listed counter-clockwise in a y-up frame has positive area;
//! in the y-down screen frame the same list appears clockwise.

/// A point or vector in px.
pub type Point = [f64; 2];

// ---- 2-D vectors and rigid poses --------------------------------------------------------
//
// Small allocation-free helpers every controller and perception use many thousand times per
// plan; one definition keeps their rounding identical. A pose `[x px, y px, θ rad]` maps a
// body-frame point `v` to `p + R(θ)·v` (Chipmunk's sense: positive θ turns +x toward +y).

/// `a + b`.
#[inline]
pub fn add(a: Point, b: Point) -> Point {
    [a[0] + b[0], a[1] + b[1]]
}

/// `a − b`.
#[inline]
pub fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1]]
}

/// `k·a`.
#[inline]
pub fn scale(a: Point, k: f64) -> Point {
    [a[0] * k, a[1] * k]
}

/// Dot product.
#[inline]
pub fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// z-component of the cross product `a × b` (positive: `b` is turned from `a` toward +y).
#[inline]
pub fn cross(a: Point, b: Point) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Euclidean length, px (plain `sqrt`: `hypot` is several times slower and px-sized values
/// cannot overflow).
#[inline]
pub fn norm(a: Point) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// Distance between two points, px.
#[inline]
pub fn dist(a: Point, b: Point) -> f64 {
    norm(sub(a, b))
}

/// `a / |a|` (the zero vector stays zero).
#[inline]
pub fn unit(a: Point) -> Point {
    let n = norm(a);
    if n > 0.0 {
        scale(a, 1.0 / n)
    } else {
        [0.0, 0.0]
    }
}

/// `a` turned by +90° (`(−a_y, a_x)`: the direction `ω × r` takes, the tangent of a normal).
#[inline]
pub fn perp(a: Point) -> Point {
    [-a[1], a[0]]
}

/// `R(θ)·v`.
#[inline]
pub fn rotate(v: Point, theta_rad: f64) -> Point {
    let (s, c) = theta_rad.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// World point of body-frame point `v` under `pose`: `p + R(θ)·v`, px.
#[inline]
pub fn to_world(pose: [f64; 3], v: Point) -> Point {
    add([pose[0], pose[1]], rotate(v, pose[2]))
}

/// Body-frame point of world point `w` under `pose`: `R(−θ)·(w − p)`, px.
#[inline]
pub fn to_body(pose: [f64; 3], w: Point) -> Point {
    rotate(sub(w, [pose[0], pose[1]]), -pose[2])
}

/// Angle wrapped to (−π, π], rad.
#[inline]
pub fn wrap_angle(a_rad: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut a = a_rad % two_pi;
    if a > std::f64::consts::PI {
        a -= two_pi;
    } else if a <= -std::f64::consts::PI {
        a += two_pi;
    }
    a
}

/// `p` clamped into the box `[x_min, y_min, x_max, y_max]`, px.
#[inline]
pub fn clamp_to_box(p: Point, b: [f64; 4]) -> Point {
    [p[0].clamp(b[0], b[2]), p[1].clamp(b[1], b[3])]
}

// ---- polygons ---------------------------------------------------------------------------

/// Signed area (shoelace formula), px².
pub fn signed_area(poly: &[Point]) -> f64 {
    let n = poly.len();
    let mut twice = 0.0;
    for i in 0..n {
        let [x0, y0] = poly[i];
        let [x1, y1] = poly[(i + 1) % n];
        twice += x0 * y1 - x1 * y0;
    }
    0.5 * twice
}

/// Area centroid of a simple polygon (either winding), px.
pub fn centroid(poly: &[Point]) -> Point {
    let n = poly.len();
    let (mut cx, mut cy, mut twice) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let [x0, y0] = poly[i];
        let [x1, y1] = poly[(i + 1) % n];
        let cross = x0 * y1 - x1 * y0;
        twice += cross;
        cx += (x0 + x1) * cross;
        cy += (y0 + y1) * cross;
    }
    [cx / (3.0 * twice), cy / (3.0 * twice)]
}

/// Second moment of area about the origin, ∫(x² + y²) dA, of a simple polygon, px⁴.
///
/// Sign-corrected so that either winding gives a positive value; multiply by the density
/// (mass / area) to get the moment of inertia about the origin.
pub fn polar_second_moment(poly: &[Point]) -> f64 {
    let n = poly.len();
    let mut acc = 0.0;
    for i in 0..n {
        let [x0, y0] = poly[i];
        let [x1, y1] = poly[(i + 1) % n];
        let cross = x0 * y1 - x1 * y0;
        acc += cross * (x0 * x0 + x0 * x1 + x1 * x1 + y0 * y0 + y0 * y1 + y1 * y1);
    }
    let value = acc / 12.0;
    if signed_area(poly) < 0.0 {
        -value
    } else {
        value
    }
}

/// Intersection of two convex polygons (Sutherland–Hodgman), either winding.
///
/// Returns an empty list when they do not overlap. Exact up to floating-point rounding,
/// which is what the coverage metric needs (shapely computes the same area).
pub fn clip_convex(subject: &[Point], clip: &[Point]) -> Vec<Point> {
    let mut output: Vec<Point> = subject.to_vec();
    let n = clip.len();
    if n < 3 || subject.len() < 3 {
        return Vec::new();
    }
    let orientation = if signed_area(clip) >= 0.0 { 1.0 } else { -1.0 };
    let mut input = Vec::with_capacity(output.len() + n);
    for i in 0..n {
        if output.is_empty() {
            break;
        }
        let a = clip[i];
        let b = clip[(i + 1) % n];
        let side = |p: &Point| {
            orientation * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))
        };
        std::mem::swap(&mut input, &mut output);
        output.clear();
        let m = input.len();
        for j in 0..m {
            let p = input[j];
            let q = input[(j + 1) % m];
            let sp = side(&p);
            let sq = side(&q);
            if sp >= 0.0 {
                output.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                output.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
    output
}

/// Distance from `p` to the closed segment `a`–`b`, px.
pub fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

/// Even–odd point-in-ring test (a point exactly on the boundary may go either way).
pub fn point_in_ring(p: Point, ring: &[Point]) -> bool {
    let n = ring.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Axis-aligned bounding box `[min_x, min_y, max_x, max_y]`, px.
pub fn bounds(poly: &[Point]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in poly {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].min(p[1]);
        b[2] = b[2].max(p[0]);
        b[3] = b[3].max(p[1]);
    }
    b
}

/// Rigid transform of a body-frame point by pose `(x, y, θ)`: `p + R(θ)·v`, px.
pub fn transform_point(pose: [f64; 3], v: Point) -> Point {
    let (s, c) = pose[2].sin_cos();
    [pose[0] + c * v[0] - s * v[1], pose[1] + s * v[0] + c * v[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_body_round_trip_and_angle_wrap() {
        let pose = [10.0, -3.0, 0.7];
        let v = [4.0, 9.0];
        let back = to_body(pose, to_world(pose, v));
        assert!((back[0] - v[0]).abs() < 1e-12 && (back[1] - v[1]).abs() < 1e-12);
        let w = to_world(pose, v);
        let t = transform_point(pose, v);
        assert!((w[0] - t[0]).abs() < 1e-12 && (w[1] - t[1]).abs() < 1e-12);
        assert!((wrap_angle(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
        assert_eq!(wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
        assert_eq!(unit([0.0, 0.0]), [0.0, 0.0]);
        let u = unit([3.0, 4.0]);
        assert!((u[0] - 0.6).abs() < 1e-15 && (u[1] - 0.8).abs() < 1e-15);
        assert_eq!(cross([1.0, 0.0], perp([1.0, 0.0])), 1.0);
        assert_eq!(dist([1.0, 1.0], [4.0, 5.0]), 5.0);
    }

    #[test]
    fn square_area_centroid_moment() {
        let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        assert_eq!(signed_area(&sq), 4.0);
        assert_eq!(centroid(&sq), [1.0, 1.0]);
        // ∫(x²+y²) over [0,2]² = 2·(8/3·2) = 32/3.
        assert!((polar_second_moment(&sq) - 32.0 / 3.0).abs() < 1e-12);
        let rev: Vec<_> = sq.iter().rev().copied().collect();
        assert!((polar_second_moment(&rev) - 32.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn clip_overlapping_squares() {
        let a = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let b = [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]];
        assert!((signed_area(&clip_convex(&a, &b)).abs() - 1.0).abs() < 1e-12);
        let far = [[5.0, 5.0], [6.0, 5.0], [6.0, 6.0]];
        assert!(signed_area(&clip_convex(&a, &far)).abs() < 1e-12);
    }
}
