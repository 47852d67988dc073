//! One module per subcommand: its arguments (clap) and its `run`. Each parses and checks
//! its options, calls the library ([`crate::eval`], `pushbench_harness`, `pushbench_demos`,
//! the simulator) and prints its result.

pub mod arm;
pub mod bench;
pub mod curriculum;
pub mod demos;
pub mod eval;
pub mod perception;
pub mod policy;
pub mod render;
pub mod report;
pub mod results;
pub mod rollout;
pub mod serve;
pub mod soak;
pub mod spec;
pub mod sweep;
