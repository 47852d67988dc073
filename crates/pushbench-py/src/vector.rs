//! `VecSim`: N environments stepped on Rust threads, the engine under
//! `pushbench.PushBenchVectorEnv`.
//!
//! Every output lives in a numpy array that the worker threads write directly (no
//! intermediate copies), with the GIL released while the physics runs. With `copy=False`
//! the same arrays are reused on every call (gymnasium's `copy=False`); with `copy=True`
//! fresh arrays are allocated and filled in place.

use numpy::{
    PyArray1, PyArray2, PyArray4, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pushbench_harness::Channel;
use pushbench_sim::env::{Env, Info, validate_action};
use pushbench_sim::geometry::Point;
use pushbench_sim::perturb::{Axis, WorldChoice};
use pushbench_sim::spec::Visibility;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::convert::{config, world_choice};
use crate::errors::{render_err, sim_err};
use crate::render::{RenderError, render_frame};

/// Which arrays an observation type fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObsLayout {
    /// `state`: `(N, 5)`.
    pub state: bool,
    /// `environment_state`: `(N, 2K)` keypoints.
    pub env_state: bool,
    /// `agent_pos`: `(N, 2)`.
    pub agent_pos: bool,
    /// `pixels`: `(N, S, S, 3)` with this `S`.
    pub pixels: Option<usize>,
}

impl ObsLayout {
    /// The layout of one of gym_pusht's observation types.
    pub fn parse(obs_type: &str, size: usize) -> PyResult<ObsLayout> {
        let none = ObsLayout {
            state: false,
            env_state: false,
            agent_pos: false,
            pixels: None,
        };
        Ok(match obs_type {
            "state" => ObsLayout {
                state: true,
                ..none
            },
            "environment_state_agent_pos" => ObsLayout {
                env_state: true,
                agent_pos: true,
                ..none
            },
            "pixels" => ObsLayout {
                pixels: Some(size),
                ..none
            },
            "pixels_agent_pos" => ObsLayout {
                pixels: Some(size),
                agent_pos: true,
                ..none
            },
            other => {
                return Err(PyValueError::new_err(format!(
                    "Unknown obs_type {other}. Must be one of [pixels, state, \
                     environment_state_agent_pos, pixels_agent_pos]"
                )));
            }
        })
    }
}

/// What to do with one environment in a batched call.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    /// One control step toward the action.
    Step([f64; 2]),
    /// Gymnasium's next-step autoreset: reset without a seed, reward 0, flags false.
    AutoReset,
    /// `reset(seed)`.
    Reset(Option<u64>),
    /// `reset(seed, options={"reset_to_state": state})`.
    ResetTo([f64; 5], Option<u64>),
    /// Leave the environment alone, report its current observation.
    Keep,
}

/// One environment, its autoreset bookkeeping and its episode's channel (a perturbed
/// world's latency and state noise, the harness's code: docs/perturbed.md).
struct Member {
    env: Env,
    /// How each episode's world is chosen.
    choice: WorldChoice,
    /// The current episode's channel between the caller and the world.
    channel: Channel,
    /// The state last shown to the caller (what a row of an unmasked reset repeats).
    seen: [f64; 5],
    /// Ended (terminated or truncated) on the previous step: the next step resets it.
    needs_reset: bool,
    /// The last action taken, kept across resets (gym_pusht's `_last_action`) for the marker.
    last_action: Option<Point>,
}

/// The output arrays of one call.
struct Arrays<'py> {
    state: Option<Bound<'py, PyArray2<f64>>>,
    env_state: Option<Bound<'py, PyArray2<f64>>>,
    agent_pos: Option<Bound<'py, PyArray2<f64>>>,
    pixels: Option<Bound<'py, PyArray4<u8>>>,
    rewards: Bound<'py, PyArray1<f64>>,
    terminations: Bound<'py, PyArray1<bool>>,
    truncations: Bound<'py, PyArray1<bool>>,
    pos_agent: Bound<'py, PyArray2<f64>>,
    vel_agent: Bound<'py, PyArray2<f64>>,
    block_pose: Bound<'py, PyArray2<f64>>,
    goal_pose: Bound<'py, PyArray2<f64>>,
    n_contacts: Bound<'py, PyArray1<i64>>,
    is_success: Bound<'py, PyArray1<bool>>,
    coverage: Bound<'py, PyArray1<f64>>,
    pushes: Bound<'py, PyArray1<i64>>,
    escaped: Bound<'py, PyArray1<bool>>,
}

