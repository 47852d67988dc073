//! The files of `--out DIR`: `summary.json`, `episodes.csv` and `final_states.json`, each
//! written atomically, and read back by `pushbench report`.

use std::path::Path;

use anyhow::{Context, bail};
use pushbench_harness::EpisodeResult;
use serde::{Deserialize, Serialize};

use super::summary::Summary;
use crate::output::{atomic, csv};

/// The columns of `episodes.csv`.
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

/// One row of `episodes.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeRow {
    /// `push-t` or `alphabet`.
    pub task: String,
    /// The letter (None for Push-T).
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
    /// Failure reason (empty on success).
    pub failure: String,
    /// Episode wall time, ms.
    pub wall_ms: f64,
}

/// The final state of one episode (what a figure tile shows).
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

/// The `episodes.csv` rows of a run.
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
            })
            .collect(),
    }
}

/// `episodes.csv` text.
pub fn csv_text(rows: &[EpisodeRow]) -> String {
    let mut out = csv::line(&CSV_HEADER) + "\n";
    for r in rows {
        let fields = [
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
        out.push_str(&csv::line(&fields));
        out.push('\n');
    }
    out
}

/// Parses `episodes.csv` text.
pub fn parse_csv(text: &str) -> anyhow::Result<Vec<EpisodeRow>> {
    let records = csv::parse(text).map_err(anyhow::Error::msg)?;
    let Some((header, body)) = records.split_first() else {
        bail!("empty file")
    };
    if header.iter().map(String::as_str).ne(CSV_HEADER) {
        bail!("unexpected header {header:?} (expected {CSV_HEADER:?})");
    }
    body.iter()
        .enumerate()
        .map(|(i, rec)| {
            let line = i + 2;
            if rec.len() != CSV_HEADER.len() {
                bail!(
                    "line {line}: {} fields, expected {}",
                    rec.len(),
                    CSV_HEADER.len()
                );
            }
            let letter = match rec[1].as_str() {
                "" => None,
                l => Some(crate::args::parse_letter(l).with_context(|| format!("line {line}"))?),
            };
            let p = |c: usize| -> anyhow::Result<f64> {
                rec[c]
                    .parse::<f64>()
                    .with_context(|| format!("line {line}: {} = {:?}", CSV_HEADER[c], rec[c]))
            };
            let u = |c: usize| -> anyhow::Result<u64> {
                rec[c]
                    .parse::<u64>()
                    .with_context(|| format!("line {line}: {} = {:?}", CSV_HEADER[c], rec[c]))
            };
            Ok(EpisodeRow {
                task: rec[0].clone(),
                letter,
                seed: u(2)?,
                success: rec[3]
                    .parse::<bool>()
                    .with_context(|| format!("line {line}: success = {:?}", rec[3]))?,
                steps: u32::try_from(u(4)?).context("steps out of range")?,
                pushes: u32::try_from(u(5)?).context("pushes out of range")?,
                final_coverage: p(6)?,
                failure: rec[7].clone(),
                wall_ms: p(8)?,
            })
        })
        .collect()
}

/// Writes the three files into `dir` (which must exist).
pub fn write_all(
    dir: &Path,
    summary: &Summary,
    rows: &[EpisodeRow],
    states: &FinalStates,
) -> anyhow::Result<()> {
    atomic::write(&dir.join("episodes.csv"), csv_text(rows).as_bytes())?;
    atomic::write(
        &dir.join("final_states.json"),
        serde_json::to_string(states)?.as_bytes(),
    )?;
    atomic::write(
        &dir.join("summary.json"),
        (serde_json::to_string_pretty(summary)? + "\n").as_bytes(),
    )?;
    Ok(())
}

/// Reads `summary.json`, `episodes.csv` and (if present) `final_states.json` from `dir`.
pub fn read_all(dir: &Path) -> anyhow::Result<(Summary, Vec<EpisodeRow>, Option<FinalStates>)> {
    let read = |name: &str| {
        let p = dir.join(name);
        std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))
    };
    let summary: Summary =
        serde_json::from_str(&read("summary.json")?).context("parsing summary.json")?;
    let rows = parse_csv(&read("episodes.csv")?).context("parsing episodes.csv")?;
    let states = match dir.join("final_states.json").exists() {
        true => Some(
            serde_json::from_str(&read("final_states.json")?)
                .context("parsing final_states.json")?,
        ),
        false => None,
    };
    Ok((summary, rows, states))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip() {
        let rows = vec![
            EpisodeRow {
                task: "alphabet".into(),
                letter: Some('B'),
                seed: 3,
                success: false,
                steps: 720,
                pushes: 4,
                final_coverage: 0.123_456_789_012_345_6,
                failure: "controller error: external controller: malformed reply \"x, y\"".into(),
                wall_ms: 12.5,
            },
            EpisodeRow {
                task: "alphabet".into(),
                letter: None,
                seed: 4,
                success: true,
                steps: 10,
                pushes: 1,
                final_coverage: 0.95,
                failure: String::new(),
                wall_ms: 1.0,
            },
        ];
        assert_eq!(parse_csv(&csv_text(&rows)).unwrap(), rows);
        assert!(parse_csv("a,b\n").is_err());
    }
}
