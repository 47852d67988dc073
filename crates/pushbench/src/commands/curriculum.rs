//! The curriculum of the paper's self-learning loop: quick `practice` runs on the letters a
//! controller struggles with, full `exam`s on all 26, each appended as one JSON line to a
//! history file, and `history --plot` to draw success over runs.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use serde::{Deserialize, Serialize};

use crate::eval::selection::{LetterList, SeedRange, all_letters};
use crate::eval::{Evaluation, RunArgs, Selection, evaluate, print};
use crate::figures::history_chart;

/// Default history file, in the current folder.
pub const DEFAULT_HISTORY: &str = "pushbench-history.jsonl";

/// First seed of every practice run: practice episodes use seeds `PRACTICE_FIRST_SEED..`,
/// exams `0..N-1` with N at most this, so a curriculum never practises on exam episodes.
pub const PRACTICE_FIRST_SEED: u64 = 1_000_000;

/// Most episodes per letter of a practice or exam run (keeps the two seed ranges apart).
pub const MAX_EPISODES_PER_LETTER: u64 = PRACTICE_FIRST_SEED;

/// Arguments of `pushbench practice`.
#[derive(Debug, Args)]
pub struct PracticeArgs {
    /// The letters to practise, comma-separated (e.g. B,C,G).
    #[arg(long, value_parser = LetterList::parse, required = true)]
    pub letters: LetterList,
    /// Episodes per letter, on seeds 1000000..1000000+N-1: disjoint from every exam's 0..N-1
    /// (at most 1000000).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=MAX_EPISODES_PER_LETTER))]
    pub episodes: u64,
    /// History file to append the run to.
    #[arg(long, default_value = DEFAULT_HISTORY)]
    pub history: PathBuf,
    /// The options shared with eval.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Arguments of `pushbench exam`.
#[derive(Debug, Args)]
pub struct ExamArgs {
    /// Episodes per letter (seeds 0..N-1, at most 1000000), on all 26 letters.
    #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u64).range(1..=MAX_EPISODES_PER_LETTER))]
    pub episodes: u64,
    /// History file to append the run to.
    #[arg(long, default_value = DEFAULT_HISTORY)]
    pub history: PathBuf,
    /// The options shared with eval.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Arguments of `pushbench history`.
#[derive(Debug, Args)]
pub struct HistoryArgs {
    /// The history file.
    #[arg(long, default_value = DEFAULT_HISTORY)]
    pub history: PathBuf,
    /// Draw success over runs into this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// One line of the history file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// When the run finished, UTC, RFC 3339.
    pub time: String,
    /// `practice` or `exam`.
    pub kind: String,
    /// The controller name.
    pub controller: String,
    /// `git rev-parse --short HEAD` of the current folder, if it is a repository.
    pub git_rev: Option<String>,
    /// The letters run.
    pub letters: Vec<String>,
    /// Episodes per letter.
    pub episodes_per_letter: u64,
    /// Episodes in all.
    pub episodes: usize,
    /// Share of successful episodes, [0, 1].
    pub success_rate: Option<f64>,
    /// Mean final coverage, [0, 1].
    pub mean_coverage: Option<f64>,
    /// Mean steps of successful episodes.
    pub mean_steps: Option<f64>,
    /// Mean pushes of successful episodes.
    pub mean_pushes: Option<f64>,
    /// Success rate per letter, [0, 1].
    pub by_letter: std::collections::BTreeMap<String, Option<f64>>,
    /// Figures and files written (with --out).
    pub figures: Vec<String>,
}

/// The short git revision of the current folder, if any.
fn git_rev() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    let rev = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (out.status.success() && !rev.is_empty()).then_some(rev)
}

/// Now, UTC, as RFC 3339 (`2026-05-01T12:34:56Z`), without a date crate.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    rfc3339(secs)
}

