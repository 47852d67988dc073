//! `Sim`: one environment, the engine under `pushbench.PushTEnv` / `PushAlphabetEnv`.

use std::sync::Mutex;

use numpy::{PyArray1, PyArray3, PyArrayMethods};
use pushbench_harness::Channel;
use pushbench_sim::SimError;
use pushbench_sim::env::{Env, validate_action};
use pushbench_sim::geometry::Point;
use pushbench_sim::perturb::{Perturbation, WorldChoice};
use pushbench_sim::spec::Visibility;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{config, info_dict, perturbation_dict, world_choice};
use crate::errors::{render_err, sim_err};
use crate::render::render_frame;

/// One Push-T / Push-Alphabet environment (the raw world: no time limit unless `max_steps`).
///
/// The Python environments draw reset states from gymnasium's `np_random` and hand them to
/// [`Sim::reset_to_state`]; [`Sim::reset`] draws from the simulator's own numpy-exact
/// generator instead (the vector environment's path).
///
/// A perturbed world (`world="perturbed"` or `perturb`, docs/perturbed.md) puts its physics
/// in the world and its latency and state noise in the harness's [`Channel`], exactly as
/// `pushbench eval` and `rollout` do: the state a step or reset returns is what a controller
/// sees; [`Sim::obs`] and `info` stay the world's truth.
#[pyclass(module = "pushbench._pushbench", name = "Sim")]
pub struct Sim {
    env: Mutex<Episode>,
}

/// The world, how each episode's world is chosen, and the current episode's channel.
struct Episode {
    env: Env,
    choice: WorldChoice,
    channel: Channel,
}

impl Episode {
    /// The info dict of `info`, with the episode's `perturbation` when there is one.
    fn info<'py>(
        &self,
        py: Python<'py>,
        info: &pushbench_sim::env::Info,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = info_dict(py, info)?;
        if let Some(p) = self.env.perturbation() {
            d.set_item("perturbation", perturbation_dict(py, p)?)?;
        }
        Ok(d)
    }

    /// Starts the episode's channel once the world is reset (`seed`: the episode's).
    fn open_channel(&mut self, seed: u64) {
        let p: Option<Perturbation> = self.env.perturbation().copied();
        self.channel = Channel::for_episode(p.as_ref(), seed, self.env.info().pos_agent);
    }
}

impl std::ops::Deref for Episode {
    type Target = Env;
    fn deref(&self) -> &Env {
        &self.env
    }
}

impl std::ops::DerefMut for Episode {
    fn deref_mut(&mut self) -> &mut Env {
        &mut self.env
    }
}

impl Sim {
    fn env(&self) -> std::sync::MutexGuard<'_, Episode> {
        // A panic while holding the lock cannot leave the Env half-updated in a way that
        // matters more than the panic itself: keep serving.
        self.env.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// The 5-value state observation as a new float64 array.
pub fn obs_array<'py>(py: Python<'py>, obs: &[f64; 5]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, obs)
}

/// Keypoints flattened to `[x0, y0, x1, y1, ...]`.
pub fn flat_keypoints(kp: &[Point]) -> Vec<f64> {
    kp.iter().flatten().copied().collect()
}

#[pymethods]
impl Sim {
    /// Builds an environment: `task` is `"push-t"` or `"alphabet"` (with `letter`, A to Z);
    /// `world` `"nominal"` (gym_pusht's) or `"perturbed"`, `perturb` `NAME=VALUE[,...]`
    /// (docs/perturbed.md).
    #[new]
    #[pyo3(signature = (task = "push-t", letter = None, random_goal = false, max_steps = None, world = "nominal", perturb = ""))]
    fn new(
        task: &str,
        letter: Option<&str>,
        random_goal: bool,
        max_steps: Option<u32>,
        world: &str,
        perturb: &str,
    ) -> PyResult<Self> {
        let env = Env::new(config(task, letter, random_goal, max_steps)?).map_err(sim_err)?;
        Ok(Sim {
            env: Mutex::new(Episode {
                env,
                choice: world_choice(world, perturb)?,
                channel: Channel::ideal(),
            }),
        })
    }

    /// gym_pusht's `reset(seed=seed)` with the simulator's own generator; returns the state
    /// a controller sees (a perturbed world's: the episode's seed is `seed`, or seedless the
    /// generator's next value, as for a randomized goal).
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&self, py: Python<'py>, seed: Option<u64>) -> Bound<'py, PyArray1<f64>> {
        let mut e = self.env();
        let choice = e.choice.clone();
        let (obs, _, drawn) = e.env.reset_in(seed, &choice);
        e.open_channel(drawn.map_or(0, |(s, _)| s));
        obs_array(py, &e.channel.state(obs))
    }

