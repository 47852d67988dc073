//! Vision controllers: any state controller driven from camera frames through perception.
//!
//! [`VisionController`] takes [`Observation::Pixels`] only, estimates gym_pusht's 5-value
//! state with [`Perception`], and hands the inner controller `Observation::State(estimate)`:
//! the inner controller plans on what the camera saw and never receives the true state.
//! Under `blind` visibility the spec has no shape, so the inner controller is reset on the
//! first frame instead, with the shape (and pusher radius) perception recovered from it: a
//! `shape`-level spec (polygon and pusher radius, no physics), marked as such.

use pushbench_sim::spec::{TaskSpec, Visibility};

use crate::perception::{Estimate, Perception};
use crate::{Action, ControlError, Controller, Observation};

/// A state controller behind a perception front end.
pub struct VisionController {
    /// The perception pipeline (one episode at a time).
    pub perception: Perception,
    /// The state controller that plans on the perceived state.
    pub inner: Box<dyn Controller>,
    spec: Option<TaskSpec>,
    inner_ready: bool,
    last: Option<Estimate>,
}

impl std::fmt::Debug for VisionController {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VisionController")
            .field("spec", &self.spec.as_ref().map(|s| s.task.clone()))
            .field("inner_ready", &self.inner_ready)
            .field("last", &self.last)
            .finish_non_exhaustive()
    }
}

/// Wraps a state controller so that it runs on camera frames.
pub fn wrap(inner: Box<dyn Controller>) -> VisionController {
    VisionController::new(inner)
}

impl VisionController {
    /// A vision controller around `inner`.
    pub fn new(inner: Box<dyn Controller>) -> VisionController {
        VisionController {
            perception: Perception::new(),
            inner,
            spec: None,
            inner_ready: false,
            last: None,
        }
    }

    /// What perception reported for the last frame (for logging and measurements).
    pub fn last_estimate(&self) -> Option<&Estimate> {
        self.last.as_ref()
    }

    /// The spec the inner controller was reset with: the episode's, or under `blind` the
    /// recovered shape and pusher radius at visibility `shape` (`Ok(None)` before reset or
    /// the first frame of a blind episode; an error when the recovered outline cannot be made
    /// into a polygon).
    pub fn inner_spec(&self) -> Result<Option<TaskSpec>, ControlError> {
        let Some(spec) = self.spec.as_ref() else {
            return Ok(None);
        };
        if spec.shape.is_some() {
            return Ok(Some(spec.clone()));
        }
        let Some(shape) = self.perception.recovered_shape_spec()? else {
            return Ok(None);
        };
        let mut s = spec.clone();
        s.shape = Some(shape);
        s.pusher_radius = Some(self.perception.pusher_radius_px());
        // Polygon and pusher radius, nothing else: what the `shape` level tells.
        s.visibility = Visibility::Shape;
        Ok(Some(s))
    }
}

impl Controller for VisionController {
    fn reset(&mut self, spec: &TaskSpec) -> Result<(), ControlError> {
        // Forget the previous episode first: a reset that fails leaves none behind.
        self.spec = None;
        self.last = None;
        self.inner_ready = false;
        crate::controller::check_spec(spec)?;
        self.perception.reset(spec)?;
        if spec.shape.is_some() {
            self.inner.reset(spec)?;
            self.inner_ready = true;
        }
        self.spec = Some(spec.clone());
        Ok(())
    }

    fn act(&mut self, obs: &Observation) -> Result<Action, ControlError> {
        let frame = match obs {
            Observation::Pixels(img) => img,
            Observation::State(_) => return Err(ControlError::WrongObservation("state")),
        };
        if self.spec.is_none() {
            return Err(ControlError::NotReset);
        }
        let est = match self.perception.observe(frame) {
            Ok(e) => e,
            // The arm camera at reset: the arm may stand over the block; move the tip aside
            // until the block shows (planar frames never ask for this).
            Err(e) => return self.perception.reveal_target().ok_or(e),
        };
        if !self.inner_ready {
            let spec = self.inner_spec()?.ok_or(ControlError::MissingSpec(
                "a shape (recovery from the first frame failed)",
            ))?;
            self.inner.reset(&spec)?;
            self.inner_ready = true;
        }
        let action = self.inner.act(&Observation::State(est.state))?;
        self.perception.note_action(action);
        self.last = Some(est);
        Ok(action)
    }
}
