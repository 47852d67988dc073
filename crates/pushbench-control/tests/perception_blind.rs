//! Blind visibility: the shape recovered from the frames, and poses tracked with it.

use pushbench_control::perception::report::GreedyPositionController;
use pushbench_control::perception::{AccuracyConfig, accuracy_report};
use pushbench_control::vision::wrap;
use pushbench_control::{Controller, Observation};
use pushbench_planar::polygon::signed_area;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

#[test]
fn recovers_the_shape_and_tracks_it() {
    let mut cfg = AccuracyConfig::all_tasks(96, 2, 16);
    cfg.tasks = vec![
        Task::PushT,
        Task::Alphabet('B'),
        Task::Alphabet('O'),
        Task::Alphabet('W'),
    ];
    cfg.visibility = Visibility::Blind;
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    println!("{}", report.markdown());
    for r in &report.rows {
        let q = r.shape.unwrap();
        assert_eq!(q.failures, 0, "{}: recovery failed", r.name);
        assert!(q.iou > 0.88 && q.mean_px < 1.5, "{}: {q:?}", r.name);
        assert!(
            r.all.median_px < 2.0 && r.all.median_deg < 1.0,
            "{}: median {:.2} px {:.2}°",
            r.name,
            r.all.median_px,
            r.all.median_deg
        );
        assert_eq!(r.failures, 0, "{}: unreadable frames", r.name);
    }
}

#[test]
fn blind_inner_controller_gets_a_shape_spec() {
    let config = EnvConfig::benchmark(Task::PushT);
    let mut env = Env::new(config.clone()).unwrap();
    env.reset(Some(3));
    let spec = TaskSpec::new(&config, env.goal(), Visibility::Blind).unwrap();
    assert!(spec.shape.is_none());
    let mut c = wrap(Box::new(GreedyPositionController::new(0)));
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
    let config = EnvConfig::benchmark(Task::PushT);
    let mut env = Env::new(config.clone()).unwrap();
    env.reset(Some(128));
    let spec = TaskSpec::new(&config, env.goal(), Visibility::Blind).unwrap();
    let mut c = wrap(Box::new(GreedyPositionController::new(0)));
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

/// A recovered shape is never switched to its near-twin basin on the smooth model alone:
/// with `mpc` in the loop on the I (seed 7), a basin check without the exact likelihood
/// flipped the perceived angle by half a turn on alternate frames from step 76 on and the
/// episode stalled. The perceived angle must move continuously, and the letter get home.
#[test]
fn a_recovered_near_symmetric_shape_does_not_flip() {
    use pushbench_control::{ObsKind, registry};
    let config = EnvConfig::benchmark(Task::Alphabet('I'));
    let mut env = Env::new(config.clone()).unwrap();
    env.reset(Some(7));
    let spec = TaskSpec::new(&config, env.goal(), Visibility::Blind).unwrap();
    let mut c = wrap(registry::make("mpc", ObsKind::State).unwrap());
    c.reset(&spec).unwrap();
    let mut last: Option<f64> = None;
    let mut success = false;
    for step in 0..300 {
        let a = c.act(&Observation::Pixels(env.render(96, false))).unwrap();
        let th = c.last_estimate().unwrap().block_pose[2];
        if let Some(prev) = last {
            let d = (th - prev + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(
                d.abs() < 0.5,
                "step {step}: perceived angle jumped {d:.2} rad"
            );
        }
        last = Some(th);
        if env.step(a).unwrap().terminated {
            success = true;
            break;
        }
    }
    assert!(success, "final coverage {:.3}", env.coverage());
}

/// `mpc` from blind frames where it used to stall: on W seed 7 and X seed 11 the perceived
/// pusher jittered by ±1.2 px at the end of the approach path and never settled within the
/// 1 px the approach waited for; the push never started.
#[test]
fn blind_mpc_starts_its_push_despite_pusher_jitter() {
    use pushbench_control::{ObsKind, registry};
    for (letter, seed) in [('W', 7), ('X', 11)] {
        let config = EnvConfig::benchmark(Task::Alphabet(letter));
        let mut env = Env::new(config.clone()).unwrap();
        env.reset(Some(seed));
        let spec = TaskSpec::new(&config, env.goal(), Visibility::Blind).unwrap();
        let mut c = wrap(registry::make("mpc", ObsKind::State).unwrap());
        c.reset(&spec).unwrap();
        let mut success = false;
        for _ in 0..200 {
            let a = c.act(&Observation::Pixels(env.render(96, false))).unwrap();
            if env.step(a).unwrap().terminated {
                success = true;
                break;
            }
        }
        assert!(
            success,
            "{letter} seed {seed}: coverage {:.3}",
            env.coverage()
        );
    }
}
