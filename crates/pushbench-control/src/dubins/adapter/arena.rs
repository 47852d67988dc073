//! The bounded workspace: where the block's outline may go (inside the walls) and where the
//! pusher may be sent (the action space). The spec gives the arena; gym_pusht's walls stand a
//! few px inside it (segments at 5 px with radius 2), so the block keeps [`WALL_INSET_PX`].

use pushbench_sim::geometry::Point;

use super::shape::BlockShape;
use pushbench_planar::geometry::Pose;

/// Distance from the arena's edge to the walls' inner faces, px.
pub const WALL_INSET_PX: f64 = 7.0;

/// The arena of one task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arena {
    /// `[x_min, y_min, x_max, y_max]` of the action space, px.
    pub bounds: [f64; 4],
}

impl Arena {
    /// Inner faces of the walls, `[x_min, y_min, x_max, y_max]`, px.
    pub fn walls(&self) -> [f64; 4] {
        let b = self.bounds;
        [
            b[0] + WALL_INSET_PX,
            b[1] + WALL_INSET_PX,
            b[2] - WALL_INSET_PX,
            b[3] - WALL_INSET_PX,
        ]
    }

    /// Smallest distance from the block's outline at `pose` to a wall (negative = through it), px.
    pub fn wall_margin_px(&self, shape: &BlockShape, pose: Pose) -> f64 {
        let w = self.walls();
        shape
            .exterior_world(pose)
            .iter()
            .map(|p| {
                (p[0] - w[0])
                    .min(w[2] - p[0])
                    .min(p[1] - w[1])
                    .min(w[3] - p[1])
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance of a point from the nearest wall face (negative = beyond it), px.
    pub fn point_margin_px(&self, p: Point) -> f64 {
        let w = self.walls();
        (p[0] - w[0])
            .min(w[2] - p[0])
            .min(p[1] - w[1])
            .min(w[3] - p[1])
    }

    /// Whether `p` lies in the action space.
    pub fn in_action_space(&self, p: Point) -> bool {
        let b = self.bounds;
        p[0] >= b[0] && p[0] <= b[2] && p[1] >= b[1] && p[1] <= b[3]
    }

    /// `p` clamped into the action space.
    pub fn clamp_action(&self, p: Point) -> Point {
        let b = self.bounds;
        [p[0].clamp(b[0], b[2]), p[1].clamp(b[1], b[3])]
    }
}
