//! Runs a list of episodes on a pool of `--jobs` rayon threads.
//!
//! Each worker owns one controller (so an external controller is one process per worker,
//! reused across episodes) and pulls the next episode index from a shared counter. Every
//! episode is independent (fresh environment, controller reset), and results are stored by
//! index, so the results are the same for every `--jobs`. A controller that broke (error or
//! panic) is rebuilt before the worker's next episode.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pushbench_control::{Controller, registry};
use pushbench_harness::{EpisodeKey, EpisodeOptions, EpisodeResult, StepHook, run_episode_in};
use pushbench_sim::perturb::WorldChoice;

use crate::output::gif::GifRecorder;

/// Which episodes get a video.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum VideoMode {
    /// Only the failed episodes.
    Failures,
    /// Every episode.
    All,
    /// No videos.
    None,
}

/// Where and how videos are written.
#[derive(Debug, Clone)]
pub struct VideoPlan {
    /// Which episodes.
    pub mode: VideoMode,
    /// The `videos/` folder (exists).
    pub dir: PathBuf,
    /// Frame side, px.
    pub size_px: usize,
}

/// Everything a run needs.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// Episodes, sorted by (letter, seed).
    pub keys: Vec<EpisodeKey>,
    /// Per-episode setup.
    pub opts: EpisodeOptions,
    /// Controller name (registry name or `ext:CMD`).
    pub controller: String,
    /// Reply timeout of an external controller.
    pub ext_timeout: Duration,
    /// Worker threads.
    pub jobs: usize,
    /// Videos, if any.
    pub video: Option<VideoPlan>,
    /// Show a progress bar (on stderr).
    pub progress: bool,
    /// The world of each episode: nominal, or perturbed per seed (`--world`, `--perturb`).
    pub world: WorldChoice,
}

/// The results of a run, in the order of the plan's keys.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// One result per episode.
    pub results: Vec<EpisodeResult>,
    /// Wall time of the whole run, s.
    pub wall_s: f64,
    /// Problems that did not stop the run (e.g. a video that could not be written).
    pub warnings: Vec<String>,
}

/// The file name of an episode's video: `push-t_seed007.gif` or `alphabet_B_seed007.gif`.
pub fn video_name(key: &EpisodeKey) -> String {
    match key.letter {
        Some(l) => format!("alphabet_{l}_seed{:03}.gif", key.seed),
        None => format!("push-t_seed{:03}.gif", key.seed),
    }
}

/// An episode's name in messages and video headers: `T seed 7`, `B seed 7`.
pub fn label(key: &EpisodeKey) -> String {
    match key.letter {
        Some(l) => format!("{l} seed {}", key.seed),
        None => format!("T seed {}", key.seed),
    }
}

fn progress_bar(plan: &RunPlan, len: usize, what: &str) -> ProgressBar {
    if !plan.progress {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    let template = format!("{{bar:24.cyan/blue}} {{pos}}/{{len}} {what}, {{msg}}, ETA {{eta}}");
    let style = ProgressStyle::with_template(&template)
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message("success 0");
    bar
}

/// Whether a pass records videos, and which it keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Recording {
    /// No videos.
    Off,
    /// Record every episode and keep every video.
    KeepAll,
}

/// Runs the plan. With `--video failures` the episodes run without recording first, then
/// only the failed ones run again with a recorder: encoding is paid for failures only.
/// (Episodes are deterministic; a re-run that ends differently is reported as a warning.)
pub fn run(plan: &RunPlan) -> anyhow::Result<RunOutcome> {
    // Fail early and clearly on an unknown controller or an observation kind it does not take.
    drop(make(plan).with_context(|| format!("controller {:?}", plan.controller))?);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.jobs)
        .thread_name(|i| format!("pushbench-eval-{i}"))
        .build()
        .context("starting the worker threads")?;
    let mode = plan.video.as_ref().map_or(VideoMode::None, |v| v.mode);
    let start = Instant::now();
    let first = if mode == VideoMode::All {
        Recording::KeepAll
    } else {
        Recording::Off
    };
    let (results, mut warnings) = pass(&pool, plan, &plan.keys, first, "episodes")?;
    let wall_s = start.elapsed().as_secs_f64();
    if mode == VideoMode::Failures {
        let failed: Vec<&EpisodeResult> = results.iter().filter(|r| !r.success).collect();
        let keys: Vec<EpisodeKey> = failed.iter().map(|r| r.key).collect();
        let (again, more) = pass(&pool, plan, &keys, Recording::KeepAll, "failure videos")?;
        warnings.extend(more);
        for (a, b) in failed.iter().zip(&again) {
            if (a.success, a.steps, a.final_coverage) != (b.success, b.steps, b.final_coverage) {
                warnings.push(format!(
                    "the video of {} is of a re-run that ended differently (the controller is not deterministic)",
                    label(&a.key)
                ));
            }
        }
    }
    Ok(RunOutcome {
        results,
        wall_s,
        warnings,
    })
}

