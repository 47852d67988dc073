//! The goal as the adapter uses it: the goal pose of the centre of mass, the poses that are
//! equally good because the letter looks the same there (e.g. I, N, O turned by π), and the
//! coverage of a candidate pose (the success test, computed from the spec's polygon).

use pushbench_planar::coverage::coverage;
use pushbench_planar::geometry::{Point, Pose};
use pushbench_planar::symmetry::turn_equivalents;

use super::frame::ComFrameShape;

/// Coverage a symmetric copy of the goal must reach to count as another goal (the adapter
/// stops on coverage, so an equivalent must nearly succeed by itself: see
/// [`pushbench_planar::symmetry`]).
pub const EQUIVALENT_COVERAGE: f64 = 0.96;

/// The goal and its symmetric equivalents.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalSet {
    /// Goal poses of the centre of mass; the first is the task's own.
    pub poses: Vec<Pose>,
    /// The goal footprint's convex pieces, world px.
    pub pieces: Vec<Vec<Point>>,
}

impl GoalSet {
    /// The goal set of `shape` for the centre-of-mass goal pose `goal`: the goal turned about
    /// the centre of mass wherever it covers its own footprint nearly as well.
    pub fn new(shape: &ComFrameShape, goal: Pose) -> GoalSet {
        GoalSet {
            poses: turn_equivalents(&shape.geometry.pieces, goal, EQUIVALENT_COVERAGE),
            pieces: shape.geometry.pieces_world(goal),
        }
    }

    /// Coverage of the goal by the block at centre-of-mass pose `pose`.
    pub fn coverage(&self, shape: &ComFrameShape, pose: Pose) -> f64 {
        coverage(&shape.geometry.pieces_world(pose), &self.pieces)
    }
}
