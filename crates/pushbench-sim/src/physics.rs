//! A Chipmunk world built from plain parts: walls, a kinematic pusher disc driven by the PD
//! model, and one dynamic block made of convex pieces.
//!
//! The environment's [`World`](crate::world::World) is one (built from the true block); a
//! controller's digital twin is another, built from the spec's geometry and the controller's
//! own estimates of mass, moment and centre of gravity: its physics hypothesis, never the
//! evaluation world. Both are made with the call sequence gym_pusht makes through pymunk and
//! stepped by the same [`PusherModel`], so a twin given the true parts steps bit for bit as the
//! world does.

use pushbench_planar::constants::{WALL_RADIUS_PX, WALLS};
use pushbench_planar::pusher::{PusherModel, PusherState};

use crate::chipmunk::{BodyId, ShapeId, Space};
use crate::geometry::Point;
use crate::render::{LIGHT_GRAY, LIGHT_SLATE_GRAY, ROYAL_BLUE};

/// A shape's fill colour as the debug draw reports it (pymunk's `shape.color`), RGBA.
fn opaque([r, g, b]: [u8; 3]) -> [u8; 4] {
    [r, g, b, 255]
}

/// What a physics world is made of, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldParts {
    /// Convex pieces of the block, body frame, px; one Chipmunk poly each, in this order
    /// (contact order decides results at walls).
    pub pieces: Vec<Vec<Point>>,
    /// Block mass (any positive value: the motion is quasi-static, only moment/mass counts).
    pub mass: f64,
    /// Block moment of inertia about its centre of gravity, mass·px².
    pub moment: f64,
    /// Block centre of gravity, body frame, px.
    pub center_of_gravity: Point,
    /// The pusher drive: PD gains, substep, substeps and disc radius.
    pub pusher: PusherModel,
    /// Wall segments `(a, b)`, px, in insertion order.
    pub walls: Vec<(Point, Point)>,
    /// Wall segment radius, px.
    pub wall_radius_px: f64,
    /// Coulomb friction coefficient between the pusher and the block (0: gym_pusht's
    /// frictionless contact; walls stay frictionless whatever it is).
    pub pusher_friction: f64,
    /// Chipmunk's space damping: the fraction of the block's velocity kept after 1 s of free
    /// sliding (0: gym_pusht's, the velocity is gone every substep; the kinematic pusher
    /// ignores it).
    pub damping: f64,
}

impl WorldParts {
    /// A block's parts in gym_pusht's arena: its walls and `pusher`.
    pub fn in_arena(
        pieces: Vec<Vec<Point>>,
        mass: f64,
        moment: f64,
        center_of_gravity: Point,
        pusher: PusherModel,
    ) -> WorldParts {
        WorldParts {
            pieces,
            mass,
            moment,
            center_of_gravity,
            pusher,
            walls: WALLS.to_vec(),
            wall_radius_px: WALL_RADIUS_PX,
            pusher_friction: 0.0,
            damping: 0.0,
        }
    }
}

/// A Chipmunk space holding the walls, the pusher and the block.
pub struct PhysicsWorld {
    pub(crate) space: Space,
    pub(crate) agent: BodyId,
    pub(crate) block: BodyId,
    pub(crate) block_shapes: Vec<ShapeId>,
    pusher: PusherModel,
}

impl PhysicsWorld {
    /// Builds the world as `PushTEnv._setup` does: the parts' damping (gym_pusht's 0), no
    /// gravity, the walls on the static body, the pusher at `pusher` (added, then given its
    /// velocity), the block at origin pose `pose` `[x px, y px, θ rad]` at rest (angle set
    /// before position, so the origin lands exactly there whatever the centre of gravity),
    /// and the contact-point counter of gym_pusht's collision handler. A non-zero pusher
    /// friction is set on the shapes (gym_pusht's `body.friction = 1` lines set a body
    /// attribute Chipmunk never reads: its shapes are frictionless).
    pub fn build(parts: &WorldParts, pose: [f64; 3], pusher: PusherState) -> PhysicsWorld {
        let mut space = Space::new();
        space.set_gravity([0.0, 0.0]);
        space.set_damping(parts.damping);

        // pymunk's `space.static_body` is created (and added) on first use, by the first wall.
        let static_body = space.new_static_body();
        space.add_body(static_body);
        for &(a, b) in &parts.walls {
            let w = space.new_segment(static_body, a, b, parts.wall_radius_px);
            space.set_shape_color(w, opaque(LIGHT_GRAY));
            space.add_shape(w);
        }

        let agent = space.new_kinematic_body();
        space.set_position(agent, pusher.p);
        let agent_shape = space.new_circle(agent, parts.pusher.radius_px(), [0.0, 0.0]);
        space.set_shape_color(agent_shape, opaque(ROYAL_BLUE));
        if parts.pusher_friction != 0.0 {
            // Chipmunk's contact friction is the product of the shapes' values: μ on the
            // pusher, 1 on the block, 0 (the default) on the walls.
            space.set_shape_friction(agent_shape, parts.pusher_friction);
        }
        space.add_body(agent);
        space.add_shape(agent_shape);
        space.set_velocity(agent, pusher.v);

        let block = space.new_dynamic_body(parts.mass, parts.moment);
        let block_shapes: Vec<ShapeId> = parts
            .pieces
            .iter()
            .map(|p| space.new_poly(block, p, 0.0))
            .collect();
        for &s in &block_shapes {
            space.set_shape_color(s, opaque(LIGHT_SLATE_GRAY));
            space.set_shape_filter(s, u32::MAX, u32::MAX);
            if parts.pusher_friction != 0.0 {
                space.set_shape_friction(s, 1.0);
            }
        }
        space.set_center_of_gravity(block, parts.center_of_gravity);
        space.set_angle(block, pose[2]);
        space.set_position(block, [pose[0], pose[1]]);
        space.add_body(block);
        for &s in &block_shapes {
            space.add_shape(s);
        }
        space.count_contacts(0, 0);
        PhysicsWorld {
            space,
            agent,
            block,
            block_shapes,
            pusher: parts.pusher,
        }
    }

