//! Perception accuracy and latency against ground truth on generated frames.
//!
//! `cargo run --release -p pushbench-control --example perception_report -- [SIZE] [SEEDS] [STEPS] [TASKS] [VIS] [NEAR_PX]`
//! (defaults: 96 px, 8 seeds, 60 steps, all tasks `T,A..Z` (or `all`), full visibility; with
//! `NEAR_PX` shapes within that many px of a rotational symmetry are compared modulo it).
use pushbench_control::perception::{AccuracyConfig, accuracy_report};
use pushbench_sim::env::Task;
use pushbench_sim::spec::Visibility;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let size: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(96);
    let seeds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(8);
    let steps: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(60);
    let mut cfg = AccuracyConfig::all_tasks(size, seeds, steps);
    if let Some(list) = args.get(4).filter(|s| *s != "all") {
        cfg.tasks = list
            .split(',')
            .map(|t| match t {
                "T" | "push-t" => Task::PushT,
                l => Task::Alphabet(l.chars().next().unwrap_or('A')),
            })
            .collect();
    }
    if let Some(v) = args.get(5) {
        cfg.visibility = Visibility::parse(v).unwrap_or(Visibility::Full);
    }
    if let Some(px) = args.get(6).and_then(|s| s.parse().ok()) {
        cfg.near_symmetry_px = px;
    }
    match accuracy_report(&cfg) {
        Ok(r) => print!("{}", r.markdown()),
        Err(e) => {
            eprintln!("perception report failed: {e}");
            std::process::exit(1);
        }
    }
}
