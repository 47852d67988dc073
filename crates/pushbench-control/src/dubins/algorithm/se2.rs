//! Planar poses `[x px, y px, θ rad]` and body twists: the few SE(2) operations the method needs.
//!
//! Angles follow the simulator's convention (`p_world = p + R(θ) p_body` with the usual rotation
//! matrix); in the y-down screen frame a positive angle looks clockwise, but the algebra is the
//! plain right-handed one, so "left" below means positive curvature in that algebra.

pub use pushbench_sim::geometry::{Point, dot, rotate, sub, to_body, to_world, wrap_angle};

use super::limit_surface::Twist;

/// Euclidean norm of a 2-vector, px, by `hypot` (not the shared `sqrt` form: the baseline's
/// figures were measured with it, and a last-bit change moves its chaotic episodes; with the
/// shared `norm` `dubins-refined` lost one of its 650 episodes).
pub fn norm(v: Point) -> f64 {
    v[0].hypot(v[1])
}

/// A planar pose `[x px, y px, θ rad]`.
pub type Pose = [f64; 3];

/// Wraps an angle to [0, 2π), rad.
pub fn mod_two_pi(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w >= std::f64::consts::TAU { 0.0 } else { w }
}

/// Applies a constant body twist for unit time: the exact screw motion (rotation about the
/// twist's centre of rotation, or a straight translation), starting from `pose`.
pub fn integrate_body_twist(pose: Pose, t: Twist) -> Pose {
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
pub fn body_twist_between(from: Pose, to: Pose) -> Twist {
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

/// `a + k b`.
pub fn add_scaled(a: Point, b: Point, k: f64) -> Point {
    [a[0] + k * b[0], a[1] + k * b[1]]
}
