//! Renders a frame of each arm after a reset: `cargo run --release -p pushbench-arms
//! --example arm_frame -- OUT_DIR [SIZE] [SEED]`.

use pushbench_arms::env::{ArmEnv, ArmEnvConfig};
use pushbench_arms::robot::Robot;
use pushbench_sim::env::Task;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = args.get(1).map(String::as_str).unwrap_or("out");
    let size: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(480);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
    std::fs::create_dir_all(out).expect("output folder");
    for robot in Robot::ALL {
        let mut env = ArmEnv::new(ArmEnvConfig::benchmark(robot, Task::PushT)).expect("env");
        env.reset(Some(seed)).expect("reset");
        for (view, img) in [
            ("camera", env.render(size)),
            ("overview", env.render_overview(size)),
        ] {
            let path = format!("{out}/{}_{view}_{size}.png", robot.name());
            image::save_buffer(
                &path,
                img.as_raw(),
                size as u32,
                size as u32,
                image::ColorType::Rgb8,
            )
            .expect("write png");
            println!("{path}");
        }
    }
}
