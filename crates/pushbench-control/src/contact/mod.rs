//! `contact`: a geometric hybrid feedback controller for Push-T (and any block given by a
//! polygon spec).
//!
//! Each step it estimates the full state (the pusher's velocity from its exact PD model, the
//! block's carried velocity from the quasi-static model), then runs the phase machine:
//! plan a face and a forward path for the block, approach that face around the block, push
//! along the path with per-step replanning, and replan or recover when the face is lost,
//! walls get in the way, or progress stalls. See `docs/contact.md`.
//!
//! Module map:
//! - the block's shape (polygon, faces, pieces, distances) is [`crate::model::shape`]'s, the
//!   CoG and I/m identification [`crate::model::identify::replay`]'s (over [`model`]).
//! - [`model`]: a Chipmunk-order replay of the quasi-static push (the closed form is
//!   `pushbench_planar::push_model`; vectors, polygons, Dubins words and the PD pusher are
//!   `pushbench_planar`'s too).
//! - [`face_pushes`]: the contact library (face pushes through the CoG and offset pushes).
//! - [`path`]: the centre of gravity's path while a face is pushed (Dubins words).
//! - [`approach`]: collision-free disc paths around the block and their tracking.
//! - [`planner`]: choosing the face and path that reach the goal soonest.
//! - [`phases`]: the plan → approach → push → replan state machine.

pub mod approach;
pub mod face_pushes;
pub mod model;
pub mod path;
pub mod phases;
pub mod planner;
pub mod track;

use pushbench_planar::constants::walls_inside;
use pushbench_planar::geometry::{Point, clamp_to_box, norm, sub, to_world};
use pushbench_planar::polygon::bounds;
use pushbench_planar::push_model::Inertia;
use pushbench_planar::pusher::PusherState;
use pushbench_sim::spec::{TaskSpec, Visibility};

use crate::model::identify::pusher_gains::DRIVE_REFITS_AT;
use crate::model::identify::{
    FrictionConfig, FrictionFit, IdentifyConfig, PusherId, ReplayFit, Sample, SlideId,
};
use crate::model::shape::BlockShape;
use crate::{Action, ControlError, Controller, Observation};
use face_pushes::ContactLibrary;
use model::{MAX_STRETCH_STEPS, ModelState, QuasiStaticModel, Stretch, StretchReplay};
use phases::{Context, Phase, PhaseConfig, Stats};
use planner::{Arena, PlannerConfig};
use std::collections::VecDeque;

/// Tunables of the contact controller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactConfig {
    /// Planner tunables.
    pub planner: PlannerConfig,
    /// State-machine tunables.
    pub phases: PhaseConfig,
}

/// How much faster than the slide-limited push speed an approach may move (it slows to its
/// end, where it meets the block, at the motion limits' deceleration).
pub const APPROACH_OVER_PUSH_SPEED: f64 = 3.0;

/// How the speed caps of a planar world whose block slides (a perturbed world's viscous
/// damping) differ from an arm's table, where the caps above hold throughout.
///
/// The slide only matters where the disc lets go, so in a planar world the cruise may run
/// [`PLANAR_CRUISE_OVER_PUSH_SPEED`] times the slide-limited speed and slow to it over a
/// finish stretched [`PLANAR_FINISH_STRETCH`] times; approaches may run
/// [`PLANAR_APPROACH_OVER_PUSH_SPEED`] times as fast. Measured on Push-T, `full`, perturbed
/// worlds: seeds 0..99 87 % → 94 %, held-out seeds 200..399 85.0 % → 93.0 % (a push capped at
/// the release speed over its whole path ran out of steps). The arms' rows were measured with
/// the caps above and keep them.
pub const PLANAR_CRUISE_OVER_PUSH_SPEED: f64 = 5.0;
/// See [`PLANAR_CRUISE_OVER_PUSH_SPEED`].
pub const PLANAR_FINISH_STRETCH: f64 = 3.0;
/// See [`PLANAR_CRUISE_OVER_PUSH_SPEED`].
pub const PLANAR_APPROACH_OVER_PUSH_SPEED: f64 = 10.0;

