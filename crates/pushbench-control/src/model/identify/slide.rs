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

/// The block's deceleration after release, from a prior and the releases seen.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlideId {
    /// Deceleration from the spec (`table_friction`·g), px/s², used until releases are seen.
    prior_px_s2: Option<f64>,
    /// Deceleration estimates of recent releases, px/s².
    estimates: Vec<f64>,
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
            prior_px_s2: prior_px_s2.filter(|a| a.is_finite() && *a > 0.0),
            ..SlideId::default()
        }
    }

    /// The prior of a spec stating the block–table friction coefficient `table_friction`.
    pub fn from_table_friction(table_friction: Option<f64>) -> SlideId {
        SlideId::new(table_friction.map(|mu| mu * GRAVITY_PX_S2))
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
                if self.estimates.len() == MAX_RELEASES {
                    self.estimates.remove(0);
                }
                self.estimates.push(v * v / (2.0 * slide));
            }
        }
    }

    /// The deceleration after release, px/s²: the median of the releases seen, else the prior;
    /// `None` when neither exists (no slide has shown).
    pub fn deceleration_px_s2(&self) -> Option<f64> {
        if self.estimates.is_empty() {
            return self.prior_px_s2;
        }
        let mut e = self.estimates.clone();
        e.sort_by(f64::total_cmp);
        Some(e[e.len() / 2])
    }

    /// The fastest push (px/s) whose slide after release stays within `allow_px` (px):
    /// `sqrt(2·a·allow)`; infinite while no slide is known.
    pub fn push_speed_limit_px_s(&self, allow_px: f64) -> f64 {
        self.deceleration_px_s2()
            .map_or(f64::INFINITY, |a| (2.0 * a * allow_px).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block released at `v` (px/s) decelerating at `a` (px/s²), observed every `t` s.
    fn release(id: &mut SlideId, v: f64, a: f64, t: f64) {
        let mut x = 100.0;
        id.observe([x, 50.0], true, t);
        x += v * t;
        id.observe([x, 50.0], true, t);
        let mut speed = v;
        for _ in 0..20 {
            let dt_stop = (speed / a).min(t);
            x += speed * dt_stop - 0.5 * a * dt_stop * dt_stop;
            speed = (speed - a * dt_stop).max(0.0);
            id.observe([x, 50.0], false, t);
        }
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
}