/// Seconds since the Unix epoch as RFC 3339 UTC (Howard Hinnant's civil-from-days).
pub fn rfc3339(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

fn record(kind: &str, ev: &Evaluation, episodes_per_letter: u64) -> Record {
    let s = &ev.summary;
    Record {
        time: utc_now(),
        kind: kind.to_string(),
        controller: s.config.controller.clone(),
        git_rev: git_rev(),
        letters: s.config.letters.clone(),
        episodes_per_letter,
        episodes: s.episodes,
        success_rate: s.success_rate,
        mean_coverage: s.mean_coverage,
        mean_steps: s.mean_steps,
        mean_pushes: s.mean_pushes,
        by_letter: s
            .by_letter
            .iter()
            .map(|(l, m)| (l.clone(), m.success_rate))
            .collect(),
        figures: ev.written.iter().map(|p| p.display().to_string()).collect(),
    }
}

/// Appends one record as one line (a single write, so concurrent appends do not interleave).
pub fn append(path: &Path, rec: &Record) -> anyhow::Result<()> {
    let line = serde_json::to_string(rec)? + "\n";
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .with_context(|| format!("opening {}", path.display()))?;
    f.write_all(line.as_bytes())
        .with_context(|| format!("appending to {}", path.display()))
}

/// Reads every record of a history file.
pub fn read(path: &Path) -> anyhow::Result<Vec<Record>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).with_context(|| format!("{}: line {}", path.display(), i + 1))
        })
        .collect()
}

fn run_and_record(
    kind: &str,
    letters: Vec<char>,
    seeds: SeedRange,
    history: &Path,
    run: &RunArgs,
) -> anyhow::Result<()> {
    let episodes = seeds.count();
    let ev = evaluate(
        &Selection {
            letters: Some(letters),
            seeds,
        },
        run,
    )?;
    let rec = record(kind, &ev, episodes);
    append(history, &rec)?;
    print(&ev, run.json)?;
    if !run.json {
        println!("appended the {kind} to {}", history.display());
    }
    Ok(())
}

/// Runs `pushbench practice`.
pub fn practice(args: &PracticeArgs) -> anyhow::Result<()> {
    let seeds = SeedRange::starting_at(PRACTICE_FIRST_SEED, args.episodes)
        .context("--episodes must be at least 1")?;
    run_and_record(
        "practice",
        args.letters.0.clone(),
        seeds,
        &args.history,
        &args.run,
    )
}

/// Runs `pushbench exam`.
pub fn exam(args: &ExamArgs) -> anyhow::Result<()> {
    let seeds = SeedRange::first_n(args.episodes).context("--episodes must be at least 1")?;
    run_and_record("exam", all_letters(), seeds, &args.history, &args.run)
}

/// Runs `pushbench history`: lists the runs, and plots them with `--plot`.
pub fn history(args: &HistoryArgs) -> anyhow::Result<()> {
    let records = read(&args.history)?;
    if records.is_empty() {
        bail!(
            "{} has no runs yet (run `pushbench practice` or `pushbench exam`)",
            args.history.display()
        );
    }
    println!("| # | time | kind | controller | rev | letters | episodes | success |");
    println!("|--:|------|------|------------|-----|---------|---------:|--------:|");
    for (i, r) in records.iter().enumerate() {
        let letters = if r.kind == "exam" {
            format!("all {}", r.letters.len())
        } else {
            r.letters.join(" ")
        };
        let success = r
            .success_rate
            .map_or("-".into(), |v| format!("{:.1}%", 100.0 * v));
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            i + 1,
            r.time,
            r.kind,
            r.controller,
            r.git_rev.as_deref().unwrap_or("-"),
            letters,
            r.episodes,
            success
        );
    }
    if let Some(plot) = &args.plot {
        let points: Vec<history_chart::Point> = records
            .iter()
            .map(|r| history_chart::Point {
                exam: r.kind == "exam",
                success_rate: r.success_rate.unwrap_or(0.0),
                letters: r.letters.clone(),
            })
            .collect();
        history_chart::draw(plot, "Curriculum: success over runs", &points)?;
        println!("wrote {}", plot.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_dates() {
        assert_eq!(rfc3339(0), "1970-01-01T00:00:00Z");
        assert_eq!(rfc3339(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(rfc3339(1_700_000_000), "2023-11-14T22:13:20Z");
    }
}