/// Steps of the stretches the mass-property fit replays in a planar world (one on an arm,
/// whose rows were measured with one). Push-T, `shape`, perturbed worlds, with the pusher
/// filtered through its drive ([`PusherId::filtered`]): seeds 0..199 37.0 % → 44.0 %,
/// held-out seeds 200..399 32.5 % → 46.0 % (one-step samples from noisy starts read the
/// observation noise as mass properties).
pub const PLANAR_STRETCH_STEPS: usize = 3;

impl ContactConfig {
    /// The tunables with the push speeds capped so that the block's slide after release,
    /// as identified so far, stays within [`PhaseConfig::slide_allow_px`]; approaches, which
    /// touch the block only where they end, may go [`APPROACH_OVER_PUSH_SPEED`] times as fast
    /// (in a `planar` world the caps of [`PLANAR_CRUISE_OVER_PUSH_SPEED`]).
    /// Where the block slides, a single push that keeps straying is given up for a staged
    /// one ([`phases::LOOPED_PUSH_REPLANS`]).
    fn capped(&self, slide: &SlideId, planar: bool) -> (PlannerConfig, PhaseConfig) {
        let (mut planner, mut phases) = (self.planner, self.phases);
        let v = slide.push_speed_limit_px_s(phases.slide_allow_px);
        if !v.is_finite() {
            return (planner, phases);
        }
        let (cruise, approach) = if planar {
            phases.finish_px *= PLANAR_FINISH_STRETCH;
            (
                PLANAR_CRUISE_OVER_PUSH_SPEED,
                PLANAR_APPROACH_OVER_PUSH_SPEED,
            )
        } else {
            (1.0, APPROACH_OVER_PUSH_SPEED)
        };
        planner.push_speed_px_s = planner.push_speed_px_s.min(v);
        phases.cruise_push_speed_px_s = phases.cruise_push_speed_px_s.min(cruise * v);
        phases.looped_push_replans = Some(phases::LOOPED_PUSH_REPLANS);
        planner.approach_speed_px_s = planner.approach_speed_px_s.min(approach * v);
        phases.motion.v_max_px_s = phases.motion.v_max_px_s.min(approach * v);
        (planner, phases)
    }
}

/// What the controller remembers between steps of an episode.
struct Episode {
    shape: BlockShape,
    model: QuasiStaticModel,
    lib: ContactLibrary,
    goal: [f64; 3],
    goal_pieces: Vec<Vec<Point>>,
    arena: Arena,
    action_bounds: [f64; 4],
    phase: Phase,
    /// Last observation, the target the world applies in the step after it (the action
    /// sent, or under latency an earlier one), and the model's prediction of the outcome.
    last: Option<(ModelState, Point, ModelState)>,
    /// The pusher's observed positions and the actions sent: the action latency (never
    /// stated) and, when the spec withholds them, the PD gains are fitted to them.
    drive: PusherId,
    /// Whether the spec states the PD gains, dt and substeps.
    gains_given: bool,
    /// Whether the world is planar (no arm): there the drive's latency is identified (an
    /// arm's tip lags its reference through the arm's dynamics, which a step delay does not
    /// describe) and a sliding block gets the planar speed caps.
    planar: bool,
    /// How far (px) an observed pusher position may miss the drive's prediction before the
    /// drive and the latency are refitted.
    tracking_tolerance_px: f64,
    /// Control steps so far.
    steps: u32,
    /// Whether the last modelled step had the disc on the block.
    last_contact: bool,
    /// Online estimate of the withheld mass distribution (`None` when the spec gives it).
    identifier: Option<ReplayFit<Stretch>>,
    /// The consecutive push steps that ended at the last one (state before, action), for
    /// the mass-property fit's stretches.
    stretch: VecDeque<(ModelState, Point)>,
    /// Online estimate of the withheld disc–block friction (`None` when the spec gives it).
    friction_fit: Option<FrictionFit<ModelState>>,
    /// Disc radius, px.
    radius_px: f64,
    /// The block's slide after release (none in gym_pusht's world; on a table it caps the
    /// push speed).
    slide: SlideId,
    /// What the phase machine did so far.
    stats: Stats,
    /// Trace decisions to stderr (`CONTACT_DEBUG` set at reset).
    debug: bool,
}

