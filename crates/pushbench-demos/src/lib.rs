//! # pushbench-demos
//!
//! Demonstration datasets from pushbench's expert controllers, in the formats robot-learning
//! code trains on: LeRobotDataset v3.0 (lerobot ≥ 0.4), LeRobotDataset v2.1, and
//! diffusion_policy's zarr replay buffer. Pure Rust writers: arrow-rs `parquet`, `zarrs`,
//! OpenH264 + the `mp4` crate.
//!
//! Depends on `pushbench-planar`, `pushbench-sim`, `pushbench-control` and `pushbench-harness`
//! (episodes run through the harness's one loop).
//!
//! [`run_demos`] runs the expert on each seed (in parallel, rayon), keeps the successful
//! episodes (or all of them), and writes them in seed order, so the output is byte-identical
//! for any number of jobs. The dataset is written into a temporary sibling directory and
//! renamed to its final place only when complete.
//!
//! Module map: [`config`] (what to do), [`record`] (one episode), [`keypoints`]
//! (diffusion_policy's 9 block keypoints), [`stats`] (feature statistics), [`video`]
//! (H.264/MP4), [`lerobot`] (shared LeRobot pieces), [`lerobot_v3`], [`lerobot_v21`],
//! [`zarr`], [`manifest`] (the checking sidecar), [`dataset`] (finished episodes into a
//! folder: the writer every producer shares, and the atomic swap).

pub mod config;
pub mod dataset;
pub mod keypoints;
pub mod lerobot;
pub mod lerobot_v21;
pub mod lerobot_v3;
pub mod manifest;
pub mod record;
pub mod stats;
pub mod video;
pub mod zarr;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use pushbench_sim::env::Task;
use rayon::prelude::*;
use serde_json::json;
use thiserror::Error;

pub use config::{
    ControllerFactory, DemosConfig, Format, Keep, TaskKind, VideoSettings, registry_factory,
    task_text,
};
pub use dataset::{DatasetWriter, swap_into_place, temp_dir_for};

use crate::lerobot::FPS;
use crate::record::{EpisodeRecord, IMAGE_SIZE, record_episode};
use crate::video::{EncodedVideo, encode_episode};

