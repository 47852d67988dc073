//! The files of an `eval --out` folder (docs/harness.md): `summary.json`, `episodes.csv` and
//! `final_states.json`. Their rows and text are made here from episode results, and read back
//! here by the one reader that `pushbench report` and the web app's Browse both use, so a
//! change to a file's layout happens in one place. (Writing them, atomically, is the binary's;
//! the summary's metrics are too: the reader takes the summary type it is asked for.)

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize};
use thiserror::Error;

use pushbench_sim::perturb::{Axis, Perturbation, WorldKind};

use crate::episode::EpisodeResult;

/// The run's summary (metrics, set-up, timing).
pub const SUMMARY_FILE: &str = "summary.json";
/// One row per episode.
pub const EPISODES_FILE: &str = "episodes.csv";
/// Every episode's final state (what a figure tile shows).
pub const FINAL_STATES_FILE: &str = "final_states.json";

/// The columns of `episodes.csv`, in order; a run in a perturbed world adds one column per
/// perturbation axis ([`Axis::ALL`], named by [`Axis::name`]) after them.
pub const CSV_HEADER: [&str; 9] = [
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

/// Why a run folder could not be read.
#[derive(Debug, Error)]
#[error("{file}: {message}")]
pub struct RunFolderError {
    /// The file at fault (or the folder).
    pub file: String,
    /// What is wrong with it.
    pub message: String,
}

fn folder_err(file: &str, message: impl ToString) -> RunFolderError {
    RunFolderError {
        file: file.to_string(),
        message: message.to_string(),
    }
}

/// How a run was set up (`summary.json`'s `config`): what a reader needs to reproduce it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letters of an alphabet run (empty for Push-T).
    pub letters: Vec<String>,
    /// The seed range, `A..B` with both ends included.
    pub seeds: String,
    /// The controller name.
    pub controller: String,
    /// `state` or `vision`.
    pub obs: String,
    /// `full`, `shape` or `blind`.
    pub visibility: String,
    /// Camera frame side of vision observations, px.
    pub camera_size_px: usize,
    /// Randomized goals.
    pub random_goal: bool,
    /// The step limit of every episode, steps.
    pub max_steps: u32,
    /// Worker threads.
    pub jobs: usize,
    /// `nominal` (gym_pusht's world) or `perturbed` (drawn per episode); absent in runs
    /// written before perturbed worlds: nominal.
    #[serde(default)]
    pub world: WorldKind,
    /// The `--perturb` overrides, `NAME=VALUE,...` (absent: none).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub perturb: String,
}

/// One row of `episodes.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letter (None for Push-T; an empty field in the file).
    #[serde(deserialize_with = "letter_or_empty")]
    pub letter: Option<char>,
    /// Reset seed.
    pub seed: u64,
    /// Reached the success criterion.
    pub success: bool,
    /// Control steps taken.
    pub steps: u32,
    /// Pushes counted by the simulator.
    pub pushes: u32,
    /// Final coverage, [0, 1].
    pub final_coverage: f64,
    /// Failure reason (empty on success): [`crate::Failure::describe`].
    pub failure: String,
    /// Episode wall time, ms.
    pub wall_ms: f64,
    /// The episode's perturbed world (its axis columns; None: the nominal world).
    #[serde(skip)]
    pub perturbation: Option<Perturbation>,
}

fn letter_or_empty<'de, D: Deserializer<'de>>(d: D) -> Result<Option<char>, D::Error> {
    let s = String::deserialize(d)?;
    let mut chars = s.chars();
    match (chars.next(), chars.next()) {
        (None, _) => Ok(None),
        (Some(c), None) if c.is_ascii_uppercase() => Ok(Some(c)),
        _ => Err(serde::de::Error::custom(format!(
            "letter {s:?} is not one of A–Z"
        ))),
    }
}

