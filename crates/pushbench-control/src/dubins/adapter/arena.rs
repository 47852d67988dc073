//! The bounded workspace: where the block's outline may go (inside the walls) and where the
//! pusher may be sent (the action space). The spec gives the arena; gym_pusht's walls stand a
//! few px inside it (segments at 5 and 506 px with radius 2: inner faces 7 px inside the low
//! edges, 8 px inside the high ones, [`walls_inside`]).

use pushbench_planar::constants::walls_inside;
use pushbench_sim::geometry::Point;

use super::frame::ComFrameShape;
use pushbench_planar::geometry::Pose;

/// The arena of one task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arena {
    /// `[x_min, y_min, x_max, y_max]` of the action space, px.
    pub bounds: [f64; 4],
}

impl Arena {
    /// Inner faces of the walls, `[x_min, y_min, x_max, y_max]`, px.
    pub fn walls(&self) -> [f64; 4] {
        walls_inside(self.bounds)
    }

    /// Smallest distance from the block's outline at `pose` to a wall (negative = through it), px.
    pub fn wall_margin_px(&self, shape: &ComFrameShape, pose: Pose) -> f64 {
        let w = self.walls();
        shape
            .geometry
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
