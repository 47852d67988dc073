//! The quasi-static point push with Coulomb friction between the pusher and the block.
//!
//! A block with no momentum (space damping 0: its velocity is gone at every substep) takes
//! the twist of the contact impulse `j = (jn, jt)` along the normal `n` (into the block) and
//! the tangent `t = perp(n)`: CoG velocity `jn·n + jt·t` (mass 1), angular velocity
//! `(jn·(r×n) + jt·(r×t))/k` with `r` the contact point from the CoG and `k = I/m`. The
//! contact point then moves at `W·j` in the `(n, t)` frame, with the inverse effective mass
//! `W = [[1 + rn²/k, rn·rt/k], [rn·rt/k, 1 + rt²/k]]` (`rn = r×n`, `rt = r×t`). Under Coulomb's
//! law with friction coefficient μ the contact either
//!
//! - **sticks**: the contact point moves with the disc, `W·j = u` (`u` the disc's velocity in
//!   the `(n, t)` frame) — the minimum-norm twist in the mass metric that matches both
//!   components — as long as the impulse lies in the cone, `|jt| ≤ μ·jn`; or
//! - **slides** on the cone's edge, `jt = ±μ·jn` (the sign of the sticking `jt`), with `jn`
//!   matching the normal component alone: `jn = u_n / (W_nn ± μ·W_nt)`.
//!
//! μ = 0 is the frictionless push of [`crate::push_model`] (`jt = 0`, `jn = u_n/W_nn`). A
//! disc that moves exactly with the frictionless contact point's velocity sticks with
//! `jt = 0` for every μ: the frictionless arcs the planners follow are unchanged by friction
//! so long as the disc keeps to its body-fixed contact point; friction only changes what a
//! disc moving otherwise (sliding along a face, arriving at an angle) does to the block.

use crate::geometry::{Point, add, cross, dot, perp, scale};

/// The block's motion under one push, and how the contact behaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionPush {
    /// CoG velocity, in the frame of the inputs, px/s.
    pub v_cog: Point,
    /// Angular velocity, rad/s.
    pub omega_rad_s: f64,
    /// Normal and tangent impulse (mass 1), px/s.
    pub impulse: [f64; 2],
    /// Whether the contact sticks (`false`: the disc slides on the face).
    pub sticking: bool,
}