/// Everything that can go wrong while making a dataset.
#[derive(Debug, Error)]
pub enum DemosError {
    /// A bad configuration value.
    #[error("invalid configuration: {0}")]
    Config(String),
    /// The output directory exists (and `overwrite` is off).
    #[error("output directory {0} already exists (use overwrite to replace it)")]
    OutputExists(PathBuf),
    /// The simulator refused something.
    #[error("simulator: {0}")]
    Sim(#[from] pushbench_sim::SimError),
    /// The world of an episode (planar or arm) could not be built or driven.
    #[error("world: {0}")]
    Harness(#[from] pushbench_harness::HarnessError),
    /// The controller failed on an episode.
    #[error("controller failed on {task} seed {seed}: {message}")]
    Controller {
        /// The task variant.
        task: String,
        /// The reset seed.
        seed: u64,
        /// What the controller said.
        message: String,
    },
    /// File system.
    #[error("I/O: {0}")]
    Io(#[from] std::io::Error),
    /// Parquet writing.
    #[error("parquet: {0}")]
    Parquet(#[from] parquet::errors::ParquetError),
    /// Arrow table building.
    #[error("arrow: {0}")]
    Arrow(#[from] arrow_schema::ArrowError),
    /// JSON writing.
    #[error("json: {0}")]
    Json(#[from] serde_json::Error),
    /// Video encoding or muxing.
    #[error("video: {0}")]
    Video(String),
    /// Zarr writing.
    #[error("zarr: {0}")]
    Zarr(String),
    /// The worker pool could not be built.
    #[error("thread pool: {0}")]
    Pool(String),
    /// A broken invariant (a bug).
    #[error("internal error: {0}")]
    Internal(String),
}

/// Per task variant: what was tried and kept.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSummary {
    /// The task variant.
    pub task: Task,
    /// Seeds run.
    pub seeds_tried: usize,
    /// Of those, successful.
    pub successes: usize,
    /// Episodes written.
    pub episodes_written: usize,
    /// Frames written.
    pub frames_written: usize,
}

/// What `run_demos` did.
#[derive(Debug, Clone, PartialEq)]
pub struct DemosReport {
    /// The finished dataset.
    pub out: PathBuf,
    /// Its format.
    pub format: Format,
    /// Episodes written.
    pub episodes: usize,
    /// Frames written.
    pub frames: usize,
    /// Seeds run (all variants).
    pub seeds_tried: usize,
    /// Successful episodes among them.
    pub successes: usize,
    /// Per task variant.
    pub by_task: Vec<TaskSummary>,
    /// Wall-clock time of the whole run.
    pub wall: Duration,
    /// CPU time in episodes (simulation, controller, rendering), summed over workers.
    pub record_cpu: Duration,
    /// CPU time in H.264 encoding, summed over workers.
    pub encode_cpu: Duration,
    /// Wall-clock time of the (sequential) dataset writer: parquet/zarr, muxing, stats, metadata.
    pub write_wall: Duration,
}

struct Outcome {
    rec: EpisodeRecord,
    video: Option<EncodedVideo>,
    record_time: Duration,
    encode_time: Duration,
}

/// Makes a demonstration dataset as `cfg` says. `progress(done, total)` is called after
/// each batch of episodes: with `cfg.episodes` set, episodes kept out of the number wanted
/// (over all variants); otherwise seeds run out of seeds to run.
pub fn run_demos(
    cfg: &DemosConfig,
    progress: &dyn Fn(usize, usize),
) -> Result<DemosReport, DemosError> {
    cfg.validate()?;
    if cfg.out.exists() && !cfg.overwrite {
        return Err(DemosError::OutputExists(cfg.out.clone()));
    }
    let tmp = temp_dir_for(&cfg.out)?;
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp)?;
    }
    std::fs::create_dir_all(&tmp)?;
    match run_into(cfg, &tmp, progress) {
        Ok(mut report) => {
            dataset::swap_into_place(&tmp, &cfg.out)?;
            report.out = cfg.out.clone();
            Ok(report)
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(e)
        }
    }
}

fn run_into(
    cfg: &DemosConfig,
    root: &Path,
    progress: &dyn Fn(usize, usize),
) -> Result<DemosReport, DemosError> {
    let start = Instant::now();
    let tasks = cfg.tasks()?;
    let (a, b) = cfg.seeds;
    let n_seeds = (b - a + 1) as usize;
    let jobs = if cfg.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        cfg.jobs
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| DemosError::Pool(e.to_string()))?;
    let lerobot = DatasetWriter::needs_video(cfg.format);
    let mut sink = DatasetWriter::create(root, cfg.format, cfg.environment_state)?;
    let total_target = match cfg.episodes {
        Some(n) => n * tasks.len(),
        None => n_seeds * tasks.len(),
    };
    let mut report = DemosReport {
        out: root.to_path_buf(),
        format: cfg.format,
        episodes: 0,
        frames: 0,
        seeds_tried: 0,
        successes: 0,
        by_task: Vec::new(),
        wall: Duration::ZERO,
        record_cpu: Duration::ZERO,
        encode_cpu: Duration::ZERO,
        write_wall: Duration::ZERO,
    };
    // Batch size only changes how much work may be wasted past the quota, never the output.
    let batch = (jobs * 4).max(8);
    for &task in &tasks {
        let mut summary = TaskSummary {
            task,
            seeds_tried: 0,
            successes: 0,
            episodes_written: 0,
            frames_written: 0,
        };
        let mut next = a;
        let mut done = false;
        while !done && next <= b {
            let end = b.min(next.saturating_add(batch as u64 - 1));
            let seeds: Vec<u64> = (next..=end).collect();
            next = end.saturating_add(1);
            if end == u64::MAX {
                done = true;
            }
            let keep_all = cfg.keep == Keep::All;
            let outcomes: Vec<Result<Outcome, DemosError>> = pool.install(|| {
                seeds
                    .par_iter()
                    .map(|&seed| {
                        let t0 = Instant::now();
                        let rec = record_episode(
                            task,
                            seed,
                            cfg.max_steps,
                            cfg.embodiment,
                            &cfg.world,
                            &cfg.controller,
                        )?;
                        let record_time = t0.elapsed();
                        let t1 = Instant::now();
                        let video = if lerobot && (keep_all || rec.success) {
                            Some(encode_episode(
                                &rec.frames,
                                IMAGE_SIZE,
                                IMAGE_SIZE,
                                FPS,
                                &cfg.video,
                            )?)
                        } else {
                            None
                        };
                        Ok(Outcome {
                            rec,
                            video,
                            record_time,
                            encode_time: t1.elapsed(),
                        })
                    })
                    .collect()
            });
            let tw = Instant::now();
            for outcome in outcomes {
                let o = outcome?;
                summary.seeds_tried += 1;
                report.record_cpu += o.record_time;
                report.encode_cpu += o.encode_time;
                if o.rec.success {
                    summary.successes += 1;
                }
                if keep_all || o.rec.success {
                    // Inside the pool: the zarr writer compresses chunks in parallel.
                    pool.install(|| sink.add(&o.rec, o.video.as_ref()))?;
                    report.episodes += 1;
                    report.frames += o.rec.len();
                    summary.episodes_written += 1;
                    summary.frames_written += o.rec.len();
                    if cfg.episodes.is_some_and(|n| summary.episodes_written >= n) {
                        done = true;
                        break;
                    }
                }
            }
            report.write_wall += tw.elapsed();
            let so_far = if cfg.episodes.is_some() {
                report.episodes
            } else {
                report.seeds_tried + summary.seeds_tried
            };
            progress(so_far.min(total_target), total_target);
        }
        report.seeds_tried += summary.seeds_tried;
        report.successes += summary.successes;
        report.by_task.push(summary);
    }
    let tw = Instant::now();
    let header = json!({
        "pushbench": {
            "generator": format!("pushbench-demos {}", env!("CARGO_PKG_VERSION")),
            "repo_id": cfg.repo_id,
            "task": cfg.task.name(),
            "letters": tasks.iter().filter_map(|t| t.letter()).map(|c| c.to_string()).collect::<Vec<_>>(),
            "controller": cfg.controller_name,
            "seeds": [a, b],
            "episodes_per_variant": cfg.episodes,
            "keep": match cfg.keep { Keep::All => "all", Keep::Successful => "successful" },
            "max_steps": cfg.max_steps,
            "embodiment": cfg.embodiment.name(),
            "environment_state": cfg.environment_state,
            "format": cfg.format.name(),
            "video": {"codec": "h264", "encoder": "openh264", "qp": cfg.video.qp, "gop": cfg.video.gop, "pix_fmt": "yuv420p"},
        }
    });
    let mut header = header;
    if !cfg.world.is_nominal() {
        // Nominal datasets keep their metadata as it was.
        header["pushbench"]["world"] = json!(cfg.world.kind.name());
        header["pushbench"]["perturb"] = json!(cfg.world.overrides.to_string());
    }
    pool.install(|| sink.finish(header))?;
    report.write_wall += tw.elapsed();
    report.wall = start.elapsed();
    if cfg.episodes.is_none() {
        progress(total_target, total_target);
    }
    Ok(report)
}
