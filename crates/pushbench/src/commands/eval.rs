//! `pushbench eval`: evaluates a controller and prints the paper's table (with no arguments:
//! Push-T, the best state controller, seeds 0..199).

use anyhow::bail;
use clap::Args;

use crate::args::TaskKind;
use crate::eval::selection::{self, LetterList, SeedRange};
use crate::eval::{RunArgs, Selection, evaluate, print};

/// Arguments of `pushbench eval`.
#[derive(Debug, Clone, Args)]
pub struct EvalArgs {
    /// The task.
    #[arg(long, value_enum, default_value = "push-t")]
    pub task: TaskKind,
    /// Letters of an alphabet run, comma-separated (e.g. B,C,G) [default: all 26].
    #[arg(long, value_parser = LetterList::parse)]
    pub letters: Option<LetterList>,
    /// Seeds, `A..B` with both ends included, or one seed [default: 0..199 for Push-T,
    /// 0..24 per letter for the alphabet].
    #[arg(long, value_parser = SeedRange::parse)]
    pub seeds: Option<SeedRange>,
    /// The options shared with practice and exam.
    #[command(flatten)]
    pub run: RunArgs,
}

/// What `args` selects: the task's letters (or Push-T) and the seeds, with the defaults.
pub fn selection_of(args: &EvalArgs) -> anyhow::Result<Selection> {
    let letters = match (args.task, &args.letters) {
        (TaskKind::PushT, Some(_)) => bail!("--letters only applies to --task alphabet"),
        (TaskKind::PushT, None) => None,
        (TaskKind::Alphabet, l) => Some(
            l.as_ref()
                .map_or_else(selection::all_letters, |l| l.0.clone()),
        ),
    };
    let default_seeds = if letters.is_some() {
        SeedRange { first: 0, last: 24 }
    } else {
        SeedRange {
            first: 0,
            last: 199,
        }
    };
    Ok(Selection {
        letters,
        seeds: args.seeds.unwrap_or(default_seeds),
    })
}

/// Runs `pushbench eval`.
pub fn run(args: &EvalArgs) -> anyhow::Result<()> {
    let ev = evaluate(&selection_of(args)?, &args.run)?;
    print(&ev, args.run.json)
}
