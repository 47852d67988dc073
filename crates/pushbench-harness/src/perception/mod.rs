//! Accuracy of perception against ground truth, on frames generated with the simulator.
//!
//! The measurement runs episodes of a scripted pusher ([`scripted::ScriptedController`],
//! driven by the true state; it is not a controller under test) through the harness's
//! episode runner; a [`StepHook`] renders every frame (the reset's and each step's) at the
//! camera size, hands it to a fresh [`Perception`] per episode and compares its estimate
//! with `env.obs()`. For shapes that are truly symmetric after simplification (I and N turn
//! onto themselves by a half turn) angles are compared modulo the symmetry; every other
//! shape, near-symmetric ones such as O, H, S, X and Z included, must be resolved.
//!
//! Module map: [`scripted`] (the frame-making pusher), [`stats`] (errors and their
//! statistics), [`markdown`] (the printed report).

pub mod markdown;
pub mod scripted;
pub mod stats;

use std::time::Instant;

use pushbench_control::perception::Perception;
use pushbench_control::perception::template::ShapeTemplate;
use pushbench_control::{ControlError, ObsKind};
use pushbench_sim::env::Task;
use pushbench_sim::spec::{TaskSpec, Visibility};

pub use self::scripted::{ScriptedController, ScriptedPusher, Xorshift};
pub use self::stats::{
    ErrorStats, ShapeQuality, pose_error, pose_error_under, quantile, shape_quality,
};
use self::stats::{Samples, mean_quality};
use crate::episode::{EpisodeKey, EpisodeOptions, Moment, StepHook, run_episode};
use crate::error::HarnessError;
use crate::world::{Embodiment, World};

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyConfig {
    /// Tasks (the T and/or letters).
    pub tasks: Vec<Task>,
    /// Episode seeds per task.
    pub seeds: Vec<u64>,
    /// Control steps per episode (one frame each, plus the reset frame; an episode the
    /// scripted pushes happen to finish, or push out of the arena, ends there).
    pub steps: usize,
    /// Camera size, px (96 = gym_pusht's observation).
    pub size_px: usize,
    /// Visibility the perception is given (blind recovers the shape).
    pub visibility: Visibility,
    /// Use randomized goals.
    pub random_goal: bool,
    /// Also compare modulo a rotation the shape is within this many px of (0: only true
    /// symmetries; `blind` always uses at least [`BLIND_NEAR_SYMMETRY_PX`]).
    pub near_symmetry_px: f64,
    /// Time each frame (the fastest of [`TIMING_REPEATS`] runs on copies); off, the report's
    /// latencies are single runs and the measurement is 3× faster.
    pub timing: bool,
    /// The world whose frames are measured: the planar look, or an arm's calibrated
    /// perspective camera (the arm occluding the block and the tip).
    pub embodiment: Embodiment,
}

impl AccuracyConfig {
    /// The T and all 26 letters, `seeds` episodes of `steps` steps each at `size_px`.
    pub fn all_tasks(size_px: usize, seeds: u64, steps: usize) -> AccuracyConfig {
        let mut tasks = vec![Task::PushT];
        tasks.extend(
            pushbench_sim::letters::LETTERS
                .iter()
                .map(|&c| Task::Alphabet(c)),
        );
        AccuracyConfig {
            tasks,
            seeds: (0..seeds).collect(),
            steps,
            size_px,
            visibility: Visibility::Full,
            random_goal: false,
            near_symmetry_px: 0.0,
            timing: true,
            embodiment: Embodiment::Planar,
        }
    }
}

