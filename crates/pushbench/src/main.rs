//! `pushbench`: the command line of the Push-T / Push-Alphabet benchmark.
//!
//! Errors are reported ripgrep-style (`pushbench: ...` with their context chain) with exit
//! code 2; nothing is written half-way.

mod atomic;
mod bench;
mod bitmap_font;
mod cli;
mod csv;
mod curriculum;
mod demos_cmd;
mod eval;
mod figures;
mod frames;
mod perception_cmd;
mod policy;
mod render_cmd;
mod report;
mod rollout;
mod serve_cmd;
mod soak;
mod spec_cmd;
mod task_args;
mod video;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            eprintln!("pushbench: {err:#}");
            ExitCode::from(2)
        }
    }
}

/// `pushbench ... | head` closes stdout early; that is not an error worth reporting.
fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
