//! Browse: an `eval --out` folder (docs/harness.md) as tables, figures and replays.
//!
//! The folder's `summary.json`, `episodes.csv` and `final_states.json` are read once at
//! start by the harness's one reader of run folders ([`pushbench_harness::run_folder`], the
//! one `pushbench report` uses); its files are served through [`files::resolve`] only. `--out` stores no per-step
//! trajectories, so an episode is replayed by re-simulating it from its seed with the run's
//! controller and settings ([`replay`]) — eval is deterministic, and the replay says whether
//! it ended exactly as the run recorded.

pub mod files;
pub mod replay;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use pushbench_harness::Embodiment;
use pushbench_harness::run_folder::{self, EpisodeRow, FinalState, RunConfig};
use serde_json::Value;

use crate::ServeError;

/// A loaded run folder.
#[derive(Debug, Clone)]
pub struct RunFolder {
    /// The folder, canonical.
    pub root: PathBuf,
    /// `summary.json` as written.
    pub summary: Value,
    /// Its `config`.
    pub setup: RunConfig,
    /// Who pushed (`summary.json`'s `embodiment`; `planar` for runs written before the arms).
    pub embodiment: Embodiment,
    /// `episodes.csv`, in file order.
    pub episodes: Vec<EpisodeRow>,
    /// `final_states.json` by (letter, seed), when present.
    pub final_states: HashMap<(Option<char>, u64), FinalState>,
    /// The figures present (`tiles.png`, `letters.png`).
    pub figures: Vec<String>,
    /// GIFs in `videos/`, by file name.
    pub videos: Vec<String>,
}

fn run_err(dir: &Path, message: impl Into<String>) -> ServeError {
    ServeError::Run {
        path: dir.display().to_string(),
        message: message.into(),
    }
}

impl RunFolder {
    /// Reads an `eval --out` folder.
    pub fn open(dir: &Path) -> Result<RunFolder, ServeError> {
        let root = dir
            .canonicalize()
            .map_err(|e| run_err(dir, format!("cannot open: {e}")))?;
        if !root.is_dir() {
            return Err(run_err(dir, "not a folder"));
        }
        let files = run_folder::read::<Value>(&root).map_err(|e| run_err(dir, e.to_string()))?;
        let summary = files.summary;
        let setup: RunConfig = serde_json::from_value(summary["config"].clone())
            .map_err(|e| run_err(dir, format!("summary.json config: {e}")))?;
        let embodiment = match summary.get("embodiment").and_then(Value::as_str) {
            None => Embodiment::Planar,
            Some(name) => Embodiment::parse(name)
                .map_err(|e| run_err(dir, format!("summary.json embodiment: {e}")))?,
        };
        let episodes = files.episodes;
        let final_states = files
            .final_states
            .map(|f| f.episodes)
            .unwrap_or_default()
            .into_iter()
            .map(|f| ((f.letter, f.seed), f))
            .collect();
        let figures = ["tiles.png", "letters.png"]
            .into_iter()
            .filter(|f| files::resolve(&root, f).is_ok())
            .map(String::from)
            .collect();
        let mut videos: Vec<String> = std::fs::read_dir(root.join("videos"))
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .filter_map(|e| e.file_name().into_string().ok())
                    .filter(|n| n.ends_with(".gif"))
                    .filter(|n| files::resolve(&root, &format!("videos/{n}")).is_ok())
                    .collect()
            })
            .unwrap_or_default();
        videos.sort();
        Ok(RunFolder {
            root,
            summary,
            setup,
            embodiment,
            episodes,
            final_states,
            figures,
            videos,
        })
    }

    /// The episode of (letter, seed), if the run has it.
    pub fn episode(&self, letter: Option<char>, seed: u64) -> Option<&EpisodeRow> {
        self.episodes
            .iter()
            .find(|e| e.letter == letter && e.seed == seed)
    }

    /// The GIF eval wrote for an episode (`push-t_seed007.gif`, `alphabet_B_seed007.gif`).
    pub fn video_of(&self, e: &EpisodeRow) -> Option<String> {
        let name = match e.letter {
            None => format!("{}_seed{:03}.gif", e.task, e.seed),
            Some(l) => format!("{}_{l}_seed{:03}.gif", e.task, e.seed),
        };
        self.videos
            .contains(&name)
            .then(|| format!("videos/{name}"))
    }

    /// The episodes as Browse lists them: failures first (lowest coverage first), then the
    /// successes in the run's order.
    pub fn listing(&self) -> Vec<Value> {
        let mut rows: Vec<&EpisodeRow> = self.episodes.iter().collect();
        rows.sort_by(|a, b| {
            a.success.cmp(&b.success).then_with(|| {
                if a.success {
                    std::cmp::Ordering::Equal
                } else {
                    a.final_coverage.total_cmp(&b.final_coverage)
                }
            })
        });
        rows.into_iter()
            .map(|e| {
                let mut v = serde_json::to_value(e).unwrap_or(Value::Null);
                v["video"] = serde_json::to_value(self.video_of(e)).unwrap_or(Value::Null);
                v
            })
            .collect()
    }
}
