//! The pusher's drive from the observation stream: its PD gains (withheld under visibility
//! `shape`) and the action latency (never stated: a real arm's command reaches its motors
//! late, and `--world perturbed` delays actions by 0–2 steps).
//!
//! The pusher is kinematic, so its trajectory depends only on the actions it received and
//! the PD law. [`PusherId`] replays the recorded actions from the episode start for a
//! candidate drive and delay, and fits the observed positions: the gains by Gauss–Newton
//! ([`PusherId::fit`]), the delay by trying each candidate ([`PusherId::fit_delay`]). With
//! gym_pusht's drive the replay is exact after one step; from a wrong prior the gains converge
//! in a few iterations. While an action is in flight the world holds the pusher where the
//! reset put it (the harness's latency channel), which is what the replay assumes too.

#[cfg(test)]
use pushbench_planar::geometry::dist;
use pushbench_planar::geometry::{Point, sub};
use pushbench_planar::pusher::{PusherModel, PusherState};

/// The most action latency [`PusherId::fit_delay`] considers, control steps (the perturbed
/// worlds draw 0–2; `--perturb` accepts up to 4).
pub const MAX_DELAY_STEPS: usize = 4;

/// Control steps at which a controller refits the drive when its predictions miss (every
/// step up to 6, then more sparsely): the delay and the gains are constants of the episode, so
/// a few fits on a growing record settle them, and each fit replays the whole record.
pub const DRIVE_REFITS_AT: [u32; 12] = [1, 2, 3, 4, 5, 6, 8, 10, 14, 20, 30, 45];

/// Observation residuals below this RMS are rounding, not noise, px.
pub const NOISE_FLOOR_PX: f64 = 0.05;
/// Steps of residuals [`PusherId::filtered`] judges the noise by.
pub const NOISE_WINDOW_STEPS: usize = 8;
/// Lag-1 correlation of the residuals above which they are a drive error, not noise.
pub const NOISE_MAX_CORRELATION: f64 = 0.5;
/// Weight of the newest residual in [`PusherId::filtered`]'s running mean.
pub const NOISE_FILTER_GAIN: f64 = 0.2;

/// Replays actions through a candidate pusher drive and delay, and fits them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PusherId {
    /// Observed positions, px (index 0 = reset).
    positions: Vec<Point>,
    /// Actions sent after each observation.
    actions: Vec<Point>,
    /// Steps between sending an action and the world applying it (the current estimate).
    delay_steps: usize,
}

impl PusherId {
    /// Records an observed pusher position.
    pub fn observe(&mut self, p: Point) {
        self.positions.push(p);
    }

    /// Records the action sent after the last observation.
    pub fn act(&mut self, a: Point) {
        self.actions.push(a);
    }

    /// The assumed action latency, control steps (0 until [`PusherId::fit_delay`] finds
    /// otherwise).
    pub fn delay_steps(&self) -> usize {
        self.delay_steps
    }

    /// The target the world applies during step `k` (0-based) under the assumed delay: the
    /// action sent `delay` steps earlier, or the reset position while none has arrived yet
    /// (`None` when that action was not sent yet or nothing was observed).
    pub fn applied(&self, k: usize) -> Option<Point> {
        self.applied_with(k, self.delay_steps)
    }

    fn applied_with(&self, k: usize, delay: usize) -> Option<Point> {
        if k < delay {
            self.positions.first().copied()
        } else {
            self.actions.get(k - delay).copied()
        }
    }

    /// The targets the world will apply in the next steps, oldest first: the actions sent
    /// but not yet applied under the assumed delay (empty without latency). Call it before
    /// recording the next action.
    pub fn in_flight(&self) -> Vec<Point> {
        let next = self.positions.len().saturating_sub(1);
        (next..next + self.delay_steps)
            .filter_map(|k| self.applied(k))
            .collect()
    }

    /// Steps whose outcome has been observed.
    fn observed_steps(&self) -> usize {
        self.actions
            .len()
            .min(self.positions.len().saturating_sub(1))
    }

    /// Position residuals (px, x then y per step) of replaying every observed step with
    /// `model` and `delay`, starting from rest at the reset position.
    fn residuals(&self, model: &PusherModel, delay: usize) -> Vec<f64> {
        let n = self.observed_steps();
        let mut out = Vec::with_capacity(2 * n);
        let Some(&p0) = self.positions.first() else {
            return out;
        };
        let mut s = at_rest(p0);
        for k in 0..n {
            let a = self.applied_with(k, delay).unwrap_or(p0);
            s = model.step(s, a);
            let d = sub(s.p, self.positions[k + 1]);
            out.push(d[0]);
            out.push(d[1]);
        }
        out
    }

