//! `pushbench`: the command line of the Push-T / Push-Alphabet benchmark.
//!
//! Parses the arguments and hands them to the library ([`pushbench::cli::run`]). Errors are
//! reported ripgrep-style (`pushbench: ...` with their context chain) with exit code 2;
//! nothing is written half-way.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = pushbench::cli::Cli::parse();
    match pushbench::cli::run(cli) {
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
