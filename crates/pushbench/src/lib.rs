//! The library behind the `pushbench` command line.
//!
//! Depends on every library crate of the workspace; holds no physics, no controller and no
//! episode loop of its own.
//!
//! Module map: [`cli`] (the argument parser and dispatch), [`commands`] (one module per
//! subcommand), [`args`] (options several commands share), [`eval`] (runs a benchmark through
//! the harness's episode runner and reports the paper's metrics), [`figures`] (the pictures
//! of a run), [`output`] (every file format pushbench writes: PNG, GIF, CSV, atomic writes,
//! and the two fonts it draws text with). Episodes themselves run in `pushbench_harness`.

#![warn(missing_docs)]

pub mod args;
pub mod cli;
pub mod commands;
pub mod eval;
pub mod figures;
pub mod output;
