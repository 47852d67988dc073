//! # pushbench-sim
//!
//! The world of Push-T and Push-Alphabet, reproducing `gym_pusht` 0.1.8 (PyPI) faithfully:
//! Chipmunk2D physics driven exactly as pymunk drives it, numpy-compatible seeding, the same
//! observations, rewards, coverage and look, plus a simulator-side push counter.
//!
//! Depends on `pushbench-planar` only (and Chipmunk through its private binding).
//!
//! This crate knows nothing of controllers. Module map:
//! - `chipmunk` (private): the only `unsafe` code: a small safe binding to Chipmunk 7.0.3.
//! - [`physics`]: a Chipmunk world built from plain parts (the env's world, controllers' twins).
//! - [`perturb`]: what a perturbed world changes (`--world perturbed`), drawn per episode.
//! - [`rng`]: numpy's `SeedSequence` → `PCG64` → `Generator`, bit for bit.
//! - [`geometry`]: re-export of `pushbench_planar::geometry`.
//! - [`block`]: block geometry (gym_pusht's T, the alphabet letters) as plain data.
//! - [`letters`]: DejaVu Sans capitals turned into block geometry.
//! - [`coverage`]: re-export of `pushbench_planar::coverage` (exact footprint overlap).
//! - [`world`]: the physics world (walls, pusher, block) and its step.
//! - [`env`](mod@env): the gym-style environment: reset/step/observe/info.
//! - [`pushes`]: the Schmitt-trigger push counter.
//! - [`render`]: gym_pusht's pygame look and cv2 resize, in pure Rust.
//! - [`task`]: the task enum (T or letter), its success rule, step limit and goal.
//! - [`spec`]: the task specification handed to controllers.

pub mod block;
mod chipmunk;
pub mod env;
pub mod error;
pub mod letters;
pub mod perturb;
pub mod physics;
pub mod pushes;
pub mod render;
pub mod rng;
pub mod spec;
pub mod task;
pub mod validate;
pub mod world;

pub use error::SimError;
/// Exact footprint-overlap coverage (re-exported from `pushbench_planar`: the world's success
/// metric, which controllers use too).
pub use pushbench_planar::coverage;
/// The shared planar geometry (re-exported: the world's polygons are its plain data).
pub use pushbench_planar::geometry;
