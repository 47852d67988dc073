//! The disc–block friction coefficient μ by replaying a one-step model (the `contact`
//! controller's, beside [`super::ReplayFit`]'s CoG and I/m).
//!
//! A frictionless disc can only push along the contact normal; with Coulomb friction the
//! disc's motion along the face drags the block as well (up to μ times the normal impulse),
//! so the block turns and shifts differently from the frictionless prediction whenever the
//! disc's tangential velocity differs from the contact point's. The fit minimises the
//! one-step prediction error over the recent push samples in μ alone (Gauss–Newton with a
//! forward difference, backtracking), with the block's mass distribution held at the
//! current estimate. It starts from a prior that assumes nothing of the world (μ = 0, the
//! frictionless contact, with a wide σ) and moves wherever the samples put it, inside
//! `[0, MAX_FRICTION]`.

use std::collections::VecDeque;

use pushbench_planar::geometry::{Point, wrap_angle};
use pushbench_planar::push_model::Inertia;

use super::replay::{MAX_SAMPLES, Sample};

/// A one-step model of the block under a push whose friction coefficient is a parameter.
pub trait FrictionModel {
    /// Everything the model needs at the start of a step besides the parameters.
    type State;
    /// Block origin pose `[x px, y px, θ rad]` after one control step from `start` with
    /// `action` (px), under block parameters `params` and disc–block friction `mu`.
    fn predict_pose_with_friction(
        &self,
        params: &Inertia,
        mu: f64,
        start: &Self::State,
        action: Point,
    ) -> [f64; 3];
}

/// Largest μ the fit considers (the perturbed worlds draw up to 0.6).
pub const MAX_FRICTION: f64 = 1.0;

/// Tunables of the friction fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionConfig {
    /// Prior value of μ (0: the frictionless contact).
    pub prior: f64,
    /// Prior standard deviation of μ.
    pub sigma: f64,
    /// Lever turning angle residuals into px, px.
    pub angle_lever_px: f64,
    /// Samples needed before the first update.
    pub min_samples: usize,
    /// Forward-difference step of μ.
    pub step: f64,
}

impl Default for FrictionConfig {
    fn default() -> Self {
        FrictionConfig {
            prior: 0.0,
            sigma: 0.5,
            angle_lever_px: 60.0,
            min_samples: 3,
            step: 0.01,
        }
    }
}

/// Online estimate of the disc–block friction coefficient (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionFit<S> {
    samples: VecDeque<Sample<S>>,
    estimate: f64,
    cfg: FrictionConfig,
}

impl<S> FrictionFit<S> {
    /// Starts at the prior of `cfg`.
    pub fn new(cfg: FrictionConfig) -> FrictionFit<S> {
        FrictionFit {
            samples: VecDeque::with_capacity(MAX_SAMPLES),
            estimate: cfg.prior.clamp(0.0, MAX_FRICTION),
            cfg,
        }
    }

    /// The current estimate of μ.
    pub fn estimate(&self) -> f64 {
        self.estimate
    }

    /// Adds a sample (drops the oldest beyond [`MAX_SAMPLES`]).
    pub fn record(&mut self, s: Sample<S>) {
        if self.samples.len() == MAX_SAMPLES {
            self.samples.pop_front();
        }
        self.samples.push_back(s);
    }

    /// Prediction residuals at `mu` (px, angles through the lever) and the prior's last.
    fn residuals<M>(&self, model: &M, params: &Inertia, mu: f64, out: &mut Vec<f64>)
    where
        M: FrictionModel<State = S>,
    {
        out.clear();
        for s in &self.samples {
            let pose = model.predict_pose_with_friction(params, mu, &s.start, s.action);
            out.push(pose[0] - s.observed[0]);
            out.push(pose[1] - s.observed[1]);
            out.push(self.cfg.angle_lever_px * wrap_angle(pose[2] - s.observed[2]));
        }
        out.push((mu - self.cfg.prior) / self.cfg.sigma);
    }

    /// Runs up to `iterations` Gauss–Newton steps in μ with the mass distribution `params`;
    /// returns whether the estimate changed.
    pub fn refine<M>(&mut self, model: &M, params: &Inertia, iterations: usize) -> bool
    where
        M: FrictionModel<State = S>,
    {
        if self.samples.len() < self.cfg.min_samples {
            return false;
        }
        let mut mu = self.estimate;
        let (mut r0, mut r1) = (Vec::new(), Vec::new());
        let mut changed = false;
        for _ in 0..iterations {
            self.residuals(model, params, mu, &mut r0);
            let cost0: f64 = r0.iter().map(|r| r * r).sum();
            // The forward difference, taken backwards at the upper bound.
            let h = if mu + self.cfg.step <= MAX_FRICTION {
                self.cfg.step
            } else {
                -self.cfg.step
            };
            self.residuals(model, params, mu + h, &mut r1);
            let jac: Vec<f64> = r1.iter().zip(&r0).map(|(a, b)| (a - b) / h).collect();
            let jtj: f64 = jac.iter().map(|j| j * j).sum();
            let jtr: f64 = jac.iter().zip(&r0).map(|(j, r)| j * r).sum();
            if jtj < 1e-12 {
                break;
            }
            let delta = -jtr / (jtj * (1.0 + 1e-3));
            // Backtrack (halving the step) until the cost drops.
            let next = (0..5)
                .map(|i| (mu + delta * 0.5f64.powi(i)).clamp(0.0, MAX_FRICTION))
                .take_while(|&q| q != mu)
                .find(|&q| {
                    self.residuals(model, params, q, &mut r1);
                    r1.iter().map(|r| r * r).sum::<f64>() < cost0
                });
            match next {
                Some(q) => {
                    mu = q;
                    changed = true;
                }
                None => break,
            }
        }
        if changed {
            self.estimate = mu;
        }
        changed
    }
}
