//! Re-simulating one episode of a run, step by step, for the scrubber.
//!
//! The episode is run again exactly as `pushbench eval` ran it (same environment
//! configuration, spec, controller, observation kind and camera size, the same ending
//! rules), recording every state, action, coverage and push count. Built-in controllers are
//! deterministic, so the replay ends where the run did; [`Trajectory::matches_run`] checks it
//! against `episodes.csv` and `final_states.json`. An external controller is re-run only if
//! the server was started with that exact `--controller ext:...` (a run folder never starts
//! a command by itself).

use pushbench_control::ObsKind;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde::Serialize;

use super::RunFolder;
use crate::episode::{
    ControllerRun, Embodiment, EpisodeSettings, Mode, WorldKind, step_env, step_outcome,
};
use crate::scene::Scene;

/// Longest episode re-simulated, steps (bounds a run folder's `max_steps`).
pub const MAX_REPLAY_STEPS: u32 = 10_000;

/// One re-simulated episode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// The geometry.
    pub scene: Scene,
    /// The state after the reset and after every step (`steps + 1` entries).
    pub states: Vec<[f64; 5]>,
    /// The action of every step (`actions[k]` led from `states[k]` to `states[k + 1]`).
    pub actions: Vec<[f64; 2]>,
    /// Coverage of every state.
    pub coverage: Vec<f64>,
    /// Pushes counted up to every state.
    pub pushes: Vec<u32>,
    /// How the replay ended (the harness's text: `success`, `timeout`, ...).
    pub outcome: String,
    /// Whether steps, success, coverage and final state equal the run's.
    pub matches_run: bool,
    /// What differs, when something does.
    pub mismatch: Option<String>,
    /// The run's GIF of this episode, if it wrote one (a path under the run folder).
    pub video: Option<String>,
}

/// Re-simulates the run's episode (letter, seed); `allowed` says whether its controller may
/// be started here.
pub fn replay(
    run: &RunFolder,
    letter: Option<char>,
    seed: u64,
    allowed: &dyn Fn(&str) -> bool,
) -> Result<Trajectory, String> {
    let row = run
        .episode(letter, seed)
        .ok_or_else(|| format!("the run has no episode {letter:?} seed {seed}"))?;
    let setup = &run.setup;
    if !allowed(&setup.controller) {
        return Err(format!(
            "controller {:?} is not started from a run folder; start the server with \
             --controller '{}' to replay it",
            setup.controller, setup.controller
        ));
    }
    let task = match (setup.task.as_str(), letter) {
        ("push-t", None) => Task::PushT,
        ("alphabet", Some(l)) => Task::Alphabet(l),
        (t, l) => return Err(format!("task {t:?} with letter {l:?}")),
    };
    if setup.max_steps == 0 || setup.max_steps > MAX_REPLAY_STEPS {
        return Err(format!(
            "max_steps {} is outside 1..={MAX_REPLAY_STEPS}",
            setup.max_steps
        ));
    }
    if !(8..=1024).contains(&setup.camera_size_px) {
        return Err(format!("camera size {} px", setup.camera_size_px));
    }
    let obs = ObsKind::parse(&setup.obs).map_err(|e| e.to_string())?;
    let visibility = Visibility::parse(&setup.visibility).map_err(|e| e.to_string())?;
    let mut env = Env::new(EnvConfig {
        task,
        random_goal: setup.random_goal,
        max_steps: Some(setup.max_steps),
    })
    .map_err(|e| e.to_string())?;
    env.reset(Some(seed));
    let settings = EpisodeSettings {
        mode: Mode::Watch,
        task,
        seed,
        visibility,
        world: WorldKind::Nominal,
        embodiment: Embodiment::Planar,
        controller: setup.controller.clone(),
        obs,
        speed: 1,
    };
    let scene = Scene::of(&env, &settings)?;
    let spec = TaskSpec::new(env.config(), env.goal(), visibility).map_err(|e| e.to_string())?;
    let mut t = Trajectory {
        scene,
        states: vec![env.obs()],
        actions: Vec::new(),
        coverage: vec![env.coverage()],
        pushes: vec![env.pushes()],
        outcome: String::new(),
        matches_run: false,
        mismatch: None,
        video: run.video_of(row),
    };
    let outcome = match ControllerRun::start(&setup.controller, obs, setup.camera_size_px, &spec) {
        Err(o) => o,
        Ok(mut ctrl) => loop {
            let action = match ctrl.act(&mut env) {
                Ok((a, _)) => a,
                Err(o) => break o,
            };
            let step = match step_env(&mut env, action) {
                Ok(s) => s,
                Err(o) => break o,
            };
            t.actions.push(action);
            t.states.push(env.obs());
            t.coverage.push(env.coverage());
            t.pushes.push(env.pushes());
            if let Some(o) = step_outcome(&step) {
                break o;
            }
        },
    };
    t.outcome = outcome.describe();
    let mut diffs = Vec::new();
    let (steps, cov) = (env.steps(), env.coverage());
    if steps != row.steps {
        diffs.push(format!("{steps} steps (run: {})", row.steps));
    }
    if outcome.is_success() != row.success {
        diffs.push(format!(
            "success {} (run: {})",
            outcome.is_success(),
            row.success
        ));
    }
    if cov.to_string() != row.final_coverage.to_string() {
        diffs.push(format!("coverage {cov} (run: {})", row.final_coverage));
    }
    if let Some(fs) = run.final_states.get(&(letter, seed))
        && fs.state != env.obs()
    {
        diffs.push(format!("final state {:?} (run: {:?})", env.obs(), fs.state));
    }
    t.matches_run = diffs.is_empty();
    t.mismatch = (!diffs.is_empty()).then(|| diffs.join("; "));
    Ok(t)
}