    /// Sum of squared position errors (px²) of replaying every observed step with `model`
    /// under the assumed delay, starting from rest at the first position (the reset state).
    pub fn replay_error(&self, model: &PusherModel) -> f64 {
        self.replay_error_with(model, self.delay_steps)
    }

    fn replay_error_with(&self, model: &PusherModel, delay: usize) -> f64 {
        // Summed per step as dot(d, d), the order the fit was measured with.
        self.residuals(model, delay)
            .chunks_exact(2)
            .fold(0.0, |e, d| e + (d[0] * d[0] + d[1] * d[1]))
    }

    /// The velocity (px/s) the pusher has now according to `model`, replaying everything
    /// under the assumed delay.
    pub fn velocity(&self, model: &PusherModel) -> Point {
        let n = self.observed_steps();
        let p0 = self.positions.first().copied().unwrap_or([0.0, 0.0]);
        let mut s = at_rest(p0);
        for k in 0..n {
            s = model.step(s, self.applied(k).unwrap_or(p0));
            // Re-anchor on the observation so position errors do not accumulate.
            if k + 1 < self.positions.len() {
                s.p = self.positions[k + 1];
            }
        }
        s.v
    }

    /// Chooses the delay (0..=[`MAX_DELAY_STEPS`]) whose replay fits the observed positions
    /// best, with `model`'s gains or, when `fit_gains`, gains fitted for each delay from
    /// `model` as the prior. Returns the drive to use (the fitted one, or `model`). A delay
    /// replaces a shorter one only when it fits clearly better (half the squared error), so
    /// noise alone never adds latency; a step with the pusher at rest says nothing, and the
    /// delay stays.
    pub fn fit_delay(&mut self, model: &PusherModel, fit_gains: bool) -> PusherModel {
        let mut best: Option<(usize, f64, PusherModel)> = None;
        for delay in 0..=MAX_DELAY_STEPS {
            let m = if fit_gains {
                self.fit_with(model, delay)
            } else {
                *model
            };
            let e = self.replay_error_with(&m, delay);
            // NaN errors (a diverged fit) never win.
            let better = best.as_ref().is_none_or(|(_, be, _)| e < 0.5 * be);
            if better && !e.is_nan() {
                best = Some((delay, e, m));
            }
        }
        match best {
            Some((delay, _, m)) => {
                self.delay_steps = delay;
                m
            }
            None => *model,
        }
    }

    /// Gauss–Newton fit of `(kp, kv)` under the assumed delay, starting from `prior` (dt,
    /// substeps and speed limit kept).
    pub fn fit(&self, prior: &PusherModel) -> PusherModel {
        self.fit_with(prior, self.delay_steps)
    }

    fn fit_with(&self, prior: &PusherModel, delay: usize) -> PusherModel {
        let [mut kp, mut kv] = prior.gains();
        let make = |kp: f64, kv: f64| {
            PusherModel::new([kp, kv], prior.dt_s(), prior.substeps(), prior.radius_px())
                .with_max_speed(prior.max_speed_px_s())
        };
        let mut err = self.replay_error_with(&make(kp, kv), delay);
        for _ in 0..30 {
            if err < 1e-12 {
                break;
            }
            let hp = 1e-4 * kp.abs().max(1.0);
            let hv = 1e-4 * kv.abs().max(1.0);
            let r0 = self.residuals(&make(kp, kv), delay);
            let rp = self.residuals(&make(kp + hp, kv), delay);
            let rv = self.residuals(&make(kp, kv + hv), delay);
            let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for i in 0..r0.len() {
                let jp = (rp[i] - r0[i]) / hp;
                let jv = (rv[i] - r0[i]) / hv;
                a11 += jp * jp;
                a12 += jp * jv;
                a22 += jv * jv;
                b1 += jp * r0[i];
                b2 += jv * r0[i];
            }
            let det = a11 * a22 - a12 * a12;
            if det.abs() < 1e-18 {
                break;
            }
            let dkp = -(a22 * b1 - a12 * b2) / det;
            let dkv = -(a11 * b2 - a12 * b1) / det;
            // Backtracking keeps the fit stable far from the optimum.
            let mut t = 1.0;
            let mut improved = false;
            for _ in 0..12 {
                let (nkp, nkv) = (kp + t * dkp, kv + t * dkv);
                if nkp > 0.0 && nkv >= 0.0 {
                    let e = self.replay_error_with(&make(nkp, nkv), delay);
                    if e < err {
                        kp = nkp;
                        kv = nkv;
                        err = e;
                        improved = true;
                        break;
                    }
                }
                t *= 0.5;
            }
            if !improved {
                break;
            }
        }
        make(kp, kv)
    }

