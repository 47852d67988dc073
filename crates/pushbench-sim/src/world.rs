//! The physics world of gym_pusht: four walls, a kinematic pusher disc and the block, in
//! Chipmunk, built and stepped with exactly the call sequence that `PushTEnv` makes through
//! pymunk (so results match bit for bit, walls included).

use crate::block::BlockGeometry;
use crate::chipmunk::{BodyId, DebugDrawCall, ShapeId, Space};
use crate::geometry::Point;

pub use pushbench_planar::constants::{
    DT_S, PD_GAINS, PUSHER_RADIUS_PX, SUBSTEPS, WALL_RADIUS_PX, WALLS,
};

/// pygame colour names used by gym_pusht, RGBA.
pub mod colors {
    /// Walls (`LightGray`).
    pub const LIGHT_GRAY: [u8; 4] = [211, 211, 211, 255];
    /// Pusher (`RoyalBlue`).
    pub const ROYAL_BLUE: [u8; 4] = [65, 105, 225, 255];
    /// Block (`LightSlateGray`).
    pub const LIGHT_SLATE_GRAY: [u8; 4] = [119, 136, 153, 255];
    /// Goal (`LightGreen`).
    pub const LIGHT_GREEN: [u8; 4] = [144, 238, 144, 255];
}

/// A Chipmunk world holding the arena, the pusher and one block.
pub struct World {
    space: Space,
    agent: BodyId,
    block: BodyId,
    block_shapes: Vec<ShapeId>,
    /// Piece vertices in body coordinates, in Chipmunk's hull order (what gym_pusht's
    /// `shape.get_vertices()` returns): used for coverage, keypoints and the goal drawing.
    piece_vertices: Vec<Vec<Point>>,
}

impl World {
    /// Builds the world as `PushTEnv._setup` does: walls on a fresh static body, the pusher at
    /// (256, 400), the block at (256, 300) with angle 0, and the contact-point counter.
    pub fn new(block: &BlockGeometry) -> World {
        let mut space = Space::new();
        space.set_gravity([0.0, 0.0]);
        space.set_damping(0.0);

        // pymunk's `space.static_body` is created (and added) on first use, by the first wall.
        let static_body = space.new_static_body();
        space.add_body(static_body);
        let walls: Vec<ShapeId> = WALLS
            .iter()
            .map(|&(a, b)| space.new_segment(static_body, a, b, WALL_RADIUS_PX))
            .collect();
        for &w in &walls {
            space.set_shape_color(w, colors::LIGHT_GRAY);
            space.add_shape(w);
        }

        let agent = space.new_kinematic_body();
        space.set_position(agent, [256.0, 400.0]);
        let agent_shape = space.new_circle(agent, PUSHER_RADIUS_PX, [0.0, 0.0]);
        space.set_shape_color(agent_shape, colors::ROYAL_BLUE);
        space.add_body(agent);
        space.add_shape(agent_shape);

        let body = space.new_dynamic_body(block.mass, block.moment);
        let block_shapes: Vec<ShapeId> = block
            .pieces
            .iter()
            .map(|p| space.new_poly(body, p, 0.0))
            .collect();
        for &s in &block_shapes {
            space.set_shape_color(s, colors::LIGHT_SLATE_GRAY);
            space.set_shape_filter(s, u32::MAX, u32::MAX);
        }
        space.set_center_of_gravity(body, block.center_of_gravity);
        space.set_angle(body, 0.0);
        space.set_position(body, [256.0, 300.0]);
        space.add_body(body);
        for &s in &block_shapes {
            space.add_shape(s);
        }
        space.count_contacts(0, 0);

        let piece_vertices = block_shapes
            .iter()
            .map(|&s| space.poly_vertices(s))
            .collect();
        World {
            space,
            agent,
            block: body,
            block_shapes,
            piece_vertices,
        }
    }

    /// `PushTEnv._set_state`: pusher position, then block position, then block angle (legacy
    /// order: the angle turns about the centre of gravity), then one physics substep.
    pub fn set_state(&mut self, state: [f64; 5]) {
        self.space.set_position(self.agent, [state[0], state[1]]);
        self.space.set_position(self.block, [state[2], state[3]]);
        self.space.set_angle(self.block, state[4]);
        self.space.step(DT_S);
    }

