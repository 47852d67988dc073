//! Goal symmetries of a shape: the poses in which a block covers its own goal footprint
//! nearly as well as at the goal itself (an I, N, O, S, X or Z turned by π, an H shifted too).
//!
//! A block resting in such a pose already succeeds, or nearly, so a controller may aim at
//! whichever equivalent of the goal is nearest instead of turning the block all the way.
//!
//! Both searches scan the self-coverage of the turned footprint for local maxima away from the
//! identity and refine each; they differ in what they refine. [`equivalents`] (the MPC's)
//! refines a turn and a shift, and returns offsets from the goal frame; [`turn_equivalents`]
//! (the Dubins adapter's) refines the turn about the body origin only, at the goal itself.
//! They are kept as two named variants because each controller's figures were measured with
//! its own: giving the Dubins adapter the turn-and-shift search moves its chaotic N, O and Z
//! episodes (`dubins-refined` 149.4 → 150.7 mean steps, all still solved). The coverage
//! threshold is the caller's in both: how close to success an equivalent must be to be worth
//! aiming at depends on how the controller finishes (the MPC, which plans against a pose metric
//! and ends precisely, takes 0.94; the Dubins adapter, which stops on coverage, 0.96).

use crate::coverage::coverage;
use crate::geometry::{Point, Pose, rotate, sub, to_world, wrap_angle};

/// A pose, relative to the goal frame, in which the block nearly covers the goal footprint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equivalent {
    /// Origin pose `[x px, y px, θ rad]` of the block with the goal at the identity pose.
    pub offset: Pose,
    /// Best coverage reachable there, [0, 1].
    pub coverage: f64,
}

/// Rotations closer to the identity than this are not looked at, rad (about 20°: the
/// identity's own coverage peak).
const MIN_TURN_RAD: f64 = 0.35;

/// The equivalents of the goal for a block of convex `pieces` (body frame, px): the identity
/// first, then every pose covering the footprint at least `min_coverage`.
///
/// Rotations about `centre_px` (body frame; the area centroid or the centre of mass) are
/// scanned every 2°; each local maximum of coverage at least 0.5 and more than about 20° from
/// the identity is refined over a shift and a rotation by coordinate descent (an H, X or Z
/// needs a shift of a few px to lie on itself) and kept when it reaches `min_coverage`.
///
/// `min_coverage` is the caller's (see the module docs).
pub fn equivalents(pieces: &[Vec<Point>], centre_px: Point, min_coverage: f64) -> Vec<Equivalent> {
    let place = |pose: Pose| placed(pieces, pose);
    let goal = place([0.0, 0.0, 0.0]);
    // Pose rotated by d about the centre, then shifted by (dx, dy).
    let pose_of = |d: f64, dx: f64, dy: f64| {
        let o = sub(centre_px, rotate(centre_px, d));
        [o[0] + dx, o[1] + dy, d]
    };
    let cov = |x: [f64; 3]| coverage(&place(pose_of(x[2], x[0], x[1])), &goal);
    let n = 180;
    let step = std::f64::consts::TAU / n as f64;
    let vals: Vec<f64> = (0..n).map(|i| cov([0.0, 0.0, i as f64 * step])).collect();
    let mut out = vec![Equivalent {
        offset: [0.0, 0.0, 0.0],
        coverage: 1.0,
    }];
    for i in 1..n {
        let (a, b, c) = (vals[i - 1], vals[i], vals[(i + 1) % n]);
        let d0 = wrap_angle(i as f64 * step);
        if !(b >= a && b >= c && b >= 0.5 && d0.abs() > MIN_TURN_RAD) {
            continue;
        }
        let mut x = [0.0, 0.0, d0];
        let mut best = b;
        for &(h, ha) in &[
            (4.0, 0.02),
            (2.0, 0.01),
            (1.0, 0.005),
            (0.5, 0.0025),
            (0.25, 0.001),
        ] {
            let mut improved = true;
            while improved {
                improved = false;
                for (k, delta) in [(0, h), (0, -h), (1, h), (1, -h), (2, ha), (2, -ha)] {
                    let mut y = x;
                    y[k] += delta;
                    let v = cov(y);
                    if v > best + 1e-12 {
                        best = v;
                        x = y;
                        improved = true;
                    }
                }
            }
        }
        if best >= min_coverage {
            out.push(Equivalent {
                offset: pose_of(x[2], x[0], x[1]),
                coverage: best,
            });
        }
    }
    out
}

