//! Blind visibility: controllers in the loop on shapes recovered from the frames (shape and
//! pose accuracy against ground truth are measured by pushbench-harness).

use pushbench_control::vision::wrap;
use pushbench_control::{Controller, Observation};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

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
