//! `pushbench report DIR`: redraws the figures of an `eval --out DIR` run from its files
//! (`summary.json`, `episodes.csv`, `final_states.json`) and prints its table again.

use std::path::PathBuf;

use clap::Args;

use crate::eval::{self, files, table};

/// Arguments of `pushbench report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A folder written by `pushbench eval --out DIR`.
    pub dir: PathBuf,
}

/// Redraws the figures and prints the table.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    let (summary, rows, states) = files::read_all(&args.dir)?;
    let mut warnings = Vec::new();
    let tiles = match &states {
        Some(s) => eval::tiles_of(&rows, s),
        None => Vec::new(),
    };
    let written = eval::write_figures(&args.dir, &summary, &tiles, &mut warnings)?;
    for w in &warnings {
        eprintln!("pushbench: warning: {w}");
    }
    print!("{}", table::render(&summary));
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}
