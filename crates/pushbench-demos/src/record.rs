//! Running one expert episode and recording what the dataset formats need.
//!
//! Frame `t` of an episode holds the observation before action `t` (camera frame, agent
//! position, block pose, keypoints, contacts), action `t`, and what followed it
//! (`next.reward`, `next.done`, `next.success`), as in `lerobot/pusht`. The observation
//! after the last action is not stored.

use pushbench_harness::{
    Embodiment, EpisodeKey, EpisodeOptions, Failure, Moment, StepHook, World, run_episode_in,
};
use pushbench_sim::env::Task;
use pushbench_sim::perturb::{Perturbation, WorldChoice};

use crate::DemosError;
use crate::config::ControllerFactory;
use crate::keypoints::{LocalKeypoints, N_KEYPOINTS, local_keypoints, world_keypoints};
use crate::stats::ImageHistogram;

/// Camera frame side, px (gym_pusht's pixel observation).
pub const IMAGE_SIZE: usize = 96;
/// Bytes of one RGB frame.
pub const FRAME_BYTES: usize = IMAGE_SIZE * IMAGE_SIZE * 3;

/// One recorded episode, frame-major.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeRecord {
    /// The task variant.
    pub task: Task,
    /// The reset seed.
    pub seed: u64,
    /// `len() * FRAME_BYTES` bytes: RGB frames, row-major, 96×96.
    pub frames: Vec<u8>,
    /// gym_pusht's 5-value observation `[agent_x, agent_y, block_x, block_y, angle mod 2π]`.
    pub obs: Vec<[f64; 5]>,
    /// diffusion_policy's `state`: `pos_agent` + `block_pose` from info (angle unwrapped).
    pub dp_state: Vec<[f64; 5]>,
    /// The 9 block keypoints in world coordinates.
    pub keypoints: Vec<[[f64; 2]; N_KEYPOINTS]>,
    /// gym_pusht's `info["n_contacts"]` at observation time.
    pub n_contacts: Vec<u64>,
    /// The action taken.
    pub actions: Vec<[f64; 2]>,
    /// Reward after the action.
    pub rewards: Vec<f64>,
    /// Success rule holds after the action.
    pub successes: Vec<bool>,
    /// Last frame of the episode (terminated or truncated).
    pub dones: Vec<bool>,
    /// Whether the episode reached the success criterion.
    pub success: bool,
    /// Coverage after the last action.
    pub final_coverage: f64,
    /// Pushes counted by the simulator.
    pub pushes: u32,
    /// Per-channel histogram of every frame (for the image statistics), filled at the end.
    pub image_hist: ImageHistogram,
    /// Each frame's per-channel mean, 0–255 (for the manifest), filled at the end.
    pub frame_means: Vec<[f32; 3]>,
    /// The perturbed world the episode ran in (None: gym_pusht's).
    pub perturbation: Option<Perturbation>,
}

impl EpisodeRecord {
    /// Number of frames (= actions).
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    /// Whether the episode has no frames (never for a recorded episode).
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    /// Frame `k`'s RGB bytes.
    pub fn frame(&self, k: usize) -> &[u8] {
        &self.frames[k * FRAME_BYTES..(k + 1) * FRAME_BYTES]
    }

    /// A record with no frames yet, room for `cap` of them.
    fn empty(task: Task, seed: u64, cap: usize) -> EpisodeRecord {
        EpisodeRecord {
            task,
            seed,
            frames: Vec::with_capacity((cap + 1).min(400) * FRAME_BYTES),
            obs: Vec::with_capacity(cap + 1),
            dp_state: Vec::with_capacity(cap + 1),
            keypoints: Vec::with_capacity(cap + 1),
            n_contacts: Vec::with_capacity(cap + 1),
            actions: Vec::with_capacity(cap),
            rewards: Vec::with_capacity(cap),
            successes: Vec::with_capacity(cap),
            dones: Vec::with_capacity(cap),
            success: false,
            final_coverage: 0.0,
            pushes: 0,
            image_hist: ImageHistogram::default(),
            frame_means: Vec::new(),
            perturbation: None,
        }
    }

    /// Drops the observation side of the frame after the last action (it has no action:
    /// the observation after the last action is not stored).
    fn drop_final_observation(&mut self) {
        let n = self.actions.len();
        self.frames.truncate(n * FRAME_BYTES);
        self.obs.truncate(n);
        self.dp_state.truncate(n);
        self.keypoints.truncate(n);
        self.n_contacts.truncate(n);
    }
}

