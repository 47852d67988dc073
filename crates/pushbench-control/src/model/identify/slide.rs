//! How far the block slides once the pusher lets go, identified from the observed motion.
//!
//! gym_pusht's space has zero damping: the block's velocity is wiped every substep, so it stops
//! the instant contact ends and a push may go as fast as the pusher can. On a table (the arms
//! worlds) Coulomb friction stops it over a distance instead: released at speed `v` it slides
//! `v² / (2a)` with the deceleration `a = μ_table·g`. A controller that plans for the first world
//! overshoots in the second by as much, so it must learn `a` from what it sees: after a step
//! with the pusher on the block, the steps without contact show the slide. [`SlideId`] keeps
//! the median of `v²/(2·slide)` over such releases and turns it into the fastest push whose
//! slide stays within an allowance ([`SlideId::push_speed_limit_px_s`]).
//!
//! A perturbed planar world (`--world perturbed`) damps the block's velocity instead
//! (viscously: `v·exp(−t/τ)`), so a release at `v` slides `v·τ`. Which law holds is read off
//! the releases when no spec states it: the law whose one coefficient fits the slides seen
//! best (with a single release, the one that limits the speed more). A stated
//! `table_friction` or an arm embodiment (a real table) means Coulomb, a stated
//! `block_damping_tau` viscous.
//!
//! In gym_pusht's world no release ever shows a slide, so nothing is recorded and no limit
//! applies: the planar behaviour is unchanged.

use pushbench_planar::geometry::{Point, dist};

/// Standard gravity, px/s² in the arms worlds' scale (1 px = 1 mm).
pub const GRAVITY_PX_S2: f64 = 9810.0;
/// Slower releases than this are not measured (their slide drowns in observation noise), px/s.
const MIN_RELEASE_SPEED_PX_S: f64 = 40.0;
/// A slide below this counts as none (sub-pixel noise), px.
const MIN_SLIDE_PX: f64 = 0.3;
/// Releases kept (the most recent).
const MAX_RELEASES: usize = 16;

/// How the block slows down after release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlideLaw {
    /// Coulomb friction on a table: a constant deceleration, px/s²; slide `v²/(2a)`.
    Coulomb {
        /// Deceleration, px/s².
        deceleration_px_s2: f64,
    },
    /// Viscous damping: the velocity decays as `exp(−t/τ)`; slide `v·τ`.
    Viscous {
        /// Decay time, s.
        tau_s: f64,
    },
}

impl SlideLaw {
    /// The fastest release (px/s) whose slide stays within `allow_px`.
    pub fn speed_limit_px_s(&self, allow_px: f64) -> f64 {
        match *self {
            SlideLaw::Coulomb { deceleration_px_s2 } => {
                (2.0 * deceleration_px_s2 * allow_px).sqrt()
            }
            SlideLaw::Viscous { tau_s } => allow_px / tau_s,
        }
    }
}

/// The block's slide after release, from a prior and the releases seen.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlideId {
    /// The law from the spec, used until releases are seen.
    prior: Option<SlideLaw>,
    /// Whether the law is known to be Coulomb (`Some(true)`), viscous (`Some(false)`), or is
    /// read off the releases (`None`).
    coulomb: Option<bool>,
    /// Recent releases: block speed at release (px/s) and the slide that followed (px).
    releases: Vec<(f64, f64)>,
    /// The release being watched: block speed at release (px/s) and slide so far (px).
    open: Option<(f64, f64)>,
    /// Block position after the last step, px.
    last: Option<Point>,
}

impl SlideId {
    /// A slide estimate with the deceleration `prior_px_s2` (px/s²) known beforehand, e.g. from
    /// the spec's `table_friction`; `None` when nothing is known (nothing is limited then until a
    /// slide is seen).
    pub fn new(prior_px_s2: Option<f64>) -> SlideId {
        SlideId {
            coulomb: Some(true),
            prior: prior_px_s2
                .filter(|a| a.is_finite() && *a > 0.0)
                .map(|a| SlideLaw::Coulomb {
                    deceleration_px_s2: a,
                }),
            ..SlideId::default()
        }
    }

    /// The prior of a spec stating the block–table friction coefficient `table_friction`.
    pub fn from_table_friction(table_friction: Option<f64>) -> SlideId {
        SlideId::new(table_friction.map(|mu| mu * GRAVITY_PX_S2))
    }

    /// The prior of a spec: Coulomb from a stated `table_friction` or an arm embodiment
    /// (`on_table`), else viscous from a stated `block_damping_tau` (s), else a law read off
    /// the releases.
    pub fn from_spec(
        table_friction: Option<f64>,
        block_damping_tau_s: Option<f64>,
        on_table: bool,
    ) -> SlideId {
        let tau = block_damping_tau_s.filter(|t| t.is_finite() && *t > 0.0);
        if table_friction.is_some() || on_table {
            return SlideId::from_table_friction(table_friction);
        }
        match tau {
            Some(tau_s) => SlideId {
                prior: Some(SlideLaw::Viscous { tau_s }),
                coulomb: Some(false),
                ..SlideId::default()
            },
            None => SlideId::default(),
        }
    }

