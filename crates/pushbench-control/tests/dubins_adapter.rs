//! Tests of the benchmark adapter: controller contract, geometry helpers, identification,
//! and a few closed-loop episodes.

use pushbench_control::dubins::adapter::approach::ApproachPlanner;
use pushbench_control::dubins::adapter::frame::ComFrameShape;
use pushbench_control::dubins::adapter::goal::GoalSet;
use pushbench_control::dubins::adapter::identify::{Probe, fit_gain};
use pushbench_control::dubins::adapter::sites::contact_sites;
use pushbench_control::dubins::{by_name, direct, refined};
use pushbench_control::{ControlError, Controller, Observation};
use pushbench_planar::geometry::{integrate_body_twist, norm_hypot, sub, to_body};
use pushbench_planar::pusher::PusherState;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{ShapeSpec, TaskSpec, Visibility};

fn spec(letter: char, vis: Visibility) -> TaskSpec {
    TaskSpec::for_task(Task::Alphabet(letter), vis).unwrap()
}

/// Runs one benchmark episode; returns (success, steps, actions).
fn episode(ctrl: &mut dyn Controller, letter: char, seed: u64) -> (bool, u32, Vec<[f64; 2]>) {
    let mut env = Env::new(EnvConfig::benchmark(Task::Alphabet(letter))).unwrap();
    env.reset(Some(seed));
    let spec = TaskSpec::new(env.config(), env.goal(), Visibility::Full).unwrap();
    ctrl.reset(&spec).unwrap();
    let mut actions = Vec::new();
    loop {
        let a = ctrl.act(&Observation::State(env.obs())).unwrap();
        actions.push(a);
        let s = env.step(a).unwrap();
        if s.terminated || s.truncated {
            return (s.terminated, env.steps(), actions);
        }
    }
}

#[test]
fn names_and_constructors() {
    assert_eq!(direct().name(), "dubins");
    assert_eq!(refined().name(), "dubins-refined");
    assert_eq!(by_name("dubins").unwrap().name(), "dubins");
    assert_eq!(by_name("dubins-refined").unwrap().name(), "dubins-refined");
    assert!(by_name("mpc").is_none());
    // Same algorithm, different adapter switches.
    assert!(!direct().config().wall_aware && refined().config().wall_aware);
}

#[test]
fn blind_spec_is_missing_geometry() {
    let mut c = direct();
    assert_eq!(
        c.reset(&spec('A', Visibility::Blind)),
        Err(ControlError::MissingSpec("the block polygon"))
    );
}

#[test]
fn contract_errors_never_panic() {
    let mut c = refined();
    assert_eq!(
        c.act(&Observation::State([1.0; 5])),
        Err(ControlError::NotReset)
    );
    c.reset(&spec('B', Visibility::Full)).unwrap();
    let nan = c.act(&Observation::State([f64::NAN, 0.0, 256.0, 256.0, 0.0]));
    assert!(matches!(nan, Err(ControlError::Invalid(_))));
    let inf = c.act(&Observation::State([0.0, 0.0, f64::INFINITY, 256.0, 0.0]));
    assert!(matches!(inf, Err(ControlError::Invalid(_))));
    let img = Rgb8Image {
        width: 1,
        height: 1,
        data: vec![0; 3],
    };
    assert_eq!(
        c.act(&Observation::Pixels(img)),
        Err(ControlError::WrongObservation("vision"))
    );
    // Still usable after errors, and actions stay in the action space.
    let a = c
        .act(&Observation::State([100.0, 100.0, 256.0, 256.0, 1.0]))
        .unwrap();
    assert!(a.iter().all(|v| (0.0..=512.0).contains(v)));
    // A degenerate polygon is an error, not a panic.
    let mut bad = spec('B', Visibility::Full);
    bad.shape = Some(ShapeSpec {
        exterior: vec![[0.0, 0.0], [1.0, 0.0]],
        holes: vec![],
        pieces: vec![],
    });
    assert!(c.reset(&bad).is_err());
}

#[test]
fn shape_visibility_falls_back_to_default_gains() {
    let mut c = direct();
    c.reset(&spec('E', Visibility::Shape)).unwrap();
    assert!(
        c.act(&Observation::State([100.0, 100.0, 256.0, 300.0, 2.0]))
            .is_ok()
    );
}

#[test]
fn corners_of_a_square() {
    let mut s = spec('A', Visibility::Full);
    let sq = vec![[-30.0, -30.0], [30.0, -30.0], [30.0, 30.0], [-30.0, 30.0]];
    s.shape = Some(ShapeSpec {
        exterior: sq.clone(),
        holes: vec![],
        pieces: vec![sq],
    });
    s.center_of_gravity = Some([0.0, 0.0]);
    // No moment in the spec: c comes from uniform pressure over the polygon.
    s.moment = None;
    let shape = ComFrameShape::from_spec(&s).unwrap();
    let sites = contact_sites(&shape, 15.0, 4f64.to_radians());
    assert_eq!(sites.len(), 4);
    for site in &sites {
        // A square corner's normal cone is 90° wide and centred on the diagonal.
        assert!(((site.cone_hi_rad - site.cone_lo_rad).to_degrees() - 90.0).abs() < 1.0);
        let mid = 0.5 * (site.cone_lo_rad + site.cone_hi_rad);
        let back = (-site.point_px[1]).atan2(-site.point_px[0]);
        assert!(pushbench_planar::geometry::wrap_angle(mid - back).abs() < 0.01);
    }
    // c = ρ of a uniform square: c² = (w² + h²)/12.
    assert!((shape.limit_surface.c2() - 2.0 * 3600.0 / 12.0).abs() < 1e-6);
}

