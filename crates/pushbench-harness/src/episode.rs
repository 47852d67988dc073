//! One episode: reset, hand the controller its spec, then observe → act → step until the
//! episode terminates (success), the block escapes the arena, the step limit truncates it,
//! or the controller fails.
//!
//! This is the only observe → act → step loop of pushbench: `eval`, `demos` and `perception`
//! run every episode here, so they agree on when an episode ends and why. Everything it
//! records comes from the simulator's ground truth (coverage, pushes, escape), never from the
//! controller. A [`StepHook`] sees the world after the reset and after every step (for GIF
//! frames, dataset frames, perception measurements).
//!
//! The loop is built from one step core that the web app's live, one-step-per-tick loops
//! (`pushbench serve`'s Play and Watch) call too: [`observe`] (what a controller sees),
//! [`guarded`] (a controller call whose errors and panics become failures), [`step_world`]
//! (one step, a refused action a failure) and [`judge`] (the ending rules). So there is one
//! definition of when and why an episode ends. A perturbed world's latency and observation
//! noise sit in the [`Channel`] between controller and world ([`observe_through`],
//! [`step_through`]); the world, its hooks and the recorded outcome stay the truth.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use pushbench_control::{Action, ControlError, Controller, ObsKind, Observation};
use pushbench_sim::env::{EnvConfig, Task};
use pushbench_sim::perturb::{Perturbation, WorldChoice};
use pushbench_sim::spec::Visibility;

use crate::channel::Channel;
use crate::error::HarnessError;
use crate::world::{Embodiment, World, WorldInfo, WorldStep};

/// One episode to run: a task variant and a reset seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct EpisodeKey {
    /// The letter (None for Push-T); sorts before the seed, so results group by letter.
    pub letter: Option<char>,
    /// The reset seed.
    pub seed: u64,
}

impl EpisodeKey {
    /// The episode of `task` reset with `seed`.
    pub fn new(task: Task, seed: u64) -> EpisodeKey {
        EpisodeKey {
            letter: task.letter(),
            seed,
        }
    }

    /// The task of this episode.
    pub fn task(&self) -> Task {
        match self.letter {
            Some(c) => Task::Alphabet(c),
            None => Task::PushT,
        }
    }
}

/// How an episode is set up (the same for every episode of a run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeOptions {
    /// Observation kind fed to the controller.
    pub obs: ObsKind,
    /// What the task spec handed to the controller reveals.
    pub visibility: Visibility,
    /// Camera frame side for vision observations, px.
    pub camera_size_px: usize,
    /// Draw goals from the seed instead of gym_pusht's fixed goal.
    pub random_goal: bool,
    /// Step limit override, steps (None: the task's own, 300 or 720).
    pub max_steps: Option<u32>,
    /// Who pushes: the planar disc or an arm in 3-D.
    pub embodiment: Embodiment,
}

impl EpisodeOptions {
    /// State observations, full visibility, the fixed goal and the task's step limit: how
    /// demonstrations are recorded.
    pub fn state() -> EpisodeOptions {
        EpisodeOptions {
            obs: ObsKind::State,
            visibility: Visibility::Full,
            camera_size_px: 96,
            random_goal: false,
            max_steps: None,
            embodiment: Embodiment::Planar,
        }
    }
}

/// Why an episode failed, as recorded in `episodes.csv` (`failure` column).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// The step limit was reached without success.
    Timeout,
    /// The block left the arena (the planar world; the episode ends there).
    Escaped,
    /// The controller returned an error from `reset` or `act`.
    Controller(String),
    /// The controller panicked.
    Panic(String),
    /// The controller's action was rejected by the simulator (non-finite or absurd).
    InvalidAction(String),
    /// The arms world ended the episode: the block `tipped`, went `off_table` or `off_arena`.
    World(&'static str),
}

impl Failure {
    /// The text form: `timeout`, `escaped`, `controller error: ...`, `controller panic: ...`,
    /// `invalid action: ...`, or the arms world's reason (`tipped`, `off_table`, `off_arena`).
    pub fn describe(&self) -> String {
        match self {
            Failure::Timeout => "timeout".into(),
            Failure::Escaped => "escaped".into(),
            Failure::Controller(e) => format!("controller error: {e}"),
            Failure::Panic(e) => format!("controller panic: {e}"),
            Failure::InvalidAction(e) => format!("invalid action: {e}"),
            Failure::World(reason) => (*reason).into(),
        }
    }

