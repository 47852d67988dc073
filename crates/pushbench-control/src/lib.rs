//! # pushbench-control
//!
//! Procedural controllers and perception. A controller sees only the task specification
//! (redacted by visibility) and observations; it never reads the environment's state.
//!
//! Depends on `pushbench-planar` and, of `pushbench-sim`, only the task spec, the task enum,
//! the observation image type, the world builder for its own twins and the error type
//! (`tests/layering.rs` checks it); never on the env, the world, the block or the letters.
//!
//! - [`controller`]: the `Controller` trait and observation types.
//! - [`registry`]: controllers by name (`--controller NAME`), and the default one.
//! - [`trivial`]: `hold` and `random`, baselines that exercise the harness.
//! - [`protocol`]: the JSON-lines policy protocol (both directions).
//! - [`external`]: a controller in another process, over that protocol.
//! - [`contact`]: the Push-T geometric contact controller (plan → approach → push → retreat).
//! - [`dubins`]: the classical baseline, Dubins pushing (Zhou, Hou, Mason) and its adapters.
//! - [`perception`], [`vision`]: pose estimation from RGB frames, and the wrapper that feeds it
//!   to a state controller.
//! - [`mpc`]: receding-horizon MPC over push primitives (Push-Alphabet and Push-T).
//! - [`model`]: model knowledge the controllers share: the block's shape, CoG and I/m
//!   identification, the approach roadmaps' search.
//! - [`pusher`]: the pusher drive a controller assumes (the spec's, or gym_pusht's).

pub mod contact;
pub mod controller;
pub mod dubins;
pub mod external;
pub mod model;
pub mod mpc;
pub mod perception;
pub mod protocol;
pub mod pusher;
pub mod registry;
pub mod trivial;
pub mod vision;

pub use controller::{Action, ControlError, Controller, ObsKind, Observation};
pub use vision::VisionController;
