//! The summary of a run: the paper's metrics overall and per letter, plus how the run was
//! set up and how fast it went. Its JSON form is what `--json` prints and `summary.json`
//! holds; `pushbench report` and the curriculum read it back.

use std::collections::BTreeMap;

use pushbench_harness::EpisodeResult;
use serde::{Deserialize, Serialize};

use super::metrics::{EpisodeStats, Metrics, by_letter, failure_counts, percentile};

/// How a run was set up: the run folder's type, shared with its readers.
pub use pushbench_harness::run_folder::RunConfig;

/// The summary object (its first keys are the contract's, docs/contracts.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Episodes run.
    pub episodes: usize,
    /// Share of successful episodes, [0, 1].
    pub success_rate: Option<f64>,
    /// Mean control steps of the successful episodes (null without successes).
    pub mean_steps: Option<f64>,
    /// Mean control steps of all episodes.
    pub mean_steps_all: Option<f64>,
    /// Mean pushes of the successful episodes (null without successes).
    pub mean_pushes: Option<f64>,
    /// Mean final coverage of all episodes, [0, 1].
    pub mean_coverage: Option<f64>,
    /// The same metrics per letter (empty for Push-T).
    pub by_letter: BTreeMap<String, Metrics>,
    /// Successful episodes.
    pub successes: usize,
    /// Failed episodes by kind (`timeout`, `escaped`, `controller error`, ...).
    pub failures: BTreeMap<String, usize>,
    /// The run's setup.
    pub config: RunConfig,
    /// Wall time of the run, s.
    pub wall_s: f64,
    /// Control steps simulated in the run.
    pub sim_steps: u64,
    /// Control steps simulated per wall-clock second (all workers together), steps/s.
    pub sim_steps_per_s: f64,
    /// Median latency of the controller's `act`, ms.
    pub act_ms_p50: Option<f64>,
    /// 99th-percentile latency of the controller's `act`, ms.
    pub act_ms_p99: Option<f64>,
    /// Median thread CPU time of `act` (one core, load-independent), ms.
    pub act_cpu_ms_p50: Option<f64>,
    /// 99th-percentile thread CPU time of `act` (one core, load-independent), ms.
    pub act_cpu_ms_p99: Option<f64>,
    /// As `act_cpu_ms_p99` without each episode's first `act`, which carries one-time set-up
    /// (a vision controller calibrates its camera and finds the goal there), ms.
    #[serde(default)]
    pub act_cpu_ms_p99_after_first: Option<f64>,
    /// Who pushed: `planar`, `franka` or `ur5e` (`planar` for summaries written before).
    #[serde(default = "planar")]
    pub embodiment: String,
}

fn planar() -> String {
    "planar".into()
}

impl Summary {
    /// The run's embodiment (an unknown name reads as the planar world).
    pub fn embodiment(&self) -> pushbench_harness::Embodiment {
        pushbench_harness::Embodiment::parse(&self.embodiment).unwrap_or_default()
    }
}

/// The ground-truth stats of an episode result.
pub fn stats(r: &EpisodeResult) -> EpisodeStats {
    EpisodeStats {
        success: r.success,
        steps: r.steps,
        pushes: r.pushes,
        final_coverage: r.final_coverage,
    }
}

impl Summary {
    /// Summarises results (in the plan's sorted order, so the numbers do not depend on `--jobs`).
    pub fn build(config: RunConfig, results: &[EpisodeResult], wall_s: f64) -> Summary {
        let all: Vec<EpisodeStats> = results.iter().map(stats).collect();
        let m = Metrics::of(&all);
        let letters: Vec<(Option<char>, EpisodeStats)> =
            results.iter().map(|r| (r.key.letter, stats(r))).collect();
        let failures = failure_counts(
            results
                .iter()
                .filter_map(|r| r.failure.as_ref())
                .map(|f| f.describe())
                .collect::<Vec<_>>()
                .iter()
                .map(String::as_str),
        );
        let mut act: Vec<f64> = results
            .iter()
            .flat_map(|r| r.act_ms.iter().copied())
            .collect();
        let mut act_cpu: Vec<f64> = results
            .iter()
            .flat_map(|r| r.act_cpu_ms.iter().copied())
            .collect();
        let mut act_cpu_later: Vec<f64> = results
            .iter()
            .flat_map(|r| r.act_cpu_ms.iter().skip(1).copied())
            .collect();
        let sim_steps: u64 = results.iter().map(|r| u64::from(r.steps)).sum();
        Summary {
            episodes: m.episodes,
            success_rate: m.success_rate,
            mean_steps: m.mean_steps,
            mean_steps_all: m.mean_steps_all,
            mean_pushes: m.mean_pushes,
            mean_coverage: m.mean_coverage,
            by_letter: by_letter(&letters),
            successes: m.successes,
            failures,
            config,
            wall_s,
            sim_steps,
            sim_steps_per_s: if wall_s > 0.0 {
                sim_steps as f64 / wall_s
            } else {
                0.0
            },
            act_ms_p50: percentile(&mut act, 0.50),
            act_ms_p99: percentile(&mut act, 0.99),
            act_cpu_ms_p50: percentile(&mut act_cpu, 0.50),
            act_cpu_ms_p99: percentile(&mut act_cpu, 0.99),
            act_cpu_ms_p99_after_first: percentile(&mut act_cpu_later, 0.99),
            embodiment: planar(),
        }
    }

    /// The overall metrics as a [`Metrics`] value.
    pub fn metrics(&self) -> Metrics {
        Metrics {
            episodes: self.episodes,
            successes: self.successes,
            success_rate: self.success_rate,
            mean_steps: self.mean_steps,
            mean_steps_all: self.mean_steps_all,
            mean_pushes: self.mean_pushes,
            mean_coverage: self.mean_coverage,
        }
    }
}