    /// The kind alone (the text before any `:`): `timeout`, `escaped`, `controller error`,
    /// `controller panic`, `invalid action`, `tipped`, `off_table`, `off_arena`.
    pub fn kind(&self) -> &'static str {
        match self {
            Failure::Timeout => "timeout",
            Failure::Escaped => "escaped",
            Failure::Controller(_) => "controller error",
            Failure::Panic(_) => "controller panic",
            Failure::InvalidAction(_) => "invalid action",
            Failure::World(reason) => reason,
        }
    }

    /// Whether the controller itself broke, so the harness should build a fresh one.
    pub fn controller_broke(&self) -> bool {
        matches!(self, Failure::Controller(_) | Failure::Panic(_))
    }

    /// Whether the controller misbehaved (broke, or sent an action the world refuses), as
    /// opposed to an episode that simply ended unsuccessfully (timeout, escape, a block the
    /// arm tipped over or pushed off).
    pub fn is_controller_fault(&self) -> bool {
        self.controller_broke() || matches!(self, Failure::InvalidAction(_))
    }
}

/// How an episode ended: the success rule held, or a [`Failure`] ended it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ending {
    /// The success rule holds.
    Success,
    /// It ended short of success.
    Failed(Failure),
}

impl Ending {
    /// `success`, or the failure's [`Failure::kind`].
    pub fn kind(&self) -> &'static str {
        match self {
            Ending::Success => "success",
            Ending::Failed(f) => f.kind(),
        }
    }

    /// `success`, or the failure's [`Failure::describe`] (`episodes.csv`'s text).
    pub fn describe(&self) -> String {
        match self {
            Ending::Success => "success".into(),
            Ending::Failed(f) => f.describe(),
        }
    }

    /// Whether it is a success.
    pub fn is_success(&self) -> bool {
        matches!(self, Ending::Success)
    }

    /// The failure, None on success.
    pub fn failure(self) -> Option<Failure> {
        match self {
            Ending::Success => None,
            Ending::Failed(f) => Some(f),
        }
    }
}

/// Everything recorded about one episode.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeResult {
    /// Which episode.
    pub key: EpisodeKey,
    /// Reached the success criterion within the step limit.
    pub success: bool,
    /// Control steps taken.
    pub steps: u32,
    /// Pushes counted by the simulator.
    pub pushes: u32,
    /// Coverage at the end, [0, 1].
    pub final_coverage: f64,
    /// Coverage right after the reset, [0, 1].
    pub reset_coverage: f64,
    /// Why it failed (None on success).
    pub failure: Option<Failure>,
    /// Wall time of the whole episode, ms.
    pub wall_ms: f64,
    /// Latency of every `act` call (wall clock), ms.
    pub act_ms: Vec<f64>,
    /// CPU time of every `act` call on its thread, ms: the controller's own cost on one core,
    /// independent of how loaded the machine is (≈0 for an external controller, whose work
    /// happens in another process — its wall-clock latency is what counts there).
    pub act_cpu_ms: Vec<f64>,
    /// The final state observation `[ax, ay, bx, by, θ]` (px, rad): what figure tiles show.
    pub final_state: [f64; 5],
    /// The goal pose `[x px, y px, θ rad]`.
    pub goal: [f64; 3],
    /// The perturbed world the episode ran in (None: gym_pusht's).
    pub perturbation: Option<Perturbation>,
}

/// How the world got to a [`Moment`]: the action taken and what its step returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// The action, px.
    pub action: Action,
    /// The step's reward, `clip(coverage / success_coverage, 0, 1)`.
    pub reward: f64,
    /// The success rule holds after the step.
    pub terminated: bool,
    /// The step limit was reached.
    pub truncated: bool,
}

/// The world at one moment of an episode, as a [`StepHook`] sees it: right after the reset,
/// or right after a step.
#[derive(Debug, Clone, Copy)]
pub struct Moment<'a> {
    /// The state observation the reset or step returned.
    pub obs: [f64; 5],
    /// The info the reset or step returned.
    pub info: &'a WorldInfo,
    /// None right after the reset; else the step that led here.
    pub transition: Option<Transition>,
}