/// The geometric hybrid feedback controller (see the module docs).
pub struct ContactController {
    config: ContactConfig,
    episode: Option<Episode>,
}

/// A fresh contact controller with default tunables (the registry's constructor).
pub fn new() -> ContactController {
    ContactController::new(ContactConfig::default())
}

impl Default for ContactController {
    fn default() -> Self {
        ContactController::new(ContactConfig::default())
    }
}

impl ContactController {
    /// A controller with the given tunables.
    pub fn new(config: ContactConfig) -> ContactController {
        ContactController {
            config,
            episode: None,
        }
    }

    /// The current phase (for tests and diagnostics); `None` before `reset`.
    pub fn phase(&self) -> Option<&Phase> {
        self.episode.as_ref().map(|e| &e.phase)
    }

    /// What the phase machine did this episode (plans, path replans, recoveries).
    pub fn stats(&self) -> Option<&Stats> {
        self.episode.as_ref().map(|e| &e.stats)
    }

    /// The block parameters currently assumed (spec values or estimates).
    pub fn params(&self) -> Option<Inertia> {
        self.episode.as_ref().map(|e| e.model.params)
    }

    /// The disc–block friction coefficient currently assumed (the spec's or the estimate).
    pub fn friction(&self) -> Option<f64> {
        self.episode.as_ref().map(|e| e.model.friction)
    }
}

fn unwrap_near(angle: f64, reference: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    angle + ((reference - angle) / tau).round() * tau
}

