//! Accuracy of perception against ground truth, on frames generated with the simulator.
//!
//! This is the harness, so it may see both sides: a scripted pusher (driven by the true
//! state; it is not a controller under test) walks around the block and pushes it in random
//! directions with random offsets, so most frames show the pusher touching the block, where
//! occlusion is worst. Each frame is rendered at the camera size and handed to a fresh
//! [`Perception`] per episode; its estimate is compared with `env.obs()`. For shapes that are
//! truly symmetric after simplification (I and N turn onto themselves by a half turn) angles
//! are compared modulo the symmetry; every other shape, near-symmetric ones such as O, H, S, X
//! and Z included, must be resolved.

use std::time::Instant;

use pushbench_control::perception::Perception;
use pushbench_control::perception::template::{ShapeTemplate, exact_sd, pose_error_under};
use pushbench_control::scripted::ScriptedPusher;
use pushbench_planar::constants::ARENA_SIDE_PX;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyConfig {
    /// Tasks (the T and/or letters).
    pub tasks: Vec<Task>,
    /// Episode seeds per task.
    pub seeds: Vec<u64>,
    /// Control steps per episode (one frame each, plus the reset frame).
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
        }
    }
}

/// Error statistics over a set of frames.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErrorStats {
    /// Frames.
    pub frames: usize,
    /// Block position error, median, px.
    pub median_px: f64,
    /// Block position error, 99th percentile, px.
    pub p99_px: f64,
    /// Block position error, max, px.
    pub max_px: f64,
    /// Block angle error, median, deg.
    pub median_deg: f64,
    /// Block angle error, 99th percentile, deg.
    pub p99_deg: f64,
    /// Block angle error, max, deg.
    pub max_deg: f64,
    /// Pusher position error, median, px.
    pub pusher_median_px: f64,
    /// Pusher position error, 99th percentile, px.
    pub pusher_p99_px: f64,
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
    /// Under `blind`: how well the shape was recovered from the first frame (mean over
    /// episodes).
    pub shape: Option<ShapeQuality>,
    /// Under `blind`: the shape at the end of the episode, after the rebuilds from the
    /// evidence of every tracked frame.
    pub shape_final: Option<ShapeQuality>,
}

/// How close a recovered shape is to the true one (both in the body frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShapeQuality {
    /// Area intersection over union.
    pub iou: f64,
    /// Mean distance of the recovered outline from the true one, px.
    pub mean_px: f64,
    /// Largest distance of the recovered outline from the true one, px.
    pub max_px: f64,
    /// Episodes in which recovery failed.
    pub failures: usize,
}

fn mean_quality(v: &[ShapeQuality], failures: usize) -> ShapeQuality {
    let n = v.len().max(1) as f64;
    ShapeQuality {
        iou: v.iter().map(|q| q.iou).sum::<f64>() / n,
        mean_px: v.iter().map(|q| q.mean_px).sum::<f64>() / n,
        max_px: v.iter().map(|q| q.max_px).fold(0.0, f64::max),
        failures,
    }
}

/// Compares a recovered template with the true one.
pub fn shape_quality(recovered: &ShapeTemplate, truth: &ShapeTemplate) -> ShapeQuality {
    let mut dists = Vec::new();
    for ring in std::iter::once(&recovered.exterior).chain(&recovered.holes) {
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            for k in 0..4 {
                let t = k as f64 / 4.0;
                let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
                dists.push(exact_sd(&truth.exterior, &truth.holes, p).abs());
            }
        }
    }
    let bb = [
        truth.bbox_px[0].min(recovered.bbox_px[0]) - 2.0,
        truth.bbox_px[1].min(recovered.bbox_px[1]) - 2.0,
        truth.bbox_px[2].max(recovered.bbox_px[2]) + 2.0,
        truth.bbox_px[3].max(recovered.bbox_px[3]) + 2.0,
    ];
    let (mut inter, mut union) = (0usize, 0usize);
    let step = 0.5;
    let mut y = bb[1];
    while y < bb[3] {
        let mut x = bb[0];
        while x < bb[2] {
            let a = truth.sd([x, y]) < 0.0;
            let b = recovered.sd([x, y]) < 0.0;
            inter += usize::from(a && b);
            union += usize::from(a || b);
            x += step;
        }
        y += step;
    }
    ShapeQuality {
        iou: inter as f64 / union.max(1) as f64,
        mean_px: dists.iter().sum::<f64>() / dists.len().max(1) as f64,
        max_px: dists.iter().copied().fold(0.0, f64::max),
        failures: 0,
    }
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