/// Sees the environment after the reset and after every step (video frames, dataset
/// frames, perception measurements). The last call of an episode is its final state.
pub trait StepHook {
    /// Called with the world in its current state and how it got there.
    fn observe(&mut self, world: &mut World, moment: &Moment<'_>);
}

/// The environment configuration of an episode.
pub fn env_config(key: &EpisodeKey, opts: &EpisodeOptions) -> EnvConfig {
    let task = key.task();
    EnvConfig {
        task,
        random_goal: opts.random_goal,
        max_steps: Some(opts.max_steps.unwrap_or(task.default_max_steps())),
    }
}

/// Runs one episode with `controller` in the world of `opts.embodiment`. Environment
/// construction errors (e.g. a letter that does not exist) are the caller's to catch before
/// the run; everything the controller does wrong becomes a recorded [`Failure`].
pub fn run_episode(
    controller: &mut dyn Controller,
    key: EpisodeKey,
    opts: &EpisodeOptions,
    hook: Option<&mut dyn StepHook>,
) -> Result<EpisodeResult, HarnessError> {
    run_episode_in(controller, key, opts, &WorldChoice::nominal(), hook)
}

/// [`run_episode`] in the world `choice` picks for the episode's seed: gym_pusht's, or a
/// perturbed one (its physics in the world, its latency and noise in the [`Channel`]
/// between the controller and the world; planar embodiment only).
pub fn run_episode_in(
    controller: &mut dyn Controller,
    key: EpisodeKey,
    opts: &EpisodeOptions,
    choice: &WorldChoice,
    mut hook: Option<&mut dyn StepHook>,
) -> Result<EpisodeResult, HarnessError> {
    let start = Instant::now();
    let perturbation = choice.perturbation(key.seed);
    let mut env = World::new(opts.embodiment, env_config(&key, opts))?;
    env.set_perturbation(perturbation)?;
    let (first_obs, info) = env.reset(key.seed)?;
    let spec = env.spec(opts.visibility)?;
    let mut channel = Channel::for_episode(perturbation.as_ref(), key.seed, info.pos_agent);
    let mut result = EpisodeResult {
        key,
        success: false,
        steps: 0,
        pushes: info.pushes,
        final_coverage: info.coverage,
        reset_coverage: info.coverage,
        failure: None,
        wall_ms: 0.0,
        act_ms: Vec::new(),
        act_cpu_ms: Vec::new(),
        final_state: first_obs,
        goal: env.goal(),
        perturbation,
    };
    if let Some(h) = hook.as_deref_mut() {
        let moment = Moment {
            obs: first_obs,
            info: &info,
            transition: None,
        };
        h.observe(&mut env, &moment);
    }
    result.failure = match guarded(|| controller.reset(&spec)) {
        Err(f) => Some(f),
        Ok(()) => drive(controller, &mut env, &mut channel, opts, &mut result, hook),
    };
    result.success = result.failure.is_none();
    result.final_coverage = env.coverage();
    result.pushes = env.pushes();
    result.steps = env.steps();
    result.final_state = env.obs();
    result.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    Ok(result)
}

/// CPU time consumed by the calling thread so far, ms (the arms' thread clock, one for all).
fn thread_cpu_ms() -> f64 {
    pushbench_arms::bench::thread_cpu_s() * 1e3
}

/// The observe → act → step loop; returns the failure, or None on success.
fn drive(
    controller: &mut dyn Controller,
    env: &mut World,
    channel: &mut Channel,
    opts: &EpisodeOptions,
    result: &mut EpisodeResult,
    mut hook: Option<&mut dyn StepHook>,
) -> Option<Failure> {
    let limit = env.config().max_steps.unwrap_or(u32::MAX);
    result.act_ms.reserve(limit.min(10_000) as usize);
    result.act_cpu_ms.reserve(limit.min(10_000) as usize);
    loop {
        let obs = observe_through(env, channel, opts.obs, opts.camera_size_px);
        let t = Instant::now();
        let cpu = thread_cpu_ms();
        let action = guarded(|| controller.act(&obs));
        result.act_cpu_ms.push(thread_cpu_ms() - cpu);
        result.act_ms.push(t.elapsed().as_secs_f64() * 1e3);
        let action = match action {
            Ok(a) => a,
            Err(f) => return Some(f),
        };
        let step = match step_through(env, channel, action) {
            Ok(s) => s,
            Err(f) => return Some(f),
        };
        if let Some(h) = hook.as_deref_mut() {
            let moment = Moment {
                obs: step.obs,
                info: &step.info,
                transition: Some(Transition {
                    action,
                    reward: step.reward,
                    terminated: step.info.is_success,
                    truncated: step.truncated,
                }),
            };
            h.observe(env, &moment);
        }
        if let Some(ending) = judge(&step) {
            return ending.failure();
        }
    }
}

/// What a controller of `kind` observes of `world` now: the state, or the camera frame of
/// `camera_size_px` × `camera_size_px` px.
pub fn observe(world: &mut World, kind: ObsKind, camera_size_px: usize) -> Observation {
    match kind {
        ObsKind::State => Observation::State(world.obs()),
        ObsKind::Vision => Observation::Pixels(world.observation_frame(camera_size_px)),
    }
}

/// [`observe`] through `channel`: a state observation with the channel's noise, a camera
/// frame through the channel's camera (the world's own frame for recordings is untouched).
pub fn observe_through(
    world: &mut World,
    channel: &mut Channel,
    kind: ObsKind,
    camera_size_px: usize,
) -> Observation {
    match observe(world, kind, camera_size_px) {
        Observation::State(s) => Observation::State(channel.state(s)),
        Observation::Pixels(frame) => Observation::Pixels(channel.image(frame)),
    }
}

/// [`step_world`] through `channel`: the controller's `action` is checked at once (a refused
/// one fails the episode when it is sent), and the world steps toward the action that
/// arrives now (the one sent the channel's latency ago).
pub fn step_through(
    world: &mut World,
    channel: &mut Channel,
    action: Action,
) -> Result<WorldStep, Failure> {
    if channel.latency_steps() > 0 {
        pushbench_sim::env::validate_action(action)
            .map_err(|e| Failure::InvalidAction(e.to_string()))?;
    }
    step_world(world, channel.send(action))
}

/// One step of `world` toward `action` (px); an action the world refuses (non-finite or
/// absurd) is [`Failure::InvalidAction`].
pub fn step_world(world: &mut World, action: Action) -> Result<WorldStep, Failure> {
    world
        .step(action)
        .map_err(|e| Failure::InvalidAction(e.to_string()))
}

/// The ending rules, in their order of precedence: success, then the world's own ending
/// (the planar block escaping; an arm's block `tipped`, `off_table`, `off_arena`), then the
/// step limit. None: the episode goes on.
pub fn judge(step: &WorldStep) -> Option<Ending> {
    if step.info.is_success {
        return Some(Ending::Success);
    }
    match step.info.failure {
        Some("escaped") => Some(Ending::Failed(Failure::Escaped)),
        Some(reason) => Some(Ending::Failed(Failure::World(reason))),
        None if step.truncated => Some(Ending::Failed(Failure::Timeout)),
        None => None,
    }
}

/// Runs a controller call (build, reset, act), turning its errors into
/// [`Failure::Controller`] and its panics into [`Failure::Panic`].
pub fn guarded<T>(f: impl FnOnce() -> Result<T, ControlError>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(Failure::Controller(e.to_string())),
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(Failure::Panic(msg))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::spec::TaskSpec;

    struct Scripted(Vec<Result<Action, ControlError>>, bool);

    impl Controller for Scripted {
        fn reset(&mut self, _spec: &TaskSpec) -> Result<(), ControlError> {
            Ok(())
        }
        fn act(&mut self, _obs: &Observation) -> Result<Action, ControlError> {
            if self.1 {
                panic!("boom");
            }
            if self.0.is_empty() {
                return Err(ControlError::Invalid("out of actions".into()));
            }
            self.0.remove(0)
        }
    }

    fn opts() -> EpisodeOptions {
        EpisodeOptions {
            max_steps: Some(3),
            ..EpisodeOptions::state()
        }
    }

    fn key() -> EpisodeKey {
        EpisodeKey::new(Task::PushT, 0)
    }

    /// Records what the hook is shown.
    #[derive(Default)]
    struct Log(Vec<(u32, Option<Transition>, [f64; 5])>);

    impl StepHook for Log {
        fn observe(&mut self, env: &mut World, moment: &Moment<'_>) {
            assert_eq!(env.obs(), moment.obs);
            self.0.push((env.steps(), moment.transition, moment.obs));
        }
    }

    /// The observations a controller was shown, and the state the world was in (hook).
    struct Seen(Vec<[f64; 5]>, Vec<Action>);

    impl Controller for Seen {
        fn reset(&mut self, _spec: &TaskSpec) -> Result<(), ControlError> {
            Ok(())
        }
        fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
            if let Observation::State(s) = obs {
                self.0.push(*s);
            }
            Ok(self
                .1
                .get(self.0.len() - 1)
                .copied()
                .unwrap_or([100.0, 100.0]))
        }
    }

