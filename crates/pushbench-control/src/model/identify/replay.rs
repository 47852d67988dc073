//! CoG and I/m by replaying a one-step model (the `contact` controller's identification).
//!
//! Every step in contact leaves a sample: the state before, the action, and the observed
//! pose after. The estimate minimises a one-step model's prediction error over
//! the recent samples (Gauss–Newton on `(cog_x, cog_y, ln k)` with finite differences),
//! regularised toward the uniform-density prior so a few poor samples cannot run away.
//! With a frictionless point push the motion reveals all three: the rotation per px of push
//! grows with the moment arm as `τ/k` (zero arm: the CoG's line), and the origin's sideways
//! drift while turning places the CoG along the push.

use std::collections::VecDeque;

use pushbench_planar::geometry::{Point, wrap_angle};
use pushbench_planar::push_model::Inertia;

/// A one-step model of the block under a push whose mass distribution is a parameter: what
/// [`ReplayFit`] replays (the `contact` controller's Chipmunk-order quasi-static model).
pub trait OneStepModel {
    /// Everything the model needs at the start of a step besides the block parameters.
    type State;
    /// Block origin pose `[x px, y px, θ rad]` after one control step from `start` with
    /// `action` (px), under block parameters `params`.
    fn predict_pose(&self, params: &Inertia, start: &Self::State, action: Point) -> [f64; 3];
}

/// Samples kept (the most recent), steps.
pub const MAX_SAMPLES: usize = 48;

/// One observed push step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<S> {
    /// Estimated state before the step.
    pub start: S,
    /// Action sent, px.
    pub action: Point,
    /// Observed block pose after the step (angle unwrapped near the start's).
    pub observed: [f64; 3],
}

/// Tunables of the identifier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentifyConfig {
    /// Prior standard deviation of the centre of gravity, px.
    pub cog_sigma_px: f64,
    /// Prior standard deviation of ln(I/m).
    pub log_k_sigma: f64,
    /// Lever turning angle residuals into px, px.
    pub angle_lever_px: f64,
    /// Samples needed before the first update.
    pub min_samples: usize,
}

impl Default for IdentifyConfig {
    fn default() -> Self {
        IdentifyConfig {
            cog_sigma_px: 15.0,
            log_k_sigma: 0.7,
            angle_lever_px: 60.0,
            min_samples: 3,
        }
    }
}

/// Online estimate of the block's centre of gravity and I/m by replaying samples through a
/// [`OneStepModel`] (Gauss–Newton).
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayFit<S> {
    samples: VecDeque<Sample<S>>,
    prior: Inertia,
    estimate: Inertia,
    cfg: IdentifyConfig,
    bounds: [f64; 4],
}

impl<S> ReplayFit<S> {
    /// Starts from `prior`; the centre of gravity is kept inside `bounds` (body frame, px).
    pub fn new(prior: Inertia, bounds: [f64; 4], cfg: IdentifyConfig) -> ReplayFit<S> {
        ReplayFit {
            samples: VecDeque::with_capacity(MAX_SAMPLES),
            prior,
            estimate: prior,
            cfg,
            bounds,
        }
    }

    /// The current estimate.
    pub fn estimate(&self) -> Inertia {
        self.estimate
    }

    /// Samples held.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no sample is held yet.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Adds a sample (drops the oldest beyond [`MAX_SAMPLES`]).
    pub fn record(&mut self, s: Sample<S>) {
        if self.samples.len() == MAX_SAMPLES {
            self.samples.pop_front();
        }
        self.samples.push_back(s);
    }

    fn params_of(&self, p: [f64; 3]) -> Inertia {
        Inertia {
            cog: [p[0], p[1]],
            inertia_ratio_px2: p[2].exp(),
        }
    }

    fn residuals<M>(&self, model: &M, p: [f64; 3], out: &mut Vec<f64>)
    where
        M: OneStepModel<State = S>,
    {
        out.clear();
        let params = self.params_of(p);
        for s in &self.samples {
            let pose = model.predict_pose(&params, &s.start, s.action);
            out.push(pose[0] - s.observed[0]);
            out.push(pose[1] - s.observed[1]);
            out.push(self.cfg.angle_lever_px * wrap_angle(pose[2] - s.observed[2]));
        }
        out.push((p[0] - self.prior.cog[0]) / self.cfg.cog_sigma_px);
        out.push((p[1] - self.prior.cog[1]) / self.cfg.cog_sigma_px);
        out.push((p[2] - self.prior.inertia_ratio_px2.ln()) / self.cfg.log_k_sigma);
    }

    /// Runs up to `iterations` Gauss–Newton steps; returns whether the estimate changed.
    pub fn refine<M>(&mut self, model: &M, iterations: usize) -> bool
    where
        M: OneStepModel<State = S>,
    {
        if self.samples.len() < self.cfg.min_samples {
            return false;
        }
        let mut p = [
            self.estimate.cog[0],
            self.estimate.cog[1],
            self.estimate.inertia_ratio_px2.ln(),
        ];
        let eps = [0.25, 0.25, 0.01];
        let mut r0 = Vec::new();
        let mut r1 = Vec::new();
        let mut changed = false;
        for _ in 0..iterations {
            self.residuals(model, p, &mut r0);
            let cost0: f64 = r0.iter().map(|r| r * r).sum();
            let mut jac = [Vec::new(), Vec::new(), Vec::new()];
            for (v, j) in jac.iter_mut().enumerate() {
                let mut q = p;
                q[v] += eps[v];
                self.residuals(model, q, &mut r1);
                *j = r1.iter().zip(&r0).map(|(a, b)| (a - b) / eps[v]).collect();
            }
            let mut m = [[0.0; 4]; 3];
            for i in 0..3 {
                for k in 0..3 {
                    m[i][k] = jac[i].iter().zip(&jac[k]).map(|(a, b)| a * b).sum();
                }
                m[i][i] *= 1.0 + 1e-3;
                m[i][3] = -jac[i].iter().zip(&r0).map(|(a, b)| a * b).sum::<f64>();
            }
            let Some(delta) = solve3(m) else { break };
            // Backtrack until the cost drops.
            let mut step = 1.0;
            let mut accepted = false;
            for _ in 0..5 {
                let mut q = [
                    p[0] + step * delta[0],
                    p[1] + step * delta[1],
                    p[2] + step * delta[2],
                ];
                q[0] = q[0].clamp(self.bounds[0], self.bounds[2]);
                q[1] = q[1].clamp(self.bounds[1], self.bounds[3]);
                q[2] = q[2].clamp(
                    self.prior.inertia_ratio_px2.ln() - 2.0,
                    self.prior.inertia_ratio_px2.ln() + 2.0,
                );
                self.residuals(model, q, &mut r1);
                let c: f64 = r1.iter().map(|r| r * r).sum();
                if c < cost0 {
                    p = q;
                    accepted = true;
                    changed = true;
                    break;
                }
                step *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if changed {
            self.estimate = self.params_of(p);
        }
        changed
    }
}

fn solve3(mut m: [[f64; 4]; 3]) -> Option<[f64; 3]> {
    for c in 0..3 {
        let p = (c..3).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[p][c].abs() < 1e-12 {
            return None;
        }
        m.swap(c, p);
        let pivot = m[c];
        for (r, row) in m.iter_mut().enumerate() {
            if r != c {
                let f = row[c] / pivot[c];
                for (x, pv) in row.iter_mut().zip(pivot.iter()).skip(c) {
                    *x -= f * pv;
                }
            }
        }
    }
    Some([m[0][3] / m[0][0], m[1][3] / m[1][1], m[2][3] / m[2][2]])
}
