//! Shared conversions: task names, info dicts, observation kinds.

use numpy::PyArray1;
use pushbench_sim::SimError;
use pushbench_sim::env::{EnvConfig, Info, Task};
use pushbench_sim::perturb::{Axis, Overrides, Perturbation, WorldChoice, WorldKind};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::sim_err;

/// Parses a task name (`push-t` or `alphabet`) and the letter of an alphabet task.
pub fn parse_task(task: &str, letter: Option<&str>) -> PyResult<Task> {
    match (task, letter) {
        ("push-t" | "pusht" | "PushT", None) => Ok(Task::PushT),
        ("push-t" | "pusht" | "PushT", Some(l)) => Err(sim_err(SimError::Invalid(format!(
            "Push-T takes no letter (got {l:?}); use task=\"alphabet\""
        )))),
        ("alphabet", Some(l)) => {
            let mut chars = l.chars();
            match (chars.next(), chars.next()) {
                (Some(c), None) if c.is_ascii_uppercase() => Ok(Task::Alphabet(c)),
                _ => Err(sim_err(SimError::UnknownLetter(l.to_string()))),
            }
        }
        ("alphabet", None) => Err(sim_err(SimError::Invalid(
            "the alphabet task needs a letter (A to Z)".into(),
        ))),
        (other, _) => Err(sim_err(SimError::Invalid(format!(
            "unknown task {other:?} (expected \"push-t\" or \"alphabet\")"
        )))),
    }
}

/// An environment configuration from the Python arguments.
pub fn config(
    task: &str,
    letter: Option<&str>,
    random_goal: bool,
    max_steps: Option<u32>,
) -> PyResult<EnvConfig> {
    Ok(EnvConfig {
        task: parse_task(task, letter)?,
        random_goal,
        max_steps,
    })
}

/// gym_pusht's info dict (`pos_agent`, `vel_agent`, `block_pose`, `goal_pose`, `n_contacts`,
/// `is_success`, `coverage`) plus `pushes` and `escaped`, with gym_pusht's value types.
pub fn info_dict<'py>(py: Python<'py>, info: &Info) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("pos_agent", PyArray1::from_slice(py, &info.pos_agent))?;
    d.set_item("vel_agent", PyArray1::from_slice(py, &info.vel_agent))?;
    d.set_item("block_pose", PyArray1::from_slice(py, &info.block_pose))?;
    d.set_item("goal_pose", PyArray1::from_slice(py, &info.goal_pose))?;
    d.set_item("n_contacts", info.n_contacts)?;
    d.set_item("is_success", info.is_success)?;
    d.set_item("coverage", info.coverage)?;
    d.set_item("pushes", info.pushes)?;
    d.set_item("escaped", info.escaped)?;
    Ok(d)
}

/// The world choice of `world` (`nominal` or `perturbed`) and `perturb` (`NAME=VALUE[,...]`,
/// empty: none), with `pushbench eval`'s parser and messages (a `ValueError` when bad).
pub fn world_choice(world: &str, perturb: &str) -> PyResult<WorldChoice> {
    Ok(WorldChoice {
        kind: WorldKind::parse(world).map_err(sim_err)?,
        overrides: Overrides::parse(perturb).map_err(sim_err)?,
    })
}

/// A perturbation as a dict of its axes (the `--perturb` names; latency an int).
pub fn perturbation_dict<'py>(py: Python<'py>, p: &Perturbation) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for axis in Axis::ALL {
        if axis == Axis::LatencySteps {
            d.set_item(axis.name(), p.latency_steps)?;
        } else {
            d.set_item(axis.name(), p.get(axis))?;
        }
    }
    Ok(d)
}