fn make(plan: &RunPlan) -> Result<Box<dyn Controller>, pushbench_control::ControlError> {
    registry::make_with_timeout(&plan.controller, plan.opts.obs, plan.ext_timeout)
}

/// Runs `keys` on the pool; returns their results in the order of `keys`, and warnings.
fn pass(
    pool: &rayon::ThreadPool,
    plan: &RunPlan,
    keys: &[EpisodeKey],
    recording: Recording,
    what: &str,
) -> anyhow::Result<(Vec<EpisodeResult>, Vec<String>)> {
    let n = keys.len();
    let next = AtomicUsize::new(0);
    let successes = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let slots: Vec<Mutex<Option<EpisodeResult>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let fatal: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let warnings: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let bar = progress_bar(plan, n, what);
    pool.scope(|scope| {
        for _ in 0..plan.jobs.min(n) {
            scope.spawn(|_| {
                let mut controller: Option<Box<dyn Controller>> = None;
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= n || abort.load(Ordering::SeqCst) {
                        break;
                    }
                    let key = keys[i];
                    let outcome = (|| -> anyhow::Result<EpisodeResult> {
                        let c = match controller.as_mut() {
                            Some(c) => c,
                            None => controller.insert(make(plan)?),
                        };
                        match (recording, plan.video.as_ref()) {
                            (Recording::KeepAll, Some(video)) => {
                                recorded_episode(c.as_mut(), key, plan, video, &warnings)
                            }
                            _ => Ok(run_episode_in(
                                c.as_mut(),
                                key,
                                &plan.opts,
                                &plan.world,
                                None,
                            )?),
                        }
                    })();
                    match outcome {
                        Ok(r) => {
                            if r.failure.as_ref().is_some_and(|f| f.controller_broke()) {
                                controller = None;
                            }
                            let ok = successes.fetch_add(usize::from(r.success), Ordering::SeqCst)
                                + usize::from(r.success);
                            let d = done.fetch_add(1, Ordering::SeqCst) + 1;
                            bar.set_message(format!(
                                "success {ok} ({:.1}%)",
                                100.0 * ok as f64 / d as f64
                            ));
                            bar.inc(1);
                            if let Ok(mut slot) = slots[i].lock() {
                                *slot = Some(r);
                            }
                        }
                        Err(e) => {
                            abort.store(true, Ordering::SeqCst);
                            if let Ok(mut f) = fatal.lock() {
                                f.get_or_insert(e.context(format!("episode {}", label(&key))));
                            }
                            break;
                        }
                    }
                }
            });
        }
    });
    bar.finish_and_clear();
    if let Some(e) = fatal.into_inner().ok().flatten() {
        return Err(e);
    }
    let results = slots
        .into_iter()
        .map(|s| s.into_inner().ok().flatten())
        .collect::<Option<Vec<_>>>()
        .context("a worker stopped without recording its episode")?;
    Ok((results, warnings.into_inner().unwrap_or_default()))
}

/// One episode recorded to `video.dir`, kept when it finished.
fn recorded_episode(
    controller: &mut dyn Controller,
    key: EpisodeKey,
    plan: &RunPlan,
    video: &VideoPlan,
    warnings: &Mutex<Vec<String>>,
) -> anyhow::Result<EpisodeResult> {
    let name = video_name(&key);
    let tmp = video.dir.join(format!(".{name}.part"));
    let mut recorder = GifRecorder::create(&tmp, video.size_px, &label(&key))?;
    let result = run_episode_in(
        controller,
        key,
        &plan.opts,
        &plan.world,
        Some(&mut recorder as &mut dyn StepHook),
    );
    let final_path = video.dir.join(&name);
    let keep = result.is_ok().then_some(final_path.as_path());
    if let (Err(e), Ok(mut w)) = (recorder.finish(keep), warnings.lock()) {
        w.push(format!("{e:#}"));
    }
    Ok(result?)
}