/// The persistent arrays of `copy=False`.
struct Stored {
    state: Option<Py<PyArray2<f64>>>,
    env_state: Option<Py<PyArray2<f64>>>,
    agent_pos: Option<Py<PyArray2<f64>>>,
    pixels: Option<Py<PyArray4<u8>>>,
    rewards: Py<PyArray1<f64>>,
    terminations: Py<PyArray1<bool>>,
    truncations: Py<PyArray1<bool>>,
    pos_agent: Py<PyArray2<f64>>,
    vel_agent: Py<PyArray2<f64>>,
    block_pose: Py<PyArray2<f64>>,
    goal_pose: Py<PyArray2<f64>>,
    n_contacts: Py<PyArray1<i64>>,
    is_success: Py<PyArray1<bool>>,
    coverage: Py<PyArray1<f64>>,
    pushes: Py<PyArray1<i64>>,
    escaped: Py<PyArray1<bool>>,
}

impl<'py> Arrays<'py> {
    fn alloc(py: Python<'py>, n: usize, layout: ObsLayout, n_kp_values: usize) -> Arrays<'py> {
        let f2 = |w: usize| PyArray2::<f64>::zeros(py, [n, w], false);
        Arrays {
            state: layout.state.then(|| f2(5)),
            env_state: layout.env_state.then(|| f2(n_kp_values)),
            agent_pos: layout.agent_pos.then(|| f2(2)),
            pixels: layout
                .pixels
                .map(|s| PyArray4::<u8>::zeros(py, [n, s, s, 3], false)),
            rewards: PyArray1::zeros(py, n, false),
            terminations: PyArray1::zeros(py, n, false),
            truncations: PyArray1::zeros(py, n, false),
            pos_agent: f2(2),
            vel_agent: f2(2),
            block_pose: f2(3),
            goal_pose: f2(3),
            n_contacts: PyArray1::zeros(py, n, false),
            is_success: PyArray1::zeros(py, n, false),
            coverage: PyArray1::zeros(py, n, false),
            pushes: PyArray1::zeros(py, n, false),
            escaped: PyArray1::zeros(py, n, false),
        }
    }

    fn store(&self) -> Stored {
        Stored {
            state: self.state.as_ref().map(|a| a.clone().unbind()),
            env_state: self.env_state.as_ref().map(|a| a.clone().unbind()),
            agent_pos: self.agent_pos.as_ref().map(|a| a.clone().unbind()),
            pixels: self.pixels.as_ref().map(|a| a.clone().unbind()),
            rewards: self.rewards.clone().unbind(),
            terminations: self.terminations.clone().unbind(),
            truncations: self.truncations.clone().unbind(),
            pos_agent: self.pos_agent.clone().unbind(),
            vel_agent: self.vel_agent.clone().unbind(),
            block_pose: self.block_pose.clone().unbind(),
            goal_pose: self.goal_pose.clone().unbind(),
            n_contacts: self.n_contacts.clone().unbind(),
            is_success: self.is_success.clone().unbind(),
            coverage: self.coverage.clone().unbind(),
            pushes: self.pushes.clone().unbind(),
            escaped: self.escaped.clone().unbind(),
        }
    }

    fn load(py: Python<'py>, s: &Stored) -> Arrays<'py> {
        Arrays {
            state: s.state.as_ref().map(|a| a.bind(py).clone()),
            env_state: s.env_state.as_ref().map(|a| a.bind(py).clone()),
            agent_pos: s.agent_pos.as_ref().map(|a| a.bind(py).clone()),
            pixels: s.pixels.as_ref().map(|a| a.bind(py).clone()),
            rewards: s.rewards.bind(py).clone(),
            terminations: s.terminations.bind(py).clone(),
            truncations: s.truncations.bind(py).clone(),
            pos_agent: s.pos_agent.bind(py).clone(),
            vel_agent: s.vel_agent.bind(py).clone(),
            block_pose: s.block_pose.bind(py).clone(),
            goal_pose: s.goal_pose.bind(py).clone(),
            n_contacts: s.n_contacts.bind(py).clone(),
            is_success: s.is_success.bind(py).clone(),
            coverage: s.coverage.bind(py).clone(),
            pushes: s.pushes.bind(py).clone(),
            escaped: s.escaped.bind(py).clone(),
        }
    }

    /// The observation arrays by name (`state`, `environment_state`, `agent_pos`, `pixels`).
    fn obs_dict(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        if let Some(a) = &self.state {
            d.set_item("state", a)?;
        }
        if let Some(a) = &self.env_state {
            d.set_item("environment_state", a)?;
        }
        if let Some(a) = &self.agent_pos {
            d.set_item("agent_pos", a)?;
        }
        if let Some(a) = &self.pixels {
            d.set_item("pixels", a)?;
        }
        Ok(d)
    }

    /// The info arrays by key.
    fn info_dict(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("pos_agent", &self.pos_agent)?;
        d.set_item("vel_agent", &self.vel_agent)?;
        d.set_item("block_pose", &self.block_pose)?;
        d.set_item("goal_pose", &self.goal_pose)?;
        d.set_item("n_contacts", &self.n_contacts)?;
        d.set_item("is_success", &self.is_success)?;
        d.set_item("coverage", &self.coverage)?;
        d.set_item("pushes", &self.pushes)?;
        d.set_item("escaped", &self.escaped)?;
        Ok(d)
    }
}

/// One environment's share of the output arrays.
struct Slot<'a> {
    state: Option<&'a mut [f64]>,
    env_state: Option<&'a mut [f64]>,
    agent_pos: Option<&'a mut [f64]>,
    pixels: Option<&'a mut [u8]>,
    reward: &'a mut f64,
    terminated: &'a mut bool,
    truncated: &'a mut bool,
    pos_agent: &'a mut [f64],
    vel_agent: &'a mut [f64],
    block_pose: &'a mut [f64],
    goal_pose: &'a mut [f64],
    n_contacts: &'a mut i64,
    is_success: &'a mut bool,
    coverage: &'a mut f64,
    pushes: &'a mut i64,
    escaped: &'a mut bool,
}

fn rows<T>(s: Option<&mut [T]>, n: usize, width: usize) -> std::vec::IntoIter<Option<&mut [T]>> {
    let v: Vec<Option<&mut [T]>> = match s {
        Some(s) if width > 0 => s.chunks_mut(width).map(Some).collect(),
        Some(_) => (0..n).map(|_| Some(&mut [][..])).collect(),
        None => (0..n).map(|_| None).collect(),
    };
    v.into_iter()
}

fn required<'a, T>(it: &mut std::vec::IntoIter<Option<&'a mut [T]>>) -> &'a mut [T] {
    // Every required array has exactly one row per environment.
    it.next().flatten().unwrap_or(&mut [])
}

