//! Errors of the arms worlds.

use thiserror::Error;

/// What can go wrong building or driving an arms world.
#[derive(Debug, Error)]
pub enum ArmError {
    /// A bad argument (robot name, joint vector, action, option).
    #[error("{0}")]
    Invalid(String),
    /// MuJoCo rejected the generated model (a bug in the scene, reported with MuJoCo's text).
    #[error("MuJoCo could not compile the scene: {0}")]
    Model(String),
    /// The planar task could not provide its block or reset draw.
    #[error(transparent)]
    Sim(#[from] pushbench_sim::SimError),
}