/// Runs the expert on `task` from the reset of `seed` in the world of `embodiment` through
/// the harness's episode runner (so an episode ends where `pushbench eval`'s does: success,
/// the step limit, or the block escaping the arena, tipping or leaving the table), recording
/// every frame with a step hook, in the world `world` picks for the seed (the frames and
/// states are that world's truth; a perturbed world's latency and noise sit between the
/// controller and the world, as in `eval`).
pub fn record_episode(
    task: Task,
    seed: u64,
    max_steps: Option<u32>,
    embodiment: Embodiment,
    world: &WorldChoice,
    factory: &ControllerFactory,
) -> Result<EpisodeRecord, DemosError> {
    let ctrl_err = |message: String| DemosError::Controller {
        task: format!("{task:?}"),
        seed,
        message,
    };
    let mut controller = factory(task).map_err(|e| ctrl_err(e.to_string()))?;
    let opts = EpisodeOptions {
        max_steps,
        embodiment,
        ..EpisodeOptions::state()
    };
    let cap = max_steps.unwrap_or_else(|| task.default_max_steps()) as usize;
    let mut recorder = Recorder {
        rec: EpisodeRecord::empty(task, seed, cap),
        kp_local: local_keypoints(task)?,
        error: None,
    };
    let result = run_episode_in(
        controller.as_mut(),
        EpisodeKey::new(task, seed),
        &opts,
        world,
        Some(&mut recorder),
    )?;
    if let Some(e) = recorder.error {
        return Err(e);
    }
    match &result.failure {
        Some(Failure::Controller(message)) => return Err(ctrl_err(message.clone())),
        Some(f) if f.is_controller_fault() => return Err(ctrl_err(f.describe())),
        _ => {}
    }
    let mut rec = recorder.rec;
    rec.drop_final_observation();
    // The last frame ends the episode, whichever way it ended (an escape included).
    if let Some(done) = rec.dones.last_mut() {
        *done = true;
    }
    rec.success = result.success;
    rec.final_coverage = result.final_coverage;
    rec.pushes = result.pushes;
    rec.perturbation = result.perturbation;
    summarise_frames(&mut rec);
    Ok(rec)
}

/// The step hook that records an episode: the observation side of a frame at every moment
/// (after the reset and after each step), the action side after each step.
struct Recorder {
    rec: EpisodeRecord,
    kp_local: &'static LocalKeypoints,
    error: Option<DemosError>,
}

impl StepHook for Recorder {
    fn observe(&mut self, env: &mut World, moment: &Moment<'_>) {
        if self.error.is_some() {
            return;
        }
        let rec = &mut self.rec;
        if let Some(t) = moment.transition {
            rec.actions.push(t.action);
            rec.rewards.push(t.reward);
            rec.successes.push(t.terminated);
            rec.dones.push(t.terminated || t.truncated);
        }
        let frame = env.camera_frame(IMAGE_SIZE);
        if frame.data.len() != FRAME_BYTES {
            self.error = Some(DemosError::Internal(format!(
                "renderer gave {} bytes for a {IMAGE_SIZE}×{IMAGE_SIZE} frame",
                frame.data.len()
            )));
            return;
        }
        rec.frames.extend_from_slice(&frame.data);
        rec.obs.push(moment.obs);
        let (agent, bp) = (moment.info.pos_agent, moment.info.block_pose);
        rec.dp_state.push([agent[0], agent[1], bp[0], bp[1], bp[2]]);
        rec.keypoints.push(world_keypoints(self.kp_local, bp));
        rec.n_contacts.push(moment.info.n_contacts);
    }
}

/// Fills [`EpisodeRecord::image_hist`] and [`EpisodeRecord::frame_means`] from the frames
/// (done in the worker, so the sequential writer does not touch every pixel again).
pub fn summarise_frames(rec: &mut EpisodeRecord) {
    let mut hist = ImageHistogram::default();
    let mut means = Vec::with_capacity(rec.len());
    let n_px = (FRAME_BYTES / 3) as f64;
    for frame in rec.frames.chunks_exact(FRAME_BYTES) {
        let sums = hist.add_frame(frame);
        means.push(sums.map(|s| (s as f64 / n_px) as f32));
    }
    rec.image_hist = hist;
    rec.frame_means = means;
}
