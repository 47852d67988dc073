//! The planar controllers on the arms, unchanged at the task level: `mpc` pushes letters and
//! `contact` the T with a Franka and a UR5e (docs/arms.md, "Controllers on the arms"). The
//! models they adapt (the tip's speed-limited drive from the spec, the block's slide on the
//! table identified online) are unit-tested where they live; this checks whole episodes.

use pushbench_control::{ObsKind, registry};
use pushbench_harness::{Embodiment, EpisodeKey, EpisodeOptions, run_episode};
use pushbench_sim::env::Task;
use pushbench_sim::spec::Visibility;

fn run(
    controller: &str,
    embodiment: Embodiment,
    task: Task,
    seed: u64,
    vis: Visibility,
) -> (bool, u32) {
    let mut c = registry::make(controller, ObsKind::State).unwrap();
    let opts = EpisodeOptions {
        embodiment,
        visibility: vis,
        ..EpisodeOptions::state()
    };
    let r = run_episode(c.as_mut(), EpisodeKey::new(task, seed), &opts, None).unwrap();
    assert!(r.failure.is_none() || !r.success);
    (r.success, r.steps)
}

#[test]
fn mpc_pushes_letters_with_both_arms() {
    for (embodiment, letter, seed) in [
        (Embodiment::Franka, 'C', 0),
        (Embodiment::Franka, 'M', 1),
        (Embodiment::Ur5e, 'G', 2),
    ] {
        let (ok, steps) = run(
            "mpc",
            embodiment,
            Task::Alphabet(letter),
            seed,
            Visibility::Full,
        );
        // The paper's Franka mean is 477 steps; ours are near 85 (docs/arms.md).
        assert!(
            ok && steps < 300,
            "{embodiment:?} {letter} seed {seed}: {ok} in {steps} steps"
        );
    }
}

#[test]
fn contact_pushes_the_t_with_both_arms() {
    for (embodiment, seed) in [(Embodiment::Franka, 0), (Embodiment::Ur5e, 1)] {
        let (ok, steps) = run("contact", embodiment, Task::PushT, seed, Visibility::Full);
        assert!(
            ok && steps < 200,
            "{embodiment:?} seed {seed}: {ok} in {steps} steps"
        );
    }
}

#[test]
fn withheld_physics_is_identified_on_an_arm() {
    // `shape`: no gains, dt, substeps, speed limit or table friction; the controllers fall
    // back to gym_pusht's drive and learn the rest from the motion.
    let (ok, steps) = run(
        "mpc",
        Embodiment::Franka,
        Task::Alphabet('L'),
        0,
        Visibility::Shape,
    );
    assert!(ok && steps < 400, "mpc shape: {ok} in {steps} steps");
}