/// One task's row.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskAccuracy {
    /// "T" or the letter.
    pub name: String,
    /// Symmetry order used for the comparison (1 = none).
    pub symmetry_order: usize,
    /// Every frame.
    pub all: ErrorStats,
    /// Frames with the pusher touching the block (true gap below 1 px).
    pub contact: ErrorStats,
    /// Frames that needed a global search.
    pub searches: usize,
    /// Frames perception could not read (errors or coasting).
    pub failures: usize,
    /// The coasted frames among the failures (the block mostly hidden, e.g. by the arm),
    /// their estimates measured against the truth like the others.
    pub coasted: ErrorStats,
    /// Under `blind`: how well the shape was recovered from the first frame (mean over
    /// episodes).
    pub shape: Option<ShapeQuality>,
    /// Under `blind`: the shape at the end of the episode, after the rebuilds from the
    /// evidence of every tracked frame.
    pub shape_final: Option<ShapeQuality>,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyReport {
    /// Camera size, px.
    pub size_px: usize,
    /// Visibility given to perception.
    pub visibility: Visibility,
    /// Per task.
    pub rows: Vec<TaskAccuracy>,
    /// Every frame of every task.
    pub overall: ErrorStats,
    /// Every coasted frame of every task.
    pub overall_coasted: ErrorStats,
    /// The world measured.
    pub embodiment: Embodiment,
    /// Mean time per frame of `observe`, ms (the first frame's calibration excluded).
    pub latency_mean_ms: f64,
    /// 99th percentile time per frame, ms.
    pub latency_p99_ms: f64,
    /// Mean time of the first frame (calibration, goal, recovery), ms.
    pub first_frame_mean_ms: f64,
    /// Motion model after adaptation, mean over episodes: the pusher-lag coefficients
    /// `[a, b]` and the block's follow gain (see `pushbench_control::perception::track`).
    pub lag_coef_mean: [f64; 2],
    /// Mean follow gain after adaptation.
    pub follow_gain_mean: f64,
    /// Median error of the tracker's pusher prediction (before each frame), px.
    pub pusher_prediction_median_px: f64,
    /// Median error of the tracker's block-position prediction (before each frame), px.
    pub block_prediction_median_px: f64,
}

/// Timed runs per frame; the fastest counts (see [`accuracy_report`]).
pub const TIMING_REPEATS: usize = 3;

/// Under `blind`, shapes within this many px of a rotational symmetry are compared modulo it:
/// a shape recovered from 96-px frames cannot tell an O's half-turns apart, and either body
/// frame is consistent (the goal is registered with the same one).
pub const BLIND_NEAR_SYMMETRY_PX: f64 = 2.0;

/// What one task's episodes measured.
#[derive(Default)]
struct TaskSamples {
    all: Samples,
    contact: Samples,
    coasted: Samples,
    searches: usize,
    failures: usize,
    shapes: Vec<ShapeQuality>,
    shapes_final: Vec<ShapeQuality>,
    shape_failures: usize,
}

/// What every task's episodes measured together.
#[derive(Default)]
struct Totals {
    everything: Samples,
    coasted: Samples,
    latency_ms: Vec<f64>,
    first_ms: Vec<f64>,
    lag: [f64; 2],
    follow: f64,
    episodes: usize,
    pusher_pred_px: Vec<f64>,
    block_pred_px: Vec<f64>,
}

/// The step hook of one episode: perception fed every frame, its estimates compared with
/// the true state.
struct Meter<'a> {
    cfg: &'a AccuracyConfig,
    truth: &'a ShapeTemplate,
    /// Symmetry order the angles are compared under.
    order: usize,
    task: &'a mut TaskSamples,
    totals: &'a mut Totals,
    perception: Perception,
    /// Frames seen so far in this episode.
    frame: usize,
    error: Option<ControlError>,
}

