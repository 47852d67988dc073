//! Errors of the harness: what stops an episode from being run at all (a world that cannot
//! be built, a spec that cannot be made). What a controller does wrong is not an error here:
//! it becomes the episode's recorded [`crate::Failure`].

use pushbench_arms::ArmError;
use pushbench_control::ControlError;
use pushbench_sim::SimError;
use thiserror::Error;

/// Why the harness could not run or measure an episode.
#[derive(Debug, Error)]
pub enum HarnessError {
    /// The world (or its task spec) could not be built.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// An arms world could not be built or driven.
    #[error(transparent)]
    Arm(#[from] ArmError),
    /// A bad argument (e.g. an unknown embodiment).
    #[error("{0}")]
    Invalid(String),
    /// A perception measurement could not be set up (e.g. a shape with no template).
    #[error(transparent)]
    Control(#[from] ControlError),
}
