//! `pushbench results`: re-runs every row of the README's results table and prints the
//! table in the README's format, so the published figures are reproducible by one command
//! (`scripts/results.sh`).
//!
//! Each row is its command line, parsed by the same parser as the command line itself: the
//! `eval` rows run in this process; the rows on the real gym_pusht run
//! `tools/run_on_gym_pusht.py` with a Python that has gym_pusht 0.1.8, and are printed as
//! skipped (with the reason) when there is none. The paper's figures, in brackets, are the
//! README's.

use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

use anyhow::{Context, bail};
use clap::{Args, Parser};
use serde::Deserialize;

use crate::cli::{self, Cli};
use crate::commands::eval::selection_of;
use crate::eval::evaluate;
use Source::{GymPusht, Pushbench};

/// Arguments of `pushbench results`.
#[derive(Debug, Args)]
pub struct ResultsArgs {
    /// Only the rows whose label, controller or command contains this text (e.g. `vision`).
    #[arg(long)]
    pub only: Option<String>,
    /// Worker threads of every run [default: available cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// Python with gym_pusht 0.1.8, shapely and OpenCV, for the rows on the real gym_pusht
    /// [default: $GYM_PUSHT_PYTHON, else python3].
    #[arg(long)]
    pub python: Option<String>,
    /// The script that drives the real gym_pusht.
    #[arg(long, default_value = "tools/run_on_gym_pusht.py")]
    pub gym_script: PathBuf,
    /// Print each row's command instead of running it.
    #[arg(long)]
    pub list: bool,
}

