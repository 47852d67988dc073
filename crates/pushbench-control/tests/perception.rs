//! Perception on odd frames (accuracy against ground truth is measured by pushbench-harness).

use pushbench_control::ControlError;
use pushbench_control::perception::Perception;
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

fn spec_for(task: Task, visibility: Visibility) -> (Env, TaskSpec) {
    let config = EnvConfig::benchmark(task);
    let mut env = Env::new(config.clone()).unwrap();
    env.reset(Some(0));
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
