//! Short-horizon tracking in contact: choose the next few pusher targets so that the modelled
//! block follows reference poses (a few control steps of the planned path).
//!
//! Levenberg–Marquardt on the actions with finite-difference Jacobians through the
//! quasi-static model ([`QuasiStaticModel::step`]); the model is cheap (~1 µs a step), so a
//! horizon of three steps and a handful of iterations fit well inside a millisecond. Only the
//! first action is sent; the rest warm-start the next step.

use pushbench_planar::geometry::{Point, clamp_to_box, sub, to_body, to_world, wrap_angle};

use super::face_pushes::FaceContact;
use super::model::{ModelState, QuasiStaticModel};

/// Longest horizon, steps.
pub const MAX_HORIZON: usize = 4;

/// Weights of the tracking cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackWeights {
    /// Lever that turns an angle error into px (error of a point that far from the CoG), px.
    pub angle_lever_px: f64,
    /// Weight of the last reference (the furthest look-ahead), relative to the others.
    pub terminal: f64,
    /// Penalty per px of gap above zero at a step end (keeps the disc on the block).
    pub gap: f64,
    /// Penalty per px of penetration beyond `max_press_px`.
    pub press: f64,
    /// Penetration tolerated without penalty, px.
    pub max_press_px: f64,
    /// Penalty per px of action change between consecutive steps.
    pub smooth: f64,
    /// Penalty per px of disc offset error along the face.
    pub offset: f64,
}

impl Default for TrackWeights {
    fn default() -> Self {
        TrackWeights {
            angle_lever_px: 40.0,
            terminal: 2.0,
            gap: 0.3,
            press: 1.0,
            max_press_px: 1.5,
            smooth: 0.03,
            offset: 0.3,
        }
    }
}

/// One tracking problem.
pub struct Problem<'a> {
    /// World model.
    pub model: &'a QuasiStaticModel,
    /// State now.
    pub start: ModelState,
    /// Reference origin poses after 1, 2, … steps (at most [`MAX_HORIZON`]).
    pub refs: &'a [[f64; 3]],
    /// The face pushed and the disc offsets wanted along it after each step, px.
    pub face: Option<(&'a FaceContact, &'a [f64])>,
    /// Weights.
    pub w: TrackWeights,
    /// Action bounds `[x_min, y_min, x_max, y_max]`, px.
    pub bounds: [f64; 4],
}

impl Problem<'_> {
    fn residuals(&self, actions: &[Point], out: &mut Vec<f64>) {
        out.clear();
        let cog = self.model.params.cog;
        let mut s = self.start;
        let h = self.refs.len();
        let mut prev_a = self.start.pusher.p;
        for (i, (a, r)) in actions.iter().zip(self.refs.iter()).enumerate() {
            let (n, _) = self.model.step(&s, *a);
            let wt = if i + 1 == h {
                self.w.terminal.sqrt()
            } else {
                1.0
            };
            let g = to_world(n.pose, cog);
            let gr = to_world(*r, cog);
            out.push(wt * (g[0] - gr[0]));
            out.push(wt * (g[1] - gr[1]));
            out.push(wt * self.w.angle_lever_px * wrap_angle(n.pose[2] - r[2]));
            let gap = self
                .model
                .shape
                .disc_gap(to_body(n.pose, n.pusher.p), self.model.pusher.radius_px());
            out.push(self.w.gap * gap.max(0.0));
            out.push(self.w.press * (-gap - self.w.max_press_px).max(0.0));
            if let Some((f, ts)) = self.face {
                let t = f.t_of(to_body(n.pose, n.pusher.p));
                out.push(self.w.offset * (t - ts[i]));
            }
            let da = sub(*a, prev_a);
            out.push(self.w.smooth * da[0]);
            out.push(self.w.smooth * da[1]);
            prev_a = *a;
            s = n;
        }
    }

    fn cost(&self, actions: &[Point], buf: &mut Vec<f64>) -> f64 {
        self.residuals(actions, buf);
        buf.iter().map(|r| r * r).sum()
    }

    fn clamp(&self, a: Point) -> Point {
        clamp_to_box(a, self.bounds)
    }

    /// Improves `actions` (one per reference) in place; returns the final cost.
    pub fn solve(&self, actions: &mut [Point], iterations: usize) -> f64 {
        let n = actions.len().min(self.refs.len());
        let actions = &mut actions[..n];
        let nv = 2 * n;
        let mut r0 = Vec::new();
        let mut r1 = Vec::new();
        let mut cost = self.cost(actions, &mut r0);
        let mut mu = 1e-3;
        let eps = 0.25;
        let mut jac: Vec<Vec<f64>> = vec![Vec::new(); nv];
        for _ in 0..iterations {
            self.residuals(actions, &mut r0);
            for v in 0..nv {
                let mut trial = actions.to_vec();
                trial[v / 2][v % 2] += eps;
                self.residuals(&trial, &mut r1);
                jac[v] = r1.iter().zip(&r0).map(|(a, b)| (a - b) / eps).collect();
            }
            // Normal equations (JᵀJ + μ·diag) δ = −Jᵀr, solved by Gaussian elimination.
            let mut improved = false;
            for _ in 0..4 {
                let mut m = vec![vec![0.0; nv + 1]; nv];
                for i in 0..nv {
                    for j in 0..nv {
                        m[i][j] = jac[i].iter().zip(&jac[j]).map(|(a, b)| a * b).sum();
                    }
                    m[i][i] += mu * (1.0 + m[i][i]);
                    m[i][nv] = -jac[i].iter().zip(&r0).map(|(a, b)| a * b).sum::<f64>();
                }
                let Some(delta) = gauss(m) else { break };
                let trial: Vec<Point> = actions
                    .iter()
                    .enumerate()
                    .map(|(i, a)| self.clamp([a[0] + delta[2 * i], a[1] + delta[2 * i + 1]]))
                    .collect();
                let c = self.cost(&trial, &mut r1);
                if c < cost {
                    actions.copy_from_slice(&trial);
                    cost = c;
                    mu = (mu * 0.3).max(1e-6);
                    improved = true;
                    break;
                }
                mu *= 10.0;
            }
            if !improved {
                break;
            }
        }
        cost
    }
}

fn gauss(mut m: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let n = m.len();
    for c in 0..n {
        let p = (c..n).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[p][c].abs() < 1e-12 {
            return None;
        }
        m.swap(c, p);
        let pivot = m[c].clone();
        for (r, row) in m.iter_mut().enumerate() {
            if r != c {
                let f = row[c] / pivot[c];
                if f != 0.0 {
                    for (x, pv) in row.iter_mut().zip(pivot.iter()).skip(c) {
                        *x -= f * pv;
                    }
                }
            }
        }
    }
    Some((0..n).map(|i| m[i][n] / m[i][i]).collect())
}