    /// gym_pusht's `_set_state(state)` after a fresh `_setup()`; with a randomized goal the goal
    /// is drawn from `goal_seed` (the episode's seed, or one drawn from the caller's stream).
    /// A perturbed world needs `world_seed` (the episode's seed: its world and noise are
    /// drawn from it). Returns the state a controller sees.
    #[pyo3(signature = (state, goal_seed = None, world_seed = None))]
    fn reset_to_state<'py>(
        &self,
        py: Python<'py>,
        state: [f64; 5],
        goal_seed: Option<u64>,
        world_seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut e = self.env();
        let perturbation = match world_seed {
            Some(s) => e.choice.perturbation(s),
            None if e.choice.is_nominal() => None,
            None => {
                return Err(sim_err(SimError::Invalid(
                    "a perturbed world needs the episode's world_seed".into(),
                )));
            }
        };
        e.env.set_perturbation(perturbation);
        let (obs, _) = e.env.reset_to_state(state, goal_seed).map_err(sim_err)?;
        e.open_channel(world_seed.unwrap_or(0));
        Ok(obs_array(py, &e.channel.state(obs)))
    }

    /// The drawn perturbation of the current episode as a dict (None: gym_pusht's world).
    fn perturbation<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.env()
            .perturbation()
            .map(|p| perturbation_dict(py, p))
            .transpose()
    }

    /// Whether every episode runs in gym_pusht's world exactly.
    #[getter]
    fn nominal(&self) -> bool {
        self.env().choice.is_nominal()
    }

    /// One control step toward `(x, y)` px: `(state, reward, terminated, truncated, info)`.
    /// In a perturbed world the action reaches the world `latency_steps` late and the state
    /// is what a controller sees (the info stays the truth, with the `perturbation`).
    ///
    /// A NaN, infinite or absurdly large action raises `ValueError` and changes nothing.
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
        validate_action([x, y]).map_err(sim_err)?;
        let mut e = self.env();
        let arriving = e.channel.send([x, y]);
        let step = e.env.step(arriving).map_err(sim_err)?;
        let seen = e.channel.state(step.obs);
        Ok((
            obs_array(py, &seen),
            step.reward,
            step.terminated,
            step.truncated,
            e.info(py, &step.info)?,
        ))
    }

    /// The world's true state `[agent_x, agent_y, block_x, block_y, block_angle]` (what
    /// `reset` and `step` return in gym_pusht's world).
    fn obs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        obs_array(py, &self.env().obs())
    }

    /// The pusher position `[x, y]`, px.
    fn agent_pos<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let o = self.env().obs();
        PyArray1::from_slice(py, &o[..2])
    }

    /// gym_pusht's `environment_state`: every piece vertex in world coordinates, flattened.
    fn keypoints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, flat_keypoints(&self.env().keypoints()))
    }

    /// The info dict of the current state (`is_success` as of the last step).
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.env();
        e.info(py, &e.env.info())
    }

    /// A `size`×`size` RGB frame (uint8, `(size, size, 3)`), with the action marker at
    /// `marker` when given (gym_pusht's `render()` marks its last action).
    #[pyo3(signature = (size, marker = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        size: usize,
        marker: Option<(f64, f64)>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let mut env = self.env();
        let img = render_frame(&mut env, size, marker.map(|(x, y)| [x, y])).map_err(render_err)?;
        let arr = PyArray1::from_slice(py, &img.data);
        arr.reshape([img.height, img.width, 3])
    }

    /// The task specification of the current episode (its goal) as JSON, redacted to
    /// `visibility` (`full`, `shape` or `blind`); under `full` it states a perturbed world's
    /// drawn physics, as `eval` does (latency and noise never).
    #[pyo3(signature = (visibility = "full"))]
    fn task_spec(&self, visibility: &str) -> PyResult<String> {
        let vis = Visibility::parse(visibility).map_err(sim_err)?;
        let spec = self.env().task_spec(vis).map_err(sim_err)?;
        serde_json::to_string(&spec)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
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

    /// Whether goals are randomized.
    #[getter]
    fn random_goal(&self) -> bool {
        self.env().config().random_goal
    }

    /// The simulator-side step limit (`None`: never truncates).
    #[getter]
    fn max_steps(&self) -> Option<u32> {
        self.env().config().max_steps
    }

    /// The task's own step limit (300 for Push-T, 720 for the alphabet).
    #[getter]
    fn default_max_steps(&self) -> u32 {
        self.env().task().default_max_steps()
    }

    /// The coverage threshold of success (0.95, strictly above, or 0.90, at least).
    #[getter]
    fn success_coverage(&self) -> f64 {
        self.env().task().success_coverage()
    }

    /// Control steps since the last reset.
    #[getter]
    fn steps(&self) -> u32 {
        self.env().steps()
    }

    /// Coverage of the goal now, [0, 1].
    #[getter]
    fn coverage(&self) -> f64 {
        self.env().coverage()
    }

    /// The goal pose `(x, y, theta)`.
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.env().goal())
    }

    /// Number of keypoints (`environment_state` has twice as many values).
    #[getter]
    fn n_keypoints(&self) -> usize {
        self.env().keypoints().len()
    }

    /// Pushes counted since the last reset.
    #[getter]
    fn pushes(&self) -> u32 {
        self.env().pushes()
    }
}