fn contiguous<E>(r: Result<E, numpy::AsSliceError>) -> PyResult<E> {
    r.map_err(|e| PyRuntimeError::new_err(format!("output array: {e}")))
}

/// Writes the current observation and `info` of `m` into `slot`: the state as the channel
/// shows it (a fresh observation, or with `fresh` false the last one shown again).
#[allow(clippy::too_many_arguments)]
fn write_slot(
    m: &mut Member,
    info: &Info,
    reward: f64,
    terminated: bool,
    truncated: bool,
    slot: &mut Slot<'_>,
    pixels: Option<usize>,
    fresh: bool,
) -> Result<(), RenderError> {
    let obs = m.env.obs();
    if let Some(s) = slot.state.as_deref_mut() {
        if fresh {
            m.seen = m.channel.state(obs);
        }
        s.copy_from_slice(&m.seen);
    }
    if let Some(s) = slot.env_state.as_deref_mut() {
        for (dst, kp) in s.chunks_mut(2).zip(m.env.keypoints()) {
            dst.copy_from_slice(&kp);
        }
    }
    if let Some(s) = slot.agent_pos.as_deref_mut() {
        s.copy_from_slice(&obs[..2]);
    }
    if let (Some(dst), Some(size)) = (slot.pixels.as_deref_mut(), pixels) {
        let img = render_frame(&mut m.env, size, None)?;
        if img.data.len() != dst.len() {
            return Err(RenderError::Sim(pushbench_sim::SimError::Invalid(format!(
                "renderer returned a {}x{} frame, expected {size}x{size}",
                img.width, img.height
            ))));
        }
        dst.copy_from_slice(&img.data);
    }
    *slot.reward = reward;
    *slot.terminated = terminated;
    *slot.truncated = truncated;
    slot.pos_agent.copy_from_slice(&info.pos_agent);
    slot.vel_agent.copy_from_slice(&info.vel_agent);
    slot.block_pose.copy_from_slice(&info.block_pose);
    slot.goal_pose.copy_from_slice(&info.goal_pose);
    *slot.n_contacts = info.n_contacts as i64;
    *slot.is_success = info.is_success;
    *slot.coverage = info.coverage;
    *slot.pushes = i64::from(info.pushes);
    *slot.escaped = info.escaped;
    Ok(())
}

