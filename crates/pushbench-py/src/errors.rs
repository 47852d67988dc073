//! Turning Rust errors into Python exceptions with clear messages.

use pushbench_control::ControlError;
use pushbench_sim::SimError;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

use crate::render::RenderError;

/// A simulator error as a Python exception: bad input is a `ValueError`, anything else a
/// `RuntimeError`.
pub fn sim_err(e: SimError) -> PyErr {
    match e {
        SimError::NonFiniteAction(..)
        | SimError::ActionOutOfRange(..)
        | SimError::InvalidState(_)
        | SimError::UnknownLetter(_)
        | SimError::InvalidSpec(_)
        | SimError::Invalid(_) => PyValueError::new_err(e.to_string()),
        SimError::Geometry(_) => PyRuntimeError::new_err(e.to_string()),
    }
}

/// A controller error as a Python exception: a wrong name, observation or spec is a
/// `ValueError`; a controller that failed while acting is a `RuntimeError`.
pub fn control_err(e: ControlError) -> PyErr {
    match e {
        ControlError::WrongObservation(_)
        | ControlError::MissingSpec(_)
        | ControlError::InvalidSpec(_)
        | ControlError::Invalid(_) => PyValueError::new_err(e.to_string()),
        ControlError::NotReset | ControlError::Perception(_) | ControlError::External(_) => {
            PyRuntimeError::new_err(e.to_string())
        }
    }
}

/// An error of a rendering or batched call, as [`sim_err`].
pub fn render_err(e: RenderError) -> PyErr {
    match e {
        RenderError::Sim(s) => sim_err(s),
    }
}
