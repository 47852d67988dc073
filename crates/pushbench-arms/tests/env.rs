//! The arms environment: the planar task's reset draw, determinism, observations, coverage,
//! pushes, failures and frames.

use pushbench_arms::env::{ArmEnv, ArmEnvConfig, Failure, clear_start};
use pushbench_arms::robot::Robot;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::pushes::surface_gap;

fn env(robot: Robot, task: Task) -> ArmEnv {
    ArmEnv::new(ArmEnvConfig::benchmark(robot, task)).unwrap()
}

#[test]
fn reset_places_the_planar_draw() {
    for (robot, task) in [
        (Robot::Franka, Task::PushT),
        (Robot::Ur5e, Task::Alphabet('B')),
    ] {
        let mut arm = env(robot, task);
        let mut planar = Env::new(EnvConfig::benchmark(task)).unwrap();
        for seed in 0..5 {
            let (obs, info) = arm.reset(Some(seed)).unwrap();
            let (p, _) = planar.reset(Some(seed));
            // Block pose: the planar draw, up to the 0.2 s of settling (a block drawn overlapping
            // a rail is pushed clear of it, as the planar world's settling substep begins to).
            assert!(
                (obs[2] - p[2]).abs() < 1.0 && (obs[3] - p[3]).abs() < 1.0,
                "{seed}: {obs:?} vs {p:?}"
            );
            let turn = (obs[4] - p[4]).abs();
            assert!(
                turn.min((turn - std::f64::consts::TAU).abs()) < 5e-3,
                "{seed}: {obs:?} vs {p:?}"
            );
            // Tip: the planar draw, or just clear of the block when the drawn disc overlaps it.
            let start = clear_start(arm.block(), [p[2], p[3], p[4]], [p[0], p[1]]);
            assert!(
                (obs[0] - start[0]).abs() < 0.5 && (obs[1] - start[1]).abs() < 0.5,
                "{seed}: tip {obs:?} vs {start:?}"
            );
            assert_eq!(info.goal_pose, planar.goal());
            assert!(info.failure.is_none() && !info.is_success);
        }
    }
}

#[test]
fn a_drawn_start_inside_the_block_is_moved_clear() {
    let block = pushbench_sim::block::for_task(Task::Alphabet('O')).unwrap();
    let pose = [256.0, 256.0, 0.3];
    for tip in [
        [256.0, 256.0],
        [300.0, 256.0],
        [256.0, 200.0],
        [230.0, 270.0],
    ] {
        let s = clear_start(block, pose, tip);
        let (sn, cs) = pose[2].sin_cos();
        let d = [s[0] - pose[0], s[1] - pose[1]];
        let local = [cs * d[0] + sn * d[1], -sn * d[0] + cs * d[1]];
        let gap = surface_gap(&block.exterior, &block.holes, local, 15.0);
        assert!(gap >= 2.0 - 1e-9, "{tip:?} → {s:?}: gap {gap}");
    }
}

fn rollout(robot: Robot, seed: u64) -> Vec<[f64; 5]> {
    let mut e = env(robot, Task::PushT);
    let (obs, _) = e.reset(Some(seed)).unwrap();
    let mut out = vec![obs];
    for k in 0..20 {
        let a = [200.0 + 7.0 * k as f64, 300.0 - 5.0 * k as f64];
        out.push(e.step(a).unwrap().obs);
    }
    out
}

#[test]
fn two_runs_are_bit_identical_and_threads_do_not_matter() {
    for robot in Robot::ALL {
        let a = rollout(robot, 3);
        let b = rollout(robot, 3);
        assert_eq!(a, b);
        let c = std::thread::spawn(move || rollout(robot, 3))
            .join()
            .unwrap();
        assert_eq!(a, c);
    }
}

#[test]
fn pushing_raises_coverage_and_counts_one_push() {
    // Block at the goal's position turned, tip below the stem: push up 60 mm.
    let mut e = env(Robot::Franka, Task::PushT);
    e.reset_to_state([256.0, 460.0, 256.0, 300.0, 0.0], Some(0))
        .unwrap();
    let c0 = e.coverage();
    let mut last = None;
    for k in 0..14 {
        last = Some(e.step([256.0, 440.0 - 10.0 * k as f64]).unwrap());
    }
    let s = last.unwrap();
    assert_eq!(s.info.pushes, 1, "{:?}", s.info);
    assert!(s.obs[3] < 290.0, "block not pushed: {:?}", s.obs);
    assert!(s.info.coverage != c0);
    assert!(s.info.failure.is_none());
}

#[test]
fn squeezing_the_block_against_a_rail_tips_it() {
    let mut e = env(Robot::Ur5e, Task::PushT);
    e.reset_to_state([256.0, 170.0, 256.0, 30.0, 0.0], Some(0))
        .unwrap();
    let mut failure = None;
    for _ in 0..40 {
        let s = e.step([256.0, 0.0]).unwrap();
        if s.terminated {
            failure = s.info.failure;
            break;
        }
    }
    assert_eq!(failure, Some(Failure::Tipped));
}

#[test]
fn frames_are_deterministic_and_show_the_scene() {
    let mut e = env(Robot::Franka, Task::Alphabet('A'));
    e.reset(Some(1)).unwrap();
    let a = e.render(96);
    let b = e.render(96);
    assert_eq!(a.as_raw(), b.as_raw());
    // The goal's green, the block's slate grey and the tip's blue are all in view.
    let has = |want: [u8; 3], tol: i32| {
        (0..96).any(|y| {
            (0..96).any(|x| {
                let p = a.pixel(x, y);
                (0..3).all(|k| (i32::from(p[k]) - i32::from(want[k])).abs() <= tol)
            })
        })
    };
    assert!(has([144, 238, 144], 40), "no goal green");
    assert!(has([119, 136, 153], 40), "no block grey");
    assert!(has([65, 105, 225], 60), "no tip blue");
}
