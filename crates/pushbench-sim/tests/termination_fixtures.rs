//! Termination against gym_pusht 0.1.8: successful episodes recorded from the real env
//! (`tools/record_termination_fixture.py`) end on the same step here, with the same
//! observations, rewards and coverage on every step before it.

use pushbench_sim::env::{Env, EnvConfig, Task};
use serde_json::Value;

fn fs(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn successful_episodes_terminate_on_gym_pushts_step() {
    let path = format!(
        "{}/../../fixtures/terminations.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let data: Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("json");
    let episodes = data["episodes"].as_array().expect("episodes");
    assert!(
        episodes.len() >= 10,
        "the fixture holds successful episodes"
    );
    let mut env = Env::new(EnvConfig {
        task: Task::PushT,
        random_goal: false,
        max_steps: None,
    })
    .unwrap();
    for ep in episodes {
        let seed = ep["seed"].as_u64().unwrap();
        env.reset(Some(seed));
        let steps = ep["steps"].as_array().unwrap();
        let actions = ep["actions"].as_array().unwrap();
        assert_eq!(steps.len(), actions.len());
        for (k, (a, snap)) in actions.iter().zip(steps).enumerate() {
            let a = fs(a);
            let step = env.step([a[0], a[1]]).unwrap();
            assert_eq!(step.obs.to_vec(), fs(&snap["obs"]), "seed {seed} step {k}");
            let coverage = snap["coverage"].as_f64().unwrap();
            assert!(
                (step.info.coverage - coverage).abs() <= 1e-9,
                "seed {seed} step {k}: coverage {} vs {coverage}",
                step.info.coverage
            );
            let reward = snap["reward"].as_f64().unwrap();
            assert!((step.reward - reward).abs() <= 1e-9, "seed {seed} step {k}");
            let last = k + 1 == steps.len();
            assert!(
                snap["terminated"].as_bool().unwrap() == last,
                "fixture shape"
            );
            assert_eq!(
                step.terminated, last,
                "seed {seed}: termination at step {k}"
            );
            assert_eq!(
                step.info.is_success, last,
                "seed {seed}: success at step {k}"
            );
        }
    }
}
