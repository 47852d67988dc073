//! Running one expert episode and recording what the dataset formats need.
//!
//! Frame `t` of an episode holds the observation before action `t` (camera frame, agent
//! position, block pose, keypoints, contacts), action `t`, and what followed it
//! (`next.reward`, `next.done`, `next.success`), as in `lerobot/pusht`. The observation
//! after the last action is not stored.

use pushbench_control::controller::Observation;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

use crate::DemosError;
use crate::config::ControllerFactory;
use crate::keypoints::{N_KEYPOINTS, local_keypoints, world_keypoints};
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
}

/// Runs the expert on `task` from the reset of `seed` until success or the step limit.
pub fn record_episode(
    task: Task,
    seed: u64,
    max_steps: Option<u32>,
    factory: &ControllerFactory,
) -> Result<EpisodeRecord, DemosError> {
    let limit = max_steps.unwrap_or_else(|| task.default_max_steps());
    let config = EnvConfig {
        max_steps: Some(limit),
        ..EnvConfig::benchmark(task)
    };
    let mut env = Env::new(config)?;
    let kp_local = local_keypoints(task)?;
    let (mut obs, mut info) = env.reset(Some(seed));
    let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full)?;
    let ctrl_err = |e| DemosError::Controller {
        task: format!("{task:?}"),
        seed,
        message: format!("{e}"),
    };
    let mut controller = factory(task).map_err(ctrl_err)?;
    controller.reset(&spec).map_err(ctrl_err)?;
    let cap = limit as usize;
    let mut rec = EpisodeRecord {
        task,
        seed,
        frames: Vec::with_capacity(cap.min(400) * FRAME_BYTES),
        obs: Vec::with_capacity(cap),
        dp_state: Vec::with_capacity(cap),
        keypoints: Vec::with_capacity(cap),
        n_contacts: Vec::with_capacity(cap),
        actions: Vec::with_capacity(cap),
        rewards: Vec::with_capacity(cap),
        successes: Vec::with_capacity(cap),
        dones: Vec::with_capacity(cap),
        success: false,
        final_coverage: info.coverage,
        pushes: 0,
        image_hist: ImageHistogram::default(),
        frame_means: Vec::new(),
    };
    loop {
        let frame = env.frame(IMAGE_SIZE, None);
        if frame.data.len() != FRAME_BYTES {
            return Err(DemosError::Internal(format!(
                "renderer gave {} bytes for a {IMAGE_SIZE}×{IMAGE_SIZE} frame",
                frame.data.len()
            )));
        }
        rec.frames.extend_from_slice(&frame.data);
        rec.obs.push(obs);
        let bp = info.block_pose;
        rec.dp_state
            .push([info.pos_agent[0], info.pos_agent[1], bp[0], bp[1], bp[2]]);
        rec.keypoints.push(world_keypoints(kp_local, bp));
        rec.n_contacts.push(info.n_contacts);
        let action = controller.act(&Observation::State(obs)).map_err(ctrl_err)?;
        let step = env.step(action)?;
        rec.actions.push(action);
        rec.rewards.push(step.reward);
        rec.successes.push(step.terminated);
        let done = step.terminated || step.truncated;
        rec.dones.push(done);
        obs = step.obs;
        info = step.info;
        if done {
            rec.success = step.terminated;
            rec.final_coverage = info.coverage;
            rec.pushes = info.pushes;
            break;
        }
    }
    summarise_frames(&mut rec);
    Ok(rec)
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