#[derive(Default)]
struct Samples {
    pos: Vec<f64>,
    ang: Vec<f64>,
    pusher: Vec<f64>,
}

impl Samples {
    fn push(&mut self, pos: f64, ang_deg: f64, pusher: f64) {
        self.pos.push(pos);
        self.ang.push(ang_deg);
        self.pusher.push(pusher);
    }

    fn extend(&mut self, o: &Samples) {
        self.pos.extend_from_slice(&o.pos);
        self.ang.extend_from_slice(&o.ang);
        self.pusher.extend_from_slice(&o.pusher);
    }

    fn stats(&self) -> ErrorStats {
        let q = |v: &[f64], p: f64| quantile(v, p);
        ErrorStats {
            frames: self.pos.len(),
            median_px: q(&self.pos, 0.5),
            p99_px: q(&self.pos, 0.99),
            max_px: q(&self.pos, 1.0),
            median_deg: q(&self.ang, 0.5),
            p99_deg: q(&self.ang, 0.99),
            max_deg: q(&self.ang, 1.0),
            pusher_median_px: q(&self.pusher, 0.5),
            pusher_p99_px: q(&self.pusher, 0.99),
        }
    }
}

/// Quantile `p` in [0, 1] of `v` (nearest rank); 0 for an empty set.
pub fn quantile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let k = ((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1;
    s[k]
}

/// Timed runs per frame; the fastest counts (see [`accuracy_report`]).
pub const TIMING_REPEATS: usize = 3;

/// Under `blind`, shapes within this many px of a rotational symmetry are compared modulo it:
/// a shape recovered from 96-px frames cannot tell an O's half-turns apart, and either body
/// frame is consistent (the goal is registered with the same one).
pub const BLIND_NEAR_SYMMETRY_PX: f64 = 2.0;

/// Runs the measurement (see the module docs).
pub fn accuracy_report(cfg: &AccuracyConfig) -> anyhow::Result<AccuracyReport> {
    let mut rows = Vec::new();
    let mut everything = Samples::default();
    let mut lat = Vec::new();
    let mut first = Vec::new();
    let (mut lag, mut follow, mut episodes) = ([0.0f64; 2], 0.0f64, 0usize);
    let (mut pusher_pred, mut block_pred) = (Vec::new(), Vec::new());
    for &task in &cfg.tasks {
        let config = EnvConfig {
            random_goal: cfg.random_goal,
            ..EnvConfig::benchmark(task)
        };
        let mut env = Env::new(config.clone())?;
        let block = env.block();
        let full = TaskSpec::new(&config, env.goal(), Visibility::Full)?;
        let truth_template = ShapeTemplate::from_spec(&full)?;
        let near = truth_template.symmetry.nearest;
        let near_px = if cfg.visibility == Visibility::Blind {
            cfg.near_symmetry_px.max(BLIND_NEAR_SYMMETRY_PX)
        } else {
            cfg.near_symmetry_px
        };
        let order = if near.1 < near_px {
            near.0.max(truth_template.symmetry.order)
        } else {
            truth_template.symmetry.order
        };
        let mut all = Samples::default();
        let mut contact = Samples::default();
        let (mut searches, mut failures) = (0, 0);
        let mut shapes: Vec<ShapeQuality> = Vec::new();
        let mut shapes_final: Vec<ShapeQuality> = Vec::new();
        let mut shape_failures = 0;
        for &seed in &cfg.seeds {
            env.reset(Some(seed));
            let spec = TaskSpec::new(&config, env.goal(), cfg.visibility)?;
            let mut perception = Perception::new();
            perception.reset(&spec)?;
            let mut script = ScriptedPusher::new(seed);
            for step in 0..=cfg.steps {
                let frame = env.render(cfg.size_px, false);
                let truth_now = env.obs();
                if step > 0 {
                    if let Some(p) = perception.tracker().predict_pusher() {
                        pusher_pred.push((p[0] - truth_now[0]).hypot(p[1] - truth_now[1]));
                    }
                    if let Some(b) = perception.tracker().predict_block() {
                        block_pred.push((b[0] - truth_now[2]).hypot(b[1] - truth_now[3]));
                    }
                }
                // Latency: the fastest of a few runs on copies of the state, so time lost to
                // other processes on a shared machine does not count.
                let mut dt = f64::INFINITY;
                let repeats = if cfg.timing { TIMING_REPEATS } else { 0 };
                for _ in 0..repeats {
                    let mut copy = perception.clone();
                    let t0 = Instant::now();
                    let _ = copy.observe(&frame);
                    dt = dt.min(t0.elapsed().as_secs_f64() * 1e3);
                }
                let t0 = Instant::now();
                let est = perception.observe(&frame);
                dt = dt.min(t0.elapsed().as_secs_f64() * 1e3);
                if step == 0 && cfg.visibility == Visibility::Blind {
                    match perception.recovered() {
                        Some(r) => shapes.push(shape_quality(&r.template, &truth_template)),
                        None => shape_failures += 1,
                    }
                }
                if step == 0 {
                    first.push(dt);
                } else {
                    lat.push(dt);
                }
                let obs = env.obs();
                match est {
                    Ok(e) if !e.coasted => {
                        searches += usize::from(e.searched && step > 0);
                        let truth = [obs[2], obs[3], obs[4]];
                        let (dp, da) =
                            pose_error_under(&truth_template, e.block_pose, truth, order);
                        let dpu = (e.state[0] - obs[0]).hypot(e.state[1] - obs[1]);
                        all.push(dp, da, dpu);
                        if env.surface_gap() < 1.0 {
                            contact.push(dp, da, dpu);
                        }
                    }
                    _ => failures += 1,
                }
                if step == cfg.steps {
                    if let Some(r) = perception.recovered() {
                        shapes_final.push(shape_quality(&r.template, &truth_template));
                    }
                    let t = perception.tracker();
                    lag[0] += t.lag.coef[0];
                    lag[1] += t.lag.coef[1];
                    follow += t.follow_gain;
                    episodes += 1;
                    break;
                }
                let action = script.act(obs, &block.exterior, truth_template.centroid_px);
                perception.note_action(action);
                env.step(action)?;
            }
        }
        everything.extend(&all);
        rows.push(TaskAccuracy {
            name: block.name.clone(),
            symmetry_order: order,
            all: all.stats(),
            contact: contact.stats(),
            searches,
            failures,
            shape: (cfg.visibility == Visibility::Blind)
                .then(|| mean_quality(&shapes, shape_failures)),
            shape_final: (cfg.visibility == Visibility::Blind)
                .then(|| mean_quality(&shapes_final, shape_failures)),
        });
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    Ok(AccuracyReport {
        size_px: cfg.size_px,
        visibility: cfg.visibility,
        rows,
        overall: everything.stats(),
        latency_mean_ms: mean(&lat),
        latency_p99_ms: quantile(&lat, 0.99),
        first_frame_mean_ms: mean(&first),
        lag_coef_mean: [
            lag[0] / episodes.max(1) as f64,
            lag[1] / episodes.max(1) as f64,
        ],
        follow_gain_mean: follow / episodes.max(1) as f64,
        pusher_prediction_median_px: quantile(&pusher_pred, 0.5),
        block_prediction_median_px: quantile(&block_pred, 0.5),
    })
}

impl AccuracyReport {
    /// The report as a Markdown table (errors in world px and degrees).
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "Perception accuracy at {0}×{0} ({1} visibility); errors in arena px (1 px at {0} = {2:.2} arena px) and degrees.\n\n",
            self.size_px,
            self.visibility.name(),
            ARENA_SIDE_PX / self.size_px as f64
        );
        s.push_str("| shape | sym | frames | contact | median px | p99 px | max px | median ° | p99 ° | max ° | contact median px | contact p99 px | contact median ° | contact p99 ° | pusher median px | pusher p99 px | searches | failures |\n");
        s.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for r in &self.rows {
            let a = &r.all;
            let c = &r.contact;
            s.push_str(&format!(
                "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} |\n",
                r.name, r.symmetry_order, a.frames, c.frames, a.median_px, a.p99_px, a.max_px,
                a.median_deg, a.p99_deg, a.max_deg, c.median_px, c.p99_px, c.median_deg,
                c.p99_deg, a.pusher_median_px, a.pusher_p99_px, r.searches, r.failures
            ));
        }
        if self.rows.iter().any(|r| r.shape.is_some()) {
            s.push_str("\nShape recovery (blind): outline distance from the true polygon, from the first frame and at the end of the episode (rebuilt from every tracked frame).\n\n| shape | first IoU | first mean px | first max px | final IoU | final mean px | final max px | failed |\n|---|---|---|---|---|---|---|---|\n");
            for r in &self.rows {
                if let (Some(q), Some(f)) = (r.shape, r.shape_final) {
                    s.push_str(&format!(
                        "| {} | {:.3} | {:.2} | {:.2} | {:.3} | {:.2} | {:.2} | {} |\n",
                        r.name, q.iou, q.mean_px, q.max_px, f.iou, f.mean_px, f.max_px, q.failures
                    ));
                }
            }
        }
        let o = &self.overall;
        s.push_str(&format!(
            "\nOverall: {} frames, position median {:.2} / p99 {:.2} px, angle median {:.2} / p99 {:.2}°, pusher median {:.2} / p99 {:.2} px.\n",
            o.frames, o.median_px, o.p99_px, o.median_deg, o.p99_deg, o.pusher_median_px, o.pusher_p99_px
        ));
        s.push_str(&format!(
            "Latency per frame: mean {:.3} ms, p99 {:.3} ms (first frame with calibration: {:.1} ms).\n",
            self.latency_mean_ms, self.latency_p99_ms, self.first_frame_mean_ms
        ));
        s.push_str(&format!(
            "Motion model after adaptation: pusher lag a = {:.3}, b = {:.3}; follow gain {:.2}; prediction error median: pusher {:.2} px, block {:.2} px.\n",
            self.lag_coef_mean[0],
            self.lag_coef_mean[1],
            self.follow_gain_mean,
            self.pusher_prediction_median_px,
            self.block_prediction_median_px
        ));
        s
    }
}

