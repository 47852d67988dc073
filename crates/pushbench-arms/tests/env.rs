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

#[test]
fn the_spec_states_the_tips_drive_and_it_predicts_the_tip() {
    use pushbench_planar::pusher::{PusherModel, PusherState};
    use pushbench_sim::spec::Visibility;
    for robot in [Robot::Franka, Robot::Ur5e] {
        let mut e = env(robot, Task::PushT);
        let spec = e.task_spec(Visibility::Full).unwrap();
        let (dt, n) = (spec.dt.unwrap(), spec.substeps.unwrap());
        // One control step is 0.1 s of physics, as in the planar task.
        assert!((dt * f64::from(n) - 0.1).abs() < 1e-12, "{dt} × {n}");
        let model = PusherModel::new(spec.pd_gains.unwrap(), dt, n, spec.pusher_radius.unwrap())
            .with_max_speed(spec.pusher_max_speed.unwrap());
        // The block far away at the top; the tip sweeps the lower half, fast enough for the
        // speed limit to bind on the long moves.
        e.reset_to_state([100.0, 400.0, 256.0, 110.0, 0.0], Some(0))
            .unwrap();
        let mut s = PusherState {
            p: [100.0, 400.0],
            v: [0.0, 0.0],
        };
        let targets = [
            [420.0, 420.0],
            [420.0, 300.0],
            [120.0, 330.0],
            [300.0, 460.0],
        ];
        let (mut worst, mut settled): (f64, f64) = (0.0, 0.0);
        for target in targets {
            for _ in 0..6 {
                let obs = e.step(target).unwrap().obs;
                s = model.step(s, target);
                worst = worst.max((obs[0] - s.p[0]).hypot(obs[1] - s.p[1]));
            }
            // Slowed down at the end of each move: the lag has all but gone.
            let obs = e.obs();
            settled = settled.max((obs[0] - s.p[0]).hypot(obs[1] - s.p[1]));
        }
        // The tip follows the modelled reference through the arm's dynamics, a few ms behind:
        // at most 3.3 mm at the 1 m/s limit, 1.6 mm (UR5e) once slowed down (measured).
        assert!(worst < 4.0, "{robot:?}: {worst} px");
        assert!(settled < 2.0, "{robot:?}: {settled} px");
        assert!(
            e.task_spec(Visibility::Shape)
                .unwrap()
                .pusher_max_speed
                .is_none()
        );
    }
}
