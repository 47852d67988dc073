//! The quasi-static frictionless point push, in closed form.
//!
//! With the world's `space.damping = 0` the block keeps no momentum: each substep its velocity
//! is what the contact impulse gives it. A frictionless contact can only push along its
//! normal, so the impulse is `j·f` at the contact point `q` (`f` the unit push direction, into
//! the block), and the block's twist is the inverse mass matrix times that generalised force:
//! CoG velocity `j·f/m`, angular velocity `j·((q − cog) × f)/I` (the minimum-norm twist in the
//! mass metric that gives the contact point the pusher's normal speed). Measured per px of CoG
//! travel, a contact held at a fixed body point therefore moves the CoG along the body-fixed
//! direction `f` while turning at the constant rate `κ = ((q − cog) × f)/(I/m)` rad/px: a
//! circular arc in SE(2), whose end pose [`advance`] gives exactly. Mass itself cancels; only
//! the centre of gravity and `I/m` matter, and the pusher travels `1 + arm²/(I/m)` px along
//! the normal per px of CoG travel.
//!
//! The arc is integrated in two forms, each rounding as a controller's figures were measured:
//! [`advance`] (the MPC's, per px of CoG travel, forwards or backwards) and [`push_arc`] (the
//! contact controller's, per px of pusher travel, as a chord at the mid heading).

use crate::geometry::{
    Point, Pose, add, cross, dot, pose_from_point, rotate, scale, sub, to_world,
};

/// What the push model needs of the block's mass distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Centre of gravity, body frame, px.
    pub cog: Point,
    /// Moment of inertia about the CoG over mass, `I/m` (the squared radius of gyration),
    /// px².
    pub inertia_ratio_px2: f64,
}

/// The motion a contact held at one body point produces, per px of CoG travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushTwist {
    /// Body-frame unit direction of the CoG's motion (the push direction, into the block).
    pub dir: Point,
    /// Rotation per px of CoG travel, rad/px (positive turns x toward y).
    pub kappa_per_px: f64,
    /// Pusher travel along the normal per px of CoG travel (`1 + arm²/(I/m)`, arm the moment
    /// arm `(q − cog) × dir`, px).
    pub normal_gain: f64,
}

/// The twist of a push at body point `point` of a face whose outward normal is `normal_out`
/// (unit, body frame).
pub fn push_twist(point: Point, normal_out: Point, inertia: &Inertia) -> PushTwist {
    let f = scale(normal_out, -1.0);
    let arm_px = cross(sub(point, inertia.cog), f);
    PushTwist {
        dir: f,
        kappa_per_px: arm_px / inertia.inertia_ratio_px2,
        normal_gain: 1.0 + arm_px * arm_px / inertia.inertia_ratio_px2,
    }
}

/// The origin pose after the CoG (body point `cog`) has travelled `ell_px` along the arc of
/// `tw` from origin pose `pose` (negative `ell_px` runs the arc backwards, which planning from
/// the goal uses).
pub fn advance(pose: Pose, cog: Point, tw: &PushTwist, ell_px: f64) -> Pose {
    let g = to_world(pose, cog);
    let th = pose[2];
    let k = tw.kappa_per_px;
    let turn = k * ell_px;
    let disp = if turn.abs() < 1e-9 {
        // Second-order expansion of the arc: straight plus the start of the bend.
        let d0 = rotate(tw.dir, th);
        let d1 = rotate(tw.dir, th + std::f64::consts::FRAC_PI_2);
        add(scale(d0, ell_px), scale(d1, 0.5 * turn * ell_px))
    } else {
        // ∫₀ˡ R(θ + κs)·u ds = (S(θ + κl) − S(θ))·u / κ with S(φ) = [[sin φ, cos φ], [−cos φ, sin φ]].
        let (s1, c1) = (th + turn).sin_cos();
        let (s0, c0) = th.sin_cos();
        let u = tw.dir;
        let a = [s1 * u[0] + c1 * u[1], -c1 * u[0] + s1 * u[1]];
        let b = [s0 * u[0] + c0 * u[1], -c0 * u[0] + s0 * u[1]];
        scale(sub(a, b), 1.0 / k)
    };
    pose_from_point(add(g, disp), cog, th + turn)
}

/// The origin pose after a push of `travel_px` of pusher travel along the normal, with the
/// body-frame contact point `contact` and push direction `normal_in` (unit, into the block)
/// held fixed: the arc of [`advance`] by `travel_px / normal_gain` px of CoG travel, computed
/// as the CoG's chord `R(θ + Δθ/2)·v·travel·sinc(Δθ/2)` with the twist per px of pusher travel
/// `v = n/(1 + arm²/k)`, `ω = arm/k/(1 + arm²/k)` (the contact controller's rounding).
pub fn push_arc(
    inertia: &Inertia,
    pose: Pose,
    contact: Point,
    normal_in: Point,
    travel_px: f64,
) -> Pose {
    let arm_px = cross(sub(contact, inertia.cog), normal_in);
    let k = inertia.inertia_ratio_px2;
    let lambda = 1.0 / (1.0 + arm_px * arm_px / k);
    let v_cog = scale(normal_in, lambda);
    let omega_rad_per_px = lambda * arm_px / k;
    let g0 = to_world(pose, inertia.cog);
    let dtheta = omega_rad_per_px * travel_px;
    let mid = pose[2] + 0.5 * dtheta;
    let chord = scale(rotate(v_cog, mid), travel_px * sinc(0.5 * dtheta));
    pose_from_point(add(g0, chord), inertia.cog, pose[2] + dtheta)
}

