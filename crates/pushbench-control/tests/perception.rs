//! Perception against ground truth on frames generated on the fly (seeded, deterministic).

use pushbench_control::perception::Perception;
use pushbench_control::scripted::GreedyPositionController;
use pushbench_control::vision::wrap;
use pushbench_control::{ControlError, Controller, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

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
