//! Goal symmetries of a shape: the poses in which a block covers its own goal footprint
//! nearly as well as at the goal itself (an I, N, O, S, X or Z turned by π, an H shifted too).
//!
//! A block resting in such a pose already succeeds, or nearly, so a controller may aim at
//! whichever equivalent of the goal is nearest instead of turning the block all the way.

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
/// `min_coverage` is the caller's: how close to success an equivalent must be to be worth
/// aiming at depends on how precisely the controller finishes (the MPC, which plans against
/// the pose metric, takes 0.94; the Dubins adapter, which stops on coverage, 0.96).
pub fn equivalents(pieces: &[Vec<Point>], centre_px: Point, min_coverage: f64) -> Vec<Equivalent> {
    let place = |pose: Pose| -> Vec<Vec<Point>> {
        pieces
            .iter()
            .map(|p| p.iter().map(|&v| to_world(pose, v)).collect())
            .collect()
    };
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
    }
}