/// Perception against ground truth on frames generated on the fly (seeded, deterministic).
#[cfg(test)]
mod tests {
    use super::*;

    fn check(report: &AccuracyReport, median_px: f64, median_deg: f64, p99_px: f64, p99_deg: f64) {
        check_errors(report, median_px, median_deg, p99_px, p99_deg);
        let c: usize = report.rows.iter().map(|r| r.contact.frames).sum();
        assert!(
            c * 4 >= report.overall.frames,
            "too few contact frames ({c})"
        );
        // The frames with the pusher touching the block (where occlusion is worst) on their own.
        for r in &report.rows {
            let c = &r.contact;
            assert!(
                c.frames == 0 || (c.median_px <= median_px && c.median_deg <= median_deg),
                "{}: in contact, median {:.2} px {:.2}°",
                r.name,
                c.median_px,
                c.median_deg
            );
        }
    }

    fn check_errors(
        report: &AccuracyReport,
        median_px: f64,
        median_deg: f64,
        p99_px: f64,
        p99_deg: f64,
    ) {
        println!("{}", report.markdown());
        for r in &report.rows {
            assert_eq!(r.failures, 0, "{}: unreadable frames", r.name);
            let a = &r.all;
            assert!(a.frames > 0, "{}: no frames", r.name);
            assert!(
                a.median_px <= median_px && a.median_deg <= median_deg,
                "{}: median {:.2} px {:.2}°",
                r.name,
                a.median_px,
                a.median_deg
            );
            assert!(
                a.max_px <= p99_px && a.max_deg <= p99_deg,
                "{}: worst {:.2} px {:.2}°",
                r.name,
                a.max_px,
                a.max_deg
            );
        }
    }

