//! `cargo run --release -p pushbench-arms --example arm_bench -- [STEPS]`: the arms bench.

use pushbench_arms::robot::Robot;
use pushbench_sim::env::Task;

fn main() {
    let steps: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000);
    for robot in Robot::ALL {
        let b = pushbench_arms::bench::run(robot, Task::PushT, steps, 500).expect("bench");
        println!("{}", serde_json::to_string(&b).expect("json"));
    }
}
