//! The controllers in perturbed worlds (docs/perturbed.md, "How the controllers cope"):
//! whole episodes through the harness's latency and noise channel. Latency is never stated,
//! so these check that `contact` and `mpc` identify it from the pusher's response and plan
//! through the actions in flight; the identification itself is unit-tested where it lives
//! (`model::identify::pusher_gains`).

use pushbench_control::{ObsKind, registry};
use pushbench_harness::{EpisodeKey, EpisodeOptions, run_episode, run_episode_in};
use pushbench_sim::env::Task;
use pushbench_sim::perturb::{Overrides, WorldChoice, WorldKind};
use pushbench_sim::spec::Visibility;

fn run(controller: &str, task: Task, seed: u64, vis: Visibility, perturb: &str) -> (bool, u32) {
    let mut c = registry::make(controller, ObsKind::State).unwrap();
    let opts = EpisodeOptions {
        visibility: vis,
        ..EpisodeOptions::state()
    };
    let choice = WorldChoice {
        kind: WorldKind::Nominal,
        overrides: Overrides::parse(perturb).unwrap(),
    };
    let r = run_episode_in(
        c.as_mut(),
        EpisodeKey::new(task, seed),
        &opts,
        &choice,
        None,
    )
    .unwrap();
    (r.success, r.steps)
}

#[test]
fn contact_pushes_the_t_through_two_steps_of_latency() {
    // Before the latency was identified these seeds were 0/6 at 2 steps (docs/perturbed.md).
    for seed in 0..6 {
        for vis in [Visibility::Full, Visibility::Shape] {
            let (ok, steps) = run("contact", Task::PushT, seed, vis, "latency_steps=2");
            assert!(ok, "seed {seed} {vis:?}: {steps} steps");
            assert!(steps < 120, "seed {seed} {vis:?}: {steps} steps");
        }
    }
}

#[test]
fn mpc_pushes_letters_through_latency_and_withheld_gains() {
    for (letter, seed, perturb) in [
        ('A', 0, "latency_steps=1"),
        ('S', 1, "latency_steps=2"),
        ('K', 2, "latency_steps=2,kp_factor=0.75,kv_factor=1.25"),
    ] {
        let (ok, steps) = run(
            "mpc",
            Task::Alphabet(letter),
            seed,
            Visibility::Shape,
            perturb,
        );
        assert!(ok, "{letter} seed {seed} {perturb}: {steps} steps");
    }
}

#[test]
fn without_latency_the_nominal_episode_is_unchanged() {
    // A world with every axis at its nominal value (but built through the perturbed path)
    // gives the episode of gym_pusht's world: identification adds no latency.
    for seed in [0, 3] {
        let mut c = registry::make("contact", ObsKind::State).unwrap();
        let key = EpisodeKey::new(Task::PushT, seed);
        let nominal = run_episode(c.as_mut(), key, &EpisodeOptions::state(), None).unwrap();
        let (ok, steps) = run(
            "contact",
            Task::PushT,
            seed,
            Visibility::Full,
            "latency_steps=0",
        );
        assert_eq!((ok, steps), (nominal.success, nominal.steps), "seed {seed}");
    }
}