    /// One control step: for each of the 10 substeps, the PD update of the pusher's velocity
    /// toward `target` (px), then `cpSpaceStep(0.01)`. Resets the contact-point counter first.
    ///
    /// The caller validates `target` (finite, bounded): Chipmunk's debug build aborts on NaN.
    pub fn step(&mut self, target: [f64; 2]) {
        self.space.reset_contact_points();
        for _ in 0..SUBSTEPS {
            let p = self.space.position(self.agent);
            let vel = self.space.velocity(self.agent);
            // Same operation order as gym_pusht: acc = kp·(a − p) + kv·(0 − v); v += acc·dt.
            let acc = [
                PD_GAINS[0] * (target[0] - p[0]) + PD_GAINS[1] * (0.0 - vel[0]),
                PD_GAINS[0] * (target[1] - p[1]) + PD_GAINS[1] * (0.0 - vel[1]),
            ];
            let vel = [vel[0] + acc[0] * DT_S, vel[1] + acc[1] * DT_S];
            self.space.set_velocity(self.agent, vel);
            self.space.step(DT_S);
        }
    }

    /// Pusher position, px.
    pub fn agent_position(&self) -> Point {
        self.space.position(self.agent)
    }

    /// Pusher velocity, px/s.
    pub fn agent_velocity(&self) -> Point {
        self.space.velocity(self.agent)
    }

    /// Block pose `(x, y, θ)`: body origin (px) and unwrapped angle (rad).
    pub fn block_pose(&self) -> [f64; 3] {
        let p = self.space.position(self.block);
        [p[0], p[1], self.space.angle(self.block)]
    }

    /// Block velocity of its centre of gravity (px/s) and angular velocity (rad/s).
    pub fn block_velocity(&self) -> [f64; 3] {
        let v = self.space.velocity(self.block);
        [v[0], v[1], self.space.angular_velocity(self.block)]
    }

    /// Contact points counted by the post-solve handler during the last step (or set_state).
    pub fn contact_points(&self) -> u64 {
        self.space.contact_points()
    }

    /// Piece vertices, body frame, in Chipmunk's order (gym_pusht's `shape.get_vertices()`).
    pub fn piece_vertices(&self) -> &[Vec<Point>] {
        &self.piece_vertices
    }

    /// Piece vertices in world coordinates via `cpBodyLocalToWorld` (pymunk_to_shapely).
    pub fn block_world_pieces(&self) -> Vec<Vec<Point>> {
        self.piece_vertices
            .iter()
            .map(|piece| {
                piece
                    .iter()
                    .map(|&v| self.space.local_to_world(self.block, v))
                    .collect()
            })
            .collect()
    }

    /// gym_pusht's `get_keypoints`: every piece vertex rotated by the block angle plus the block
    /// position (Python's `Vec2d.rotated` arithmetic, not Chipmunk's transform), px.
    pub fn keypoints(&self) -> Vec<Point> {
        let [px, py, angle] = self.block_pose();
        let (c, s) = (angle.cos(), angle.sin());
        self.piece_vertices
            .iter()
            .flatten()
            .map(|v| [v[0] * c - v[1] * s + px, v[0] * s + v[1] * c + py])
            .collect()
    }

    /// A body-frame point of the block in world coordinates, px.
    pub fn block_local_to_world(&self, p: Point) -> Point {
        self.space.local_to_world(self.block, p)
    }

    /// The block's centre of gravity in world coordinates, px.
    pub fn block_center_of_gravity_world(&self, cog: Point) -> Point {
        self.space.local_to_world(self.block, cog)
    }

    /// Number of Chipmunk shapes of the block.
    pub fn block_shape_count(&self) -> usize {
        self.block_shapes.len()
    }

    /// The calls Chipmunk's debug draw makes for the current state, in order.
    pub fn debug_draw(&mut self) -> Vec<DebugDrawCall> {
        let mut calls = Vec::new();
        self.space.debug_draw(&mut |c| calls.push(c));
        calls
    }
}
