//! A private digital twin: a Chipmunk world the controller builds itself from the spec.
//!
//! It is made with the same call sequence as gym_pusht's world (walls, kinematic pusher,
//! one dynamic body with one poly per convex piece, damping 0), from the spec's geometry and
//! the controller's own estimates of mass, moment and centre of gravity. It never touches the
//! evaluation environment: the controller places its bodies from its own state estimate.
//! A fresh twin is built per rollout (≈15 µs), so no stale contact cache or leftover angular
//! velocity leaks from one rollout into the next and rollouts are deterministic.

use super::pusher::PusherModel;
use pushbench_planar::geometry::Point;
use pushbench_sim::chipmunk::{BodyId, Space};

/// Wall segments of the arena `(a, b)`, px, radius [`WALL_RADIUS_PX`] (gym_pusht's order).
pub const WALLS: [([f64; 2], [f64; 2]); 4] = [
    ([5.0, 506.0], [5.0, 5.0]),
    ([5.0, 5.0], [506.0, 5.0]),
    ([506.0, 5.0], [506.0, 506.0]),
    ([5.0, 506.0], [506.0, 506.0]),
];
/// Radius of the wall segments, px.
pub const WALL_RADIUS_PX: f64 = 2.0;

/// What the twin is made of: the block's pieces and mass properties, the pusher radius.
#[derive(Debug, Clone, PartialEq)]
pub struct TwinSpec {
    /// Convex pieces, body frame, px.
    pub pieces: Vec<Vec<Point>>,
    /// Mass (any positive value: quasi-static motion does not depend on it).
    pub mass: f64,
    /// Moment of inertia about the CoG, mass·px².
    pub moment: f64,
    /// Centre of gravity, body frame, px.
    pub cog: Point,
    /// Pusher disc radius, px.
    pub pusher_radius_px: f64,
}

/// One twin world.
pub struct Twin {
    space: Space,
    agent: BodyId,
    block: BodyId,
}

impl Twin {
    /// Builds the world with the block at origin pose `pose` (at rest) and the pusher at
    /// `pusher` moving at `pusher_vel` (px/s).
    pub fn new(spec: &TwinSpec, pose: [f64; 3], pusher: Point, pusher_vel: Point) -> Twin {
        let mut space = Space::new();
        space.set_gravity([0.0, 0.0]);
        space.set_damping(0.0);
        let static_body = space.new_static_body();
        space.add_body(static_body);
        for &(a, b) in &WALLS {
            let w = space.new_segment(static_body, a, b, WALL_RADIUS_PX);
            space.add_shape(w);
        }
        let agent = space.new_kinematic_body();
        space.set_position(agent, pusher);
        let agent_shape = space.new_circle(agent, spec.pusher_radius_px, [0.0, 0.0]);
        space.add_body(agent);
        space.add_shape(agent_shape);
        space.set_velocity(agent, pusher_vel);
        let block = space.new_dynamic_body(spec.mass, spec.moment);
        let shapes: Vec<_> = spec
            .pieces
            .iter()
            .map(|p| space.new_poly(block, p, 0.0))
            .collect();
        for &s in &shapes {
            space.set_shape_filter(s, u32::MAX, u32::MAX);
        }
        space.set_center_of_gravity(block, spec.cog);
        // Angle first, then position: places the origin exactly at `pose` whatever the CoG.
        space.set_angle(block, pose[2]);
        space.set_position(block, [pose[0], pose[1]]);
        space.add_body(block);
        for &s in &shapes {
            space.add_shape(s);
        }
        Twin {
            space,
            agent,
            block,
        }
    }

    /// One control step toward `action` with the pusher model's gains (gym_pusht's order).
    pub fn step(&mut self, action: Point, model: &PusherModel) {
        for _ in 0..model.substeps {
            let p = self.space.position(self.agent);
            let vel = self.space.velocity(self.agent);
            let acc = [
                model.kp * (action[0] - p[0]) + model.kv * (0.0 - vel[0]),
                model.kp * (action[1] - p[1]) + model.kv * (0.0 - vel[1]),
            ];
            let vel = [vel[0] + acc[0] * model.dt_s, vel[1] + acc[1] * model.dt_s];
            self.space.set_velocity(self.agent, vel);
            self.space.step(model.dt_s);
        }
    }

    /// Block origin pose `[x px, y px, θ rad]` (θ unwrapped).
    pub fn block_pose(&self) -> [f64; 3] {
        let p = self.space.position(self.block);
        [p[0], p[1], self.space.angle(self.block)]
    }

    /// Pusher position, px.
    pub fn pusher(&self) -> Point {
        self.space.position(self.agent)
    }

    /// Pusher velocity, px/s.
    pub fn pusher_velocity(&self) -> Point {
        self.space.velocity(self.agent)
    }
}
