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
use pushbench_harness::{
    Embodiment, EpisodeKey, EpisodeOptions, Moment, StepHook, World, guarded, run_episode,
};
use pushbench_sim::env::Task;
use pushbench_sim::spec::Visibility;
use serde::Serialize;

use super::RunFolder;
use crate::episode::{EpisodeSettings, Mode, WorldKind};
use crate::scene::Scene;
use crate::view::{MAX_REPLAY_FRAMES, REPLAY_VIEW_PX, png_data_url};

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
    /// An arm's overview frames ([`REPLAY_VIEW_PX`] px PNG data URLs), at most
    /// [`MAX_REPLAY_FRAMES`], evenly spaced, the final state's last; empty for the planar
    /// world (drawn from `states`).
    pub frames: Vec<String>,
    /// The state index each of `frames` shows (the page shows the latest at or before the
    /// scrubber's state).
    pub frame_states: Vec<usize>,
    /// How the replay ended (the harness's text: `success`, `timeout`, ...).
    pub outcome: String,
    /// Whether steps, success, coverage and final state equal the run's.
    pub matches_run: bool,
    /// What differs, when something does.
    pub mismatch: Option<String>,
    /// The run's GIF of this episode, if it wrote one (a path under the run folder).
    pub video: Option<String>,
}

/// Records a replayed episode as the harness runs it: the scene at the reset, then every
/// state, action, coverage and push count, and an arm's frames every `stride` states.
struct Recorder {
    settings: EpisodeSettings,
    stride: usize,
    scene: Option<Result<Scene, String>>,
    states: Vec<[f64; 5]>,
    actions: Vec<[f64; 2]>,
    coverage: Vec<f64>,
    pushes: Vec<u32>,
    frames: Vec<String>,
    frame_states: Vec<usize>,
}

impl StepHook for Recorder {
    fn observe(&mut self, world: &mut World, moment: &Moment<'_>) {
        if self.scene.is_none() {
            self.scene = Some(Scene::of(world, &self.settings));
        }
        let index = self.states.len();
        self.states.push(moment.obs);
        self.coverage.push(moment.info.coverage);
        self.pushes.push(moment.info.pushes);
        if let Some(t) = moment.transition {
            self.actions.push(t.action);
        }
        // The world's own ending (success, its failures, the step limit) is the last state.
        let last = moment.info.is_success
            || moment.info.failure.is_some()
            || moment.transition.is_some_and(|t| t.truncated);
        if world.embodiment() != Embodiment::Planar && (index.is_multiple_of(self.stride) || last) {
            let frame = world.figure_frame(REPLAY_VIEW_PX);
            if let Some(url) = png_data_url(&frame) {
                self.frames.push(url);
                self.frame_states.push(index);
            }
        }
    }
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
    let embodiment = run.embodiment;
    let settings = EpisodeSettings {
        mode: Mode::Watch,
        task,
        seed,
        visibility,
        world: WorldKind::Nominal,
        embodiment,
        controller: setup.controller.clone(),
        obs,
        speed: 1,
    };
    let mut controller = guarded(|| pushbench_control::registry::make(&setup.controller, obs))
        .map_err(|f| {
            format!(
                "the run's controller cannot be built here: {}",
                f.describe()
            )
        })?;
    let opts = EpisodeOptions {
        obs,
        visibility,
        camera_size_px: setup.camera_size_px,
        random_goal: setup.random_goal,
        max_steps: Some(setup.max_steps),
        embodiment,
    };
    // An arm's frames: at most MAX_REPLAY_FRAMES - 1 evenly spaced, plus the last state's.
    let stride = (setup.max_steps as usize + 1).div_ceil(MAX_REPLAY_FRAMES - 1);
    let mut rec = Recorder {
        settings,
        stride: stride.max(1),
        scene: None,
        states: Vec::new(),
        actions: Vec::new(),
        coverage: Vec::new(),
        pushes: Vec::new(),
        frames: Vec::new(),
        frame_states: Vec::new(),
    };
    let result = run_episode(
        controller.as_mut(),
        EpisodeKey::new(task, seed),
        &opts,
        Some(&mut rec),
    )
    .map_err(|e| e.to_string())?;
    let scene = rec.scene.ok_or("the episode was never reset")??;
    let outcome = match &result.failure {
        None => "success".to_string(),
        Some(f) => f.describe(),
    };
    let mut t = Trajectory {
        scene,
        states: rec.states,
        actions: rec.actions,
        coverage: rec.coverage,
        pushes: rec.pushes,
        frames: rec.frames,
        frame_states: rec.frame_states,
        outcome,
        matches_run: false,
        mismatch: None,
        video: run.video_of(row),
    };
    let mut diffs = Vec::new();
    let (steps, cov, last) = (result.steps, result.final_coverage, result.final_state);
    if steps != row.steps {
        diffs.push(format!("{steps} steps (run: {})", row.steps));
    }
    if result.success != row.success {
        diffs.push(format!("success {} (run: {})", result.success, row.success));
    }
    if cov.to_string() != row.final_coverage.to_string() {
        diffs.push(format!("coverage {cov} (run: {})", row.final_coverage));
    }
    if let Some(fs) = run.final_states.get(&(letter, seed))
        && fs.state != last
    {
        diffs.push(format!("final state {last:?} (run: {:?})", fs.state));
    }
    t.matches_run = diffs.is_empty();
    t.mismatch = (!diffs.is_empty()).then(|| diffs.join("; "));
    Ok(t)
}