impl Meter<'_> {
    /// Resets perception with the spec at the measured visibility (after the world's reset,
    /// when a randomized goal is known).
    fn start(&mut self, env: &mut World) -> Result<(), ControlError> {
        let spec = match env.embodiment() {
            Embodiment::Planar => TaskSpec::new(env.config(), env.goal(), self.cfg.visibility)
                .map_err(|e| ControlError::Invalid(e.to_string()))?,
            _ => env
                .spec(self.cfg.visibility)
                .map_err(|e| ControlError::Invalid(e.to_string()))?,
        };
        self.perception.reset(&spec)
    }

    /// Measures one frame.
    fn measure(&mut self, env: &mut World) {
        let (cfg, step) = (self.cfg, self.frame);
        self.frame += 1;
        let frame = env.observation_frame(cfg.size_px);
        let truth_now = env.obs();
        if step > 0 {
            let tracker = self.perception.tracker();
            if let Some(p) = tracker.predict_pusher() {
                let d = (p[0] - truth_now[0]).hypot(p[1] - truth_now[1]);
                self.totals.pusher_pred_px.push(d);
            }
            if let Some(b) = tracker.predict_block() {
                let d = (b[0] - truth_now[2]).hypot(b[1] - truth_now[3]);
                self.totals.block_pred_px.push(d);
            }
        }
        // Latency: the fastest of a few runs on copies of the state, so time lost to other
        // processes on a shared machine does not count.
        let mut dt = f64::INFINITY;
        let repeats = if cfg.timing { TIMING_REPEATS } else { 0 };
        for _ in 0..repeats {
            let mut copy = self.perception.clone();
            let t0 = Instant::now();
            let _ = copy.observe(&frame);
            dt = dt.min(t0.elapsed().as_secs_f64() * 1e3);
        }
        let t0 = Instant::now();
        let est = self.perception.observe(&frame);
        dt = dt.min(t0.elapsed().as_secs_f64() * 1e3);
        if step == 0 && cfg.visibility == Visibility::Blind {
            match self.perception.recovered() {
                Some(r) => self
                    .task
                    .shapes
                    .push(shape_quality(&r.template, self.truth)),
                None => self.task.shape_failures += 1,
            }
        }
        if step == 0 {
            self.totals.first_ms.push(dt);
        } else {
            self.totals.latency_ms.push(dt);
        }
        let obs = env.obs();
        match est {
            Ok(e) if !e.coasted => {
                self.task.searches += usize::from(e.searched && step > 0);
                let truth = [obs[2], obs[3], obs[4]];
                let (dp, da) = pose_error_under(self.truth, e.block_pose, truth, self.order);
                let dpu = (e.state[0] - obs[0]).hypot(e.state[1] - obs[1]);
                self.task.all.push(dp, da, dpu);
                if env.surface_gap_px() < 1.0 {
                    self.task.contact.push(dp, da, dpu);
                }
            }
            Ok(e) => {
                self.task.failures += 1;
                let truth = [obs[2], obs[3], obs[4]];
                let (dp, da) = pose_error_under(self.truth, e.block_pose, truth, self.order);
                let dpu = (e.state[0] - obs[0]).hypot(e.state[1] - obs[1]);
                self.task.coasted.push(dp, da, dpu);
            }
            Err(_) => self.task.failures += 1,
        }
    }

    /// Records the end of the episode: the shape rebuilt from every tracked frame and the
    /// adapted motion model.
    fn finish(&mut self) {
        if let Some(r) = self.perception.recovered() {
            self.task
                .shapes_final
                .push(shape_quality(&r.template, self.truth));
        }
        let t = self.perception.tracker();
        self.totals.lag[0] += t.lag.coef[0];
        self.totals.lag[1] += t.lag.coef[1];
        self.totals.follow += t.follow_gain;
        self.totals.episodes += 1;
    }
}

impl StepHook for Meter<'_> {
    fn observe(&mut self, env: &mut World, moment: &Moment<'_>) {
        if self.error.is_some() {
            return;
        }
        match moment.transition {
            None => {
                if let Err(e) = self.start(env) {
                    self.error = Some(e);
                    return;
                }
            }
            Some(t) => self.perception.note_action(t.action),
        }
        self.measure(env);
    }
}

