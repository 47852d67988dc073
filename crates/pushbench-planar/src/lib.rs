//! # pushbench-planar
//!
//! The planar pushing model that the world, every controller and perception share, so that a
//! concept (a pose, a ring test, a convex decomposition, the PD pusher, the push mechanics, a
//! Dubins word) is written once and rounds the same everywhere. Plain data and free functions
//! (points, poses `[x px, y px, θ rad]`, convex pieces, centre of gravity, `I/m`): no physics
//! engine, no controller types, no knowledge of tasks or visibility. Depends on nothing of
//! pushbench.
//!
//! - [`geometry`]: 2-D vectors, angles and SE(2) poses (body twists included).
//! - [`polygon`]: areas and moments, the even–odd ring test, segments, convex hull, convex
//!   clipping, topology-preserving simplification and convex decomposition.
//! - [`coverage`]: exact footprint overlap of two sets of convex pieces (the success metric).
//! - [`symmetry`]: the poses in which a shape covers its own goal footprint (goal equivalents).
//! - [`push_model`]: the quasi-static frictionless point push in closed form.
//! - [`friction_push`]: the quasi-static point push with Coulomb friction (sticking or
//!   sliding on the cone's edge).
//! - [`dubins`]: shortest Dubins words with separate left and right radii.
//! - [`constants`]: the arena, walls, pusher radius, PD gains and timing of gym_pusht.
//! - [`pusher`]: the PD-driven pusher disc, stepped as the world steps it and as a linear map.

pub mod constants;
pub mod coverage;
pub mod dubins;
pub mod friction_push;
pub mod geometry;
pub mod polygon;
pub mod push_model;
pub mod pusher;
pub mod symmetry;