/// The final state of one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalState {
    /// The letter (None for Push-T).
    pub letter: Option<char>,
    /// Reset seed (reproduces a randomized goal).
    pub seed: u64,
    /// `[ax, ay, bx, by, θ]`, px and rad.
    pub state: [f64; 5],
    /// Goal pose `[x px, y px, θ rad]`.
    pub goal: [f64; 3],
    /// The episode's perturbed world (absent: the nominal world).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perturbation: Option<Perturbation>,
}

/// `final_states.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalStates {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// Randomized goals.
    pub random_goal: bool,
    /// One per episode, sorted by (letter, seed).
    pub episodes: Vec<FinalState>,
}

/// The `episodes.csv` rows of a run of `task` (`push-t` or `alphabet`).
pub fn rows(task: &str, results: &[EpisodeResult]) -> Vec<EpisodeRow> {
    results
        .iter()
        .map(|r| EpisodeRow {
            task: task.to_string(),
            letter: r.key.letter,
            seed: r.key.seed,
            success: r.success,
            steps: r.steps,
            pushes: r.pushes,
            final_coverage: r.final_coverage,
            failure: r.failure.as_ref().map(|f| f.describe()).unwrap_or_default(),
            wall_ms: r.wall_ms,
            perturbation: r.perturbation,
        })
        .collect()
}

/// The final states of a run.
pub fn final_states(task: &str, random_goal: bool, results: &[EpisodeResult]) -> FinalStates {
    FinalStates {
        task: task.to_string(),
        random_goal,
        episodes: results
            .iter()
            .map(|r| FinalState {
                letter: r.key.letter,
                seed: r.key.seed,
                state: r.final_state,
                goal: r.goal,
                perturbation: r.perturbation,
            })
            .collect(),
    }
}

/// `episodes.csv` text: RFC 4180 (fields with commas, quotes or line breaks quoted), `\n`
/// line ends, coverage in Rust's shortest round-trip form, wall time to 0.001 ms; when any
/// row ran in a perturbed world, the axis columns follow (shortest round-trip values, empty
/// for a nominal row).
pub fn csv_text(rows: &[EpisodeRow]) -> String {
    let perturbed = rows.iter().any(|r| r.perturbation.is_some());
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail; a record of strings always encodes.
    let axes = Axis::ALL.iter().map(|a| a.name());
    let _ = w.write_record(CSV_HEADER.into_iter().chain(axes.filter(|_| perturbed)));
    for r in rows {
        let mut record = vec![
            r.task.clone(),
            r.letter.map(String::from).unwrap_or_default(),
            r.seed.to_string(),
            r.success.to_string(),
            r.steps.to_string(),
            r.pushes.to_string(),
            r.final_coverage.to_string(),
            r.failure.clone(),
            format!("{:.3}", r.wall_ms),
        ];
        if perturbed {
            record.extend(Axis::ALL.iter().map(|&a| {
                r.perturbation
                    .map(|p| p.get(a).to_string())
                    .unwrap_or_default()
            }));
        }
        let _ = w.write_record(record);
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// Parses `episodes.csv` text (its header checked against [`CSV_HEADER`], optionally
/// followed by the perturbation axes' columns).
pub fn parse_csv(text: &str) -> Result<Vec<EpisodeRow>, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| e.to_string())?.clone();
    if header.is_empty() {
        return Err("empty file".into());
    }
    // A run written before later axes existed has the first of them (those appended since
    // read as nominal).
    let n_axes = header.len().saturating_sub(CSV_HEADER.len());
    let perturbed = n_axes > 0;
    let expected: Vec<&str> = CSV_HEADER
        .into_iter()
        .chain(Axis::ALL.iter().take(n_axes).map(|a| a.name()))
        .collect();
    if header.iter().ne(expected.iter().copied()) {
        return Err(format!(
            "unexpected header {:?} (expected {CSV_HEADER:?}, optionally followed by the perturbation axes in their order)",
            header.iter().collect::<Vec<_>>()
        ));
    }
    reader
        .records()
        .enumerate()
        .map(|(i, record)| {
            let line = |e: String| format!("line {}: {e}", i + 2);
            let record = record.map_err(|e| line(e.to_string()))?;
            let mut row: EpisodeRow = record
                .deserialize(Some(&header))
                .map_err(|e| line(e.to_string()))?;
            if perturbed {
                row.perturbation = perturbation_of(&record).map_err(line)?;
            }
            Ok(row)
        })
        .collect()
}

