//! `mpc`: receding-horizon model-predictive control over push primitives.
//!
//! A push primitive is "hold the pusher on one body point of the letter and push along that
//! point's normal for some distance". Under the quasi-static frictionless contact model that
//! moves the block along a circular arc in SE(2) whose curvature follows from the inverse mass
//! matrix (`pushbench_planar::push_model`), so thousands of one- and two-push plans can be
//! scored in a few ms ([`planner`]). The best few are rolled out in a private Chipmunk twin
//! built from the spec ([`twin`]) with the very executor that will run them ([`executor`]),
//! and the best twin outcome is executed closed-loop; after every push the controller replans
//! from the observed state. Approaches go around the letter on a visibility graph
//! ([`approach`]), and the controller estimates what the `shape` visibility level withholds
//! ([`identify`]).
//!
//! Module map (vectors, polygons, coverage, goal symmetries and the arc model are
//! `pushbench_planar`'s): [`body`] the block, its symmetries and coverage; [`contacts`] where
//! the disc can touch; [`candidates`] which of those the planner uses; [`pusher`] the pusher's
//! exact linear dynamics; [`approach`] collision-free paths; [`planner`] the search;
//! [`executor`] closed-loop execution; [`twin`] the digital twin; [`rollout`] twin rollouts of
//! a plan; [`sampler`] cross-entropy search over pusher sweeps in the twin (escapes);
//! [`identify`] online identification; [`recovery`] livelock and stall detection;
//! [`controller`] the [`Controller`](crate::Controller) itself. The design and the measured
//! results are in `docs/mpc.md`.

pub mod approach;
pub mod body;
pub mod candidates;
pub mod contacts;
pub mod controller;
pub mod executor;
pub mod identify;
pub mod planner;
pub mod pusher;
pub mod recovery;
pub mod rollout;
pub mod sampler;
pub mod twin;

pub use controller::{MpcConfig, MpcController};

/// Inner faces of gym_pusht's walls (segments at 5 and 506 px, radius 2), px.
pub const ARENA_INNER_PX: [f64; 2] = [7.0, 504.0];