    /// Feeds one control step of `step_s` seconds that ended with the block's position at
    /// `block` (px); `contact` says whether the pusher was on the block during the step.
    pub fn observe(&mut self, block: Point, contact: bool, step_s: f64) {
        let Some(last) = self.last.replace(block) else {
            return;
        };
        let moved = dist(block, last);
        if contact {
            // Still pushing: the release speed is this step's mean speed.
            self.open = Some((moved / step_s, 0.0));
            return;
        }
        let Some((v, slide)) = self.open.as_mut() else {
            return;
        };
        *slide += moved;
        if moved < MIN_SLIDE_PX {
            // At rest: the release is over.
            let (v, slide) = (*v, *slide);
            self.open = None;
            if v >= MIN_RELEASE_SPEED_PX_S && slide >= MIN_SLIDE_PX {
                if self.releases.len() == MAX_RELEASES {
                    self.releases.remove(0);
                }
                self.releases.push((v, slide));
            }
        }
    }

    /// The slide law: fitted to the releases seen, else the prior; `None` when neither
    /// exists (no slide has shown). Each law's coefficient is the median over the releases
    /// (`v²/(2·slide)`, `slide/v`); a stated prior fixes the law, else the law whose
    /// coefficient predicts the slides seen with the smaller squared log error, and with one
    /// release the one that limits the speed more.
    pub fn law(&self) -> Option<SlideLaw> {
        if self.releases.is_empty() {
            return self.prior;
        }
        let median = |mut e: Vec<f64>| {
            e.sort_by(f64::total_cmp);
            e[e.len() / 2]
        };
        let coulomb = SlideLaw::Coulomb {
            deceleration_px_s2: median(
                self.releases
                    .iter()
                    .map(|&(v, s)| v * v / (2.0 * s))
                    .collect(),
            ),
        };
        let viscous = SlideLaw::Viscous {
            tau_s: median(self.releases.iter().map(|&(v, s)| s / v).collect()),
        };
        match self.coulomb {
            Some(true) => return Some(coulomb),
            Some(false) => return Some(viscous),
            None => {}
        }
        if self.releases.len() == 1 {
            // Both fit one release exactly: take the more cautious.
            let (c, v) = (coulomb.speed_limit_px_s(1.0), viscous.speed_limit_px_s(1.0));
            return Some(if v < c { viscous } else { coulomb });
        }
        let log_error = |law: &SlideLaw| -> f64 {
            self.releases
                .iter()
                .map(|&(v, s)| {
                    let predicted = match *law {
                        SlideLaw::Coulomb { deceleration_px_s2 } => {
                            v * v / (2.0 * deceleration_px_s2)
                        }
                        SlideLaw::Viscous { tau_s } => v * tau_s,
                    };
                    (predicted / s).ln().powi(2)
                })
                .sum()
        };
        Some(if log_error(&viscous) < log_error(&coulomb) {
            viscous
        } else {
            coulomb
        })
    }

    /// The Coulomb deceleration after release, px/s², when that is the law (see
    /// [`SlideId::law`]).
    pub fn deceleration_px_s2(&self) -> Option<f64> {
        match self.law()? {
            SlideLaw::Coulomb { deceleration_px_s2 } => Some(deceleration_px_s2),
            SlideLaw::Viscous { .. } => None,
        }
    }

    /// The viscous decay time after release, s, when that is the law (see [`SlideId::law`]).
    pub fn decay_tau_s(&self) -> Option<f64> {
        match self.law()? {
            SlideLaw::Viscous { tau_s } => Some(tau_s),
            SlideLaw::Coulomb { .. } => None,
        }
    }