/// Applies `op` to one environment and writes its outputs.
fn run_one(
    m: &mut Member,
    op: Op,
    slot: &mut Slot<'_>,
    pixels: Option<usize>,
    autoreset: bool,
) -> Result<(), RenderError> {
    let (reward, terminated, truncated, info) = match op {
        Op::Step(a) => {
            let s = m.env.step(m.channel.send(a)).map_err(RenderError::Sim)?;
            m.last_action = Some(a);
            m.needs_reset = autoreset && (s.terminated || s.truncated);
            (s.reward, s.terminated, s.truncated, s.info)
        }
        Op::AutoReset => reset_member(m, None),
        Op::Reset(seed) => reset_member(m, seed),
        Op::ResetTo(state, seed) => {
            // A perturbed world's reset_to_state carries its seed (checked by `reset`).
            let world_seed = seed.unwrap_or(0);
            m.env.set_perturbation(m.choice.perturbation(world_seed));
            let (_, info) = m
                .env
                .reset_to_state(state, seed)
                .map_err(RenderError::Sim)?;
            open_channel(m, world_seed);
            m.needs_reset = false;
            (0.0, false, false, info)
        }
        Op::Keep => (0.0, false, false, m.env.info()),
    };
    let fresh = op != Op::Keep;
    write_slot(m, &info, reward, terminated, truncated, slot, pixels, fresh)
}

/// Resets `m` with `seed` (None: continues its generator) into the world its choice picks.
fn reset_member(m: &mut Member, seed: Option<u64>) -> (f64, bool, bool, Info) {
    let (_, info, drawn) = m.env.reset_in(seed, &m.choice);
    open_channel(m, drawn.map_or(0, |(s, _)| s));
    m.needs_reset = false;
    (0.0, false, false, info)
}

/// Starts the channel of `m`'s new episode (`seed`: the episode's).
fn open_channel(m: &mut Member, seed: u64) {
    let p = m.env.perturbation().copied();
    m.channel = Channel::for_episode(p.as_ref(), seed, m.env.info().pos_agent);
}

/// N environments stepped together on a pool of Rust threads.
#[pyclass(module = "pushbench._pushbench", name = "VecSim")]
pub struct VecSim {
    /// Behind a mutex only to make the class `Sync`; methods take `&mut self` and use
    /// `get_mut`, so it is never contended.
    members: std::sync::Mutex<Vec<Member>>,
    layout: ObsLayout,
    n_kp_values: usize,
    autoreset: bool,
    pool: Option<rayon::ThreadPool>,
    threads: usize,
    stored: Option<Stored>,
}

