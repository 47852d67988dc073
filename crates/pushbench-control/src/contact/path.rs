//! The path the block's centre of gravity follows while one face is pushed: a Dubins word of
//! [`pushbench_planar::dubins::signed_words`] (the face is a "pushed car" whose left and right
//! radii come from the face's reachable moment arms), possibly extended by a straight lead-in,
//! or a single staged arc; moved along by [`pushbench_planar::dubins::advance_mid`].

use pushbench_planar::dubins::{self, Arc, Word};
use pushbench_planar::geometry::Point;

/// A planar car pose: position (px) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarPose {
    /// Position, px.
    pub p: Point,
    /// Heading, rad.
    pub heading_rad: f64,
}

impl CarPose {
    fn pose(self) -> [f64; 3] {
        [self.p[0], self.p[1], self.heading_rad]
    }

    fn of(pose: [f64; 3]) -> CarPose {
        CarPose {
            p: [pose[0], pose[1]],
            heading_rad: pose[2],
        }
    }

    /// The pose `l_px` further along a path of constant curvature `kappa` (1/px).
    pub fn advanced(self, kappa: f64, l_px: f64) -> CarPose {
        CarPose::of(dubins::advance_mid(self.pose(), kappa, l_px))
    }
}

/// Turning radii of a pushed car, px: `left_px > 0` (heading increasing), `right_px < 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Radii {
    /// Smallest radius turning toward increasing heading, px (> 0).
    pub left_px: f64,
    /// Smallest radius turning the other way, px, as a negative number.
    pub right_px: f64,
}

/// A forward path: constant-curvature pieces in order.
#[derive(Debug, Clone, PartialEq)]
pub struct CarPath {
    /// Pieces in order.
    pub arcs: Vec<Arc>,
    /// The Dubins word it started from (`None`: a single staged arc).
    pub word: Option<Word>,
}

impl CarPath {
    /// Total length, px.
    pub fn length_px(&self) -> f64 {
        self.arcs.iter().map(|a| a.length_px).sum()
    }

    /// The pose reached after `s_px` along the path from `start` (straight on beyond its end).
    pub fn sample(&self, start: CarPose, s_px: f64) -> CarPose {
        let (at, left) =
            dubins::sample_arcs_with(start.pose(), &self.arcs, s_px.max(0.0), dubins::advance_mid);
        let at = CarPose::of(at);
        if left > 0.0 {
            at.advanced(0.0, left)
        } else {
            at
        }
    }

    /// Curvature at arc length `s_px` (that of the last piece beyond the end), 1/px.
    pub fn curvature_at(&self, s_px: f64) -> f64 {
        dubins::curvature_at(&self.arcs, s_px)
    }

    /// A short label of the word (`"-"` for a staged arc).
    pub fn word_name(&self) -> &'static str {
        self.word.map_or("-", Word::name)
    }
}

/// Every Dubins candidate from `start` to `goal` (unsorted).
pub fn candidates(start: CarPose, goal: CarPose, radii: Radii) -> Vec<CarPath> {
    dubins::signed_words(start.pose(), goal.pose(), radii.left_px, radii.right_px)
        .into_iter()
        .map(|(word, arcs)| CarPath {
            arcs: arcs.to_vec(),
            word: Some(word),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: CarPose, b: CarPose) -> bool {
        let dh = pushbench_planar::geometry::wrap_angle(a.heading_rad - b.heading_rad);
        (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]) < 1e-6 && dh.abs() < 1e-6
    }

    #[test]
    fn every_candidate_ends_at_the_goal_and_runs_straight_on() {
        let radii = Radii {
            left_px: 60.0,
            right_px: -45.0,
        };
        let goal = CarPose {
            p: [30.0, 40.0],
            heading_rad: 1.2,
        };
        for s in [[0.0, 0.0, 0.3], [50.0, -20.0, -2.0], [10.0, 5.0, 3.0]] {
            let s = CarPose::of(s);
            let cands = candidates(s, goal, radii);
            assert!(!cands.is_empty());
            for c in cands {
                let end = c.sample(s, c.length_px());
                assert!(close(end, goal), "word {} ends at {:?}", c.word_name(), end);
                let beyond = c.sample(s, c.length_px() + 10.0);
                assert!(close(beyond, goal.advanced(0.0, 10.0)));
            }
        }
    }
}
