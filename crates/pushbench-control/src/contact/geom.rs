//! 2-D vector and pose helpers of the contact controller: the shared ones from
//! [`pushbench_sim::geometry`], and the two only it needs.
//!
//! Coordinates are the simulator's: px, y down; angles rad, positive turning +x toward +y
//! (Chipmunk's convention). A pose `[x, y, θ]` maps a body-frame point `v` to `p + R(θ)·v`.

pub use pushbench_sim::geometry::{
    Point, add, clamp_to_box, cross, dot, norm, perp, rotate, scale, sub, to_body, to_world, unit,
    wrap_angle,
};

/// Angle of a vector, rad.
pub fn angle_of(a: Point) -> f64 {
    a[1].atan2(a[0])
}

/// Distance from `p` to segment `a`–`b` and the closest point on it.
pub fn closest_on_segment(p: Point, a: Point, b: Point) -> (f64, Point) {
    let d = sub(b, a);
    let len2 = dot(d, d);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = add(a, scale(d, t));
    (norm(sub(p, q)), q)
}