    /// The pusher now, filtered where the observations are noisy (`None` where they are not).
    ///
    /// The drive is deterministic, so replaying every action through `model` from the reset
    /// gives the pusher's path without observation noise; the replay's residuals against
    /// the observations are that noise plus whatever the drive misses. When the recent
    /// residuals look like noise (RMS above [`NOISE_FLOOR_PX`], no step-to-step
    /// correlation and no mean beyond three standard errors: a wrong drive or an unfitted
    /// delay misses smoothly), the estimate is the
    /// replay corrected by a running mean of the residuals ([`NOISE_FILTER_GAIN`]), which
    /// follows slow drive errors and averages the noise out. gym_pusht's observations are
    /// exact: there the replay matches them to rounding and this is `None`.
    pub fn filtered(&self, model: &PusherModel) -> Option<PusherState> {
        let n = self.observed_steps();
        if n < NOISE_WINDOW_STEPS {
            return None;
        }
        let p0 = *self.positions.first()?;
        let mut s = at_rest(p0);
        let mut bias = [0.0, 0.0];
        let mut recent = Vec::with_capacity(NOISE_WINDOW_STEPS);
        for k in 0..n {
            s = model.step(s, self.applied(k).unwrap_or(p0));
            let r = sub(self.positions[k + 1], s.p);
            for (b, r) in bias.iter_mut().zip(r) {
                *b += NOISE_FILTER_GAIN * (r - *b);
            }
            if k + NOISE_WINDOW_STEPS >= n {
                recent.push(r);
            }
        }
        let m = recent.len() as f64;
        let mean = recent
            .iter()
            .fold([0.0, 0.0], |a, r| [a[0] + r[0] / m, a[1] + r[1] / m]);
        let dev: Vec<Point> = recent.iter().map(|r| sub(*r, mean)).collect();
        let var: f64 = dev.iter().map(|d| d[0] * d[0] + d[1] * d[1]).sum::<f64>() / m;
        if var.sqrt() < NOISE_FLOOR_PX {
            return None;
        }
        let lag1: f64 = dev
            .windows(2)
            .map(|w| w[0][0] * w[1][0] + w[0][1] * w[1][1])
            .sum::<f64>()
            / (m - 1.0);
        // White noise neither persists from step to step nor leaves a mean beyond three
        // standard errors; a drive error does one or the other.
        let mean_sq = mean[0] * mean[0] + mean[1] * mean[1];
        if lag1 > NOISE_MAX_CORRELATION * var || mean_sq > 9.0 * var / m {
            return None;
        }
        Some(PusherState {
            p: [s.p[0] + bias[0], s.p[1] + bias[1]],
            v: s.v,
        })
    }

    /// Steps recorded.
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    /// Whether nothing was recorded yet.
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }
}

