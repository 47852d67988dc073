//! The files of `--out DIR`: `summary.json`, `episodes.csv` and `final_states.json`, each
//! written atomically, and read back by `pushbench report`.

use std::path::Path;

use anyhow::Context;
use pushbench_harness::run_folder::{
    self, EPISODES_FILE, FINAL_STATES_FILE, SUMMARY_FILE, csv_text,
};

pub use pushbench_harness::run_folder::{
    CSV_HEADER, EpisodeRow, FinalState, FinalStates, final_states, rows,
};

use super::summary::Summary;
use crate::output::atomic;

/// Writes the three files into `dir` (which must exist).
pub fn write_all(
    dir: &Path,
    summary: &Summary,
    rows: &[EpisodeRow],
    states: &FinalStates,
) -> anyhow::Result<()> {
    atomic::write(&dir.join(EPISODES_FILE), csv_text(rows).as_bytes())?;
    atomic::write(
        &dir.join(FINAL_STATES_FILE),
        serde_json::to_string(states)?.as_bytes(),
    )?;
    atomic::write(
        &dir.join(SUMMARY_FILE),
        (serde_json::to_string_pretty(summary)? + "\n").as_bytes(),
    )?;
    Ok(())
}

/// Reads `summary.json`, `episodes.csv` and (if present) `final_states.json` from `dir`
/// through the harness's one reader of run folders.
pub fn read_all(dir: &Path) -> anyhow::Result<(Summary, Vec<EpisodeRow>, Option<FinalStates>)> {
    let files = run_folder::read::<Summary>(dir)
        .with_context(|| format!("reading the run folder {}", dir.display()))?;
    Ok((files.summary, files.episodes, files.final_states))
}
