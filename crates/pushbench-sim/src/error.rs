//! Errors of the simulation crate.

use thiserror::Error;

/// Everything that can go wrong when building or stepping a world.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// An action with a NaN or infinite coordinate; the world is left untouched.
    #[error("action must be finite, got [{0}, {1}]")]
    NonFiniteAction(f64, f64),
    /// An action so far outside the arena that Chipmunk's sanity checks would abort.
    #[error("action [{0}, {1}] is out of range (|x|, |y| must be at most {2} px)")]
    ActionOutOfRange(f64, f64, f64),
    /// A state vector (reset_to_state) with a non-finite or out-of-range value.
    #[error("invalid state: {0}")]
    InvalidState(String),
    /// A letter outside A–Z.
    #[error("unknown letter {0:?}: Push-Alphabet has the capitals A to Z")]
    UnknownLetter(String),
    /// Font or geometry processing failed (should not happen with the embedded font).
    #[error("geometry error: {0}")]
    Geometry(String),
    /// A task specification that fails [`crate::spec::TaskSpec::validate`]: the field, and why.
    #[error("invalid task spec: {0}")]
    InvalidSpec(String),
    /// Any other invalid argument.
    #[error("{0}")]
    Invalid(String),
}

impl From<pushbench_planar::polygon::PolygonError> for SimError {
    fn from(e: pushbench_planar::polygon::PolygonError) -> Self {
        SimError::Geometry(e.to_string())
    }
}