/// The symmetry order a task's angles are compared under: its true symmetry, or a rotation
/// it is within `near_px` of (see [`AccuracyConfig::near_symmetry_px`]).
fn comparison_order(truth: &ShapeTemplate, cfg: &AccuracyConfig) -> usize {
    let near = truth.symmetry.nearest;
    let near_px = if cfg.visibility == Visibility::Blind {
        cfg.near_symmetry_px.max(BLIND_NEAR_SYMMETRY_PX)
    } else {
        cfg.near_symmetry_px
    };
    if near.1 < near_px {
        near.0.max(truth.symmetry.order)
    } else {
        truth.symmetry.order
    }
}

/// Runs the measurement (see the module docs): `cfg.seeds` episodes of `cfg.steps` steps
/// per task, each frame measured.
pub fn accuracy_report(cfg: &AccuracyConfig) -> Result<AccuracyReport, HarnessError> {
    let max_steps = u32::try_from(cfg.steps)
        .ok()
        .filter(|&s| s > 0)
        .ok_or_else(|| {
            ControlError::Invalid(format!("steps must be 1..=2^32-1, got {}", cfg.steps))
        })?;
    let opts = EpisodeOptions {
        obs: ObsKind::State,
        visibility: Visibility::Full,
        camera_size_px: cfg.size_px,
        random_goal: cfg.random_goal,
        max_steps: Some(max_steps),
        embodiment: cfg.embodiment,
    };
    let mut rows = Vec::new();
    let mut totals = Totals::default();
    for &task in &cfg.tasks {
        let block = pushbench_sim::block::for_task(task)?;
        let truth = ShapeTemplate::from_spec(&TaskSpec::for_task(task, Visibility::Full)?)?;
        let order = comparison_order(&truth, cfg);
        let mut samples = TaskSamples::default();
        for &seed in &cfg.seeds {
            let mut meter = Meter {
                cfg,
                truth: &truth,
                order,
                task: &mut samples,
                totals: &mut totals,
                perception: Perception::new(),
                frame: 0,
                error: None,
            };
            let mut script = ScriptedController::random(seed);
            let result = run_episode(
                &mut script,
                EpisodeKey::new(task, seed),
                &opts,
                Some(&mut meter),
            )?;
            if let Some(e) = meter.error.take() {
                return Err(e.into());
            }
            if let Some(f) = result.failure.filter(|f| f.is_controller_fault()) {
                return Err(
                    ControlError::Invalid(format!("scripted pusher: {}", f.describe())).into(),
                );
            }
            meter.finish();
        }
        totals.everything.extend(&samples.all);
        totals.coasted.extend(&samples.coasted);
        let blind = cfg.visibility == Visibility::Blind;
        rows.push(TaskAccuracy {
            name: block.name.clone(),
            symmetry_order: order,
            all: samples.all.stats(),
            contact: samples.contact.stats(),
            searches: samples.searches,
            failures: samples.failures,
            coasted: samples.coasted.stats(),
            shape: blind.then(|| mean_quality(&samples.shapes, samples.shape_failures)),
            shape_final: blind.then(|| mean_quality(&samples.shapes_final, samples.shape_failures)),
        });
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let episodes = totals.episodes.max(1) as f64;
    Ok(AccuracyReport {
        size_px: cfg.size_px,
        visibility: cfg.visibility,
        rows,
        overall: totals.everything.stats(),
        overall_coasted: totals.coasted.stats(),
        embodiment: cfg.embodiment,
        latency_mean_ms: mean(&totals.latency_ms),
        latency_p99_ms: quantile(&totals.latency_ms, 0.99),
        first_frame_mean_ms: mean(&totals.first_ms),
        lag_coef_mean: [totals.lag[0] / episodes, totals.lag[1] / episodes],
        follow_gain_mean: totals.follow / episodes,
        pusher_prediction_median_px: quantile(&totals.pusher_pred_px, 0.5),
        block_prediction_median_px: quantile(&totals.block_pred_px, 0.5),
    })
}
