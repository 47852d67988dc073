//! Tests of the `mpc` controller: solved episodes, determinism, visibility levels, bad input,
//! and the model against the twin.

use pushbench_control::model::shape::BlockShape;
use pushbench_control::mpc::body::Block;
use pushbench_control::mpc::candidates;
use pushbench_control::mpc::executor::{ExecParams, PushCtx, PushState};
use pushbench_control::mpc::touches::ContactSet;
use pushbench_control::mpc::{MpcController, rollout};
use pushbench_control::{ControlError, Controller, Observation};
use pushbench_planar::geometry::to_world;
use pushbench_planar::push_model::{Inertia, advance};
use pushbench_planar::pusher::PusherModel;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::physics::WorldParts;
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

struct Run {
    success: bool,
    steps: u32,
    actions: Vec<[f64; 2]>,
    ctrl: MpcController,
}

/// The shared shape of a task's block, from its spec.
fn shape_of(task: Task) -> BlockShape {
    let spec = TaskSpec::for_task(task, Visibility::Shape).unwrap();
    BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap()
}

fn episode(task: Task, seed: u64, vis: Visibility, random_goal: bool) -> Run {
    let mut cfg = EnvConfig::benchmark(task);
    cfg.random_goal = random_goal;
    let mut env = Env::new(cfg).unwrap();
    env.reset(Some(seed));
    let spec = TaskSpec::new(env.config(), env.goal(), vis).unwrap();
    let mut ctrl = MpcController::new();
    ctrl.reset(&spec).unwrap();
    let mut actions = Vec::new();
    loop {
        let a = ctrl.act(&Observation::State(env.obs())).unwrap();
        actions.push(a);
        let s = env.step(a).unwrap();
        if s.terminated || s.truncated {
            return Run {
                success: s.terminated,
                steps: env.steps(),
                actions,
                ctrl,
            };
        }
    }
}

#[test]
fn solves_letters_from_state() {
    for (ch, seed) in [('H', 0), ('O', 3), ('B', 1), ('W', 2)] {
        let r = episode(Task::Alphabet(ch), seed, Visibility::Full, false);
        assert!(
            r.success,
            "{ch} seed {seed} not solved in {} steps",
            r.steps
        );
        assert!(r.steps < 200, "{ch} seed {seed} took {} steps", r.steps);
    }
}

#[test]
fn solves_push_t_and_a_random_goal() {
    let r = episode(Task::PushT, 0, Visibility::Full, false);
    assert!(r.success, "Push-T seed 0 took {} steps", r.steps);
    let r = episode(Task::Alphabet('S'), 4, Visibility::Full, true);
    assert!(r.success, "S with a random goal took {} steps", r.steps);
}

#[test]
fn same_seed_same_actions() {
    let a = episode(Task::Alphabet('G'), 5, Visibility::Full, false);
    let b = episode(Task::Alphabet('G'), 5, Visibility::Full, false);
    assert_eq!(a.actions, b.actions);
}

#[test]
fn shape_visibility_works_and_identifies_the_tee() {
    let r = episode(Task::Alphabet('C'), 1, Visibility::Shape, false);
    assert!(r.success);
    // Push-T under `shape`: the uniform-density prior puts the CoG at (0, 40.7) with ρ² 1932;
    // gym_pusht's T has (0, 45) and 3000. The controller must find out and still succeed.
    let r = episode(Task::PushT, 3, Visibility::Shape, false);
    assert!(r.success, "Push-T under shape took {} steps", r.steps);
    let est = r.ctrl.inertia_estimate().unwrap();
    assert!(
        est.cog[0].abs() < 1.5 && (est.cog[1] - 45.0).abs() < 1.5,
        "CoG estimate {:?}",
        est.cog
    );
    assert!(
        (est.inertia_ratio_px2 - 3000.0).abs() < 300.0,
        "ρ² estimate {}",
        est.inertia_ratio_px2
    );
    let used = r.ctrl.inertia_in_use().unwrap();
    assert_eq!(used, est);
    let m = r.ctrl.pusher_model().unwrap();
    let [kp, kv] = m.gains();
    assert!((kp - 100.0).abs() < 1e-6 && (kv - 20.0).abs() < 1e-6);
}

#[test]
fn blind_spec_is_refused() {
    let spec = TaskSpec::for_task(Task::Alphabet('A'), Visibility::Blind).unwrap();
    let mut ctrl = MpcController::new();
    assert!(matches!(
        ctrl.reset(&spec),
        Err(ControlError::MissingSpec(_))
    ));
}