    /// One control step toward `target` (px): for each substep the PD velocity of the pusher
    /// model, then `cpSpaceStep(dt)`. Resets the contact-point counter first.
    ///
    /// The caller validates `target` (finite, bounded): Chipmunk, built with `-DNDEBUG`, does not
    /// check, and a non-finite target makes the whole state non-finite.
    pub fn step(&mut self, target: Point) {
        self.space.reset_contact_points();
        for _ in 0..self.pusher.substeps() {
            let p = self.space.position(self.agent);
            let v = self.space.velocity(self.agent);
            let v = self.pusher.drive_velocity(p, v, target);
            self.space.set_velocity(self.agent, v);
            self.space.step(self.pusher.dt_s());
        }
    }

    /// The pusher drive this world steps with.
    pub fn pusher_model(&self) -> &PusherModel {
        &self.pusher
    }

    /// Pusher position (px) and velocity (px/s).
    pub fn pusher(&self) -> PusherState {
        PusherState {
            p: self.space.position(self.agent),
            v: self.space.velocity(self.agent),
        }
    }

    /// Block pose `[x px, y px, θ rad]`: body origin and unwrapped angle.
    pub fn block_pose(&self) -> [f64; 3] {
        let p = self.space.position(self.block);
        [p[0], p[1], self.space.angle(self.block)]
    }

    /// Block velocity of its centre of gravity (px/s) and angular velocity (rad/s).
    pub fn block_velocity(&self) -> [f64; 3] {
        let v = self.space.velocity(self.block);
        [v[0], v[1], self.space.angular_velocity(self.block)]
    }

    /// Contact points counted by the collision handler during the last step.
    pub fn contact_points(&self) -> u64 {
        self.space.contact_points()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::block::tee;

    fn tee_parts() -> WorldParts {
        let t = tee();
        WorldParts::in_arena(
            t.pieces.clone(),
            t.mass,
            t.moment,
            t.center_of_gravity,
            PusherModel::gym_pusht(),
        )
    }

    #[test]
    fn the_block_lands_at_the_pose_and_the_free_pusher_follows_the_model() {
        let parts = tee_parts();
        let start = PusherState {
            p: [100.0, 100.0],
            v: [5.0, -3.0],
        };
        let mut w = PhysicsWorld::build(&parts, [300.0, 320.0, 0.7], start);
        assert_eq!(w.block_pose(), [300.0, 320.0, 0.7]);
        assert_eq!(w.pusher(), start);
        // Far from the block and the walls: the disc moves exactly as the model steps it.
        w.step([140.0, 90.0]);
        assert_eq!(w.pusher(), parts.pusher.step(start, [140.0, 90.0]));
        assert_eq!(w.block_pose(), [300.0, 320.0, 0.7]);
        assert_eq!(w.contact_points(), 0);
    }

    #[test]
    fn a_push_moves_the_block_and_counts_contacts() {
        let parts = tee_parts();
        // The disc just below the stem's end, pushed up into it.
        let start = PusherState {
            p: [256.0, 300.0 + 120.0 + 16.0],
            v: [0.0, 0.0],
        };
        let mut w = PhysicsWorld::build(&parts, [256.0, 300.0, 0.0], start);
        for _ in 0..5 {
            let p = w.pusher().p;
            w.step([p[0], p[1] - 20.0]);
        }
        let pose = w.block_pose();
        assert!(pose[1] < 300.0 - 10.0, "{pose:?}");
        assert!(
            pose[2].abs() < 1e-6,
            "a centred push turned the block: {pose:?}"
        );
        assert!(w.contact_points() > 0);
    }
}
