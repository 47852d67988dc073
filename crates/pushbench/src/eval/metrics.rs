//! The benchmark's metrics, one definition everywhere (docs/contracts.md):
//! success rate; mean steps and mean pushes over successful episodes; mean steps over all
//! episodes; mean final coverage over all episodes. Means over no episodes are `None`
//! (JSON `null`), never a made-up number.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// What the metrics need of one episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeStats {
    /// Reached the success criterion.
    pub success: bool,
    /// Control steps taken.
    pub steps: u32,
    /// Pushes counted by the simulator.
    pub pushes: u32,
    /// Final coverage, [0, 1].
    pub final_coverage: f64,
}

/// The paper's metrics over a group of episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Episodes in the group.
    pub episodes: usize,
    /// Successful episodes.
    pub successes: usize,
    /// Share of successful episodes, [0, 1] (None for an empty group).
    pub success_rate: Option<f64>,
    /// Mean control steps of the successful episodes.
    pub mean_steps: Option<f64>,
    /// Mean control steps of all episodes.
    pub mean_steps_all: Option<f64>,
    /// Mean pushes of the successful episodes.
    pub mean_pushes: Option<f64>,
    /// Mean final coverage of all episodes, [0, 1].
    pub mean_coverage: Option<f64>,
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

impl Metrics {
    /// The metrics of `episodes` (summed in the given order, so equal inputs give equal bits).
    pub fn of(episodes: &[EpisodeStats]) -> Metrics {
        let ok = || episodes.iter().filter(|e| e.success);
        let successes = ok().count();
        Metrics {
            episodes: episodes.len(),
            successes,
            success_rate: (!episodes.is_empty()).then(|| successes as f64 / episodes.len() as f64),
            mean_steps: mean(ok().map(|e| f64::from(e.steps))),
            mean_steps_all: mean(episodes.iter().map(|e| f64::from(e.steps))),
            mean_pushes: mean(ok().map(|e| f64::from(e.pushes))),
            mean_coverage: mean(episodes.iter().map(|e| e.final_coverage)),
        }
    }
}

/// Metrics per letter, keyed by the letter as a string (`"A"`), sorted.
pub fn by_letter(episodes: &[(Option<char>, EpisodeStats)]) -> BTreeMap<String, Metrics> {
    let mut groups: BTreeMap<String, Vec<EpisodeStats>> = BTreeMap::new();
    for (letter, e) in episodes {
        if let Some(l) = letter {
            groups.entry(l.to_string()).or_default().push(*e);
        }
    }
    groups
        .into_iter()
        .map(|(l, es)| (l, Metrics::of(&es)))
        .collect()
}

/// The `q`-quantile (0..=1) of `values` by the nearest-rank method (None when empty).
pub fn percentile(values: &mut [f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_unstable_by(f64::total_cmp);
    let rank = (q.clamp(0.0, 1.0) * values.len() as f64).ceil() as usize;
    Some(values[rank.clamp(1, values.len()) - 1])
}

/// Failure counts by kind (`timeout`, `escaped`, `controller error`, ...): the text before
/// the first `:` of each failure reason.
pub fn failure_counts<'a>(failures: impl Iterator<Item = &'a str>) -> BTreeMap<String, usize> {
    let mut counts = BTreeMap::new();
    for f in failures {
        let kind = f.split(':').next().unwrap_or(f).trim().to_string();
        *counts.entry(kind).or_insert(0) += 1;
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ep(success: bool, steps: u32, pushes: u32, final_coverage: f64) -> EpisodeStats {
        EpisodeStats {
            success,
            steps,
            pushes,
            final_coverage,
        }
    }

    #[test]
    fn means_over_successes_and_over_all() {
        let m = Metrics::of(&[
            ep(true, 100, 2, 0.96),
            ep(false, 300, 9, 0.5),
            ep(true, 200, 4, 0.97),
        ]);
        assert_eq!(m.episodes, 3);
        assert_eq!(m.successes, 2);
        assert_eq!(m.success_rate, Some(2.0 / 3.0));
        assert_eq!(m.mean_steps, Some(150.0));
        assert_eq!(m.mean_pushes, Some(3.0));
        assert_eq!(m.mean_steps_all, Some(200.0));
        assert!((m.mean_coverage.unwrap() - (0.96 + 0.5 + 0.97) / 3.0).abs() < 1e-15);
    }

    #[test]
    fn no_successes_means_no_success_means() {
        let m = Metrics::of(&[ep(false, 300, 0, 0.1)]);
        assert_eq!(
            (m.success_rate, m.mean_steps, m.mean_pushes),
            (Some(0.0), None, None)
        );
        assert_eq!(m.mean_steps_all, Some(300.0));
        let empty = Metrics::of(&[]);
        assert_eq!((empty.success_rate, empty.mean_coverage), (None, None));
    }

    #[test]
    fn groups_by_letter() {
        let g = by_letter(&[
            (Some('B'), ep(true, 1, 1, 1.0)),
            (Some('A'), ep(false, 2, 0, 0.0)),
            (None, ep(true, 1, 1, 1.0)),
        ]);
        assert_eq!(g.keys().collect::<Vec<_>>(), vec!["A", "B"]);
        assert_eq!(g["B"].success_rate, Some(1.0));
    }

    #[test]
    fn nearest_rank_percentiles() {
        let mut v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&mut v, 0.5), Some(50.0));
        assert_eq!(percentile(&mut v, 0.99), Some(99.0));
        assert_eq!(percentile(&mut v, 1.0), Some(100.0));
        assert_eq!(percentile(&mut [3.0], 0.01), Some(3.0));
        assert_eq!(percentile(&mut [], 0.5), None);
    }

    #[test]
    fn failure_kinds() {
        let c = failure_counts(["timeout", "controller error: x: y", "timeout"].into_iter());
        assert_eq!(c["timeout"], 2);
        assert_eq!(c["controller error"], 1);
    }
}