#[test]
fn approach_routes_keep_clear_of_the_letter() {
    let mut checked = 0;
    for letter in ['C', 'E', 'K', 'W'] {
        let s = spec(letter, Visibility::Full);
        let shape = ComFrameShape::from_spec(&s).unwrap();
        let pose = [256.0, 256.0, 0.7];
        let sites = contact_sites(&shape, 15.0, 4f64.to_radians());
        // Start on the far side of the letter from every site in turn.
        for (i, site) in sites.iter().enumerate() {
            let other = &sites[(i + sites.len() / 2) % sites.len()];
            let mid = 0.5 * (other.cone_lo_rad + other.cone_hi_rad);
            let start =
                pushbench_planar::geometry::to_world(pose, other.pusher_body_px(mid, 15.0, 30.0));
            let planner = ApproachPlanner::new(
                &shape,
                pose,
                start,
                15.0,
                23.0,
                19.0,
                [0.0, 0.0, 512.0, 512.0],
            );
            let m = 0.5 * (site.cone_lo_rad + site.cone_hi_rad);
            let goal =
                pushbench_planar::geometry::to_world(pose, site.pusher_body_px(m, 15.0, 5.0));
            let Some(path) = planner.path_to(goal) else {
                continue;
            };
            checked += 1;
            assert!(norm_hypot(sub(*path.last().unwrap(), goal)) < 1e-9);
            let mut prev = start;
            for &w in &path {
                // Dense check of the pusher's clearance along each leg.
                for k in 0..=50 {
                    let t = k as f64 / 50.0;
                    let q = [
                        prev[0] + t * (w[0] - prev[0]),
                        prev[1] + t * (w[1] - prev[1]),
                    ];
                    let d = shape.geometry.signed_distance_hypot(to_body(pose, q));
                    assert!(
                        d > 15.0 + 1.0,
                        "{letter}: pusher would touch the letter (gap {:.2})",
                        d - 15.0
                    );
                }
                prev = w;
            }
        }
    }
    assert!(checked >= 8, "only {checked} routes planned");
}

#[test]
fn pusher_model_matches_the_world_and_inverts() {
    let s = spec('L', Visibility::Full);
    let m = pushbench_control::pusher::from_spec(&s, 15.0);
    let mut env = Env::new(EnvConfig::benchmark(Task::Alphabet('L'))).unwrap();
    // Pusher far from the block: free PD motion.
    env.reset_to_state([60.0, 60.0, 300.0, 300.0, 0.0], Some(0))
        .unwrap();
    let mut st = PusherState {
        p: [60.0, 60.0],
        v: [0.0, 0.0],
    };
    for target in [[90.0, 70.0], [120.0, 40.0], [100.0, 100.0]] {
        let next = m.predict(st, target);
        let o = env.step(target).unwrap().obs;
        assert!(norm_hypot(sub(next.p, [o[0], o[1]])) < 1e-9);
        st = next;
    }
    // The inverse with no velocity weight lands exactly on the requested position.
    let a = m.action_for(st, [110.0, 95.0], [0.0, 0.0], 0.0);
    assert!(norm_hypot(sub(m.predict(st, a).p, [110.0, 95.0])) < 1e-9);
}

#[test]
fn identification_recovers_a_cone_gain() {
    let s = spec('L', Visibility::Full);
    let shape = ComFrameShape::from_spec(&s).unwrap();
    let site = contact_sites(&shape, 15.0, 4f64.to_radians())[1];
    let flat = site.flat(shape.limit_surface, 0.0, 1.0).unwrap();
    // Synthetic probes whose motion corresponds to a force at g times the commanded angle.
    for g in [1.0, 0.8, 0.6] {
        let probes: Vec<Probe> = [0.3, -0.25]
            .iter()
            .map(|&cmd: &f64| {
                let k = flat.curvature_for_force_angle(g * cmd);
                let t = flat.object_twist_per_px(k);
                let before = [200.0, 200.0, 0.4];
                let after = integrate_body_twist(before, [4.0 * t[0], 4.0 * t[1], 4.0 * t[2]]);
                Probe {
                    commanded_rad: cmd,
                    before,
                    after,
                }
            })
            .collect();
        assert!((fit_gain(&flat, &probes) - g).abs() < 0.02, "gain {g}");
    }
    // Uninformative probes keep the prior.
    assert_eq!(fit_gain(&flat, &[]), 1.0);
}

#[test]
fn symmetric_letters_get_a_second_goal() {
    let goal = [256.0, 256.0, std::f64::consts::FRAC_PI_4];
    for (letter, n) in [('I', 2), ('N', 2), ('O', 2), ('L', 1), ('R', 1)] {
        let shape = ComFrameShape::from_spec(&spec(letter, Visibility::Full)).unwrap();
        let g = GoalSet::new(&shape, goal);
        assert_eq!(g.poses.len(), n, "{letter}");
        for p in &g.poses {
            assert!(g.coverage(&shape, *p) > 0.95);
        }
    }
}

#[test]
fn episodes_succeed_and_are_deterministic() {
    let (ok, steps, a1) = episode(&mut direct(), 'L', 0);
    assert!(ok, "direct L:0 failed after {steps} steps");
    let (_, _, a2) = episode(&mut direct(), 'L', 0);
    assert_eq!(a1, a2, "same seed, same actions");
    let (ok, steps, _) = episode(&mut refined(), 'T', 1);
    assert!(ok, "refined T:1 failed after {steps} steps");
}

#[test]
fn refined_rotates_an_o_through_intermediate_poses() {
    let (ok, steps, _) = episode(&mut refined(), 'O', 0);
    assert!(ok, "refined O:0 failed after {steps} steps");
}
