//! Episode-level tests of the `contact` controller: it solves Push-T from the state, is
//! deterministic, works with visibility `shape`, refuses `blind`, and rejects odd input.

use pushbench_control::contact::{self, ContactController};
use pushbench_control::{ControlError, Controller, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

/// Runs one episode; returns (success, steps, actions).
fn episode(seed: u64, visibility: Visibility) -> (bool, u32, Vec<[f64; 2]>) {
    let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
    let (mut obs, _) = env.reset(Some(seed));
    let spec = TaskSpec::new(env.config(), env.goal(), visibility).unwrap();
    let mut ctrl = contact::new();
    ctrl.reset(&spec).unwrap();
    let mut actions = Vec::new();
    loop {
        let a = ctrl.act(&Observation::State(obs)).unwrap();
        actions.push(a);
        let st = env.step(a).unwrap();
        obs = st.obs;
        if st.terminated || st.truncated {
            return (st.terminated, env.steps(), actions);
        }
    }
}

#[test]
fn solves_seeds_from_state() {
    for seed in [0, 1, 2, 3, 4] {
        let (ok, steps, _) = episode(seed, Visibility::Full);
        assert!(ok, "seed {seed} not solved in {steps} steps");
        assert!(steps < 300);
    }
}

#[test]
fn solves_wall_and_overlap_starts() {
    // 1: block jammed against the bottom wall; 8: near a wall with no single-push plan at
    // first (recovery); 96: the pusher starts inside the block; 172: drifts into a corner.
    for seed in [1, 8, 96, 172] {
        let (ok, steps, _) = episode(seed, Visibility::Full);
        assert!(ok, "seed {seed} not solved in {steps} steps");
    }
}

#[test]
fn same_seed_same_actions() {
    let (_, _, a) = episode(7, Visibility::Full);
    let (_, _, b) = episode(7, Visibility::Full);
    assert_eq!(a, b);
    let (_, _, c) = episode(7, Visibility::Shape);
    let (_, _, d) = episode(7, Visibility::Shape);
    assert_eq!(c, d);
}

#[test]
fn shape_visibility_solves() {
    for seed in [0, 5, 9] {
        let (ok, steps, _) = episode(seed, Visibility::Shape);
        assert!(
            ok,
            "seed {seed} not solved with visibility shape in {steps} steps"
        );
    }
}

#[test]
fn blind_is_refused() {
    let spec = TaskSpec::for_task(Task::PushT, Visibility::Blind).unwrap();
    let mut ctrl = ContactController::default();
    assert!(matches!(
        ctrl.reset(&spec),
        Err(ControlError::MissingSpec(_))
    ));
    // And it will not act without a successful reset.
    assert_eq!(
        ctrl.act(&Observation::State([1.0; 5])),
        Err(ControlError::NotReset)
    );
}

#[test]
fn odd_input_is_an_error_not_a_panic() {
    let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
    let mut ctrl = contact::new();
    ctrl.reset(&spec).unwrap();
    let nan = [f64::NAN, 100.0, 200.0, 200.0, 1.0];
    assert!(matches!(
        ctrl.act(&Observation::State(nan)),
        Err(ControlError::Invalid(_))
    ));
    let inf = [100.0, 100.0, f64::INFINITY, 200.0, 1.0];
    assert!(ctrl.act(&Observation::State(inf)).is_err());
    // Far outside the arena, or the disc inside the block: still an action in the arena.
    for obs in [
        [-5000.0, 9000.0, 256.0, 256.0, 0.0],
        [256.0, 256.0, 256.0, 256.0, 0.3],
        [1e9, 1e9, -1e9, 1e9, 1e9],
    ] {
        let a = ctrl.act(&Observation::State(obs)).unwrap();
        assert!(a.iter().all(|v| (0.0..=512.0).contains(v)), "{a:?}");
    }
    // A spec with a degenerate polygon is refused.
    let mut bad = TaskSpec::for_task(Task::PushT, Visibility::Shape).unwrap();
    bad.shape.as_mut().unwrap().exterior.truncate(2);
    assert!(ctrl.reset(&bad).is_err());
}

/// A controller told an outline 1.5 px larger than the block (as a perceived outline can
/// be) holds the disc just short of the true face during a push: nothing moves. It must
/// notice and choose again instead of waiting out the push's 200-step cap (without the
/// check, seed 0 and seed 5 sit still for ~195 steps).
#[test]
fn an_outline_larger_than_the_block_does_not_stall_a_push() {
    // The T's outline grown by 1.5 px (a negative inset).
    let d = -1.5;
    let shape = pushbench_sim::spec::ShapeSpec {
        exterior: vec![
            [-60.0 + d, d],
            [60.0 - d, d],
            [60.0 - d, 30.0 - d],
            [15.0 - d, 30.0 - d],
            [15.0 - d, 120.0 - d],
            [-15.0 + d, 120.0 - d],
            [-15.0 + d, 30.0 - d],
            [-60.0 + d, 30.0 - d],
        ],
        holes: vec![],
        pieces: vec![
            vec![
                [-60.0 + d, d],
                [60.0 - d, d],
                [60.0 - d, 30.0 - d],
                [-60.0 + d, 30.0 - d],
            ],
            vec![
                [-15.0 + d, 30.0 - d],
                [15.0 - d, 30.0 - d],
                [15.0 - d, 120.0 - d],
                [-15.0 + d, 120.0 - d],
            ],
        ],
    };
    let mut solved = 0;
    for seed in 0..10 {
        let mut env = Env::new(EnvConfig::benchmark(Task::PushT)).unwrap();
        let (mut obs, _) = env.reset(Some(seed));
        let mut spec = TaskSpec::new(env.config(), env.goal(), Visibility::Shape).unwrap();
        spec.shape = Some(shape.clone());
        let mut ctrl = contact::new();
        ctrl.reset(&spec).unwrap();
        let mut still = 0;
        let mut longest_still = 0;
        loop {
            let a = ctrl.act(&Observation::State(obs)).unwrap();
            let st = env.step(a).unwrap();
            let moved = (st.obs[0] - obs[0]).hypot(st.obs[1] - obs[1]) > 0.5
                || (st.obs[2] - obs[2]).hypot(st.obs[3] - obs[3]) > 0.1;
            still = if moved { 0 } else { still + 1 };
            longest_still = longest_still.max(still);
            obs = st.obs;
            if st.terminated || st.truncated {
                solved += usize::from(st.terminated);
                break;
            }
        }
        assert!(
            longest_still < 40,
            "seed {seed}: nothing moved for {longest_still} steps"
        );
    }
    assert!(solved >= 9, "{solved}/10 solved");
}