/// The pusher at rest at `p` (px): how an episode starts.
fn at_rest(p: Point) -> PusherState {
    PusherState { p, v: [0.0, 0.0] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pusher_gains_recovered_from_a_wrong_prior() {
        let truth = PusherModel::gym_pusht();
        let mut id = PusherId::default();
        let mut s = at_rest([100.0, 100.0]);
        id.observe(s.p);
        for k in 0..15 {
            let a = [
                100.0 + 20.0 * (k as f64 * 0.7).sin(),
                100.0 + 15.0 * k as f64,
            ];
            id.act(a);
            s = truth.step(s, a);
            id.observe(s.p);
        }
        let fit = id.fit(&PusherModel::new([60.0, 12.0], 0.01, 10, 15.0));
        let [kp, kv] = fit.gains();
        assert!((kp - 100.0).abs() < 1e-3, "{fit:?}");
        assert!((kv - 20.0).abs() < 1e-3, "{fit:?}");
        let vel = id.velocity(&fit);
        assert!((vel[0] - s.v[0]).abs() < 1e-3 && (vel[1] - s.v[1]).abs() < 1e-3);
    }

    /// Drives `truth` through `delay` steps of latency (the pusher held at the reset position
    /// until the first action arrives) and records what a controller sees.
    fn delayed_run(truth: &PusherModel, delay: usize, noise_px: f64) -> (PusherId, PusherState) {
        let mut id = PusherId::default();
        let p0 = [100.0, 100.0];
        let mut s = at_rest(p0);
        id.observe(s.p);
        let mut sent = Vec::new();
        for k in 0..15 {
            let a = [
                100.0 + 20.0 * (k as f64 * 0.7).sin(),
                100.0 + 15.0 * k as f64,
            ];
            id.act(a);
            sent.push(a);
            let applied = if k >= delay { sent[k - delay] } else { p0 };
            s = truth.step(s, applied);
            // A deterministic stand-in for sensor noise.
            let e = noise_px * ((k as f64 * 2.3).sin());
            id.observe([s.p[0] + e, s.p[1] - e]);
        }
        (id, s)
    }

    #[test]
    fn the_delay_is_found_with_known_and_with_fitted_gains() {
        let truth = PusherModel::gym_pusht();
        for delay in 0..=3 {
            let (mut id, _) = delayed_run(&truth, delay, 0.0);
            let m = id.fit_delay(&truth, false);
            assert_eq!(id.delay_steps(), delay);
            assert_eq!(m, truth);
            let (mut id, _) = delayed_run(&truth, delay, 0.0);
            let m = id.fit_delay(&PusherModel::new([70.0, 26.0], 0.01, 10, 15.0), true);
            assert_eq!(id.delay_steps(), delay, "fitted gains");
            let [kp, kv] = m.gains();
            assert!(
                (kp - 100.0).abs() < 1e-3 && (kv - 20.0).abs() < 1e-3,
                "{m:?}"
            );
        }
    }

    #[test]
    fn noise_alone_adds_no_delay_and_the_delay_survives_it() {
        let truth = PusherModel::gym_pusht();
        let (mut id, _) = delayed_run(&truth, 0, 1.0);
        id.fit_delay(&truth, true);
        assert_eq!(id.delay_steps(), 0);
        let (mut id, _) = delayed_run(&truth, 2, 1.0);
        id.fit_delay(&truth, true);
        assert_eq!(id.delay_steps(), 2);
    }

    #[test]
    fn the_actions_in_flight_are_the_last_ones_sent() {
        let truth = PusherModel::gym_pusht();
        let (mut id, _) = delayed_run(&truth, 2, 0.0);
        assert!(id.in_flight().is_empty(), "no delay assumed yet");
        id.fit_delay(&truth, false);
        let sent = &id.actions;
        assert_eq!(id.in_flight(), vec![sent[13], sent[14]]);
        // The replayed velocity is the world's.
        let (_, s) = delayed_run(&truth, 2, 0.0);
        let v = id.velocity(&truth);
        assert!((v[0] - s.v[0]).abs() < 1e-9 && (v[1] - s.v[1]).abs() < 1e-9);
    }

    /// Uniform white noise of standard deviation `sigma` from a fixed LCG (no dependency).
    fn white(state: &mut u64, sigma: f64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (*state >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * 3f64.sqrt() * sigma
    }

    /// What [`PusherId::filtered`] gives, step by step, against the true pusher.
    fn filter_run(
        truth: &PusherModel,
        assumed: &PusherModel,
        noise_px: f64,
    ) -> Vec<(Option<Point>, Point, Point)> {
        let mut id = PusherId::default();
        let mut rng = 7u64;
        let mut s = at_rest([200.0, 200.0]);
        id.observe(s.p);
        let mut out = Vec::new();
        for k in 0..60 {
            let a = [
                200.0 + 60.0 * (k as f64 * 0.3).sin(),
                200.0 + 40.0 * (k as f64 * 0.2).cos(),
            ];
            id.act(a);
            s = truth.step(s, a);
            let seen = [
                s.p[0] + white(&mut rng, noise_px),
                s.p[1] + white(&mut rng, noise_px),
            ];
            id.observe(seen);
            out.push((id.filtered(assumed).map(|f| f.p), seen, s.p));
        }
        out
    }

    #[test]
    fn the_filter_averages_white_noise_and_leaves_exact_or_misdriven_observations_alone() {
        let truth = PusherModel::gym_pusht();
        // gym_pusht's observations are exact: nothing to filter.
        assert!(
            filter_run(&truth, &truth, 0.0)
                .iter()
                .all(|(f, _, _)| f.is_none())
        );
        // A wrong drive misses smoothly, which is not noise.
        let wrong = PusherModel::new([70.0, 26.0], 0.01, 10, 15.0);
        let w = filter_run(&truth, &wrong, 0.0);
        assert!(w.iter().all(|(f, _, _)| f.is_none()));
        // σ = 1 px of white noise: filtered (after the window fills) and closer to the truth.
        let run = filter_run(&truth, &truth, 1.0);
        let tail = &run[20..];
        let on = tail.iter().filter(|(f, _, _)| f.is_some()).count();
        assert!(
            on * 10 >= tail.len() * 9,
            "{on} of {} steps filtered",
            tail.len()
        );
        let tail: Vec<_> = tail.iter().filter(|(f, _, _)| f.is_some()).collect();
        let rms = |e: &mut dyn Iterator<Item = f64>| {
            let v: Vec<f64> = e.collect();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        };
        let seen = rms(&mut tail.iter().map(|(_, o, t)| dist(*o, *t)));
        let filtered = rms(&mut tail.iter().map(|(f, _, t)| dist(f.unwrap(), *t)));
        assert!(
            seen > 1.0 && filtered < 0.5 * seen,
            "seen {seen} px, filtered {filtered} px"
        );
    }
}