    /// The T and every letter at 96×96, pusher in contact in many frames: the medians and the
    /// worst frame (stricter than the p99 target on this small set) within the targets.
    #[test]
    fn accuracy_at_96_for_t_and_every_letter() {
        let mut cfg = AccuracyConfig::all_tasks(96, 2, 20);
        cfg.timing = false;
        let report = accuracy_report(&cfg).unwrap();
        check(&report, 1.0, 0.5, 3.0, 2.0);
        assert!(report.overall.median_px <= 0.5 && report.overall.p99_px <= 1.5);
    }

    /// The same at 512×512 (the canvas itself) on a few shapes, with random goals.
    #[test]
    fn accuracy_at_512() {
        let mut cfg = AccuracyConfig::all_tasks(512, 1, 12);
        cfg.tasks = vec![
            Task::PushT,
            Task::Alphabet('B'),
            Task::Alphabet('O'),
            Task::Alphabet('W'),
        ];
        cfg.random_goal = true;
        cfg.timing = false;
        let report = accuracy_report(&cfg).unwrap();
        check_errors(&report, 1.0, 0.5, 3.0, 2.0);
    }

    /// The near-symmetric shapes (the O within 1.7 px of its half turn, the Z within 3.4 px) over
    /// many episodes: no frame in the wrong basin, the p99 within the target. Before the basin
    /// check, O seeds 4, 22 and 37 started (and stayed for a dozen frames) half a turn off.
    #[test]
    fn near_symmetric_shapes_are_not_flipped() {
        let mut cfg = AccuracyConfig::all_tasks(96, 48, 16);
        cfg.tasks = vec![Task::Alphabet('O'), Task::Alphabet('Z')];
        cfg.timing = false;
        let report = accuracy_report(&cfg).unwrap();
        println!("{}", report.markdown());
        for r in &report.rows {
            assert_eq!(r.symmetry_order, 1, "{}", r.name);
            assert!(
                r.all.max_deg < 10.0,
                "{}: a frame {:.1}° off",
                r.name,
                r.all.max_deg
            );
            assert!(
                r.all.median_deg <= 0.5 && r.all.p99_deg <= 2.0,
                "{}: median {:.2}°, p99 {:.2}°",
                r.name,
                r.all.median_deg,
                r.all.p99_deg
            );
        }
    }

    #[test]
    fn recovers_the_shape_and_tracks_it() {
        let mut cfg = AccuracyConfig::all_tasks(96, 2, 16);
        cfg.tasks = vec![
            Task::PushT,
            Task::Alphabet('B'),
            Task::Alphabet('O'),
            Task::Alphabet('W'),
        ];
        cfg.visibility = Visibility::Blind;
        cfg.timing = false;
        let report = accuracy_report(&cfg).unwrap();
        println!("{}", report.markdown());
        for r in &report.rows {
            let q = r.shape.unwrap();
            assert_eq!(q.failures, 0, "{}: recovery failed", r.name);
            assert!(q.iou > 0.88 && q.mean_px < 1.5, "{}: {q:?}", r.name);
            assert!(
                r.all.median_px < 2.0 && r.all.median_deg < 1.0,
                "{}: median {:.2} px {:.2}°",
                r.name,
                r.all.median_px,
                r.all.median_deg
            );
            assert_eq!(r.failures, 0, "{}: unreadable frames", r.name);
        }
    }
}
