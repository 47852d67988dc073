//! 2-D vectors, angles and rigid poses in px (y down) and rad.
//!
//! A pose `[x px, y px, θ rad]` maps a body-frame point `v` to `p + R(θ)·v` (Chipmunk's sense:
//! positive θ turns +x toward +y; in the y-down screen frame that looks clockwise, but the
//! algebra is the plain right-handed one). Small allocation-free helpers every controller and
//! perception call many thousand times per plan; one definition keeps their rounding
//! identical. Where two callers were measured with different roundings of the same quantity
//! both forms are here under their own names ([`norm`] / [`norm_hypot`], [`to_world`] /
//! [`transform_point`]), so that no result moves.

/// A point or vector in px.
pub type Point = [f64; 2];

/// A planar pose `[x px, y px, θ rad]` (or a body twist `[v_x, v_y, ω]` in the same layout).
pub type Pose = [f64; 3];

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

/// Euclidean length by `hypot`, px: the Dubins method's figures were measured with it, and a
/// last-bit change moves its chaotic episodes (with [`norm`] `dubins-refined` lost one of its
/// 650 episodes), so it keeps this form.
#[inline]
pub fn norm_hypot(a: Point) -> f64 {
    a[0].hypot(a[1])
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
pub fn to_world(pose: Pose, v: Point) -> Point {
    add([pose[0], pose[1]], rotate(v, pose[2]))
}

/// Body-frame point of world point `w` under `pose`: `R(−θ)·(w − p)`, px.
#[inline]
pub fn to_body(pose: Pose, w: Point) -> Point {
    rotate(sub(w, [pose[0], pose[1]]), -pose[2])
}

/// `a + k·b`.
#[inline]
pub fn add_scaled(a: Point, b: Point, k: f64) -> Point {
    [a[0] + k * b[0], a[1] + k * b[1]]
}

/// Angle of a vector from +x, rad (`atan2(y, x)`).
#[inline]
pub fn angle_of(a: Point) -> f64 {
    a[1].atan2(a[0])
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

/// Orders points by x, then y (a total order: `total_cmp` on each coordinate).
pub fn cmp_xy(a: &Point, b: &Point) -> std::cmp::Ordering {
    a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1]))
}

/// Orders points by y, then x: top to bottom, then left to right on the y-down screen.
pub fn cmp_yx(a: &Point, b: &Point) -> std::cmp::Ordering {
    a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0]))
}

/// Angle wrapped to [0, 2π), rad.
pub fn mod_two_pi(a_rad: f64) -> f64 {
    let w = a_rad.rem_euclid(std::f64::consts::TAU);
    if w >= std::f64::consts::TAU { 0.0 } else { w }
}

/// Rigid transform of a body-frame point by pose `(x, y, θ)`: `p + R(θ)·v`, px, summed as
/// `(x + c·v_x) − s·v_y` rather than [`to_world`]'s `x + (c·v_x − s·v_y)`: the random goals
/// and perception's fits were recorded with this rounding.
pub fn transform_point(pose: Pose, v: Point) -> Point {
    let (s, c) = pose[2].sin_cos();
    [pose[0] + c * v[0] - s * v[1], pose[1] + s * v[0] + c * v[1]]
}

/// Origin pose of a body whose body-frame point `v` lies at world point `w` with angle
/// `theta_rad`: `[w − R(θ)·v, θ]` (e.g. the pose from a centre-of-gravity position).
#[inline]
pub fn pose_from_point(w: Point, v: Point, theta_rad: f64) -> Pose {
    let o = sub(w, rotate(v, theta_rad));
    [o[0], o[1], theta_rad]
}

/// Applies a constant body twist `[v_x, v_y, ω]` for unit time: the exact screw motion
/// (rotation about the twist's centre of rotation, or a straight translation) from `pose`.
pub fn integrate_body_twist(pose: Pose, t: Pose) -> Pose {
    let w = t[2];
    let local = if w.abs() < 1e-9 {
        [t[0], t[1]]
    } else {
        // ∫₀¹ R(w s) v ds = [sin w, −(1−cos w); 1−cos w, sin w] v / w.
        let (s, c) = w.sin_cos();
        [
            (s * t[0] - (1.0 - c) * t[1]) / w,
            ((1.0 - c) * t[0] + s * t[1]) / w,
        ]
    };
    let d = rotate(local, pose[2]);
    [pose[0] + d[0], pose[1] + d[1], pose[2] + w]
}

/// The body twist that takes `from` to `to` in unit time (inverse of [`integrate_body_twist`]).
pub fn body_twist_between(from: Pose, to: Pose) -> Pose {
    let w = wrap_angle(to[2] - from[2]);
    let d = rotate([to[0] - from[0], to[1] - from[1]], -from[2]);
    if w.abs() < 1e-9 {
        return [d[0], d[1], w];
    }
    // Invert the 2×2 map of integrate_body_twist.
    let (s, c) = w.sin_cos();
    let (a, b) = (s / w, (1.0 - c) / w);
    let det = a * a + b * b;
    [(a * d[0] + b * d[1]) / det, (-b * d[0] + a * d[1]) / det, w]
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
    fn twist_integration_round_trip() {
        let from = [3.0, -2.0, 0.4];
        for t in [[10.0, 2.0, 0.7], [5.0, -1.0, 0.0]] {
            let to = integrate_body_twist(from, t);
            let back = body_twist_between(from, to);
            for k in 0..3 {
                assert!((back[k] - t[k]).abs() < 1e-12, "{back:?} vs {t:?}");
            }
        }
        assert_eq!(mod_two_pi(-0.5), std::f64::consts::TAU - 0.5);
        assert_eq!(norm_hypot([3.0, 4.0]), 5.0);
        let p = pose_from_point(to_world(from, [1.0, 2.0]), [1.0, 2.0], from[2]);
        assert!((p[0] - from[0]).abs() < 1e-12 && (p[1] - from[1]).abs() < 1e-12);
    }
}
