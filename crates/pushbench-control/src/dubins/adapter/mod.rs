//! The benchmark adapter: everything that maps Push-Alphabet onto the unchanged fixed-contact
//! method of [`super::algorithm`].
//!
//! - [`frame`]: the shared block shape in the centre-of-mass frame, the limit surface.
//! - [`sites`]: corners a disc can push and the cone of forces each offers (the method's μ prior).
//! - [`identify`]: probing pushes that identify the effective μ online.
//! - [`approach`]: collision-free routes around the letter to the next contact.
//! - [`command`]: one-step inverse that realises the method's command (force angle, travel).
//! - [`goal`]: goal poses, symmetric equivalents, coverage.
//! - [`arena`]: walls and action space.
//! - [`config`]: the `direct` and `refined` presets.
//! - [`engine`]: the state machine tying them together.

pub mod approach;
pub mod arena;
pub mod command;
pub mod config;
pub mod engine;
pub mod frame;
pub mod goal;
pub mod identify;
pub mod sites;

pub use config::AdapterConfig;
pub use engine::Adapter;