/// The perturbation in a row's axis columns (None when they are all empty: a nominal row).
fn perturbation_of(record: &csv::StringRecord) -> Result<Option<Perturbation>, String> {
    let cells: Vec<&str> = record.iter().skip(CSV_HEADER.len()).collect();
    if cells.iter().all(|c| c.is_empty()) {
        return Ok(None);
    }
    let mut p = Perturbation::nominal();
    for (&axis, cell) in Axis::ALL.iter().zip(cells) {
        let v: f64 = cell
            .parse()
            .map_err(|_| format!("{}: {cell:?} is not a number", axis.name()))?;
        p.set(axis, axis.check(v).map_err(|e| e.to_string())?);
    }
    Ok(Some(p))
}

/// An `eval --out` folder as read: the summary (of the type the reader asked for), the
/// episode rows in file order and the final states (None when the file is absent).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFiles<S> {
    /// `summary.json`.
    pub summary: S,
    /// `episodes.csv`.
    pub episodes: Vec<EpisodeRow>,
    /// `final_states.json`, when present.
    pub final_states: Option<FinalStates>,
}

/// Reads the three files of the `eval --out` folder `dir`, the summary as `S` (the binary's
/// full summary, or a JSON value).
pub fn read<S: DeserializeOwned>(dir: &Path) -> Result<RunFiles<S>, RunFolderError> {
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name))
            .map_err(|e| folder_err(name, format!("{e} (is this an `eval --out` folder?)")))
    };
    let summary =
        serde_json::from_str(&read(SUMMARY_FILE)?).map_err(|e| folder_err(SUMMARY_FILE, e))?;
    let episodes = parse_csv(&read(EPISODES_FILE)?).map_err(|e| folder_err(EPISODES_FILE, e))?;
    let final_states = match dir.join(FINAL_STATES_FILE).exists() {
        false => None,
        true => Some(
            serde_json::from_str(&read(FINAL_STATES_FILE)?)
                .map_err(|e| folder_err(FINAL_STATES_FILE, e))?,
        ),
    };
    Ok(RunFiles {
        summary,
        episodes,
        final_states,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(letter: Option<char>, success: bool, failure: &str) -> EpisodeRow {
        EpisodeRow {
            task: "alphabet".into(),
            letter,
            seed: 3,
            success,
            steps: 720,
            pushes: 4,
            final_coverage: 0.123_456_789_012_345_6,
            failure: failure.into(),
            wall_ms: 12.5,
            perturbation: None,
        }
    }

    #[test]
    fn csv_text_is_rfc4180_and_round_trips() {
        let rows = vec![
            row(
                Some('B'),
                false,
                "controller error: external controller: malformed reply \"x, y\"",
            ),
            row(None, true, ""),
        ];
        let text = csv_text(&rows);
        // The exact text `eval` has always written: only the failure with a comma and
        // quotes is quoted, quotes doubled; `\n` line ends.
        assert_eq!(
            text,
            "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms\n\
             alphabet,B,3,false,720,4,0.1234567890123456,\"controller error: external \
             controller: malformed reply \"\"x, y\"\"\",12.500\n\
             alphabet,,3,true,720,4,0.1234567890123456,,12.500\n"
        );
        assert_eq!(parse_csv(&text).unwrap(), rows);
    }

    #[test]
    fn perturbed_rows_carry_their_axes_and_round_trip() {
        let mut rows = vec![row(Some('B'), true, ""), row(Some('C'), false, "timeout")];
        rows[0].perturbation = Some(Perturbation::draw(3));
        rows[1].perturbation = Some(Perturbation::nominal());
        let text = csv_text(&rows);
        let header = text.lines().next().unwrap();
        let axes: Vec<&str> = Axis::ALL.iter().map(|a| a.name()).collect();
        assert_eq!(
            header,
            format!("{},{}", CSV_HEADER.join(","), axes.join(","))
        );
        assert!(
            text.lines()
                .nth(2)
                .unwrap()
                .ends_with(",0,0,1,0,0,1,1,0,0,0,0,0,1,0,1,1,1,0"),
            "{text}"
        );
        assert_eq!(parse_csv(&text).unwrap(), rows);
        // A run written before the vision axes (their ten columns) reads them as nominal.
        let ten: Vec<String> = text
            .lines()
            .map(|l| {
                l.split(',')
                    .take(CSV_HEADER.len() + 10)
                    .collect::<Vec<_>>()
                    .join(",")
            })
            .collect();
        let old = parse_csv(&(ten.join("\n") + "\n")).unwrap();
        let mut want = rows[0].perturbation.unwrap();
        for &axis in Axis::VISION {
            want.set(axis, axis.info().nominal);
        }
        assert_eq!(old[0].perturbation, Some(want));
        assert_eq!(old[1].perturbation, Some(Perturbation::nominal()));
        // A bad axis value names the line and the axis.
        let bad = text.replacen(
            ",0,0,1,0,0,1,1,0,0,0,0,0,1,0,1,1,1,0",
            ",0,0,1,0,0,1,1,9,0,0,0,0,1,0,1,1,1,0",
            1,
        );
        let err = parse_csv(&bad).unwrap_err();
        assert!(
            err.contains("line 3") && err.contains("latency_steps"),
            "{err}"
        );
        // Nominal rows alone keep the old columns.
        assert!(
            csv_text(&[row(None, true, "")]).starts_with(
                "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms\n"
            )
        );
    }

    #[test]
    fn reads_eval_csv_with_quoted_failures() {
        let text = "task,letter,seed,success,steps,pushes,final_coverage,failure,wall_ms\n\
            alphabet,B,3,false,720,4,0.5,\"controller error: a, b \"\"c\"\"\",12.500\n\
            push-t,,0,true,30,1,0.96,,1.000\n";
        let rows = parse_csv(text).unwrap();
        assert_eq!(rows[0].letter, Some('B'));
        assert_eq!(rows[0].failure, "controller error: a, b \"c\"");
        assert_eq!((rows[1].letter, rows[1].success), (None, true));
    }

    #[test]
    fn bad_csv_is_refused_with_the_line() {
        assert!(parse_csv("").unwrap_err().contains("empty"));
        assert!(parse_csv("a,b\n1,2\n").unwrap_err().contains("header"));
        let head = CSV_HEADER.join(",");
        let err = parse_csv(&format!("{head}\nx,BB,1,true,1,1,1,,1\n")).unwrap_err();
        assert!(err.contains("line 2") && err.contains("BB"), "{err}");
        let err = parse_csv(&format!("{head}\nx,,1,yes,1,1,1,,1\n")).unwrap_err();
        assert!(err.contains("line 2"), "{err}");
        let err = parse_csv(&format!("{head}\nx,,1,true,1,1\n")).unwrap_err();
        assert!(err.contains("line 2"), "{err}");
    }

    #[test]
    fn reads_a_folder_and_names_the_file_at_fault() {
        let dir = std::env::temp_dir().join(format!("pb-run-folder-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let err = read::<serde_json::Value>(&dir).unwrap_err();
        assert_eq!(err.file, SUMMARY_FILE);
        std::fs::write(dir.join(SUMMARY_FILE), r#"{"episodes": 1}"#).unwrap();
        let rows = vec![row(Some('C'), true, "")];
        std::fs::write(dir.join(EPISODES_FILE), csv_text(&rows)).unwrap();
        let got = read::<serde_json::Value>(&dir).unwrap();
        assert_eq!(
            (got.summary["episodes"].as_u64(), got.episodes),
            (Some(1), rows)
        );
        assert_eq!(got.final_states, None);
        std::fs::write(dir.join(FINAL_STATES_FILE), "{").unwrap();
        let err = read::<serde_json::Value>(&dir).unwrap_err();
        assert_eq!(err.file, FINAL_STATES_FILE);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