/// Runs `ops` on every member, writing into `arrays`, with the GIL released.
#[allow(clippy::too_many_arguments)]
fn run_batch(
    py: Python<'_>,
    members: &mut [Member],
    ops: &[Op],
    arrays: &Arrays<'_>,
    layout: ObsLayout,
    n_kp_values: usize,
    autoreset: bool,
    pool: Option<&rayon::ThreadPool>,
) -> PyResult<()> {
    let n = members.len();
    let mut state = arrays.state.as_ref().map(|a| a.readwrite());
    let mut env_state = arrays.env_state.as_ref().map(|a| a.readwrite());
    let mut agent_pos = arrays.agent_pos.as_ref().map(|a| a.readwrite());
    let mut pixels = arrays.pixels.as_ref().map(|a| a.readwrite());
    let mut rewards = arrays.rewards.readwrite();
    let mut terminations = arrays.terminations.readwrite();
    let mut truncations = arrays.truncations.readwrite();
    let mut pos_agent = arrays.pos_agent.readwrite();
    let mut vel_agent = arrays.vel_agent.readwrite();
    let mut block_pose = arrays.block_pose.readwrite();
    let mut goal_pose = arrays.goal_pose.readwrite();
    let mut n_contacts = arrays.n_contacts.readwrite();
    let mut is_success = arrays.is_success.readwrite();
    let mut coverage = arrays.coverage.readwrite();
    let mut pushes = arrays.pushes.readwrite();
    let mut escaped = arrays.escaped.readwrite();

    let pix_w = layout.pixels.map_or(0, |s| s * s * 3);
    let mut state_rows = rows(
        contiguous(state.as_mut().map(|a| a.as_slice_mut()).transpose())?,
        n,
        5,
    );
    let mut env_state_rows = rows(
        contiguous(env_state.as_mut().map(|a| a.as_slice_mut()).transpose())?,
        n,
        n_kp_values,
    );
    let mut agent_pos_rows = rows(
        contiguous(agent_pos.as_mut().map(|a| a.as_slice_mut()).transpose())?,
        n,
        2,
    );
    let mut pixel_rows = rows(
        contiguous(pixels.as_mut().map(|a| a.as_slice_mut()).transpose())?,
        n,
        pix_w,
    );
    let mut pos_agent_rows = rows(Some(contiguous(pos_agent.as_slice_mut())?), n, 2);
    let mut vel_agent_rows = rows(Some(contiguous(vel_agent.as_slice_mut())?), n, 2);
    let mut block_pose_rows = rows(Some(contiguous(block_pose.as_slice_mut())?), n, 3);
    let mut goal_pose_rows = rows(Some(contiguous(goal_pose.as_slice_mut())?), n, 3);
    let mut reward_it = contiguous(rewards.as_slice_mut())?.iter_mut();
    let mut term_it = contiguous(terminations.as_slice_mut())?.iter_mut();
    let mut trunc_it = contiguous(truncations.as_slice_mut())?.iter_mut();
    let mut contacts_it = contiguous(n_contacts.as_slice_mut())?.iter_mut();
    let mut success_it = contiguous(is_success.as_slice_mut())?.iter_mut();
    let mut coverage_it = contiguous(coverage.as_slice_mut())?.iter_mut();
    let mut pushes_it = contiguous(pushes.as_slice_mut())?.iter_mut();
    let mut escaped_it = contiguous(escaped.as_slice_mut())?.iter_mut();

    let mut slots = Vec::with_capacity(n);
    for _ in 0..n {
        let (
            Some(reward),
            Some(terminated),
            Some(truncated),
            Some(n_contacts),
            Some(is_success),
            Some(coverage),
            Some(pushes),
            Some(escaped),
        ) = (
            reward_it.next(),
            term_it.next(),
            trunc_it.next(),
            contacts_it.next(),
            success_it.next(),
            coverage_it.next(),
            pushes_it.next(),
            escaped_it.next(),
        )
        else {
            return Err(PyRuntimeError::new_err("output arrays of the wrong length"));
        };
        slots.push(Slot {
            state: state_rows.next().flatten(),
            env_state: env_state_rows.next().flatten(),
            agent_pos: agent_pos_rows.next().flatten(),
            pixels: pixel_rows.next().flatten(),
            reward,
            terminated,
            truncated,
            pos_agent: required(&mut pos_agent_rows),
            vel_agent: required(&mut vel_agent_rows),
            block_pose: required(&mut block_pose_rows),
            goal_pose: required(&mut goal_pose_rows),
            n_contacts,
            is_success,
            coverage,
            pushes,
            escaped,
        });
    }

    let px = layout.pixels;
    let result = py.detach(|| {
        let work = || {
            members
                .par_iter_mut()
                .zip(ops.par_iter())
                .zip(slots.par_iter_mut())
                .try_for_each(|((m, &op), slot)| run_one(m, op, slot, px, autoreset))
        };
        match pool {
            Some(p) => p.install(work),
            None => members
                .iter_mut()
                .zip(ops.iter())
                .zip(slots.iter_mut())
                .try_for_each(|((m, &op), slot)| run_one(m, op, slot, px, autoreset)),
        }
    });
    result.map_err(render_err)
}

