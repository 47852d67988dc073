//! The physics world of gym_pusht: four walls, a kinematic pusher disc and the block, in
//! Chipmunk, built and stepped with exactly the call sequence that `PushTEnv` makes through
//! pymunk (so results match bit for bit, walls included).
//!
//! It is a [`PhysicsWorld`] built from the true block and gym_pusht's pusher drive, plus what
//! the environment reads off it (Chipmunk's piece order, keypoints, the debug draw).

use crate::block::BlockGeometry;
use crate::chipmunk::{DebugDrawCall, pose_local_to_world};
use crate::geometry::Point;
use crate::physics::{PhysicsWorld, WorldParts};
use pushbench_planar::pusher::{PusherModel, PusherState};

/// A Chipmunk world holding the arena, the pusher and one block.
pub struct World {
    physics: PhysicsWorld,
    /// Piece vertices in body coordinates, in Chipmunk's hull order (what gym_pusht's
    /// `shape.get_vertices()` returns): used for coverage, keypoints and the goal drawing.
    piece_vertices: Vec<Vec<Point>>,
    /// The bodies as Chipmunk left them after the last change (build, `set_state`, `step`).
    bodies: Bodies,
}

/// What a step's observation, info and coverage read of the bodies, read from Chipmunk once
/// per change instead of once per reader.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bodies {
    /// Pusher position (px) and velocity (px/s).
    pusher: PusherState,
    /// Block origin (px) and unwrapped angle (rad).
    block_pose: [f64; 3],
}

impl Bodies {
    fn read(physics: &PhysicsWorld) -> Bodies {
        Bodies {
            pusher: physics.pusher(),
            block_pose: physics.block_pose(),
        }
    }
}

impl World {
    /// Builds the world as `PushTEnv._setup` does: walls on a fresh static body, the pusher at
    /// (256, 400), the block at (256, 300) with angle 0, and the contact-point counter.
    pub fn new(block: &BlockGeometry) -> World {
        World::from_parts(&WorldParts::in_arena(
            block.pieces.clone(),
            block.mass,
            block.moment,
            block.center_of_gravity,
            PusherModel::gym_pusht(),
        ))
    }

    /// [`World::new`] for a block and drive of other physics (a perturbed world's: moved
    /// centre of gravity, friction, damping, gains; [`crate::perturb`]).
    pub fn from_parts(parts: &WorldParts) -> World {
        let pusher = PusherState {
            p: [256.0, 400.0],
            v: [0.0, 0.0],
        };
        let physics = PhysicsWorld::build(parts, [256.0, 300.0, 0.0], pusher);
        let piece_vertices = physics
            .block_shapes
            .iter()
            .map(|&s| physics.space.poly_vertices(s))
            .collect();
        World {
            bodies: Bodies::read(&physics),
            physics,
            piece_vertices,
        }
    }

    /// `PushTEnv._set_state`: pusher position, then block position, then block angle (legacy
    /// order: the angle turns about the centre of gravity), then one physics substep.
    pub fn set_state(&mut self, state: [f64; 5]) {
        let w = &mut self.physics;
        w.space.set_position(w.agent, [state[0], state[1]]);
        w.space.set_position(w.block, [state[2], state[3]]);
        w.space.set_angle(w.block, state[4]);
        w.space.step(w.pusher_model().dt_s());
        self.bodies = Bodies::read(&self.physics);
    }

    /// One control step toward `target` (px): [`PhysicsWorld::step`] (the 10 PD substeps).
    ///
    /// The caller validates `target` (finite, bounded): Chipmunk, built with `-DNDEBUG`, does not
    /// check, and a non-finite target makes the whole state non-finite.
    pub fn step(&mut self, target: Point) {
        self.physics.step(target);
        self.bodies = Bodies::read(&self.physics);
    }

    /// Pusher position, px.
    pub fn agent_position(&self) -> Point {
        self.bodies.pusher.p
    }

    /// Pusher velocity, px/s.
    pub fn agent_velocity(&self) -> Point {
        self.bodies.pusher.v
    }

    /// Block pose `(x, y, θ)`: body origin (px) and unwrapped angle (rad).
    pub fn block_pose(&self) -> [f64; 3] {
        self.bodies.block_pose
    }

    /// Block velocity of its centre of gravity (px/s) and angular velocity (rad/s).
    pub fn block_velocity(&self) -> [f64; 3] {
        self.physics.block_velocity()
    }

    /// Contact points counted by the post-solve handler during the last step (or set_state).
    pub fn contact_points(&self) -> u64 {
        self.physics.contact_points()
    }

    /// Piece vertices, body frame, in Chipmunk's order (gym_pusht's `shape.get_vertices()`).
    pub fn piece_vertices(&self) -> &[Vec<Point>] {
        &self.piece_vertices
    }

    /// Piece vertices in world coordinates via `cpBodyLocalToWorld` (pymunk_to_shapely).
    pub fn block_world_pieces(&self) -> Vec<Vec<Point>> {
        let mut pieces = Vec::new();
        self.block_world_pieces_into(&mut pieces);
        pieces
    }

    /// [`World::block_world_pieces`] into `out`, reusing its vectors (no allocation once
    /// they have the pieces' sizes).
    pub fn block_world_pieces_into(&self, out: &mut Vec<Vec<Point>>) {
        out.resize_with(self.piece_vertices.len(), Vec::new);
        for (piece, world) in self.piece_vertices.iter().zip(out.iter_mut()) {
            world.clear();
            world.extend(piece.iter().map(|&v| self.block_local_to_world(v)));
        }
    }

    /// The block's pieces placed at `goal` `[x px, y px, θ rad]` as gym_pusht places its goal
    /// (`get_goal_pose_body`: a free body, position then angle, `local_to_world`), px.
    pub fn goal_pieces(&self, goal: [f64; 3]) -> Vec<Vec<Point>> {
        self.piece_vertices
            .iter()
            .map(|p| pose_local_to_world([goal[0], goal[1]], goal[2], p))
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
        self.physics.space.local_to_world(self.physics.block, p)
    }

    /// The calls Chipmunk's debug draw makes for the current state, in order.
    pub(crate) fn debug_draw(&mut self) -> Vec<DebugDrawCall> {
        let mut calls = Vec::new();
        self.physics.space.debug_draw(&mut |c| calls.push(c));
        calls
    }
}
