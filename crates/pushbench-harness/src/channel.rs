//! The channel between a controller and the world: where a perturbed world's action latency
//! and state-observation noise live ([`pushbench_sim::perturb`]).
//!
//! The world stays honest (its state, coverage, pushes and hooks are the truth); only what
//! the controller sees and what reaches the world pass through here. In gym_pusht's world
//! the channel is ideal: observations and actions pass unchanged.

use std::collections::VecDeque;

use pushbench_control::Action;
use pushbench_planar::geometry::Point;
use pushbench_sim::env::python_mod;
use pushbench_sim::perturb::Perturbation;
use pushbench_sim::rng::NumpyRng;
use rand_distr::{Distribution, Normal};

/// One episode's channel: a delay line for actions and a noise source for state observations.
#[derive(Debug, Clone)]
pub struct Channel {
    /// Actions on their way to the world, oldest first: `latency_steps` of them between steps.
    in_flight: VecDeque<Action>,
    /// Gaussian noise on state observations (None: exact observations).
    noise: Option<Noise>,
}

/// The noise of state observations: σ on positions (px) and on the angle (rad), from the
/// episode's own stream.
#[derive(Debug, Clone)]
struct Noise {
    rng: NumpyRng,
    position_px: Normal<f64>,
    angle_rad: Normal<f64>,
}

impl Channel {
    /// The ideal channel: every observation exact, every action applied at once.
    pub fn ideal() -> Channel {
        Channel {
            in_flight: VecDeque::new(),
            noise: None,
        }
    }

    /// The channel of a perturbed episode `seed`: `p.latency_steps` actions in flight, the
    /// first of them holding the pusher at `hold` (px, its position at the reset: the world
    /// gets no new target before the controller's first action arrives), and noise of σ
    /// `p.obs_noise_px` / `p.obs_noise_deg` drawn from the episode's noise stream.
    pub fn of(p: &Perturbation, seed: u64, hold: Point) -> Channel {
        let in_flight = std::iter::repeat_n(hold, p.latency_steps as usize).collect();
        let noisy = p.obs_noise_px > 0.0 || p.obs_noise_deg > 0.0;
        // Validated σ (finite, ≥ 0): `Normal::new` cannot fail.
        let noise = match (
            noisy,
            Normal::new(0.0, p.obs_noise_px),
            Normal::new(0.0, p.obs_noise_rad()),
        ) {
            (true, Ok(position_px), Ok(angle_rad)) => Some(Noise {
                rng: Perturbation::noise_stream(seed),
                position_px,
                angle_rad,
            }),
            _ => None,
        };
        Channel { in_flight, noise }
    }

    /// The channel of episode `seed` in the world `perturbation` picks: [`Channel::ideal`]
    /// for gym_pusht's (None), else [`Channel::of`]. Every driver of an episode (the
    /// harness's runner, `rollout`, the Python environments) builds its channel here.
    pub fn for_episode(perturbation: Option<&Perturbation>, seed: u64, hold: Point) -> Channel {
        perturbation.map_or_else(Channel::ideal, |p| Channel::of(p, seed, hold))
    }

    /// Actions delayed on the way (the latency), control steps.
    pub fn latency_steps(&self) -> usize {
        self.in_flight.len()
    }

    /// What the controller sees of the state observation `obs` `[ax, ay, bx, by, θ]`: each
    /// position plus N(0, σ_px²), the angle plus N(0, σ_rad²) wrapped to [0, 2π); drawn in
    /// that order, one draw per value.
    pub fn state(&mut self, obs: [f64; 5]) -> [f64; 5] {
        let Some(n) = self.noise.as_mut() else {
            return obs;
        };
        let mut out = obs;
        for v in &mut out[..4] {
            *v += n.position_px.sample(&mut n.rng);
        }
        out[4] = python_mod(
            obs[4] + n.angle_rad.sample(&mut n.rng),
            std::f64::consts::TAU,
        );
        out
    }

    /// The controller issues `action`; returns the action that reaches the world now (the
    /// one issued `latency_steps` steps ago).
    pub fn send(&mut self, action: Action) -> Action {
        self.in_flight.push_back(action);
        self.in_flight.pop_front().unwrap_or(action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn perturbation(latency: u32, px: f64, deg: f64) -> Perturbation {
        Perturbation {
            latency_steps: latency,
            obs_noise_px: px,
            obs_noise_deg: deg,
            ..Perturbation::nominal()
        }
    }

    #[test]
    fn the_ideal_channel_changes_nothing() {
        let mut c = Channel::ideal();
        let obs = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(c.state(obs), obs);
        assert_eq!(c.send([7.0, 8.0]), [7.0, 8.0]);
        let mut c = Channel::of(&Perturbation::nominal(), 3, [0.0, 0.0]);
        assert_eq!(c.state(obs), obs);
        assert_eq!(c.send([7.0, 8.0]), [7.0, 8.0]);
    }

    #[test]
    fn latency_delays_every_action_by_exactly_k_steps() {
        for k in 0..=4u32 {
            let hold = [11.0, 12.0];
            let mut c = Channel::of(&perturbation(k, 0.0, 0.0), 0, hold);
            assert_eq!(c.latency_steps(), k as usize);
            let sent: Vec<Action> = (0..10).map(|i| [f64::from(i), 0.0]).collect();
            let got: Vec<Action> = sent.iter().map(|&a| c.send(a)).collect();
            for (t, g) in got.iter().enumerate() {
                let want = if t < k as usize {
                    hold
                } else {
                    sent[t - k as usize]
                };
                assert_eq!(*g, want, "k = {k}, step {t}");
            }
        }
    }

    #[test]
    fn noise_has_the_stated_sigma_and_is_reproducible() {
        let p = perturbation(0, 1.0, 0.5);
        let obs = [100.0, 200.0, 300.0, 400.0, 3.0];
        let n = 20_000;
        let mut c = Channel::of(&p, 42, [0.0, 0.0]);
        let draws: Vec<[f64; 5]> = (0..n).map(|_| c.state(obs)).collect();
        let mut again = Channel::of(&p, 42, [0.0, 0.0]);
        assert_eq!(again.state(obs), draws[0], "same seed, same noise");
        let mut other = Channel::of(&p, 43, [0.0, 0.0]);
        assert_ne!(other.state(obs), draws[0], "another seed, other noise");
        let sigma = |k: usize, scale: f64| {
            let e: Vec<f64> = draws.iter().map(|d| (d[k] - obs[k]) * scale).collect();
            let mean = e.iter().sum::<f64>() / n as f64;
            let var = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            (mean, var.sqrt())
        };
        // The standard error of σ over 20 000 draws is σ/√(2n) ≈ 0.5%: 3% is > 5 SE.
        for k in 0..4 {
            let (mean, s) = sigma(k, 1.0);
            assert!(
                mean.abs() < 0.03 && (s - 1.0).abs() < 0.03,
                "{k}: {mean} {s}"
            );
        }
        let (mean, s) = sigma(4, 1.0_f64.to_degrees());
        assert!(
            mean.abs() < 0.015 && (s - 0.5).abs() < 0.015,
            "angle: {mean} {s}"
        );
        // Wrapped to [0, 2π) near 0.
        let mut c = Channel::of(&p, 1, [0.0, 0.0]);
        for _ in 0..1000 {
            let a = c.state([0.0, 0.0, 0.0, 0.0, 0.0])[4];
            assert!((0.0..std::f64::consts::TAU).contains(&a), "{a}");
        }
    }
}
