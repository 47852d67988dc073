//! Perception against ground truth on frames generated on the fly (seeded, deterministic).

use pushbench_control::perception::report::GreedyPositionController;
use pushbench_control::perception::{AccuracyConfig, AccuracyReport, Perception, accuracy_report};
use pushbench_control::vision::wrap;
use pushbench_control::{ControlError, Controller, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

fn check(report: &AccuracyReport, median_px: f64, median_deg: f64, p99_px: f64, p99_deg: f64) {
    check_errors(report, median_px, median_deg, p99_px, p99_deg);
    let c: usize = report.rows.iter().map(|r| r.contact.frames).sum();
    assert!(
        c * 4 >= report.overall.frames,
        "too few contact frames ({c})"
    );
    // The frames with the pusher touching the block (where occlusion is worst) on their own.
    for r in &report.rows {
        let c = &r.contact;
        assert!(
            c.frames == 0 || (c.median_px <= median_px && c.median_deg <= median_deg),
            "{}: in contact, median {:.2} px {:.2}°",
            r.name,
            c.median_px,
            c.median_deg
        );
    }
}

fn check_errors(
    report: &AccuracyReport,
    median_px: f64,
    median_deg: f64,
    p99_px: f64,
    p99_deg: f64,
) {
    println!("{}", report.markdown());
    for r in &report.rows {
        assert_eq!(r.failures, 0, "{}: unreadable frames", r.name);
        let a = &r.all;
        assert!(a.frames > 0, "{}: no frames", r.name);
        assert!(
            a.median_px <= median_px && a.median_deg <= median_deg,
            "{}: median {:.2} px {:.2}°",
            r.name,
            a.median_px,
            a.median_deg
        );
        assert!(
            a.max_px <= p99_px && a.max_deg <= p99_deg,
            "{}: worst {:.2} px {:.2}°",
            r.name,
            a.max_px,
            a.max_deg
        );
    }
}

/// The T and every letter at 96×96, pusher in contact in many frames: the medians and the
/// worst frame (stricter than the p99 target on this small set) within the targets.
#[test]
fn accuracy_at_96_for_t_and_every_letter() {
    let mut cfg = AccuracyConfig::all_tasks(96, 2, 20);
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    check(&report, 1.0, 0.5, 3.0, 2.0);
    assert!(report.overall.median_px <= 0.5 && report.overall.p99_px <= 1.5);
}

/// The same at 512×512 (the canvas itself) on a few shapes, with random goals.
#[test]
fn accuracy_at_512() {
    let mut cfg = AccuracyConfig::all_tasks(512, 1, 12);
    cfg.tasks = vec![
        Task::PushT,
        Task::Alphabet('B'),
        Task::Alphabet('O'),
        Task::Alphabet('W'),
    ];
    cfg.random_goal = true;
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    check_errors(&report, 1.0, 0.5, 3.0, 2.0);
}

/// The near-symmetric shapes (the O within 1.7 px of its half turn, the Z within 3.4 px) over
/// many episodes: no frame in the wrong basin, the p99 within the target. Before the basin
/// check, O seeds 4, 22 and 37 started (and stayed for a dozen frames) half a turn off.
#[test]
fn near_symmetric_shapes_are_not_flipped() {
    let mut cfg = AccuracyConfig::all_tasks(96, 48, 16);
    cfg.tasks = vec![Task::Alphabet('O'), Task::Alphabet('Z')];
    cfg.timing = false;
    let report = accuracy_report(&cfg).unwrap();
    println!("{}", report.markdown());
    for r in &report.rows {
        assert_eq!(r.symmetry_order, 1, "{}", r.name);
        assert!(
            r.all.max_deg < 10.0,
            "{}: a frame {:.1}° off",
            r.name,
            r.all.max_deg
        );
        assert!(
            r.all.median_deg <= 0.5 && r.all.p99_deg <= 2.0,
            "{}: median {:.2}°, p99 {:.2}°",
            r.name,
            r.all.median_deg,
            r.all.p99_deg
        );
    }
}

fn spec_for(task: Task, visibility: Visibility) -> (Env, TaskSpec) {
    spec_at(task, visibility, 0)
}

fn spec_at(task: Task, visibility: Visibility, seed: u64) -> (Env, TaskSpec) {
    let config = EnvConfig::benchmark(task);
    let mut env = Env::new(config.clone()).unwrap();
    env.reset(Some(seed));
    let spec = TaskSpec::new(&config, env.goal(), visibility).unwrap();
    (env, spec)
}

/// Frames perception cannot read are errors, never panics.
#[test]
fn odd_frames_are_errors() {
    let (mut env, spec) = spec_for(Task::PushT, Visibility::Full);
    let good = env.render(96, false);
    let mut p = Perception::new();
    assert!(matches!(p.observe(&good), Err(ControlError::NotReset)));
    let cases: Vec<(&str, Rgb8Image)> = vec![
        ("all white", Rgb8Image::filled(96, 96, [255, 255, 255])),
        ("all black", Rgb8Image::filled(96, 96, [0, 0, 0])),
        ("empty", Rgb8Image::filled(0, 0, [255, 255, 255])),
        (
            "short buffer",
            Rgb8Image {
                width: 96,
                height: 96,
                data: vec![255; 100],
            },
        ),
        ("walls only", {
            let mut f = good.clone();
            for px in f.data.chunks_exact_mut(3) {
                if px[0] != 211 || px[1] != 211 {
                    px.copy_from_slice(&[255, 255, 255]);
                }
            }
            f
        }),
        ("noise", {
            let mut f = good.clone();
            let mut x: u32 = 12345;
            for v in f.data.iter_mut() {
                x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
                *v = (x >> 16) as u8;
            }
            f
        }),
    ];
    for (name, frame) in cases {
        p.reset(&spec).unwrap();
        let r = p.observe(&frame);
        assert!(
            matches!(r, Err(ControlError::Perception(_))),
            "{name}: {r:?}"
        );
    }
    // A good first frame, then one of another size.
    p.reset(&spec).unwrap();
    p.observe(&good).unwrap();
    let other = env.render(128, false);
    assert!(matches!(
        p.observe(&other),
        Err(ControlError::Perception(_))
    ));
}

/// The vision controller takes pixels only and feeds the inner controller the estimate.
#[test]
fn vision_controller_in_the_loop() {
    let (mut env, spec) = spec_at(Task::PushT, Visibility::Full, 4);
    let mut c = wrap(Box::new(GreedyPositionController::new(0)));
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
