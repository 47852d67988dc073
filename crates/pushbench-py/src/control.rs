//! `NativeController`: a `pushbench_control::Controller` driven from Python.

use numpy::{PyReadonlyArray3, PyUntypedArrayMethods};
use pushbench_control::{ControlError, Controller, ObsKind, Observation};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::TaskSpec;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::{control_err, sim_err};
use pushbench_control::registry;

/// The names of the controllers the bindings can build.
#[pyfunction]
pub fn controller_names() -> Vec<&'static str> {
    registry::names()
}

/// Parses a task specification from its JSON form.
pub fn parse_spec(json: &str) -> PyResult<TaskSpec> {
    let spec: TaskSpec = serde_json::from_str(json)
        .map_err(|e| PyValueError::new_err(format!("invalid task specification: {e}")))?;
    spec.validate().map_err(sim_err)?;
    Ok(spec)
}

/// The default specification: Push-T, full visibility.
fn default_spec() -> PyResult<TaskSpec> {
    TaskSpec::for_task(
        pushbench_sim::env::Task::PushT,
        pushbench_sim::spec::Visibility::Full,
    )
    .map_err(sim_err)
}

/// A procedural controller: `reset(spec_json)` once per episode, then one action per
/// observation. The Python class `pushbench.Controller` wraps it.
#[pyclass(module = "pushbench._pushbench", name = "NativeController")]
pub struct NativeController {
    name: String,
    obs: ObsKind,
    inner: std::sync::Mutex<Box<dyn Controller>>,
    spec: TaskSpec,
    /// The last reset succeeded (a failed one leaves no episode to play).
    ready: bool,
}

impl NativeController {
    fn act_on(&self, py: Python<'_>, obs: Observation) -> PyResult<(f64, f64)> {
        if !self.ready {
            return Err(control_err(ControlError::NotReset));
        }
        let mut inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let ctl: &mut Box<dyn Controller> = &mut inner;
        // Controllers may plan for a while (MPC): let other Python threads run.
        let a = py.detach(|| ctl.act(&obs)).map_err(control_err)?;
        if !(a[0].is_finite() && a[1].is_finite()) {
            return Err(control_err(ControlError::Invalid(format!(
                "controller {} returned a non-finite action [{}, {}]",
                self.name, a[0], a[1]
            ))));
        }
        Ok((a[0], a[1]))
    }
}

#[pymethods]
impl NativeController {
    /// Builds controller `name` for `obs` observations (`state` or `vision`) and resets it
    /// with `spec_json` (default: the Push-T benchmark spec, full visibility).
    #[new]
    #[pyo3(signature = (name, spec_json = None, obs = "state"))]
    fn new(name: &str, spec_json: Option<&str>, obs: &str) -> PyResult<Self> {
        let kind = ObsKind::parse(obs).map_err(control_err)?;
        let spec = match spec_json {
            Some(j) => parse_spec(j)?,
            None => default_spec()?,
        };
        let mut inner = registry::make(name, kind).map_err(control_err)?;
        inner.reset(&spec).map_err(control_err)?;
        Ok(NativeController {
            name: name.to_string(),
            obs: kind,
            inner: std::sync::Mutex::new(inner),
            spec,
            ready: true,
        })
    }

    /// Starts a new episode; without a spec, with the previous one.
    #[pyo3(signature = (spec_json = None))]
    fn reset(&mut self, spec_json: Option<&str>) -> PyResult<()> {
        self.ready = false;
        if let Some(j) = spec_json {
            self.spec = parse_spec(j)?;
        }
        let inner = self.inner.get_mut().unwrap_or_else(|p| p.into_inner());
        inner.reset(&self.spec).map_err(control_err)?;
        self.ready = true;
        Ok(())
    }

    /// The action for a 5-value state observation.
    fn act_state(&self, py: Python<'_>, state: [f64; 5]) -> PyResult<(f64, f64)> {
        if self.obs != ObsKind::State {
            return Err(control_err(ControlError::Invalid(format!(
                "controller {} was built for {} observations, got a state",
                self.name,
                self.obs.name()
            ))));
        }
        pushbench_control::controller::check_state(&state)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        self.act_on(py, Observation::State(state))
    }

    /// The action for an RGB frame (`(H, W, 3)` uint8).
    fn act_pixels(&self, py: Python<'_>, pixels: PyReadonlyArray3<'_, u8>) -> PyResult<(f64, f64)> {
        if self.obs != ObsKind::Vision {
            return Err(control_err(ControlError::Invalid(format!(
                "controller {} was built for {} observations, got pixels",
                self.name,
                self.obs.name()
            ))));
        }
        let shape = pixels.shape().to_vec();
        if shape[2] != 3 {
            return Err(PyValueError::new_err(format!(
                "pixels must have shape (H, W, 3), got {shape:?}"
            )));
        }
        let data = pixels.as_array().iter().copied().collect();
        let img = Rgb8Image {
            width: shape[1],
            height: shape[0],
            data,
        };
        self.act_on(py, Observation::Pixels(img))
    }

    /// The controller's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// `state` or `vision`.
    #[getter]
    fn obs_kind(&self) -> &'static str {
        self.obs.name()
    }

    /// The current task specification as JSON.
    fn spec_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }
}