/// `sin(x)/x`, stable near zero.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-6 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// World velocity of the body point `b` per px of CoG travel under `tw` at angle `theta_rad`
/// (how fast the pusher must move to stay on that point).
pub fn point_rate(b: Point, cog: Point, tw: &PushTwist, theta_rad: f64) -> Point {
    rotate(body_point_rate(b, cog, tw), theta_rad)
}

/// Magnitude of [`point_rate`], px per px of CoG travel.
pub fn point_speed(b: Point, cog: Point, tw: &PushTwist) -> f64 {
    let v = body_point_rate(b, cog, tw);
    dot(v, v).sqrt()
}

/// Body-frame velocity of body point `b` per px of CoG travel: `dir + κ·ẑ × (b − cog)`.
fn body_point_rate(b: Point, cog: Point, tw: &PushTwist) -> Point {
    let r = sub(b, cog);
    add(tw.dir, scale([-r[1], r[0]], tw.kappa_per_px))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tee() -> Inertia {
        Inertia {
            cog: [0.0, 45.0],
            inertia_ratio_px2: 3000.0,
        }
    }

    #[test]
    fn push_through_cog_translates() {
        let inr = Inertia {
            cog: [0.0, 0.0],
            inertia_ratio_px2: 2500.0,
        };
        let tw = push_twist([-50.0, 0.0], [-1.0, 0.0], &inr);
        assert_eq!(tw.dir, [1.0, 0.0]);
        assert!(tw.kappa_per_px.abs() < 1e-15);
        assert!((tw.normal_gain - 1.0).abs() < 1e-15);
        let p = advance([100.0, 100.0, 0.0], [0.0, 0.0], &tw, 30.0);
        assert!((p[0] - 130.0).abs() < 1e-12 && (p[1] - 100.0).abs() < 1e-12);
        // Top face centre of the T, pushing +y: r = (0, −45) is parallel to the push.
        let pose = push_arc(&tee(), [100.0, 100.0, 0.3], [0.0, 0.0], [0.0, 1.0], 20.0);
        assert!((pose[2] - 0.3).abs() < 1e-12);
    }

    #[test]
    fn offset_pushes_rotate_opposite_ways() {
        let p = tee();
        // Top face, right of centre: r × f = x > 0 → θ increases.
        let right = push_twist([40.0, 0.0], [0.0, -1.0], &p);
        let left = push_twist([-40.0, 0.0], [0.0, -1.0], &p);
        assert!(right.kappa_per_px > 0.0 && left.kappa_per_px < 0.0);
        assert!((right.kappa_per_px + left.kappa_per_px).abs() < 1e-15);
        // The offset push needs more pusher travel per px of CoG travel.
        assert!(right.normal_gain > 1.0);
    }

    #[test]
    fn offset_push_matches_integration_and_reverses() {
        let inr = Inertia {
            cog: [3.0, -7.0],
            inertia_ratio_px2: 3000.0,
        };
        // Push the left face below the CoG: force +x at y = 40 (below): torque r×f < 0.
        let tw = push_twist([-50.0, 40.0], [-1.0, 0.0], &inr);
        assert!(tw.kappa_per_px < 0.0);
        let start = [200.0, 150.0, 0.4];
        let exact = advance(start, inr.cog, &tw, 80.0);
        // Euler integration with tiny steps must agree.
        let mut p = start;
        for _ in 0..80_000 {
            p = advance(p, inr.cog, &tw, 0.001);
        }
        for i in 0..3 {
            assert!((p[i] - exact[i]).abs() < 1e-6, "{p:?} vs {exact:?}");
        }
        // Backwards undoes forwards.
        let back = advance(exact, inr.cog, &tw, -80.0);
        for i in 0..3 {
            assert!((back[i] - start[i]).abs() < 1e-9);
        }
    }

    #[test]
    fn both_integrations_trace_the_same_arc() {
        let p = tee();
        let (c, n) = ([35.0, 0.0], [0.0, 1.0]);
        let tw = push_twist(c, [0.0, -1.0], &p);
        let pose = [150.0, 260.0, -0.7];
        let a = push_arc(&p, pose, c, n, 90.0);
        let b = advance(pose, p.cog, &tw, 90.0 / tw.normal_gain);
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn arc_keeps_contact_point_speed_along_normal() {
        let p = tee();
        let pose0 = [200.0, 200.0, 0.0];
        let c = [30.0, 0.0];
        let n = [0.0, 1.0];
        let eps = 1e-4;
        let pose1 = push_arc(&p, pose0, c, n, eps);
        let moved = sub(to_world(pose1, c), to_world(pose0, c));
        // The contact point advances along n by exactly the pusher travel (to first order).
        assert!((dot(moved, n) / eps - 1.0).abs() < 1e-3);
        // And point_rate says the same per px of CoG travel.
        let tw = push_twist(c, [0.0, -1.0], &p);
        let rate = point_rate(c, p.cog, &tw, 0.0);
        assert!((dot(rate, n) - tw.normal_gain).abs() < 1e-12);
        assert!((point_speed(c, p.cog, &tw) - rate[0].hypot(rate[1])).abs() < 1e-12);
    }
}