    fn world_with(text: &str) -> WorldChoice {
        WorldChoice {
            kind: pushbench_sim::perturb::WorldKind::Nominal,
            overrides: pushbench_sim::perturb::Overrides::parse(text).unwrap(),
        }
    }

    /// The world's states (hook) of an episode sending `actions`.
    fn states(choice: &WorldChoice, actions: &[Action]) -> (Vec<[f64; 5]>, Seen) {
        let opts = EpisodeOptions {
            max_steps: Some(actions.len() as u32),
            ..EpisodeOptions::state()
        };
        let mut c = Seen(Vec::new(), actions.to_vec());
        let mut log = Log::default();
        run_episode_in(&mut c, key(), &opts, choice, Some(&mut log)).unwrap();
        (log.0.iter().map(|m| m.2).collect(), c)
    }

    /// The camera frames a vision controller was shown.
    struct Frames(Vec<pushbench_sim::render::Rgb8Image>);

    impl Controller for Frames {
        fn reset(&mut self, _spec: &TaskSpec) -> Result<(), ControlError> {
            Ok(())
        }
        fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
            if let Observation::Pixels(f) = obs {
                self.0.push(f.clone());
            }
            Ok([300.0, 250.0 + 10.0 * self.0.len() as f64])
        }
    }

    /// The world's own camera frames (hook).
    #[derive(Default)]
    struct Truth(Vec<pushbench_sim::render::Rgb8Image>);

    impl StepHook for Truth {
        fn observe(&mut self, env: &mut World, _moment: &Moment<'_>) {
            self.0.push(env.observation_frame(96));
        }
    }

    /// The frames a vision controller saw and the world's own, over a short episode.
    fn frames(choice: &WorldChoice) -> (Vec<pushbench_sim::render::Rgb8Image>, Truth) {
        let opts = EpisodeOptions {
            obs: ObsKind::Vision,
            max_steps: Some(4),
            ..EpisodeOptions::state()
        };
        let (mut c, mut truth) = (Frames(Vec::new()), Truth::default());
        run_episode_in(&mut c, key(), &opts, choice, Some(&mut truth)).unwrap();
        (c.0, truth)
    }

    #[test]
    fn a_vision_controller_sees_the_perturbed_camera_while_the_world_keeps_its_frames() {
        let (nominal, truth) = frames(&WorldChoice::nominal());
        assert_eq!(
            nominal[..],
            truth.0[..nominal.len()],
            "gym_pusht's camera is the truth"
        );
        let (zeroed, _) = frames(&world_with("camera_scale=1,image_noise_levels=0"));
        assert_eq!(zeroed, nominal, "nominal camera axes: bit for bit");
        let (shifted, truth) = frames(&world_with("camera_shift_x_px=1"));
        assert_eq!(
            truth.0[..shifted.len()],
            nominal[..],
            "recordings stay the truth"
        );
        for (s, n) in shifted.iter().zip(&nominal) {
            // Every column moved one px right (the first repeats the edge).
            for y in 0..96 {
                for x in 1..96 {
                    let (i, j) = ((y * 96 + x) * 3, (y * 96 + x - 1) * 3);
                    assert_eq!(s.data[i..i + 3], n.data[j..j + 3], "({x}, {y})");
                }
            }
        }
        let (noisy, _) = frames(&world_with("image_noise_levels=3"));
        assert_eq!(
            noisy,
            frames(&world_with("image_noise_levels=3")).0,
            "seeded"
        );
        assert_ne!(noisy, nominal);
    }

    #[test]
    fn latency_delays_the_applied_action_by_exactly_k_steps() {
        // Push-T seed 0 starts the pusher at (264, 299)... whatever it is: the world gets
        // that hold target until the first action arrives.
        let mut env = World::new(Embodiment::Planar, env_config(&key(), &opts())).unwrap();
        let hold = env.reset(0).unwrap().1.pos_agent;
        let sent: Vec<Action> = (0..10)
            .map(|i| [200.0 + 12.0 * f64::from(i), 150.0 + 20.0 * f64::from(i)])
            .collect();
        let (direct, _) = states(&WorldChoice::nominal(), &sent);
        for k in 1..=2 {
            let (delayed, seen) = states(&world_with(&format!("latency_steps={k}")), &sent);
            let mut shifted = vec![hold; k];
            shifted.extend_from_slice(&sent[..sent.len() - k]);
            let (want, _) = states(&WorldChoice::nominal(), &shifted);
            assert_eq!(delayed, want, "latency {k}");
            assert_ne!(delayed, direct);
            // The controller saw the world's true states (no noise axis set).
            assert_eq!(seen.0[..], delayed[..sent.len()]);
        }
    }

    #[test]
    fn the_controller_sees_noisy_states_while_the_world_stays_true() {
        let sent = vec![[300.0, 300.0]; 30];
        let (truth, _) = states(&WorldChoice::nominal(), &sent);
        let (world, seen) = states(&world_with("obs_noise_px=1,obs_noise_deg=0.5"), &sent);
        assert_eq!(world, truth, "noise changed the world");
        let mut max_px: f64 = 0.0;
        for (s, t) in seen.0.iter().zip(&truth) {
            assert_ne!(s, t);
            for k in 0..4 {
                max_px = max_px.max((s[k] - t[k]).abs());
            }
            let d = (s[4] - t[4] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(d.abs() < 6.0 * 0.5_f64.to_radians(), "{d}");
        }
        assert!(max_px > 0.5 && max_px < 6.0, "{max_px}");
        // Deterministic: the same episode sees the same noise.
        let (_, again) = states(&world_with("obs_noise_px=1,obs_noise_deg=0.5"), &sent);
        assert_eq!(again.0, seen.0);
    }

    #[test]
    fn a_perturbed_episode_records_its_world_and_states_it_under_full() {
        let choice = WorldChoice {
            kind: pushbench_sim::perturb::WorldKind::Perturbed,
            overrides: Default::default(),
        };
        let mut c = Scripted(vec![Ok([100.0, 100.0]); 3], false);
        let r = run_episode_in(&mut c, key(), &opts(), &choice, None).unwrap();
        assert_eq!(
            r.perturbation,
            Some(pushbench_sim::perturb::Perturbation::draw(0))
        );
        let mut c = Scripted(vec![Ok([100.0, 100.0]); 3], false);
        let r = run_episode(&mut c, key(), &opts(), None).unwrap();
        assert_eq!(r.perturbation, None);
        // Arms worlds refuse a perturbation (planar only so far).
        let arm = EpisodeOptions {
            embodiment: Embodiment::Franka,
            ..opts()
        };
        let mut c = Scripted(vec![], false);
        let err = run_episode_in(&mut c, key(), &arm, &choice, None).unwrap_err();
        assert!(err.to_string().contains("planar"), "{err}");
    }

    #[test]
    fn timeout_after_the_step_limit() {
        let mut c = Scripted(vec![Ok([100.0, 100.0]); 5], false);
        let mut log = Log::default();
        let r = run_episode(&mut c, key(), &opts(), Some(&mut log)).unwrap();
        assert_eq!(
            (r.success, r.steps, r.failure),
            (false, 3, Some(Failure::Timeout))
        );
        assert_eq!(r.act_ms.len(), 3);
        // The reset, then every step with its action; the last one is the final state.
        let steps: Vec<u32> = log.0.iter().map(|m| m.0).collect();
        assert_eq!(steps, vec![0, 1, 2, 3]);
        assert!(log.0[0].1.is_none());
        let last = log.0[3].1.unwrap();
        assert_eq!(last.action, [100.0, 100.0]);
        assert!(last.truncated && !last.terminated);
        assert_eq!(log.0[3].2, r.final_state);
    }

    #[test]
    fn an_arm_episode_runs_through_the_same_loop() {
        // The Franka's tip is driven toward the target; the hook sees the reset and every
        // step, the episode times out at the limit like a planar one.
        let target = [256.0, 420.0];
        let mut c = Scripted(vec![Ok(target); 5], false);
        let mut log = Log::default();
        let opts = EpisodeOptions {
            embodiment: Embodiment::Franka,
            ..opts()
        };
        let r = run_episode(&mut c, key(), &opts, Some(&mut log)).unwrap();
        assert_eq!(
            (r.success, r.steps, r.failure),
            (false, 3, Some(Failure::Timeout))
        );
        let steps: Vec<u32> = log.0.iter().map(|m| m.0).collect();
        assert_eq!(steps, vec![0, 1, 2, 3]);
        let dist = |o: [f64; 5]| (o[0] - target[0]).hypot(o[1] - target[1]);
        assert!(
            dist(r.final_state) < dist(log.0[0].2) - 20.0,
            "the tip did not approach the target: {:?} -> {:?}",
            log.0[0].2,
            r.final_state
        );
    }

    #[test]
    fn judge_puts_success_first_then_the_world_then_the_step_limit() {
        let step = |is_success, failure, truncated| WorldStep {
            obs: [0.0; 5],
            reward: 0.0,
            truncated,
            info: WorldInfo {
                pos_agent: [0.0, 0.0],
                block_pose: [0.0; 3],
                goal_pose: [0.0; 3],
                n_contacts: 0,
                coverage: 0.0,
                is_success,
                pushes: 0,
                failure,
            },
        };
        let failed = |f| Some(Ending::Failed(f));
        assert_eq!(judge(&step(false, None, false)), None);
        assert_eq!(
            judge(&step(true, Some("escaped"), true)),
            Some(Ending::Success)
        );
        assert_eq!(
            judge(&step(false, Some("escaped"), true)),
            failed(Failure::Escaped)
        );
        assert_eq!(
            judge(&step(false, Some("tipped"), true)),
            failed(Failure::World("tipped"))
        );
        assert_eq!(judge(&step(false, None, true)), failed(Failure::Timeout));
        let kinds: Vec<&str> = [
            Ending::Success,
            Ending::Failed(Failure::World("off_table")),
            Ending::Failed(Failure::Controller("x: y".into())),
            Ending::Failed(Failure::Panic("boom".into())),
            Ending::Failed(Failure::InvalidAction("nan".into())),
        ]
        .iter()
        .map(Ending::kind)
        .collect();
        assert_eq!(
            kinds,
            [
                "success",
                "off_table",
                "controller error",
                "controller panic",
                "invalid action"
            ]
        );
        assert_eq!(
            Ending::Failed(Failure::Controller("x: y".into())).describe(),
            "controller error: x: y"
        );
    }

    #[test]
    fn controller_errors_panics_and_bad_actions_are_failures() {
        let mut c = Scripted(vec![Ok([100.0, 100.0])], false);
        let r = run_episode(&mut c, key(), &opts(), None).unwrap();
        assert_eq!(r.steps, 1);
        assert_eq!(
            r.failure.as_ref().map(Failure::describe).as_deref(),
            Some("controller error: out of actions")
        );
        let mut c = Scripted(vec![Ok([f64::NAN, 1.0])], false);
        let r = run_episode(&mut c, key(), &opts(), None).unwrap();
        let f = r.failure.unwrap();
        assert!(f.describe().starts_with("invalid action: "));
        assert!(f.is_controller_fault() && !f.controller_broke());
        let mut c = Scripted(vec![], true);
        let r = run_episode(&mut c, key(), &opts(), None).unwrap();
        assert_eq!(r.failure, Some(Failure::Panic("boom".into())));
        assert!(!Failure::Timeout.is_controller_fault() && !Failure::Escaped.is_controller_fault());
    }
}
