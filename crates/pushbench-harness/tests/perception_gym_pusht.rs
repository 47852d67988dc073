//! Perception on gym_pusht's own 96×96 pixel observations (recorded from gym_pusht 0.1.8 with
//! the true state; see docs/vision.md for the recording script).

use pushbench_control::perception::Perception;
use pushbench_control::perception::template::ShapeTemplate;
use pushbench_harness::perception::pose_error;
use pushbench_sim::env::Task;
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};
use serde_json::Value;

fn fixture(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/perception")
        .join(name)
}

#[test]
fn reads_gym_pusht_frames() {
    let meta: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("gym_pusht_96.json")).unwrap())
            .unwrap();
    let raw = std::fs::read(fixture("gym_pusht_96.rgb")).unwrap();
    let (w, h) = (96usize, 96usize);
    let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
    let template = ShapeTemplate::from_spec(&spec).unwrap();
    let mut perception = Perception::new();
    let mut last_seed = None;
    let frames = meta["frames"].as_array().unwrap();
    assert!(frames.len() >= 4);
    for (k, f) in frames.iter().enumerate() {
        let seed = f["seed"].as_u64().unwrap();
        if last_seed != Some(seed) {
            perception.reset(&spec).unwrap();
            last_seed = Some(seed);
        }
        let state: Vec<f64> = f["state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let data = raw[k * w * h * 3..(k + 1) * w * h * 3].to_vec();
        let frame = Rgb8Image::from_raw(w, h, data).unwrap();
        let est = perception.observe(&frame).unwrap();
        let (dp, da) = pose_error(&template, est.block_pose, [state[2], state[3], state[4]]);
        let dpu = (est.state[0] - state[0]).hypot(est.state[1] - state[1]);
        println!(
            "seed {seed} step {}: block {dp:.2} px {da:.2}°, pusher {dpu:.2} px",
            f["step"]
        );
        assert!(
            dp < 2.0 && da < 1.5,
            "seed {seed}: block off by {dp:.2} px, {da:.2}°"
        );
        assert!(dpu < 1.5, "seed {seed}: pusher off by {dpu:.2} px");
    }
}
