//! Pushing along the planned path: the stabiliser's curvature command, the probes that
//! identify μ, the monitors that end an ineffective engagement, and the conversion of each
//! command into a pusher target through the one-step world model.

use pushbench_sim::geometry::Point;

use super::{Adapter, Engagement, Next, Phase, Progress};
use crate::dubins::adapter::command::{StepGoal, StepModel, solve_target};
use crate::dubins::adapter::identify::{Probe, fit_gain};
use crate::dubins::algorithm::FlatPushing;
use crate::model::shape::Feature;
use pushbench_planar::geometry::{Pose, integrate_body_twist, norm_hypot, sub, to_body, to_world};

/// Distance of the touched point from the corner beyond which the pusher has slipped off, px.
const SLIP_PX: f64 = 3.0;
/// Gap between pusher and corner beyond which the contact counts as lost, px.
const LOST_GAP_PX: f64 = 3.0;
/// Flat-output travel of one probe, px.
const PROBE_STEP_PX: f64 = 4.0;
/// Probes per identification.
const PROBE_STEPS: usize = 2;
/// Share of the cone's half-angle used by the probes.
const PROBE_FRACTION: f64 = 0.6;
/// Weight of 1 rad of force-angle error against 1 px of travel error in command conversion.
const ANGLE_WEIGHT_PX: f64 = 60.0;

impl Adapter {
    pub(super) fn on_track(
        &mut self,
        eng: Engagement,
        mut prog: Progress,
        p: Point,
        v: Point,
        pose: Pose,
    ) -> Next {
        // Identification: the first steps of a fresh engagement are probes; once enough are in,
        // fit μ, store it for the site and replan the engagement with it.
        if let (Some(probes), Some((commanded_rad, before))) =
            (prog.probes.as_mut(), prog.pending.take())
        {
            probes.push(Probe {
                commanded_rad,
                before,
                after: pose,
            });
        }
        if let Some(probes) = &prog.probes
            && probes.len() >= PROBE_STEPS
        {
            self.gain[eng.site] = Some(fit_gain(&eng.flat, probes));
            return match self.plan(eng.site, eng.goal, pose) {
                Some(e) => Next::Go(Phase::Track(e, Progress::default())),
                None => Next::Go(Phase::Select),
            };
        }
        let car = eng.flat.car_pose(pose);
        let step = self.cfg.push_step_px;
        let err = self.stab.error(
            &eng.path,
            car,
            prog.s_px - 3.0,
            prog.s_px + 3.0 * step + 10.0,
        );
        let (gap, on_corner) = self.contact_state(eng.site, pose, p);
        prog.lost_steps = if gap > LOST_GAP_PX {
            prog.lost_steps + 1
        } else {
            0
        };
        prog.slip_steps = if on_corner { 0 } else { prog.slip_steps + 1 };
        prog.stall_steps = if err.s_px <= prog.s_px + 0.2 {
            prog.stall_steps + 1
        } else {
            0
        };
        prog.s_px = prog.s_px.max(err.s_px);
        let done = err.remaining_px < 0.5;
        let off = err.lateral_px.abs() > self.cfg.max_lateral_px
            || err.heading_rad.abs() > self.cfg.max_heading_rad;
        prog.steps += 1;
        let budget = 20.0 + 3.0 * eng.path.length_px() / step;
        let overdue = f64::from(prog.steps) > budget;
        let broken =
            prog.lost_steps >= 2 || prog.slip_steps >= 3 || prog.stall_steps >= 4 || overdue;
        if done || off || broken {
            if broken {
                self.failures[eng.site] += 1;
            }
            if self.cfg.smart_reengage
                && off
                && !broken
                && gap < 1.5
                && let Some(e) = self.plan(eng.site, eng.goal, pose)
            {
                return Next::Go(Phase::Track(e, Progress::default()));
            }
            return Next::Go(Phase::Select);
        }
        let (kmin, kmax) = self.tracking_bounds(&eng.flat);
        let kappa = self.stab.curvature(&err, kmin, kmax);
        if prog.probes.is_some() {
            // A probe pushes a short way at the planned command, kept well inside the cone
            // and never so close to straight that it shows nothing.
            let (lo, hi) = eng.flat.cone_rad();
            let alpha = eng.flat.force_angle_for_curvature(kappa);
            let alpha = if alpha.abs() < 0.3 * hi.min(-lo) {
                PROBE_FRACTION * if alpha >= 0.0 { hi } else { lo }
            } else {
                alpha.clamp(PROBE_FRACTION * lo, PROBE_FRACTION * hi)
            };
            prog.pending = Some((alpha, pose));
            let k = eng.flat.curvature_for_force_angle(alpha);
            let a = self.push_action(&eng, pose, p, v, k, PROBE_STEP_PX);
            return Next::Act(a, Phase::Track(eng, prog));
        }
        let ds = step.min(err.remaining_px);
        let a = self.push_action(&eng, pose, p, v, kappa, ds);
        Next::Act(a, Phase::Track(eng, prog))
    }

