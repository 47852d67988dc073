//! A failed reset clears the previous episode in every controller: the next `act` is
//! "no episode" (`ControlError::NotReset`), never an action for the old goal and shape.
//! Each controller is reset well, acts, then gets a spec that fails (validation, or the
//! controller's own requirements), and must refuse to act until a reset succeeds.

use pushbench_control::external::ExternalController;
use pushbench_control::{ControlError, Controller, ObsKind, Observation, registry};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;
use pushbench_sim::spec::{TaskSpec, Visibility};

/// A reset that validation refuses (Chipmunk would abort on `dt = 0`).
fn zero_dt(task: Task) -> TaskSpec {
    let mut spec = TaskSpec::for_task(task, Visibility::Full).unwrap();
    spec.dt = Some(0.0);
    spec
}

fn state_obs(task: Task) -> Observation {
    let mut env = Env::new(EnvConfig::benchmark(task)).unwrap();
    env.reset(Some(3));
    Observation::State(env.obs())
}

fn frame(task: Task) -> Observation {
    let mut env = Env::new(EnvConfig::benchmark(task)).unwrap();
    env.reset(Some(3));
    Observation::Pixels(env.render(96, false))
}

/// Reset with `good`, act once, reset with `bad` (must fail), act (must be NotReset), reset
/// with `good` again and act (must work).
fn check(
    name: &str,
    mut c: Box<dyn Controller>,
    good: &TaskSpec,
    bad: &TaskSpec,
    obs: &Observation,
) {
    c.reset(good)
        .unwrap_or_else(|e| panic!("{name}: good reset: {e}"));
    c.act(obs)
        .unwrap_or_else(|e| panic!("{name}: act after a good reset: {e}"));
    assert!(c.reset(bad).is_err(), "{name}: the bad reset was accepted");
    assert_eq!(
        c.act(obs),
        Err(ControlError::NotReset),
        "{name}: act after a failed reset must be 'no episode'"
    );
    c.reset(good).unwrap();
    c.act(obs)
        .unwrap_or_else(|e| panic!("{name}: act after recovering: {e}"));
}

#[test]
fn every_state_controller_forgets_its_episode_on_a_failed_reset() {
    for (name, task) in [
        ("contact", Task::PushT),
        ("mpc", Task::Alphabet('K')),
        ("dubins", Task::PushT),
        ("dubins-refined", Task::PushT),
        ("hold", Task::PushT),
        ("random", Task::PushT),
    ] {
        let good = TaskSpec::for_task(task, Visibility::Full).unwrap();
        let c = registry::make(name, ObsKind::State).unwrap();
        check(name, c, &good, &zero_dt(task), &state_obs(task));
    }
}

#[test]
fn a_reset_the_controller_itself_refuses_clears_the_episode_too() {
    // Valid specs that mpc and contact cannot work with (no shape under `blind`).
    for (name, task) in [("mpc", Task::Alphabet('K')), ("contact", Task::PushT)] {
        let good = TaskSpec::for_task(task, Visibility::Full).unwrap();
        let blind = TaskSpec::for_task(task, Visibility::Blind).unwrap();
        assert_eq!(blind.validate(), Ok(()));
        let c = registry::make(name, ObsKind::State).unwrap();
        check(name, c, &good, &blind, &state_obs(task));
    }
}

#[test]
fn the_vision_wrapper_forgets_its_episode_on_a_failed_reset() {
    for name in ["contact", "mpc"] {
        let task = Task::PushT;
        let good = TaskSpec::for_task(task, Visibility::Full).unwrap();
        let c = registry::make(name, ObsKind::Vision).unwrap();
        check(
            &format!("{name} (vision)"),
            c,
            &good,
            &zero_dt(task),
            &frame(task),
        );
    }
    // A frame of the wrong size after the failed reset is still "no episode", not a
    // perception error: nothing of the old episode is consulted.
    let mut c = registry::make("contact", ObsKind::Vision).unwrap();
    c.reset(&TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap())
        .unwrap();
    assert!(c.reset(&zero_dt(Task::PushT)).is_err());
    let tiny = Observation::Pixels(Rgb8Image {
        width: 1,
        height: 1,
        data: vec![0; 3],
    });
    assert_eq!(c.act(&tiny), Err(ControlError::NotReset));
}

#[test]
fn an_external_controller_forgets_its_episode_on_a_failed_reset() {
    // A process that accepts any reset and answers every observation: only the
    // controller's own bookkeeping can refuse to act.
    let script = r#"while IFS= read -r l; do case "$l" in *reset*) echo '{"ok": true}';; *) echo '{"action": [1, 2]}';; esac; done"#;
    let c =
        ExternalController::new(script, ObsKind::State, std::time::Duration::from_secs(5)).unwrap();
    let good = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
    check(
        "ext",
        Box::new(c),
        &good,
        &zero_dt(Task::PushT),
        &state_obs(Task::PushT),
    );
}
