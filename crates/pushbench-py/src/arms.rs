//! `ArmSim`: one arms environment (a Panda or a UR5e pushing the task's block in 3-D), the
//! engine under `pushbench.PushArmEnv`.

use std::sync::Mutex;

use numpy::{PyArray1, PyArray3, PyArrayMethods};
use pushbench_arms::ArmError;
use pushbench_arms::env::{ArmEnv, ArmEnvConfig, ArmInfo};
use pushbench_arms::robot::Robot;
use pushbench_sim::spec::Visibility;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::config;
use crate::errors::sim_err;
use crate::sim::obs_array;

/// An arms error as a Python exception: bad input is a `ValueError`, else `RuntimeError`.
fn arm_err(e: ArmError) -> PyErr {
    match e {
        ArmError::Invalid(_) => PyValueError::new_err(e.to_string()),
        ArmError::Sim(s) => sim_err(s),
        ArmError::Model(_) => PyRuntimeError::new_err(e.to_string()),
    }
}

/// The info dict: `pos_agent`, `block_pose`, `goal_pose`, `coverage`, `is_success`, `pushes`,
/// `tilt` (rad) and `failure` (`None`, `"tipped"`, `"off_table"` or `"off_arena"`).
fn arm_info<'py>(py: Python<'py>, info: &ArmInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("pos_agent", PyArray1::from_slice(py, &info.pos_agent))?;
    d.set_item("block_pose", PyArray1::from_slice(py, &info.block_pose))?;
    d.set_item("goal_pose", PyArray1::from_slice(py, &info.goal_pose))?;
    d.set_item("coverage", info.coverage)?;
    d.set_item("is_success", info.is_success)?;
    d.set_item("pushes", info.pushes)?;
    d.set_item("tilt", info.tilt_rad)?;
    d.set_item("failure", info.failure.map(|f| f.name()))?;
    Ok(d)
}

/// One arms environment (no time limit unless `max_steps`).
#[pyclass(module = "pushbench._pushbench", name = "ArmSim")]
pub struct ArmSim {
    env: Mutex<ArmEnv>,
}

impl ArmSim {
    fn env(&self) -> std::sync::MutexGuard<'_, ArmEnv> {
        self.env.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl ArmSim {
    /// Builds an environment: `robot` is `"franka"` or `"ur5e"`, `task` `"push-t"` or
    /// `"alphabet"` (with `letter`).
    #[new]
    #[pyo3(signature = (robot = "franka", task = "push-t", letter = None, random_goal = false, max_steps = None))]
    fn new(
        robot: &str,
        task: &str,
        letter: Option<&str>,
        random_goal: bool,
        max_steps: Option<u32>,
    ) -> PyResult<Self> {
        let robot = Robot::parse(robot).map_err(arm_err)?;
        let planar = config(task, letter, random_goal, max_steps)?;
        let mut cfg = ArmEnvConfig::benchmark(robot, planar.task);
        cfg.planar = planar;
        let env = ArmEnv::new(cfg).map_err(arm_err)?;
        Ok(ArmSim {
            env: Mutex::new(env),
        })
    }

    /// The planar task's reset draw for `seed` (the simulator's numpy-exact generator).
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (obs, _) = self.env().reset(seed).map_err(arm_err)?;
        Ok(obs_array(py, &obs))
    }

    /// Resets to a planar state `[ax, ay, bx, by, theta]`.
    #[pyo3(signature = (state, seed = None))]
    fn reset_to_state<'py>(
        &self,
        py: Python<'py>,
        state: [f64; 5],
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (obs, _) = self.env().reset_to_state(state, seed).map_err(arm_err)?;
        Ok(obs_array(py, &obs))
    }

    /// One control step toward `(x, y)` px: `(state, reward, terminated, truncated, info)`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        x: f64,
        y: f64,
    ) -> PyResult<(
        Bound<'py, PyArray1<f64>>,
        f64,
        bool,
        bool,
        Bound<'py, PyDict>,
    )> {
        let step = self.env().step([x, y]).map_err(arm_err)?;
        Ok((
            obs_array(py, &step.obs),
            step.reward,
            step.terminated,
            step.truncated,
            arm_info(py, &step.info)?,
        ))
    }

    /// The state observation `[tip_x, tip_y, block_x, block_y, block_angle]`.
    fn obs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        obs_array(py, &self.env().obs())
    }

    /// The info dict of the current state.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        arm_info(py, &self.env().info())
    }

    /// A `size`×`size` RGB frame of the calibrated camera (`overview`: the figure camera
    /// that shows the whole arm).
    #[pyo3(signature = (size, overview = false))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        size: usize,
        overview: bool,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        if size == 0 {
            return Err(PyValueError::new_err("frame size must be positive"));
        }
        let img = {
            let mut env = self.env();
            if overview {
                env.render_overview(size)
            } else {
                env.render(size)
            }
        };
        let (w, h) = (img.width, img.height);
        let arr = PyArray1::from_slice(py, img.as_raw());
        arr.reshape([h, w, 3])
    }

    /// The task specification JSON (arms additions included), redacted to `visibility`.
    #[pyo3(signature = (visibility = "full"))]
    fn task_spec(&self, visibility: &str) -> PyResult<String> {
        let vis = Visibility::parse(visibility).map_err(sim_err)?;
        let spec = self.env().spec(vis).map_err(arm_err)?;
        Ok(spec.to_string())
    }

    /// `"franka"` or `"ur5e"`.
    #[getter]
    fn robot(&self) -> &'static str {
        self.env().config().robot.name()
    }

    /// `"push-t"` or `"alphabet"`.
    #[getter]
    fn task(&self) -> &'static str {
        self.env().task().kind_name()
    }

    /// The letter of an alphabet task, else `None`.
    #[getter]
    fn letter(&self) -> Option<String> {
        self.env().task().letter().map(String::from)
    }

    /// The coverage threshold of success.
    #[getter]
    fn success_coverage(&self) -> f64 {
        self.env().task().success_coverage()
    }

    /// The task's own step limit.
    #[getter]
    fn default_max_steps(&self) -> u32 {
        self.env().task().default_max_steps()
    }

    /// Coverage now, [0, 1].
    #[getter]
    fn coverage(&self) -> f64 {
        self.env().coverage()
    }

    /// Pushes since the reset.
    #[getter]
    fn pushes(&self) -> u32 {
        self.env().pushes()
    }

    /// The goal pose `(x, y, theta)`.
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.env().goal())
    }
}