    /// Curvature bounds used while tracking: the identified cone, less a margin for the
    /// drift of the contact within one control step.
    fn tracking_bounds(&self, flat: &FlatPushing) -> (f64, f64) {
        let (lo, hi) = flat.cone_rad();
        let m = self.cfg.cone_margin_rad;
        let (lo, hi) = ((lo + m).min(0.5 * lo), (hi - m).max(0.5 * hi));
        (
            flat.curvature_for_force_angle(hi),
            flat.curvature_for_force_angle(lo),
        )
    }

    /// Pusher centre (body frame) for force angle `alpha` with surface gap `gap_px`.
    pub(super) fn pusher_body(&self, eng: &Engagement, alpha: f64, gap_px: f64) -> Point {
        let f = eng.flat.force_direction(alpha);
        let c = self.sites[eng.site].point_px;
        let d = self.radius_px + gap_px;
        [c[0] - d * f[0], c[1] - d * f[1]]
    }

    /// Converts the method's command (car curvature `kappa`, travel `ds_px`) into a pusher
    /// target: predict the object's pose after the step from the flat model, place the pusher
    /// against the corner at that pose with the commanded force direction, and ask the PD
    /// model which target gets it there.
    fn push_action(
        &self,
        eng: &Engagement,
        pose: Pose,
        p: Point,
        v: Point,
        kappa: f64,
        ds_px: f64,
    ) -> Point {
        let alpha = eng.flat.force_angle_for_curvature(kappa);
        let vp = norm_hypot(eng.flat.pusher_velocity_per_px(kappa)).max(1e-6);
        let ds = ds_px.min(self.cfg.push_pusher_step_px / vp).max(0.0);
        // First guess: the sticking model's pusher position after the step.
        let t = eng.flat.object_twist_per_px(kappa);
        let next = integrate_body_twist(pose, [t[0] * ds, t[1] * ds, t[2] * ds]);
        let body = self.pusher_body(eng, alpha, -self.cfg.press_px);
        let guess = self.target(p, v, to_world(next, body), [0.0, 0.0], 0.0);
        if !self.cfg.step_model_conversion {
            return guess;
        }
        let goal = StepGoal {
            alpha_rad: alpha,
            travel_px: ds,
        };
        solve_target(
            &self.step_model(),
            &eng.flat,
            self.sites[eng.site].point_px,
            pose,
            self.block_vel,
            p,
            v,
            &goal,
            guess,
            ANGLE_WEIGHT_PX,
        )
    }

    pub(super) fn step_model(&self) -> StepModel<'_> {
        StepModel {
            shape: &self.shape,
            pusher: &self.model,
            radius_px: self.radius_px,
        }
    }

    /// Surface gap between pusher and the site's corner (px), and whether the corner is the
    /// letter's closest feature to the pusher.
    pub(super) fn contact_state(&self, site: usize, pose: Pose, p: Point) -> (f64, bool) {
        let pb = to_body(pose, p);
        let s = &self.sites[site];
        let gap = norm_hypot(sub(pb, s.point_px)) - self.radius_px;
        let c = self.shape.geometry.closest_feature(pb);
        let on = matches!(c.feature, Feature::Vertex { ring: 0, index } if index == s.vertex)
            || norm_hypot(sub(c.point, s.point_px)) < SLIP_PX;
        (gap, on)
    }
}
