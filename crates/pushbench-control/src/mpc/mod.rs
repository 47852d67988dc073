//! `mpc`: receding-horizon model-predictive control over push primitives.
//!
//! A push primitive is "hold the pusher on one body point of the letter and push along that
//! point's normal for some distance". Under the quasi-static frictionless contact model that
//! moves the block along a circular arc in SE(2) whose curvature follows from the inverse mass
//! matrix (`pushbench_planar::push_model`), so thousands of one- and two-push plans can be
//! scored in a few ms ([`planner`]). The best few are rolled out in a private Chipmunk twin
//! built from the spec (`pushbench_sim::physics`, the builder the environment's world uses
//! too) with the very executor that will run them ([`executor`]), and the best twin outcome
//! is executed closed-loop; after every push the controller replans from the observed state.
//! Approaches go around the letter on a visibility graph ([`approach`]), and the controller
//! estimates what the `shape` visibility level withholds
//! ([`crate::model::identify`]'s kinematic fit and pusher-gain fit).
//!
//! Module map (vectors, polygons, coverage, goal symmetries, the arc model and the PD pusher
//! are `pushbench_planar`'s; the block's shape, identification and the roadmap search are
//! [`crate::model`]'s): [`body`] the pose metric over the shared block shape, its symmetries
//! and coverage; [`touches`] where the disc can touch; [`candidates`] which of those the
//! planner uses; [`pusher`] the pusher's velocity, tracked with its exact PD model;
//! [`approach`] collision-free paths; [`planner`] the search; [`executor`] closed-loop
//! execution; [`rollout`] twin rollouts of a plan; [`sampler`] cross-entropy search over pusher
//! sweeps in the twin (escapes); [`recovery`] livelock and stall detection; [`controller`] the
//! [`Controller`](crate::Controller) itself. The design and the measured
//! results are in `docs/mpc.md`.

pub mod approach;
pub mod body;
pub mod candidates;
pub mod controller;
pub mod executor;
pub mod planner;
pub mod pusher;
pub mod recovery;
pub mod rollout;
pub mod sampler;
pub mod touches;

pub use controller::{MpcConfig, MpcController};