#[test]
fn bad_observations_are_errors() {
    let mut ctrl = MpcController::default();
    assert_eq!(
        ctrl.act(&Observation::State([1.0; 5])),
        Err(ControlError::NotReset)
    );
    let spec = TaskSpec::for_task(Task::Alphabet('K'), Visibility::Full).unwrap();
    ctrl.reset(&spec).unwrap();
    let nan = Observation::State([100.0, f64::NAN, 256.0, 256.0, 0.0]);
    assert!(matches!(ctrl.act(&nan), Err(ControlError::Invalid(_))));
    let inf = Observation::State([100.0, 100.0, f64::INFINITY, 256.0, 0.0]);
    assert!(matches!(ctrl.act(&inf), Err(ControlError::Invalid(_))));
    // Finite but huge (found by the protocol fuzz): the twin would hand Chipmunk an
    // infinite velocity, which aborts the process.
    let huge = Observation::State([-1e308, -1e308, 1.8e19, 1e308, 5826.6]);
    assert!(matches!(ctrl.act(&huge), Err(ControlError::Invalid(_))));
    let pixels = Observation::Pixels(Rgb8Image {
        width: 2,
        height: 2,
        data: vec![0; 12],
    });
    assert!(matches!(
        ctrl.act(&pixels),
        Err(ControlError::WrongObservation(_))
    ));
    // After the errors the controller still works.
    let a = ctrl
        .act(&Observation::State([100.0, 100.0, 256.0, 256.0, 0.3]))
        .unwrap();
    assert!(a.iter().all(|v| v.is_finite() && (0.0..=512.0).contains(v)));
}

#[test]
fn malformed_shape_is_an_error_not_a_panic() {
    let mut spec = TaskSpec::for_task(Task::Alphabet('E'), Visibility::Full).unwrap();
    if let Some(shape) = spec.shape.as_mut() {
        shape.pieces.clear();
    }
    let mut ctrl = MpcController::new();
    assert!(ctrl.reset(&spec).is_err());
    let mut spec = TaskSpec::for_task(Task::Alphabet('E'), Visibility::Full).unwrap();
    spec.goal[0] = f64::NAN;
    assert!(ctrl.reset(&spec).is_err());
}

#[test]
fn odd_but_finite_states_give_legal_actions() {
    let spec = TaskSpec::for_task(Task::Alphabet('Q'), Visibility::Full).unwrap();
    let mut ctrl = MpcController::new();
    ctrl.reset(&spec).unwrap();
    // Pusher inside the letter, block far outside the arena, huge angle.
    for s in [
        [256.0, 256.0, 256.0, 256.0, 0.0],
        [10.0, 10.0, -300.0, 900.0, 1e6],
        [1e5, -1e5, 256.0, 256.0, 7.0],
    ] {
        let a = ctrl.act(&Observation::State(s)).unwrap();
        assert!(
            a.iter().all(|v| v.is_finite() && (0.0..=512.0).contains(v)),
            "{a:?}"
        );
    }
}

/// The closed-form arc agrees with a twin rollout of the closed-loop push executor on clean
/// edge contacts (the model the planner searches with is the physics the twin runs).
#[test]
fn arc_model_matches_the_twin() {
    for ch in ['E', 'S', 'O'] {
        let g = pushbench_sim::block::for_task(Task::Alphabet(ch)).unwrap();
        let block = Block::new(shape_of(Task::Alphabet(ch)));
        let contacts = ContactSet::new(block.polygon(), 15.0);
        let inertia = Inertia {
            cog: g.center_of_gravity,
            inertia_ratio_px2: g.moment / g.mass,
        };
        let cands = candidates::select(&contacts, &inertia, 15.0);
        let model = PusherModel::gym_pusht();
        let prm = ExecParams::default();
        let twin = WorldParts::in_arena(
            g.pieces.clone(),
            g.mass,
            g.moment,
            g.center_of_gravity,
            model,
        );
        let d2 = |a: [f64; 3], b: [f64; 3]| block.pose_distance2(a, b);
        let ctx = PushCtx {
            contacts: &contacts,
            inertia,
            model: &model,
            prm: &prm,
            distance2: &d2,
        };
        let pose = [256.0, 256.0, 0.3];
        let mut worst: f64 = 0.0;
        for c in cands.iter().step_by(5) {
            let ell = 50.0_f64.min(2.0 / c.twist.kappa_per_px.abs().max(1e-9));
            let target = advance(pose, inertia.cog, &c.twist, ell);
            let start = to_world(pose, contacts.all[c.contact].center);
            let out = rollout::run(
                &twin,
                &ctx,
                [0.0, 0.0, 512.0, 512.0],
                pose,
                start,
                [0.0, 0.0],
                None,
                PushState::new(c.contact, target, ell),
                None,
                200,
            );
            worst = worst.max(block.pose_distance2(out.end_pose, target).sqrt());
        }
        assert!(worst < 2.5, "{ch}: worst arc error {worst:.2} px");
    }
}