impl VecSim {
    /// The arrays of the next call: fresh ones (`copy`), else the stored ones.
    fn members(&mut self) -> &mut Vec<Member> {
        self.members.get_mut().unwrap_or_else(|p| p.into_inner())
    }

    fn members_ref(&self) -> std::sync::MutexGuard<'_, Vec<Member>> {
        self.members.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// `arrays`' info dict; in a perturbed world with `perturbation`, a dict of `(N,)` arrays
    /// (one per axis, the `--perturb` names; latency int64) of each environment's episode.
    fn info_with_world<'py>(
        &self,
        py: Python<'py>,
        arrays: &Arrays<'py>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = arrays.info_dict(py)?;
        let members = self.members_ref();
        if members.first().is_none_or(|m| m.choice.is_nominal()) {
            return Ok(d);
        }
        let p = PyDict::new(py);
        for axis in Axis::ALL {
            let values = members
                .iter()
                .map(|m| m.env.perturbation().map_or(f64::NAN, |p| p.get(axis)));
            if axis == Axis::LatencySteps {
                let v: Vec<i64> = values.map(|v| v as i64).collect();
                p.set_item(axis.name(), PyArray1::from_vec(py, v))?;
            } else {
                p.set_item(axis.name(), PyArray1::from_vec(py, values.collect()))?;
            }
        }
        d.set_item("perturbation", p)?;
        Ok(d)
    }

    fn arrays<'py>(&mut self, py: Python<'py>, copy: bool) -> Arrays<'py> {
        let n = self.members().len();
        if copy {
            return Arrays::alloc(py, n, self.layout, self.n_kp_values);
        }
        if let Some(s) = &self.stored {
            return Arrays::load(py, s);
        }
        let a = Arrays::alloc(py, n, self.layout, self.n_kp_values);
        self.stored = Some(a.store());
        a
    }

    fn execute<'py>(&mut self, py: Python<'py>, ops: &[Op], copy: bool) -> PyResult<Arrays<'py>> {
        let arrays = self.arrays(py, copy);
        let members = self.members.get_mut().unwrap_or_else(|p| p.into_inner());
        run_batch(
            py,
            members,
            ops,
            &arrays,
            self.layout,
            self.n_kp_values,
            self.autoreset,
            self.pool.as_ref(),
        )?;
        Ok(arrays)
    }
}

