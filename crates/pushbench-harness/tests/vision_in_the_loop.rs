//! The vision controller in the loop with the harness's goal-seeking scripted controller:
//! pixels in, the estimate fed to the inner controller, the shape recovered under `blind`.

use pushbench_control::vision::wrap;
use pushbench_control::{ControlError, Controller, Observation};
use pushbench_harness::perception::ScriptedController;
use pushbench_planar::polygon::signed_area;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

fn spec_at(task: Task, visibility: Visibility, seed: u64) -> (Env, TaskSpec) {
    let config = EnvConfig::benchmark(task);
    let mut env = Env::new(config.clone()).unwrap();
    env.reset(Some(seed));
    let spec = TaskSpec::new(&config, env.goal(), visibility).unwrap();
    (env, spec)
}

/// The vision controller takes pixels only and feeds the inner controller the estimate.
#[test]
fn vision_controller_in_the_loop() {
    let (mut env, spec) = spec_at(Task::PushT, Visibility::Full, 4);
    let mut c = wrap(Box::new(ScriptedController::toward_goal(0)));
    c.reset(&spec).unwrap();
    assert!(matches!(
        c.act(&Observation::State(env.obs())),
        Err(ControlError::WrongObservation(_))
    ));
    // Distance of the T's area centroid (0, 40.7 in the body frame) from the goal's.
    let centroid = |p: [f64; 3]| {
        let (s, c) = p[2].sin_cos();
        [p[0] - s * 40.71, p[1] + c * 40.71]
    };
    let goal = centroid(env.goal());
    let dist = |o: [f64; 5]| {
        let c = centroid([o[2], o[3], o[4]]);
        (c[0] - goal[0]).hypot(c[1] - goal[1])
    };
    let d0 = dist(env.obs());
    let mut worst: f64 = 0.0;
    for _ in 0..60 {
        let frame = env.render(96, false);
        let a = c.act(&Observation::Pixels(frame)).unwrap();
        let est = c.last_estimate().unwrap().state;
        let truth = env.obs();
        worst = worst.max((est[2] - truth[2]).hypot(est[3] - truth[3]));
        assert!((0.0..std::f64::consts::TAU).contains(&est[4]));
        env.step(a).unwrap();
    }
    let d1 = dist(env.obs());
    assert!(worst < 3.0, "perceived block off by {worst:.2} px");
    assert!(
        d1 < 0.5 * d0,
        "the block did not get closer to the goal ({d0:.1} -> {d1:.1})"
    );
}

#[test]
fn blind_inner_controller_gets_a_shape_spec() {
    let (mut env, spec) = spec_at(Task::PushT, Visibility::Blind, 3);
    assert!(spec.shape.is_none());
    let mut c = wrap(Box::new(ScriptedController::toward_goal(0)));
    c.reset(&spec).unwrap();
    assert!(
        c.inner_spec().unwrap().is_none(),
        "no shape before the first frame"
    );
    c.act(&Observation::Pixels(env.render(96, false))).unwrap();
    let inner = c.inner_spec().unwrap().unwrap();
    assert_eq!(inner.visibility, Visibility::Shape);
    let shape = inner.shape.unwrap();
    assert!(
        shape.exterior.len() <= 16,
        "{} vertices",
        shape.exterior.len()
    );
    let area = signed_area(&shape.exterior).abs();
    let pieces: f64 = shape.pieces.iter().map(|p| signed_area(p).abs()).sum();
    assert!((area - 6300.0).abs() < 300.0, "area {area}");
    assert!((pieces - area).abs() < 1.0, "pieces {pieces} vs {area}");
    assert!(shape.pieces.len() <= 6, "{} pieces", shape.pieces.len());
    let r = inner.pusher_radius.unwrap();
    assert!((r - 15.0).abs() < 1.0, "pusher radius {r}");
}

/// Push-T seed 128 starts with the pusher across the T's stem, cutting the painted block in
/// two: both pieces count (the first recovery used to keep the bar and a third of the stem,
/// area 5,078 of 6,300 px², and the episode failed).
#[test]
fn a_block_cut_in_two_by_the_pusher_is_recovered_whole() {
    let (mut env, spec) = spec_at(Task::PushT, Visibility::Blind, 128);
    let mut c = wrap(Box::new(ScriptedController::toward_goal(0)));
    c.reset(&spec).unwrap();
    c.act(&Observation::Pixels(env.render(96, false))).unwrap();
    let shape = c.inner_spec().unwrap().unwrap().shape.unwrap();
    let area = signed_area(&shape.exterior).abs();
    assert!((area - 6300.0).abs() < 200.0, "area {area}");
    let far = shape.exterior.iter().map(|v| v[1]).fold(f64::MIN, f64::max);
    assert!(
        (far - 120.0).abs() < 3.0,
        "stem ends at y = {far} (truth 120)"
    );
}
