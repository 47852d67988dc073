//! Browse: an `eval --out` folder (docs/harness.md) as tables, figures and replays.
//!
//! The folder's `summary.json`, `episodes.csv` and `final_states.json` are read once at
//! start; its files are served through [`files::resolve`] only. `--out` stores no per-step
//! trajectories, so an episode is replayed by re-simulating it from its seed with the run's
//! controller and settings ([`replay`]) — eval is deterministic, and the replay says whether
//! it ended exactly as the run recorded.

pub mod files;
pub mod replay;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::ServeError;

/// The columns of `episodes.csv` that Browse reads (eval writes exactly these, in order).
pub const CSV_COLUMNS: [&str; 9] = [
    "task",
    "letter",
    "seed",
    "success",
    "steps",
    "pushes",
    "final_coverage",
    "failure",
    "wall_ms",
];

/// One row of `episodes.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunEpisode {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letter (empty for Push-T).
    #[serde(deserialize_with = "letter_or_empty")]
    pub letter: Option<char>,
    /// Reset seed.
    pub seed: u64,
    /// Reached the success rule.
    pub success: bool,
    /// Steps taken.
    pub steps: u32,
    /// Pushes.
    pub pushes: u32,
    /// Final coverage.
    pub final_coverage: f64,
    /// Failure text (empty on success).
    pub failure: String,
    /// Episode wall time, ms.
    pub wall_ms: f64,
}

fn letter_or_empty<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<char>, D::Error> {
    let s = String::deserialize(d)?;
    let mut chars = s.chars();
    match (chars.next(), chars.next()) {
        (None, _) => Ok(None),
        (Some(c), None) if c.is_ascii_uppercase() => Ok(Some(c)),
        _ => Err(serde::de::Error::custom(format!("bad letter {s:?}"))),
    }
}

/// How the run was made (`summary.json`'s `config`): what a replay needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSetup {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// Controller name.
    pub controller: String,
    /// `state` or `vision`.
    pub obs: String,
    /// `full`, `shape` or `blind`.
    pub visibility: String,
    /// Vision camera frame side, px.
    pub camera_size_px: usize,
    /// Randomized goals.
    pub random_goal: bool,
    /// Step limit of every episode.
    pub max_steps: u32,
}

/// An episode's final state (`final_states.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalState {
    /// The letter.
    pub letter: Option<char>,
    /// Seed.
    pub seed: u64,
    /// `[ax, ay, bx, by, θ]`.
    pub state: [f64; 5],
    /// Goal pose.
    pub goal: [f64; 3],
}

#[derive(Debug, Deserialize)]
struct FinalStates {
    episodes: Vec<FinalState>,
}

/// A loaded run folder.
#[derive(Debug, Clone)]
pub struct RunFolder {
    /// The folder, canonical.
    pub root: PathBuf,
    /// `summary.json` as written.
    pub summary: Value,
    /// Its `config`.
    pub setup: RunSetup,
    /// `episodes.csv`, in file order.
    pub episodes: Vec<RunEpisode>,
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
        let read = |name: &str| {
            std::fs::read_to_string(root.join(name)).map_err(|e| {
                run_err(
                    dir,
                    format!("{name}: {e} (is this an `eval --out` folder?)"),
                )
            })
        };
        let summary: Value = serde_json::from_str(&read("summary.json")?)
            .map_err(|e| run_err(dir, format!("summary.json: {e}")))?;
        let setup: RunSetup = serde_json::from_value(summary["config"].clone())
            .map_err(|e| run_err(dir, format!("summary.json config: {e}")))?;
        let episodes = parse_csv(&read("episodes.csv")?)
            .map_err(|e| run_err(dir, format!("episodes.csv: {e}")))?;
        let final_states = match std::fs::read_to_string(root.join("final_states.json")) {
            Ok(text) => serde_json::from_str::<FinalStates>(&text)
                .map_err(|e| run_err(dir, format!("final_states.json: {e}")))?
                .episodes
                .into_iter()
                .map(|f| ((f.letter, f.seed), f))
                .collect(),
            Err(_) => HashMap::new(),
        };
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
            episodes,
            final_states,
            figures,
            videos,
        })
    }

    /// The episode of (letter, seed), if the run has it.
    pub fn episode(&self, letter: Option<char>, seed: u64) -> Option<&RunEpisode> {
        self.episodes
            .iter()
            .find(|e| e.letter == letter && e.seed == seed)
    }

    /// The GIF eval wrote for an episode (`push-t_seed007.gif`, `alphabet_B_seed007.gif`).
    pub fn video_of(&self, e: &RunEpisode) -> Option<String> {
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
        let mut rows: Vec<&RunEpisode> = self.episodes.iter().collect();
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

/// Parses `episodes.csv` (header checked against [`CSV_COLUMNS`]).
pub fn parse_csv(text: &str) -> Result<Vec<RunEpisode>, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| e.to_string())?;
    if header.iter().ne(CSV_COLUMNS) {
        return Err(format!(
            "unexpected header {:?} (expected {CSV_COLUMNS:?})",
            header.iter().collect::<Vec<_>>()
        ));
    }
    reader
        .deserialize()
        .enumerate()
        .map(|(i, r)| r.map_err(|e| format!("row {}: {e}", i + 2)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_eval_csv_with_quoted_failures() {
        let text = "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms\n\
            alphabet,B,3,false,720,4,0.5,\"controller error: a, b \"\"c\"\"\",12.500\n\
            push-t,,0,true,30,1,0.96,,1.000\n";
        let rows = parse_csv(text).unwrap();
        assert_eq!(rows[0].letter, Some('B'));
        assert_eq!(rows[0].failure, "controller error: a, b \"c\"");
        assert_eq!((rows[1].letter, rows[1].success), (None, true));
        assert!(parse_csv("a,b\n1,2\n").is_err());
        assert!(
            parse_csv(
                "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms\nx,BB,1,true,1,1,1,,1\n"
            )
            .is_err()
        );
    }
}