#[pymethods]
impl VecSim {
    /// Builds `num_envs` environments of one task, stepped on `num_threads` threads (default:
    /// as many as the machine has cores, at most one per environment). `obs_type` is one of
    /// gym_pusht's (`state`, `environment_state_agent_pos`, `pixels`, `pixels_agent_pos`);
    /// pixel frames are `obs_size` px square. With `autoreset`, an environment that ended on
    /// one step is reset (without a seed) on the next (gymnasium's `NEXT_STEP`).
    #[new]
    #[pyo3(signature = (num_envs, task = "push-t", letter = None, random_goal = false,
        max_steps = None, obs_type = "state", obs_size = 96, num_threads = None, autoreset = true,
        world = "nominal", perturb = ""))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_envs: usize,
        task: &str,
        letter: Option<&str>,
        random_goal: bool,
        max_steps: Option<u32>,
        obs_type: &str,
        obs_size: usize,
        num_threads: Option<usize>,
        autoreset: bool,
        world: &str,
        perturb: &str,
    ) -> PyResult<Self> {
        if num_envs == 0 {
            return Err(PyValueError::new_err("num_envs must be at least 1"));
        }
        let layout = ObsLayout::parse(obs_type, obs_size)?;
        if obs_size == 0 {
            return Err(PyValueError::new_err("obs_size must be at least 1"));
        }
        let cfg = config(task, letter, random_goal, max_steps)?;
        let choice = world_choice(world, perturb)?;
        let members = (0..num_envs)
            .map(|_| {
                Env::new(cfg.clone()).map(|env| Member {
                    seen: env.obs(),
                    env,
                    choice: choice.clone(),
                    channel: Channel::ideal(),
                    needs_reset: false,
                    last_action: None,
                })
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(sim_err)?;
        let n_kp_values = 2 * members[0].env.keypoints().len();
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let threads = num_threads.unwrap_or(cores).clamp(1, num_envs);
        let pool = if threads > 1 {
            Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .thread_name(|i| format!("pushbench-vec-{i}"))
                    .build()
                    .map_err(|e| PyRuntimeError::new_err(format!("thread pool: {e}")))?,
            )
        } else {
            None
        };
        Ok(VecSim {
            members: std::sync::Mutex::new(members),
            layout,
            n_kp_values,
            autoreset,
            pool,
            threads,
            stored: None,
        })
    }

    /// Resets the environments where `mask` is true (all without a mask): env `i` with
    /// `seeds[i]` (`None` continues its generator), or to `states[i]` when given.
    /// Returns `(obs, info)` dicts of arrays; rows of unmasked environments hold their
    /// current observation and info.
    #[pyo3(signature = (seeds, mask = None, states = None, copy = true))]
    #[allow(clippy::type_complexity)]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<Option<u64>>,
        mask: Option<Vec<bool>>,
        states: Option<PyReadonlyArray2<'py, f64>>,
        copy: bool,
    ) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let n = self.members().len();
        if seeds.len() != n {
            return Err(PyValueError::new_err(format!(
                "expected {n} seeds, got {}",
                seeds.len()
            )));
        }
        let mask = mask.unwrap_or_else(|| vec![true; n]);
        if mask.len() != n {
            return Err(PyValueError::new_err(format!(
                "reset_mask must have {n} entries, got {}",
                mask.len()
            )));
        }
        let states: Option<Vec<[f64; 5]>> = match &states {
            Some(s) => {
                let shape = s.shape();
                if shape != [n, 5] {
                    return Err(PyValueError::new_err(format!(
                        "reset_to_state must have shape ({n}, 5) or (5,), got {shape:?}"
                    )));
                }
                let a = s.as_array();
                Some((0..n).map(|i| std::array::from_fn(|j| a[[i, j]])).collect())
            }
            None => None,
        };
        let ops: Vec<Op> = (0..n)
            .map(|i| match (mask[i], &states) {
                (false, _) => Op::Keep,
                (true, Some(st)) => Op::ResetTo(st[i], seeds[i]),
                (true, None) => Op::Reset(seeds[i]),
            })
            .collect();
        if let Some(st) = &states {
            let nominal = self.members_ref()[0].choice.is_nominal();
            for (i, s) in st.iter().enumerate() {
                if mask[i] && !nominal && seeds[i].is_none() {
                    return Err(PyValueError::new_err(format!(
                        "env {i}: reset_to_state in a perturbed world needs a seed (the \
                         episode's world and noise are drawn from it)"
                    )));
                }
                if mask[i] && s.iter().any(|v| !v.is_finite()) {
                    return Err(PyValueError::new_err(format!(
                        "invalid state for env {i}: every value must be finite (got {s:?})"
                    )));
                }
            }
        }
        let arrays = self.execute(py, &ops, copy)?;
        Ok((arrays.obs_dict(py)?, self.info_with_world(py, &arrays)?))
    }

    /// One step of every environment with `actions` (`(N, 2)` float64, px). Environments that
    /// ended on the previous step are reset instead (with autoreset on; their action is
    /// ignored). Returns `(obs, rewards, terminations, truncations, info)`.
    ///
    /// All actions are checked first: a NaN, infinite or absurdly large one raises
    /// `ValueError` and no environment moves.
    #[pyo3(signature = (actions, copy = true))]
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
        copy: bool,
    ) -> PyResult<(
        Bound<'py, PyDict>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyArray1<bool>>,
        Bound<'py, PyDict>,
    )> {
        let n = self.members().len();
        let shape = actions.shape();
        if shape != [n, 2] {
            return Err(PyValueError::new_err(format!(
                "actions must have shape ({n}, 2), got {shape:?}"
            )));
        }
        let a = actions.as_array();
        let mut ops = Vec::with_capacity(n);
        for (i, m) in self.members().iter().enumerate() {
            if m.needs_reset {
                ops.push(Op::AutoReset);
                continue;
            }
            let act = [a[[i, 0]], a[[i, 1]]];
            validate_action(act)
                .map_err(|e| PyValueError::new_err(format!("action for env {i}: {e}")))?;
            ops.push(Op::Step(act));
        }
        let arrays = self.execute(py, &ops, copy)?;
        Ok((
            arrays.obs_dict(py)?,
            arrays.rewards.clone(),
            arrays.terminations.clone(),
            arrays.truncations.clone(),
            self.info_with_world(py, &arrays)?,
        ))
    }

    /// One `size`×`size` RGB frame per environment, with the last action's marker when
    /// `marker` (gym_pusht's `render()`).
    #[pyo3(signature = (size = 680, marker = true))]
    fn render<'py>(
        &mut self,
        py: Python<'py>,
        size: usize,
        marker: bool,
    ) -> PyResult<Vec<Bound<'py, numpy::PyArray3<u8>>>> {
        let members = self.members.get_mut().unwrap_or_else(|p| p.into_inner());
        let pool = self.pool.as_ref();
        let frames = py.detach(|| {
            let mut work = move || {
                members
                    .par_iter_mut()
                    .map(|m| {
                        let at = if marker { m.last_action } else { None };
                        render_frame(&mut m.env, size, at).cloned()
                    })
                    .collect::<Result<Vec<_>, _>>()
            };
            match pool {
                Some(p) => p.install(work),
                None => work(),
            }
        });
        let frames = frames.map_err(render_err)?;
        frames
            .into_iter()
            .map(|img| {
                let (h, w) = (img.height, img.width);
                PyArray1::from_vec(py, img.data).reshape([h, w, 3])
            })
            .collect()
    }

    /// The task specification of environment `index`'s current episode, as JSON.
    #[pyo3(signature = (index, visibility = "full"))]
    fn task_spec(&self, index: usize, visibility: &str) -> PyResult<String> {
        let members = self.members_ref();
        let m = members.get(index).ok_or_else(|| {
            PyValueError::new_err(format!(
                "env index {index} out of range (num_envs = {})",
                members.len()
            ))
        })?;
        let vis = Visibility::parse(visibility).map_err(sim_err)?;
        let spec = m.env.task_spec(vis).map_err(sim_err)?;
        serde_json::to_string(&spec).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.members_ref().len()
    }

    /// Number of worker threads.
    #[getter]
    fn num_threads(&self) -> usize {
        self.threads
    }

    /// Keypoints per environment (`environment_state` has twice as many values).
    #[getter]
    fn n_keypoints(&self) -> usize {
        self.n_kp_values / 2
    }

    /// Which environments will be reset by the next `step` (they ended on the last one).
    #[getter]
    fn needs_reset(&self) -> Vec<bool> {
        self.members_ref().iter().map(|m| m.needs_reset).collect()
    }
}
