//! # pushbench-py
//!
//! The native half of the `pushbench` Python package (`pushbench._pushbench`): thin PyO3
//! classes over `pushbench-sim` and `pushbench-control`. The gymnasium environments,
//! registration and the vector environment's gymnasium API live in the Python package
//! (`python/pushbench`); everything that costs time runs here.
//!
//! Depends on `pushbench-sim` and `pushbench-control` (and PyO3/numpy).
//!
//! - [`sim::Sim`]: one environment.
//! - [`arms::ArmSim`]: one arms environment (Panda or UR5e, MuJoCo).
//! - [`vector::VecSim`]: N environments stepped on Rust threads, GIL released.
//! - [`control::NativeController`]: a controller behind `pushbench_control::Controller`.
//! - [`render`]: the single function through which frames are drawn.

use pyo3::prelude::*;

pub mod arms;
pub mod control;
pub mod convert;
pub mod errors;
pub mod render;
pub mod sim;
pub mod vector;

/// The native module `pushbench._pushbench`.
#[pymodule]
fn _pushbench(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("RENDER_AVAILABLE", render::AVAILABLE)?;
    m.add("ACTION_LIMIT_PX", pushbench_sim::env::ACTION_LIMIT_PX)?;
    m.add_class::<sim::Sim>()?;
    m.add_class::<arms::ArmSim>()?;
    m.add_class::<vector::VecSim>()?;
    m.add_class::<control::NativeController>()?;
    m.add_function(wrap_pyfunction!(control::controller_names, m)?)?;
    m.add_function(wrap_pyfunction!(task_spec, m)?)?;
    Ok(())
}

/// The benchmark task specification (fixed goal unless `goal` is given) as JSON.
#[pyfunction]
#[pyo3(signature = (task = "push-t", letter = None, visibility = "full", goal = None, max_steps = None))]
fn task_spec(
    task: &str,
    letter: Option<&str>,
    visibility: &str,
    goal: Option<[f64; 3]>,
    max_steps: Option<u32>,
) -> PyResult<String> {
    let t = convert::parse_task(task, letter)?;
    let vis = pushbench_sim::spec::Visibility::parse(visibility).map_err(errors::sim_err)?;
    let mut cfg = pushbench_sim::env::EnvConfig::benchmark(t);
    if max_steps.is_some() {
        cfg.max_steps = max_steps;
    }
    let spec = pushbench_sim::spec::TaskSpec::new(
        &cfg,
        goal.unwrap_or(pushbench_sim::env::DEFAULT_GOAL),
        vis,
    )
    .map_err(errors::sim_err)?;
    spec.validate().map_err(errors::sim_err)?;
    serde_json::to_string(&spec)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}
