//! The block as the MPC plans with it: the shared shape, its area moments, symmetries, the
//! pose metric and coverage.
//!
//! Everything here follows from the spec's shape alone (uniform density), which is why the
//! `shape` visibility level loses little: only the centre of gravity and the moment of
//! Push-T's T differ from the uniform-density values, and [`crate::model::identify`] estimates those.

use pushbench_planar::coverage::{overlap_area, pieces_area};
use pushbench_planar::geometry::{Point, add, dist, sub, to_world, wrap_angle};
use pushbench_planar::polygon::{Polygon, centroid, polar_second_moment, signed_area};
use pushbench_planar::symmetry::{Equivalent, equivalent_pose, equivalents};

use crate::model::shape::BlockShape;

/// Smallest self-coverage at which a pose of the goal counts as equivalent (the MPC plans
/// against the pose metric and finishes precisely, so a slightly looser value than the Dubins
/// adapter's pays: see [`pushbench_planar::symmetry::equivalents`]).
pub const SYMMETRY_COVERAGE: f64 = 0.94;

/// The block's shape and the pose metric the MPC plans with.
#[derive(Debug, Clone)]
pub struct Block {
    /// The shared shape knowledge (outline, pieces, hull, distances), body frame.
    pub shape: BlockShape,
    /// Area centroid, body frame, px (what coverage is most sensitive to).
    pub centroid: Point,
    /// Polar second moment of area about the centroid over the area, px².
    pub rho2_area_px2: f64,
    /// Largest distance of an exterior vertex from the centroid, px.
    pub radius_px: f64,
    /// Weight of rotation against translation in the pose metric (1 = mean squared material
    /// displacement, the default). Weighting rotation by coverage sensitivity instead (a
    /// near-round O loses little coverage when turned) was tried and hurt: long pushes then
    /// end with rotation errors that are expensive to fix on round letters.
    pub rot_weight: f64,
    /// Poses (goal frame) that cover the goal footprint nearly as well as the goal itself;
    /// the first is the identity.
    pub symmetries: Vec<Equivalent>,
}

impl Block {
    /// Builds the pose metric over the block's shape.
    pub fn new(shape: BlockShape) -> Block {
        let pieces = &shape.pieces;
        let area: f64 = pieces.iter().map(|p| signed_area(p).abs()).sum();
        let mut c = [0.0, 0.0];
        for p in pieces {
            let a = signed_area(p).abs();
            let pc = centroid(p);
            c = add(c, [pc[0] * a / area, pc[1] * a / area]);
        }
        let mut j = 0.0;
        for p in pieces {
            let local: Vec<Point> = p.iter().map(|&v| sub(v, c)).collect();
            j += polar_second_moment(&local);
        }
        let radius = shape
            .exterior()
            .iter()
            .map(|&v| dist(v, c))
            .fold(0.0, f64::max);
        let symmetries = equivalents(pieces, c, SYMMETRY_COVERAGE);
        Block {
            shape,
            centroid: c,
            rho2_area_px2: j / area,
            radius_px: radius,
            rot_weight: 1.0,
            symmetries,
        }
    }

    /// The outline with holes, body frame.
    pub fn polygon(&self) -> &Polygon {
        &self.shape.outline
    }

    /// The pieces placed at an origin pose, world frame.
    pub fn world_pieces(&self, pose: [f64; 3]) -> Vec<Vec<Point>> {
        self.shape.pieces_world(pose)
    }

    /// Coverage of `goal_pieces` (world frame) by the block at `pose`, [0, 1].
    pub fn coverage(&self, pose: [f64; 3], goal_pieces: &[Vec<Point>]) -> f64 {
        overlap_area(goal_pieces, &self.world_pieces(pose)) / pieces_area(goal_pieces)
    }

    /// Centroid of the block at `pose`, world frame, px.
    pub fn centroid_world(&self, pose: [f64; 3]) -> Point {
        to_world(pose, self.centroid)
    }

    /// The pose distance that stands in for coverage during planning, px²: the mean squared
    /// displacement of the block's material between `pose` and `target`,
    /// `|Δc|² + 2ρ²(1 − cos Δθ)`.
    pub fn pose_distance2(&self, pose: [f64; 3], target: [f64; 3]) -> f64 {
        let dc = sub(self.centroid_world(pose), self.centroid_world(target));
        let dth = wrap_angle(pose[2] - target[2]);
        dc[0] * dc[0] + dc[1] * dc[1] + 2.0 * self.metric_rho2_px2() * (1.0 - dth.cos())
    }

    /// ρ² of the pose metric, px²: the area's radius of gyration squared times
    /// [`Block::rot_weight`].
    pub fn metric_rho2_px2(&self) -> f64 {
        self.rho2_area_px2 * self.rot_weight
    }

    /// [`Block::pose_distance2`] to the nearest equivalent of `goal`, and which one.
    pub fn pose_error2(&self, pose: [f64; 3], goal: [f64; 3]) -> (f64, usize) {
        let mut best = (f64::INFINITY, 0);
        for (i, e) in self.symmetries.iter().enumerate() {
            let d = self.pose_distance2(pose, equivalent_pose(goal, e));
            if d < best.0 {
                best = (d, i);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;

    fn block(task: Task) -> Block {
        let spec =
            pushbench_sim::spec::TaskSpec::for_task(task, pushbench_sim::spec::Visibility::Shape)
                .unwrap();
        Block::new(BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap())
    }

    #[test]
    fn letter_centroid_is_origin_and_symmetries_found() {
        let h = block(Task::Alphabet('H'));
        assert!(h.centroid[0].abs() < 1e-9 && h.centroid[1].abs() < 1e-9);
        assert!(
            h.symmetries
                .iter()
                .any(|s| (s.offset[2].abs() - std::f64::consts::PI).abs() < 0.05)
        );
        let l = block(Task::Alphabet('L'));
        assert_eq!(l.symmetries.len(), 1);
        let t = block(Task::PushT);
        assert!((t.centroid[1] - 40.714).abs() < 0.01);
    }

    #[test]
    fn pose_error_is_zero_at_goal_and_grows() {
        let f = block(Task::Alphabet('F'));
        let g = [256.0, 256.0, 0.785];
        assert!(f.pose_error2(g, g).0 < 1e-18);
        assert!((f.pose_error2([259.0, 260.0, 0.785], g).0 - 25.0).abs() < 1e-9);
        assert!(f.pose_error2([256.0, 256.0, 1.0], g).0 > 0.0);
    }
}