impl Episode {
    fn new(spec: &TaskSpec) -> Result<Episode, ControlError> {
        if spec.visibility == Visibility::Blind {
            return Err(ControlError::MissingSpec("block shape (visibility blind)"));
        }
        let shape_spec = spec
            .shape
            .as_ref()
            .ok_or(ControlError::MissingSpec("block shape"))?;
        let radius = spec
            .pusher_radius
            .ok_or(ControlError::MissingSpec("pusher radius"))?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(ControlError::Invalid(format!(
                "pusher radius must be positive, got {radius}"
            )));
        }
        if !spec.goal.iter().all(|v| v.is_finite()) || !spec.arena.iter().all(|v| v.is_finite()) {
            return Err(ControlError::Invalid(
                "goal and arena must be finite".into(),
            ));
        }
        let shape = BlockShape::from_spec(shape_spec)?;
        let (params, identifier) = match (spec.mass, spec.moment, spec.center_of_gravity) {
            (Some(m), Some(i), Some(c))
                if m > 0.0 && i > 0.0 && c.iter().all(|v| v.is_finite()) =>
            {
                (
                    Inertia {
                        cog: c,
                        inertia_ratio_px2: i / m,
                    },
                    None,
                )
            }
            _ => {
                let prior = Inertia {
                    cog: shape.area_centroid,
                    inertia_ratio_px2: shape.uniform_inertia_ratio_px2,
                };
                let b = bounds(shape.exterior());
                (
                    prior,
                    Some(ReplayFit::new(prior, b, IdentifyConfig::default())),
                )
            }
        };
        let pusher = crate::pusher::from_spec(spec, radius);
        let stated_friction = spec.friction.filter(|mu| mu.is_finite() && *mu >= 0.0);
        let lib = ContactLibrary::new(&shape, &params, radius);
        if lib.faces.is_empty() {
            return Err(ControlError::Invalid(
                "the block has no face a disc can push".into(),
            ));
        }
        let goal_pieces = shape
            .pieces
            .iter()
            .map(|p| p.iter().map(|&v| to_world(spec.goal, v)).collect())
            .collect();
        let arena = Arena {
            inner: walls_inside(spec.arena),
            radius_px: radius,
        };
        Ok(Episode {
            model: QuasiStaticModel {
                shape: shape.clone(),
                params,
                pusher,
                // An arm's spec states the stick–block μ of MuJoCo's contact, which the
                // Chipmunk-order friction replay does not describe: there the replay stays
                // frictionless, as its rows were measured (with it, UR5e Push-T vision seeds
                // 0..49 fell from 100 % to 88 %, all 200 to 88.0 %, Franka's to 92.0 %).
                friction: if spec.embodiment.is_none() {
                    stated_friction.unwrap_or(0.0)
                } else {
                    0.0
                },
            },
            shape,
            lib,
            goal: spec.goal,
            goal_pieces,
            arena,
            action_bounds: spec.arena,
            phase: Phase::Plan,
            last: None,
            drive: PusherId::default(),
            gains_given: spec.pd_gains.is_some() && spec.dt.is_some() && spec.substeps.is_some(),
            planar: spec.embodiment.is_none(),
            tracking_tolerance_px: crate::pusher::tracking_tolerance_px(spec),
            steps: 0,
            last_contact: false,
            identifier,
            stretch: VecDeque::with_capacity(PLANAR_STRETCH_STEPS),
            friction_fit: match stated_friction {
                Some(_) => None,
                None => Some(FrictionFit::new(FrictionConfig::default())),
            },
            radius_px: radius,
            slide: SlideId::from_spec(
                spec.table_friction,
                spec.block_damping_tau,
                spec.embodiment.is_some(),
            ),
            stats: Stats::default(),
            debug: std::env::var_os("CONTACT_DEBUG").is_some(),
        })
    }

    /// The state estimate for an observation.
    fn estimate(&self, obs: &[f64; 5]) -> ModelState {
        let mut s = self.model.state_from(obs, [0.0, 0.0]);
        if let Some((prev, action, predicted)) = &self.last {
            s.pose[2] = unwrap_near(obs[4], predicted.pose[2]);
            if let Some(v0) = self
                .model
                .pusher
                .infer_velocity(prev.pusher.p, s.pusher.p, *action)
            {
                let start = PusherState {
                    p: prev.pusher.p,
                    v: v0,
                };
                s.pusher.v = self.model.pusher.predict(start, *action).v;
            }
            // Noisy observations, mass properties withheld: the pusher where its drive's
            // replay puts it, so the fit's stretches start from it (under `full` it measured
            // no better: perturbed Push-T 95.5 % → 91.5 %, held out 93.0 % → 94.0 %).
            let filter = self.planar && self.identifier.is_some();
            if let Some(p) = filter
                .then(|| self.drive.filtered(&self.model.pusher))
                .flatten()
            {
                s.pusher = p;
            }
            let err = norm(sub(
                [predicted.pose[0], predicted.pose[1]],
                [s.pose[0], s.pose[1]],
            ));
            if err < 2.0 {
                s.block_v = predicted.block_v;
                s.block_w = predicted.block_w;
                s.bias_v = predicted.bias_v;
                s.bias_w = predicted.bias_w;
                s.warm = predicted.warm;
            }
        }
        s
    }
}

