//! A digital twin: a private Chipmunk world built from the spec's geometry and the
//! controller's own estimates (centre of gravity, I/m), never from the evaluation env.
//!
//! It replays candidate actions with the real contact solver (walls included), which the
//! analytic model leaves out. The controller places the twin at its *estimated* state.

use pushbench_sim::chipmunk::{BodyId, Space};
use pushbench_sim::geometry::Point;
use pushbench_sim::world::WALLS;

use super::pusher::{PusherModel, PusherState};
use super::shape::BlockShape;
use pushbench_planar::push_model::Inertia;

/// A Chipmunk space with walls, a kinematic pusher and the block.
pub struct Twin {
    space: Space,
    agent: BodyId,
    block: BodyId,
    pusher: PusherModel,
}

impl Twin {
    /// Builds the twin world (walls of radius `wall_radius_px` at gym_pusht's positions).
    pub fn new(
        shape: &BlockShape,
        params: &Inertia,
        pusher: PusherModel,
        wall_radius_px: f64,
    ) -> Twin {
        let mut space = Space::new();
        space.set_gravity([0.0, 0.0]);
        space.set_damping(0.0);
        let st = space.new_static_body();
        space.add_body(st);
        for &(a, b) in WALLS.iter() {
            let w = space.new_segment(st, a, b, wall_radius_px);
            space.add_shape(w);
        }
        let agent = space.new_kinematic_body();
        let circle = space.new_circle(agent, pusher.radius_px, [0.0, 0.0]);
        space.add_body(agent);
        space.add_shape(circle);
        let block = space.new_dynamic_body(1.0, params.inertia_ratio_px2);
        let shapes: Vec<_> = shape
            .piece_vertices
            .iter()
            .map(|p| space.new_poly(block, p, 0.0))
            .collect();
        space.set_center_of_gravity(block, params.cog);
        space.add_body(block);
        for s in shapes {
            space.add_shape(s);
        }
        Twin {
            space,
            agent,
            block,
            pusher,
        }
    }

    /// Places the twin: pusher state and block origin pose, block at rest.
    pub fn set_state(&mut self, pusher: PusherState, pose: [f64; 3]) {
        self.space.set_position(self.agent, pusher.p);
        self.space.set_velocity(self.agent, pusher.v);
        // Angle first, then position, so the origin lands exactly at the pose.
        self.space.set_angle(self.block, pose[2]);
        self.space.set_position(self.block, [pose[0], pose[1]]);
        self.space.set_velocity(self.block, [0.0, 0.0]);
    }

    /// One control step toward `target` (px), exactly as the world steps.
    pub fn step(&mut self, target: Point) {
        let dt = self.pusher.dt_s;
        for _ in 0..self.pusher.substeps {
            let p = self.space.position(self.agent);
            let vel = self.space.velocity(self.agent);
            let acc = [
                self.pusher.kp * (target[0] - p[0]) + self.pusher.kv * (0.0 - vel[0]),
                self.pusher.kp * (target[1] - p[1]) + self.pusher.kv * (0.0 - vel[1]),
            ];
            self.space
                .set_velocity(self.agent, [vel[0] + acc[0] * dt, vel[1] + acc[1] * dt]);
            self.space.step(dt);
        }
    }

    /// Pusher state.
    pub fn pusher(&self) -> PusherState {
        PusherState {
            p: self.space.position(self.agent),
            v: self.space.velocity(self.agent),
        }
    }

    /// Block origin pose (angle unwrapped).
    pub fn pose(&self) -> [f64; 3] {
        let p = self.space.position(self.block);
        [p[0], p[1], self.space.angle(self.block)]
    }
}