    /// The fastest push (px/s) whose slide after release stays within `allow_px` (px);
    /// infinite while no slide is known.
    pub fn push_speed_limit_px_s(&self, allow_px: f64) -> f64 {
        self.law()
            .map_or(f64::INFINITY, |law| law.speed_limit_px_s(allow_px))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block pushed at `v` (px/s) for a step, then released, observed every `t` s while
    /// `coast` moves it: `coast(speed)` gives one step's slide (px) and the speed after it.
    fn observe_release(id: &mut SlideId, v: f64, t: f64, coast: impl Fn(f64) -> (f64, f64)) {
        let mut x = 100.0;
        id.observe([x, 50.0], true, t);
        x += v * t;
        id.observe([x, 50.0], true, t);
        let mut speed = v;
        for _ in 0..20 {
            let (dx, after) = coast(speed);
            x += dx;
            speed = after;
            id.observe([x, 50.0], false, t);
        }
    }

    /// A block released at `v` (px/s) decelerating at `a` (px/s²), observed every `t` s.
    fn release(id: &mut SlideId, v: f64, a: f64, t: f64) {
        observe_release(id, v, t, |speed| {
            let dt_stop = (speed / a).min(t);
            (
                speed * dt_stop - 0.5 * a * dt_stop * dt_stop,
                (speed - a * dt_stop).max(0.0),
            )
        });
    }

    #[test]
    fn no_slide_means_no_limit() {
        let mut id = SlideId::new(None);
        // gym_pusht: the block stops with the pusher.
        id.observe([0.0, 0.0], true, 0.1);
        id.observe([10.0, 0.0], true, 0.1);
        id.observe([10.0, 0.0], false, 0.1);
        id.observe([10.0, 0.0], false, 0.1);
        assert_eq!(id.deceleration_px_s2(), None);
        assert_eq!(id.push_speed_limit_px_s(4.0), f64::INFINITY);
    }

    #[test]
    fn the_deceleration_of_table_friction_is_recovered() {
        // μ 0.3 on a table: a = 2943 px/s². The release speed is the last contact step's
        // mean, so a release mid-deceleration overstates it slightly: within 25 %.
        let a = 0.3 * GRAVITY_PX_S2;
        let mut id = SlideId::new(None);
        for v in [150.0, 250.0, 350.0] {
            release(&mut id, v, a, 0.1);
        }
        let est = id.deceleration_px_s2().unwrap();
        assert!((est / a - 1.0).abs() < 0.25, "{est} vs {a}");
        let v = id.push_speed_limit_px_s(4.0);
        assert!((v / (2.0 * a * 4.0).sqrt() - 1.0).abs() < 0.15);
    }

    #[test]
    fn the_prior_stands_until_a_release_is_seen() {
        let id = SlideId::from_table_friction(Some(0.3));
        assert_eq!(id.deceleration_px_s2(), Some(0.3 * GRAVITY_PX_S2));
        assert_eq!(
            SlideId::from_table_friction(Some(f64::NAN)).deceleration_px_s2(),
            None
        );
    }

    /// A block released at `v` (px/s) whose velocity decays as exp(−t/τ), observed every `t` s.
    fn viscous_release(id: &mut SlideId, v: f64, tau: f64, t: f64) {
        let kept = (-t / tau).exp();
        observe_release(id, v, t, |speed| (speed * tau * (1.0 - kept), speed * kept));
    }

    #[test]
    fn the_law_is_read_off_releases_at_different_speeds() {
        // Viscous (a perturbed planar world): slide v·τ.
        let mut id = SlideId::from_spec(None, None, false);
        for v in [150.0, 250.0, 350.0] {
            viscous_release(&mut id, v, 0.04, 0.1);
        }
        let tau = id.decay_tau_s().expect("viscous");
        assert!((tau / 0.04 - 1.0).abs() < 0.05, "{tau}");
        assert_eq!(id.deceleration_px_s2(), None);
        assert!((id.push_speed_limit_px_s(2.0) - 2.0 / tau).abs() < 1e-9);
        // Coulomb (a table): slide v²/(2a).
        let mut id = SlideId::from_spec(None, None, false);
        for v in [150.0, 250.0, 350.0] {
            release(&mut id, v, 0.3 * GRAVITY_PX_S2, 0.1);
        }
        assert!(id.deceleration_px_s2().is_some());
        assert_eq!(id.decay_tau_s(), None);
    }

    #[test]
    fn stated_values_fix_the_law() {
        let id = SlideId::from_spec(None, Some(0.05), false);
        assert_eq!(id.law(), Some(SlideLaw::Viscous { tau_s: 0.05 }));
        assert_eq!(id.push_speed_limit_px_s(2.0), 40.0);
        // An arm's table is Coulomb, stated or not: viscous-looking releases still fit a
        // deceleration.
        let mut id = SlideId::from_spec(None, None, true);
        assert_eq!(id.law(), None);
        for v in [150.0, 250.0] {
            viscous_release(&mut id, v, 0.04, 0.1);
        }
        assert!(id.deceleration_px_s2().is_some());
        assert_eq!(
            SlideId::from_spec(Some(0.3), Some(0.05), true).law(),
            Some(SlideLaw::Coulomb {
                deceleration_px_s2: 0.3 * GRAVITY_PX_S2
            })
        );
        // Nothing stated, nothing seen: no slide, no limit (gym_pusht).
        assert_eq!(
            SlideId::from_spec(None, None, false).push_speed_limit_px_s(2.0),
            f64::INFINITY
        );
    }
}