impl Episode {
    /// Learns from the last step if it pushed the block (visibility `shape` only).
    fn identify(&mut self, s: &ModelState) {
        if self.identifier.is_none() && self.friction_fit.is_none() {
            return;
        }
        let Some((prev, action, _)) = self.last else {
            return;
        };
        let moved = norm(sub([s.pose[0], s.pose[1]], [prev.pose[0], prev.pose[1]]));
        let near_wall = |pose: [f64; 3]| {
            self.shape
                .exterior()
                .iter()
                .any(|&v| !self.arena.inside(to_world(pose, v), 4.0))
        };
        if !self.last_contact || moved < 0.2 || near_wall(prev.pose) || near_wall(s.pose) {
            self.stretch.clear();
            return;
        }
        let sample = Sample {
            start: prev,
            action,
            observed: s.pose,
        };
        let steps = if self.planar { PLANAR_STRETCH_STEPS } else { 1 };
        if self.stretch.len() >= steps {
            self.stretch.pop_front();
        }
        self.stretch.push_back((prev, action));
        if let Some(id) = self.identifier.as_mut() {
            let mut lead = [[0.0; 2]; MAX_STRETCH_STEPS - 1];
            let lead_len = self.stretch.len() - 1;
            for (l, (_, a)) in lead.iter_mut().zip(&self.stretch) {
                *l = *a;
            }
            id.record(Sample {
                start: Stretch {
                    start: self.stretch[0].0,
                    lead,
                    lead_len,
                },
                action,
                observed: s.pose,
            });
            if id.refine(&StretchReplay(&self.model), 2) {
                self.model.params = id.estimate();
                self.lib = ContactLibrary::new(&self.shape, &self.model.params, self.radius_px);
            }
        }
        if let Some(fit) = self.friction_fit.as_mut() {
            fit.record(sample);
            if fit.refine(&self.model, &self.model.params, 2) {
                self.model.friction = fit.estimate();
            }
        }
    }
}

impl Episode {
    /// Refits the action latency (and the gains where the spec withholds them) when the last
    /// prediction of the pusher missed the observation `p`, px.
    fn identify_drive(&mut self, p: Point) {
        self.drive.observe(p);
        let Some((_, _, predicted)) = &self.last else {
            return;
        };
        let missed = norm(sub(predicted.pusher.p, p)) > self.tracking_tolerance_px;
        if !missed || !self.planar || !DRIVE_REFITS_AT.contains(&self.steps) {
            return;
        }
        let fitted = self.drive.fit_delay(&self.model.pusher, !self.gains_given);
        if fitted != self.model.pusher
            && self.drive.replay_error(&fitted) < self.drive.replay_error(&self.model.pusher)
        {
            self.model.pusher = fitted;
        }
    }
}

impl Controller for ContactController {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        self.episode = None;
        crate::controller::check_spec(spec)?;
        self.episode = Some(Episode::new(spec)?);
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        let ep = self.episode.as_mut().ok_or(ControlError::NotReset)?;
        let obs = match obs {
            Observation::State(o) => *o,
            Observation::Pixels(_) => return Err(ControlError::WrongObservation("vision")),
        };
        if !obs.iter().all(|v| v.is_finite()) {
            return Err(ControlError::Invalid(format!(
                "non-finite observation {obs:?}"
            )));
        }
        ep.identify_drive([obs[0], obs[1]]);
        let s = ep.estimate(&obs);
        ep.identify(&s);
        let touching = ep.last_contact || ep.model.gap(&s) < 1.0;
        ep.slide
            .observe([s.pose[0], s.pose[1]], touching, ep.model.pusher.step_s());
        let (plan_cfg, cfg) = self.config.capped(&ep.slide, ep.planar);
        let ctx = Context {
            shape: &ep.shape,
            model: &ep.model,
            lib: &ep.lib,
            goal: ep.goal,
            goal_pieces: &ep.goal_pieces,
            arena: &ep.arena,
            plan_cfg: &plan_cfg,
            cfg: &cfg,
            action_bounds: ep.action_bounds,
            stats: &ep.stats,
            debug: ep.debug,
        };
        // Under latency the action sent now is applied after those still in flight: plan
        // from the state they will have made.
        let in_flight = ep.drive.in_flight();
        let ahead = in_flight
            .iter()
            .fold(s, |st, &target| ep.model.step(&st, target).0);
        let a = phases::act(&ctx, &mut ep.phase, &ahead);
        let a = clamp_to_box(a, ep.action_bounds);
        let a = if a.iter().all(|v| v.is_finite()) {
            a
        } else {
            s.pusher.p
        };
        let applied = in_flight.first().copied().unwrap_or(a);
        let (predicted, report) = ep.model.step(&s, applied);
        ep.last = Some((s, applied, predicted));
        ep.last_contact = report.contact_substeps > 0;
        ep.drive.act(a);
        ep.steps += 1;
        Ok(a)
    }
}