/// How a row is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// `pushbench ARGS` (an `eval` command line).
    Pushbench(&'static str),
    /// `tools/run_on_gym_pusht.py ARGS` on the real gym_pusht.
    GymPusht(&'static str),
}

/// One row of the README's results table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Row {
    /// The first cell: task and input.
    label: &'static str,
    /// The controller cell, as the README writes it.
    controller: &'static str,
    /// The paper's success, mean steps, mean pushes and coverage (printed in brackets).
    paper: Option<[&'static str; 4]>,
    /// The command that measures the row.
    source: Source,
}

const fn row(
    label: &'static str,
    controller: &'static str,
    paper: Option<[&'static str; 4]>,
    source: Source,
) -> Row {
    Row {
        label,
        controller,
        paper,
        source,
    }
}

/// The README's results table, row by row, with the command behind each.
const ROWS: [Row; 33] = [
    row(
        "Push-T, state",
        "`contact`",
        Some(["100.0%", "120.1", "3.72", "96.8%"]),
        Pushbench("eval --controller contact"),
    ),
    row(
        "Push-T, state, on the real gym_pusht (`tools/run_on_gym_pusht.py`)",
        "`contact`",
        None,
        GymPusht("--controller contact --seeds 0..199"),
    ),
    row(
        "Push-T, state, seeds 1000..2999",
        "`contact`",
        None,
        Pushbench("eval --controller contact --seeds 1000..2999"),
    ),
    row(
        "Push-T, vision 96×96",
        "`contact`",
        Some(["97.2%", "170.4", "4.76", "94.2%"]),
        Pushbench("eval --controller contact --obs vision"),
    ),
    row(
        "Push-T, vision from the real gym_pusht's 96×96 frames",
        "`contact`",
        None,
        GymPusht("--controller contact --obs pixels --seeds 0..199"),
    ),
    row(
        "Push-T, vision 512×512",
        "`contact`",
        None,
        Pushbench("eval --controller contact --obs vision --camera-size 512"),
    ),
    row(
        "Push-Alphabet, state",
        "`mpc`",
        Some(["99.4%", "248.7", "5.15", "90.9%"]),
        Pushbench("eval --task alphabet --controller mpc"),
    ),
    row(
        "Push-Alphabet, state, seeds 100..124",
        "`mpc`",
        None,
        Pushbench("eval --task alphabet --controller mpc --seeds 100..124"),
    ),
    row(
        "Push-Alphabet, state, randomized goals",
        "`mpc`",
        None,
        Pushbench("eval --task alphabet --controller mpc --random-goal"),
    ),
    row(
        "Push-Alphabet, vision 96×96",
        "`mpc`",
        Some(["99.2%", "269.7", "5.36", "90.9%"]),
        Pushbench("eval --task alphabet --controller mpc --obs vision"),
    ),
    row(
        "Push-Alphabet, vision 512×512",
        "`mpc`",
        None,
        Pushbench("eval --task alphabet --controller mpc --obs vision --camera-size 512"),
    ),
    row(
        "Push-T, vision 96×96, blind (shape recovered from the frames)",
        "`contact`",
        None,
        Pushbench("eval --controller contact --obs vision --visibility blind"),
    ),
    row(
        "Push-Alphabet, vision 96×96, blind",
        "`mpc`",
        None,
        Pushbench("eval --task alphabet --controller mpc --obs vision --visibility blind"),
    ),
    row(
        "Push-T, state",
        "`mpc`",
        None,
        Pushbench("eval --controller mpc"),
    ),
    row(
        "Push-Alphabet, state",
        "`dubins` (direct adapter)",
        Some(["90.2%", "291.9", "11.00", "83.8%"]),
        Pushbench("eval --task alphabet --controller dubins"),
    ),
    row(
        "Push-Alphabet, state",
        "`dubins-refined`",
        Some(["97.2%", "293.8", "12.15", "90.3%"]),
        Pushbench("eval --task alphabet --controller dubins-refined"),
    ),
    row(
        "Push-T, state, perturbed worlds (docs/perturbed.md)",
        "`contact`",
        None,
        Pushbench("eval --controller contact --world perturbed"),
    ),
    row(
        "Push-T, state, perturbed worlds, visibility shape",
        "`contact`",
        None,
        Pushbench("eval --controller contact --world perturbed --visibility shape"),
    ),
    row(
        "Push-Alphabet, state, perturbed worlds",
        "`mpc`",
        None,
        Pushbench("eval --task alphabet --controller mpc --world perturbed"),
    ),
    row(
        "Push-Alphabet, state, perturbed worlds, visibility shape",
        "`mpc`",
        None,
        Pushbench("eval --task alphabet --controller mpc --world perturbed --visibility shape"),
    ),
    row(
        "Franka Panda, Push-Alphabet, state",
        "`mpc`",
        Some(["99.2%", "477.0", "4.10", "90.3%"]),
        Pushbench("eval --embodiment franka --task alphabet --controller mpc"),
    ),
    row(
        "Franka Panda, Push-Alphabet, state, seeds 100..124",
        "`mpc`",
        None,
        Pushbench("eval --embodiment franka --task alphabet --controller mpc --seeds 100..124"),
    ),
    row(
        "UR5e, Push-Alphabet, state",
        "`mpc`",
        None,
        Pushbench("eval --embodiment ur5e --task alphabet --controller mpc"),
    ),
    row(
        "UR5e, Push-Alphabet, state, seeds 100..124",
        "`mpc`",
        None,
        Pushbench("eval --embodiment ur5e --task alphabet --controller mpc --seeds 100..124"),
    ),
    row(
        "Franka Panda, Push-T, state",
        "`contact`",
        None,
        Pushbench("eval --embodiment franka --controller contact"),
    ),
    row(
        "UR5e, Push-T, state",
        "`contact`",
        None,
        Pushbench("eval --embodiment ur5e --controller contact"),
    ),
    row(
        "Franka Panda, Push-Alphabet, vision 96×96 (the arm's camera), randomized goals",
        "`mpc`",
        Some(["89.8%", "668.1", "5.78", "83.4%"]),
        Pushbench(
            "eval --embodiment franka --task alphabet --controller mpc --obs vision --random-goal",
        ),
    ),
    row(
        "UR5e, Push-Alphabet, vision 96×96 (the arm's camera), randomized goals",
        "`mpc`",
        Some(["98.5%", "545.8", "5.06", "90.0%"]),
        Pushbench(
            "eval --embodiment ur5e --task alphabet --controller mpc --obs vision --random-goal",
        ),
    ),
    row(
        "Franka Panda, Push-T, vision 96×96 (the arm's camera)",
        "`contact`",
        None,
        Pushbench("eval --embodiment franka --controller contact --obs vision"),
    ),
    row(
        "Franka Panda, Push-T, vision 96×96 (the arm's camera), seeds 200..399",
        "`contact`",
        None,
        Pushbench("eval --embodiment franka --controller contact --obs vision --seeds 200..399"),
    ),
    row(
        "UR5e, Push-T, vision 96×96 (the arm's camera)",
        "`contact`",
        None,
        Pushbench("eval --embodiment ur5e --controller contact --obs vision"),
    ),
    row(
        "Franka Panda, Push-Alphabet, vision 96×96 (the arm's camera)",
        "`mpc`",
        None,
        Pushbench("eval --embodiment franka --task alphabet --controller mpc --obs vision"),
    ),
    row(
        "UR5e, Push-Alphabet, vision 96×96 (the arm's camera)",
        "`mpc`",
        None,
        Pushbench("eval --embodiment ur5e --task alphabet --controller mpc --obs vision"),
    ),
];

/// The table's header and rule, as in the README.
const HEADER: &str = "| task, input | controller | episodes | success | mean steps | mean pushes | coverage |\n|---|---|---:|---:|---:|---:|---:|";

/// The figures a row shows (the first keys of both `pushbench eval --json` and
/// `run_on_gym_pusht.py --json`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
struct Figures {
    episodes: usize,
    success_rate: Option<f64>,
    mean_steps: Option<f64>,
    mean_pushes: Option<f64>,
    mean_coverage: Option<f64>,
}

impl Row {
    /// The row's command as a reader would type it.
    fn command(&self) -> String {
        match self.source {
            Pushbench(args) => format!("pushbench {args}"),
            GymPusht(args) => format!("python tools/run_on_gym_pusht.py {args}"),
        }
    }

    /// The table row with measured figures (the paper's in brackets where it has them).
    fn render(&self, f: &Figures) -> String {
        let pct = |v: Option<f64>| v.map_or("-".into(), |v| format!("{:.1}%", 100.0 * v));
        let num = |v: Option<f64>, d: usize| v.map_or("-".into(), |v| format!("{v:.d$}"));
        let mut cells = [
            pct(f.success_rate),
            num(f.mean_steps, 1),
            num(f.mean_pushes, 2),
            pct(f.mean_coverage),
        ];
        if let Some(paper) = self.paper {
            for (c, p) in cells.iter_mut().zip(paper) {
                c.push_str(&format!(" [{p}]"));
            }
        }
        format!(
            "| {} | {} | {} | {} |",
            self.label,
            self.controller,
            f.episodes,
            cells.join(" | ")
        )
    }

    /// The table row of a row that could not be measured here.
    fn skipped(&self, why: &str) -> String {
        format!(
            "| {} | {} | - | skipped: {why} | - | - | - |",
            self.label, self.controller
        )
    }
}

/// Runs an `eval` command line in this process.
fn run_pushbench(args: &str, jobs: Option<u32>) -> anyhow::Result<Figures> {
    let cli = Cli::try_parse_from(std::iter::once("pushbench").chain(args.split_whitespace()))
        .with_context(|| format!("parsing `pushbench {args}`"))?;
    let cli::Command::Eval(mut eval) = cli.command else {
        bail!("`pushbench {args}` is not an eval command");
    };
    if jobs.is_some() {
        eval.run.jobs = jobs;
    }
    let ev = evaluate(&selection_of(&eval)?, &eval.run)?;
    for w in &ev.warnings {
        eprintln!("pushbench: warning: {w}");
    }
    let s = ev.summary;
    Ok(Figures {
        episodes: s.episodes,
        success_rate: s.success_rate,
        mean_steps: s.mean_steps,
        mean_pushes: s.mean_pushes,
        mean_coverage: s.mean_coverage,
    })
}

/// Runs `run_on_gym_pusht.py` with `python`; Err(why) when it cannot run here.
fn run_gym_pusht(args: &str, python: &str, script: &PathBuf) -> Result<Figures, String> {
    if !script.is_file() {
        return Err(format!(
            "{} not found (run from the repository root)",
            script.display()
        ));
    }
    let probe = Command::new(python)
        .args(["-c", "import gym_pusht, shapely, cv2"])
        .output()
        .map_err(|e| format!("no Python with gym_pusht ({python}: {e}; set GYM_PUSHT_PYTHON)"))?;
    if !probe.status.success() {
        return Err(format!(
            "no Python with gym_pusht ({python} cannot import gym_pusht, shapely and cv2; set GYM_PUSHT_PYTHON)"
        ));
    }
    let exe = std::env::current_exe().map_err(|e| format!("locating pushbench: {e}"))?;
    let out = Command::new(python)
        .arg(script)
        .args(args.split_whitespace())
        .arg("--json")
        .arg("--pushbench")
        .arg(&exe)
        .output()
        .map_err(|e| format!("running {}: {e}", script.display()))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or("no output").trim().to_string();
        return Err(format!("{} failed: {last}", script.display()));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(text.trim()).map_err(|e| format!("reading its JSON summary: {e}"))
}

/// Runs (or lists) the rows and prints the table.
pub fn run(args: &ResultsArgs) -> anyhow::Result<()> {
    let rows: Vec<&Row> = ROWS
        .iter()
        .filter(|r| {
            args.only.as_deref().is_none_or(|o| {
                r.label.contains(o) || r.controller.contains(o) || r.command().contains(o)
            })
        })
        .collect();
    if rows.is_empty() {
        bail!(
            "--only {:?} matches no row",
            args.only.as_deref().unwrap_or("")
        );
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.list {
        for r in &rows {
            writeln!(out, "{}  # {}, {}", r.command(), r.label, r.controller)?;
        }
        return Ok(());
    }
    let python = args
        .python
        .clone()
        .or_else(|| std::env::var("GYM_PUSHT_PYTHON").ok())
        .unwrap_or_else(|| "python3".into());
    writeln!(out, "{HEADER}")?;
    out.flush()?;
    for r in rows {
        eprintln!("pushbench results: {}", r.command());
        let line = match r.source {
            Pushbench(a) => r.render(&run_pushbench(a, args.jobs).context(r.command())?),
            GymPusht(a) => match run_gym_pusht(a, &python, &args.gym_script) {
                Ok(f) => r.render(&f),
                Err(why) => r.skipped(&why),
            },
        };
        writeln!(out, "{line}")?;
        out.flush()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row's command parses as the command line it claims to be.
    #[test]
    fn every_row_command_parses() {
        for r in &ROWS {
            if let Pushbench(a) = r.source {
                let cli =
                    Cli::try_parse_from(std::iter::once("pushbench").chain(a.split_whitespace()))
                        .unwrap_or_else(|e| panic!("{a}: {e}"));
                assert!(matches!(cli.command, cli::Command::Eval(_)), "{a}");
            }
        }
    }

    #[test]
    fn rows_print_in_the_readme_format() {
        let f = Figures {
            episodes: 200,
            success_rate: Some(1.0),
            mean_steps: Some(36.79),
            mean_pushes: Some(1.245),
            mean_coverage: Some(0.97543),
        };
        assert_eq!(
            ROWS[0].render(&f),
            "| Push-T, state | `contact` | 200 | 100.0% [100.0%] | 36.8 [120.1] | 1.25 [3.72] | 97.5% [96.8%] |"
        );
        assert_eq!(
            ROWS[2].render(&f),
            "| Push-T, state, seeds 1000..2999 | `contact` | 200 | 100.0% | 36.8 | 1.25 | 97.5% |"
        );
        assert!(ROWS[1].skipped("why").contains("skipped: why"));
    }
}