/// The poses of a block of convex `pieces` (body frame, px) turned about its body origin that
/// cover the footprint at `goal` at least `min_coverage`: `goal` first, then one pose per
/// local maximum of a 1° scan more than 20° from the identity and at least
/// `min_coverage − 0.02`, refined by golden section between its neighbours.
pub fn turn_equivalents(pieces: &[Vec<Point>], goal: Pose, min_coverage: f64) -> Vec<Pose> {
    let goal_pieces = placed(pieces, goal);
    let turned = |d: f64| [goal[0], goal[1], goal[2] + d];
    let cov = |d: f64| coverage(&placed(pieces, turned(d)), &goal_pieces);
    let step = 1f64.to_radians();
    let n = 360;
    let vals: Vec<f64> = (0..n).map(|k| cov(k as f64 * step)).collect();
    let mut poses = vec![goal];
    for k in 1..n {
        let (a, b, c) = (vals[k - 1], vals[k], vals[(k + 1) % n]);
        let away = k.min(n - k) as f64 * step > 20f64.to_radians();
        if away && b >= a && b > c && b >= min_coverage - 0.02 {
            let (mut lo, mut hi) = ((k as f64 - 1.0) * step, (k as f64 + 1.0) * step);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..30 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if cov(x1) > cov(x2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            let d = 0.5 * (lo + hi);
            if cov(d) >= min_coverage {
                poses.push(turned(d));
            }
        }
    }
    poses
}

/// The pieces placed at `pose`, world frame.
fn placed(pieces: &[Vec<Point>], pose: Pose) -> Vec<Vec<Point>> {
    pieces
        .iter()
        .map(|p| p.iter().map(|&v| to_world(pose, v)).collect())
        .collect()
}

/// The world pose of equivalent `e` for a goal at `goal`.
pub fn equivalent_pose(goal: Pose, e: &Equivalent) -> Pose {
    let p = to_world(goal, [e.offset[0], e.offset[1]]);
    [p[0], p[1], goal[2] + e.offset[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(w: f64, h: f64) -> Vec<Point> {
        vec![[-w, -h], [w, -h], [w, h], [-w, h]]
    }

    #[test]
    fn a_bar_has_its_half_turn_and_an_ell_none() {
        let bar = vec![rect(40.0, 10.0)];
        let e = equivalents(&bar, [0.0, 0.0], 0.94);
        assert_eq!(e[0].offset, [0.0, 0.0, 0.0]);
        assert_eq!(e.len(), 2, "{e:?}");
        assert!((e[1].offset[2].abs() - std::f64::consts::PI).abs() < 1e-9);
        assert!(e[1].coverage > 0.999);
        // An L: bar plus an upright at one end; its half turn covers well under 0.94.
        let ell = vec![
            vec![[-40.0, 0.0], [40.0, 0.0], [40.0, 20.0], [-40.0, 20.0]],
            vec![[-40.0, -60.0], [-20.0, -60.0], [-20.0, 0.0], [-40.0, 0.0]],
        ];
        assert_eq!(equivalents(&ell, [0.0, 0.0], 0.94).len(), 1);
        let g = [100.0, 50.0, 0.5];
        let p = equivalent_pose(g, &e[1]);
        assert!((p[0] - 100.0).abs() < 1e-9 && (p[1] - 50.0).abs() < 1e-9);
        assert!((p[2] - 0.5 - e[1].offset[2]).abs() < 1e-15);
        // The turn-only search finds the same half turn at the goal itself.
        let t = turn_equivalents(&bar, g, 0.96);
        assert_eq!(t.len(), 2, "{t:?}");
        assert_eq!(t[0], g);
        assert!((t[1][2] - g[2] - std::f64::consts::PI).abs() < 1e-6);
        assert_eq!(turn_equivalents(&ell, g, 0.96).len(), 1);
    }
}
