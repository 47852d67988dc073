//! # pushbench-planar
//!
//! The planar pushing model that the world, every controller and perception share, so that a
//! concept (a pose, a ring test, the PD pusher, the push mechanics) is written once and rounds
//! the same everywhere. Plain data and free functions: no physics engine, no controller types,
//! no knowledge of tasks or visibility. Depends on nothing of pushbench.
//!
//! - [`geometry`]: 2-D vectors, SE(2) poses, polygon area, centroid, inertia, clipping.
//! - [`constants`]: the arena, walls, pusher radius, PD gains and timing of gym_pusht.
//! - [`pusher`]: the PD-driven pusher disc, stepped as the world steps it and as a linear map.

pub mod constants;
pub mod geometry;
pub mod pusher;