/// The twist of a zero-momentum block pushed at the contact point `r` (from the CoG, px) with
/// inward normal `normal_in` (unit) by a disc moving at `disc_v` (px/s), with friction
/// coefficient `mu` and `k = I/m` (px²); all vectors in one frame. A disc moving away from
/// the face (`u_n ≤ 0`) does not push: the twist is zero.
pub fn friction_push(
    r: Point,
    normal_in: Point,
    disc_v: Point,
    mu: f64,
    inertia_ratio_px2: f64,
) -> FrictionPush {
    let (n, t) = (normal_in, perp(normal_in));
    let k = inertia_ratio_px2;
    let (un, ut) = (dot(disc_v, n), dot(disc_v, t));
    if un <= 0.0 {
        return FrictionPush {
            v_cog: [0.0, 0.0],
            omega_rad_s: 0.0,
            impulse: [0.0, 0.0],
            sticking: true,
        };
    }
    let (rn, rt) = (cross(r, n), cross(r, t));
    let (wnn, wnt, wtt) = (1.0 + rn * rn / k, rn * rt / k, 1.0 + rt * rt / k);
    let det = wnn * wtt - wnt * wnt;
    let stick = [(wtt * un - wnt * ut) / det, (wnn * ut - wnt * un) / det];
    let (impulse, sticking) = if stick[0] >= 0.0 && stick[1].abs() <= mu * stick[0] {
        (stick, true)
    } else {
        let s = if stick[1] >= 0.0 { 1.0 } else { -1.0 };
        let jn = un / (wnn + s * mu * wnt);
        ([jn, s * mu * jn], false)
    };
    FrictionPush {
        v_cog: add(scale(n, impulse[0]), scale(t, impulse[1])),
        omega_rad_s: (impulse[0] * rn + impulse[1] * rt) / k,
        impulse,
        sticking,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{norm, rotate, sub};
    use crate::push_model::{Inertia, point_rate, push_twist};

    const K: f64 = 3000.0;

    /// The contact point's velocity under a push, `(v + ω × r)`.
    fn point_velocity(p: &FrictionPush, r: Point) -> Point {
        add(p.v_cog, scale(perp(r), p.omega_rad_s))
    }

    #[test]
    fn frictionless_is_the_normal_push() {
        let (r, n) = ([30.0, -45.0], [0.0, 1.0]);
        let p = friction_push(r, n, [70.0, 100.0], 0.0, K);
        // jt = 0 and the contact point's normal speed matches the disc's.
        assert_eq!(p.impulse[1], 0.0);
        assert!((dot(point_velocity(&p, r), n) - 100.0).abs() < 1e-9);
        let rn = cross(r, n);
        assert!((p.impulse[0] - 100.0 / (1.0 + rn * rn / K)).abs() < 1e-9);
    }

    #[test]
    fn sticking_moves_the_contact_point_with_the_disc() {
        let (r, n) = ([30.0, -45.0], [0.0, 1.0]);
        let u = [20.0, 100.0];
        let p = friction_push(r, n, u, 0.6, K);
        assert!(p.sticking);
        let v = point_velocity(&p, r);
        assert!(norm(sub(v, u)) < 1e-9, "{v:?}");
        assert!(p.impulse[1].abs() <= 0.6 * p.impulse[0]);
    }

    #[test]
    fn sliding_keeps_to_the_cone_edge_and_the_normal_speed() {
        let (r, n) = ([-20.0, -45.0], [0.0, 1.0]);
        let u = [150.0, 100.0];
        for mu in [0.1, 0.3] {
            let p = friction_push(r, n, u, mu, K);
            assert!(!p.sticking);
            assert!((p.impulse[1].abs() - mu * p.impulse[0]).abs() < 1e-12);
            let v = point_velocity(&p, r);
            assert!((dot(v, n) - 100.0).abs() < 1e-9);
            // The friction impulse drags the block along the disc's slip, never past it.
            let t = perp(n);
            assert!(p.impulse[1] * dot(u, t) > 0.0);
            assert!(dot(sub(v, u), t) * p.impulse[1] < 0.0);
        }
    }

    #[test]
    fn a_disc_on_its_frictionless_contact_point_sticks_without_friction_force() {
        // The disc moving with the frictionless arc's contact point: every μ gives jt = 0.
        let inertia = Inertia {
            cog: [0.0, 45.0],
            inertia_ratio_px2: K,
        };
        let (c, normal_out) = ([35.0, 0.0], [0.0, -1.0]);
        let tw = push_twist(c, normal_out, &inertia);
        let theta = 0.4;
        let u = scale(point_rate(c, inertia.cog, &tw, theta), 120.0);
        let r = rotate(sub(c, inertia.cog), theta);
        let n = rotate([0.0, 1.0], theta);
        let p0 = friction_push(r, n, u, 0.0, K);
        for mu in [0.05, 0.3, 0.6] {
            let p = friction_push(r, n, u, mu, K);
            assert!(p.sticking);
            assert!(p.impulse[1].abs() < 1e-9);
            assert!(norm(sub(p.v_cog, p0.v_cog)) < 1e-9);
            assert!((p.omega_rad_s - p0.omega_rad_s).abs() < 1e-12);
        }
    }

    #[test]
    fn a_receding_disc_does_not_push() {
        let p = friction_push([0.0, -45.0], [0.0, 1.0], [50.0, -10.0], 0.5, K);
        assert_eq!(p.v_cog, [0.0, 0.0]);
        assert_eq!(p.omega_rad_s, 0.0);
    }
}
