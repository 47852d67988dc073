//! The harness's two ways an episode ends early, driven end to end: success on the step the
//! success rule first holds (gym_pusht's own terminating step, `fixtures/terminations.json`),
//! and escape on the step the world first flags the block outside the arena.

use pushbench_control::{Action, ControlError, Controller, Observation};
use pushbench_harness::{
    EpisodeKey, EpisodeOptions, Failure, Moment, StepHook, Transition, World, run_episode,
};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::rng::NumpyRng;
use pushbench_sim::spec::TaskSpec;

/// Plays a fixed list of actions and counts how many it was asked for.
struct Replay {
    actions: Vec<Action>,
    asked: usize,
}

impl Controller for Replay {
    fn reset(&mut self, _spec: &TaskSpec) -> Result<(), ControlError> {
        self.asked = 0;
        Ok(())
    }

    fn act(&mut self, _obs: &Observation) -> Result<Action, ControlError> {
        let a = self.actions.get(self.asked).copied();
        self.asked += 1;
        a.ok_or_else(|| ControlError::Invalid("out of actions".into()))
    }
}

/// Records every transition the harness shows its hook.
#[derive(Default)]
struct Transitions(Vec<Transition>);

impl StepHook for Transitions {
    fn observe(&mut self, _world: &mut World, moment: &Moment<'_>) {
        self.0.extend(moment.transition);
    }
}

fn pair(v: &serde_json::Value) -> [f64; 2] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]
}

/// Replaying gym_pusht's successful trajectories, every episode succeeds on exactly the step
/// gym_pusht terminated on, with its coverage and final state, and the controller is not
/// asked for another action after it.
#[test]
fn success_ends_the_episode_on_gym_pushts_terminating_step() {
    let path = format!(
        "{}/../../fixtures/terminations.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fixture: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let episodes = fixture["episodes"].as_array().unwrap();
    assert!(episodes.len() >= 10, "{} episodes", episodes.len());
    for e in episodes {
        let seed = e["seed"].as_u64().unwrap();
        let actions: Vec<Action> = e["actions"].as_array().unwrap().iter().map(pair).collect();
        let steps = e["steps"].as_array().unwrap();
        let last = &steps[steps.len() - 1];
        assert_eq!(last["terminated"], true, "seed {seed}");
        // One spare action: a harness that ran past the success would play it.
        let mut c = Replay {
            actions: [&actions[..], &[[256.0, 256.0]]].concat(),
            asked: 0,
        };
        let mut hook = Transitions::default();
        let key = EpisodeKey::new(Task::PushT, seed);
        let r = run_episode(&mut c, key, &EpisodeOptions::state(), Some(&mut hook)).unwrap();
        assert!(r.success, "seed {seed}: {:?}", r.failure);
        assert_eq!(r.failure, None, "seed {seed}");
        assert_eq!(r.steps as usize, steps.len(), "seed {seed}");
        assert_eq!(c.asked, steps.len(), "seed {seed}: asked past the success");
        // Coverage is shapely's there and our clipping here: equal to 1e-9, as the world's
        // own fixture test holds it; the state is bit-exact.
        let coverage = last["coverage"].as_f64().unwrap();
        assert!(
            (r.final_coverage - coverage).abs() <= 1e-9,
            "seed {seed}: {} vs {coverage}",
            r.final_coverage
        );
        let obs: Vec<f64> = last["obs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(r.final_state.to_vec(), obs, "seed {seed}");
        assert!(r.final_coverage > 0.95);
        let terminated: Vec<bool> = hook.0.iter().map(|t| t.terminated).collect();
        assert_eq!(terminated.len(), steps.len());
        assert!(terminated[..steps.len() - 1].iter().all(|t| !t) && terminated[steps.len() - 1]);
    }
}

/// Uniform actions in the arena with 5 % far outside it (the soak), from a seeded
/// generator: the pusher then tunnels and knocks the block through a wall.
fn wild_actions(seed: u64, n: usize) -> Vec<Action> {
    let mut rng = NumpyRng::from_seed(u128::from(seed) + 5000);
    (0..n)
        .map(|_| {
            if rng.random() < 0.05 {
                [rng.uniform(-1500.0, 2000.0), rng.uniform(-1500.0, 2000.0)]
            } else {
                [rng.uniform(0.0, 512.0), rng.uniform(0.0, 512.0)]
            }
        })
        .collect()
}

/// The step on which a raw environment (no harness) first flags the escape when these
/// actions are replayed from the reset of `seed`, with the observation there; None if the
/// block is never flagged or the success rule holds first.
fn first_escape(seed: u64, actions: &[Action]) -> Option<(u32, [f64; 5])> {
    let mut env = Env::new(EnvConfig {
        task: Task::PushT,
        random_goal: false,
        max_steps: None,
    })
    .unwrap();
    env.reset(Some(seed));
    for (k, &a) in actions.iter().enumerate() {
        let s = env.step(a).unwrap();
        if s.terminated {
            return None;
        }
        if s.info.escaped {
            return Some((k as u32 + 1, s.obs));
        }
    }
    None
}

/// An escape ends the episode as a failure on the very step the world flags it, before the
/// step limit, and the controller is not asked for more.
#[test]
fn escape_ends_the_episode_on_the_flagged_step() {
    let mut escapes = 0;
    for seed in [1, 5, 43] {
        let actions = wild_actions(seed, 300);
        let Some((step, obs)) = first_escape(seed, &actions) else {
            continue;
        };
        escapes += 1;
        let mut c = Replay { actions, asked: 0 };
        let key = EpisodeKey::new(Task::PushT, seed);
        let r = run_episode(&mut c, key, &EpisodeOptions::state(), None).unwrap();
        assert_eq!(r.failure, Some(Failure::Escaped), "seed {seed}");
        assert_eq!(
            r.failure.as_ref().map(Failure::describe).as_deref(),
            Some("escaped")
        );
        assert!(!r.success && !Failure::Escaped.is_controller_fault());
        assert_eq!(r.steps, step, "seed {seed}");
        assert!(step < 300, "seed {seed}: escaped before the step limit");
        assert_eq!(c.asked, step as usize, "seed {seed}: asked past the escape");
        assert_eq!(r.final_state, obs, "seed {seed}");
    }
    assert_eq!(
        escapes, 3,
        "every one of these soaks escapes within 300 steps"
    );
}
