//! The simulator-side push counter: a Schmitt trigger on the true pusher–block surface gap.
//!
//! A push starts when the gap drops below [`ENTER_GAP_PX`] and ends once the gap has stayed
//! above [`EXIT_GAP_PX`] for [`EXIT_STEPS`] consecutive control steps. Counting here, from the
//! ground truth, makes push counts independent of any controller's own bookkeeping.

use crate::geometry::Point;
use pushbench_planar::polygon::{point_in_polygon, segment_distance};

/// Gap below which contact starts, px.
pub const ENTER_GAP_PX: f64 = 0.5;
/// Gap above which contact may end, px.
pub const EXIT_GAP_PX: f64 = 3.0;
/// Consecutive control steps above [`EXIT_GAP_PX`] that end a contact.
pub const EXIT_STEPS: u32 = 2;

/// Margin beyond [`EXIT_GAP_PX`] inside which [`trigger_gap`] always computes the exact gap,
/// px: far more than the bound's rounding error.
pub const FAR_MARGIN_PX: f64 = 1.0;

/// The gap [`PushCounter::update`] needs, without the exact distance when the disc is far.
///
/// `center_dist_px` is the distance from the disc's centre to the body origin and
/// `bounding_radius_px` the largest distance of a block vertex from that origin. Every point
/// of the block lies within the bounding circle, so `center_dist_px − bounding_radius_px −
/// radius_px` is a lower bound of the gap; when it exceeds `EXIT_GAP_PX + FAR_MARGIN_PX` it is
/// returned as it is (the trigger sees the same thing as with the exact gap: above both
/// thresholds), otherwise `exact()` is.
pub fn trigger_gap(
    center_dist_px: f64,
    bounding_radius_px: f64,
    radius_px: f64,
    exact: impl FnOnce() -> f64,
) -> f64 {
    let bound = center_dist_px - bounding_radius_px - radius_px;
    if bound > EXIT_GAP_PX + FAR_MARGIN_PX {
        bound
    } else {
        exact()
    }
}

/// The largest distance of a vertex of `exterior` from the origin, px.
pub fn bounding_radius(exterior: &[Point]) -> f64 {
    exterior
        .iter()
        .map(|v| v[0].hypot(v[1]))
        .fold(0.0, f64::max)
}

/// Hysteresis state of the push counter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PushCounter {
    in_contact: bool,
    steps_apart: u32,
    pushes: u32,
}

impl PushCounter {
    /// Feeds the gap after one control step (px); returns the push count so far.
    pub fn update(&mut self, gap_px: f64) -> u32 {
        if self.in_contact {
            if gap_px > EXIT_GAP_PX {
                self.steps_apart += 1;
                if self.steps_apart >= EXIT_STEPS {
                    self.in_contact = false;
                    self.steps_apart = 0;
                }
            } else {
                self.steps_apart = 0;
            }
        } else if gap_px < ENTER_GAP_PX {
            self.in_contact = true;
            self.steps_apart = 0;
            self.pushes += 1;
        }
        self.pushes
    }

    /// Pushes counted so far.
    pub fn pushes(&self) -> u32 {
        self.pushes
    }

    /// Whether the pusher is in contact according to the trigger.
    pub fn in_contact(&self) -> bool {
        self.in_contact
    }
}

/// Signed distance from `p` to a polygon with holes (negative inside the material), px.
pub fn signed_distance(exterior: &[Point], holes: &[Vec<Point>], p: Point) -> f64 {
    let mut d = f64::INFINITY;
    for ring in std::iter::once(exterior).chain(holes.iter().map(|h| h.as_slice())) {
        let n = ring.len();
        for i in 0..n {
            d = d.min(segment_distance(p, ring[i], ring[(i + 1) % n]));
        }
    }
    if point_in_polygon(p, exterior, holes) {
        -d
    } else {
        d
    }
}

/// Surface gap between a disc of `radius_px` centred at `center` and the polygon, px
/// (negative when they overlap).
pub fn surface_gap(exterior: &[Point], holes: &[Vec<Point>], center: Point, radius_px: f64) -> f64 {
    signed_distance(exterior, holes, center) - radius_px
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schmitt_trigger_counts_once_per_contact() {
        let mut c = PushCounter::default();
        // approach, touch, stay close (jitter below exit), leave for 1 step, come back, leave.
        for g in [10.0, 5.0, 0.4, 0.2, 2.0, 0.1, 4.0, 0.3, 5.0, 6.0, 0.0] {
            c.update(g);
        }
        // Contact 1 starts at 0.4 and survives the single step at 4.0; it ends after 5.0, 6.0;
        // contact 2 starts at 0.0.
        assert_eq!(c.pushes(), 2);
        assert!(c.in_contact());
    }

    #[test]
    fn the_far_bound_drives_the_trigger_exactly_as_the_exact_gap() {
        use crate::rng::NumpyRng;
        // Push-T's block, and a square with a hole.
        let tee = crate::block::tee();
        let hole = vec![vec![[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]]];
        let square = vec![[-40.0, -40.0], [40.0, -40.0], [40.0, 40.0], [-40.0, 40.0]];
        let shapes: [(&[Point], &[Vec<Point>]); 2] =
            [(&tee.exterior, &tee.holes), (&square, &hole)];
        let mut rng = NumpyRng::from_seed(7);
        for (exterior, holes) in shapes {
            let r = bounding_radius(exterior);
            assert!(exterior.iter().all(|v| v[0].hypot(v[1]) <= r));
            let (mut fast, mut exact) = (PushCounter::default(), PushCounter::default());
            let mut far = 0;
            let mut p = [0.0, 0.0];
            for _ in 0..20_000 {
                // A random walk that wanders in and out of contact, with jumps.
                if rng.uniform(0.0, 1.0) < 0.05 {
                    p = [rng.uniform(-300.0, 300.0), rng.uniform(-300.0, 300.0)];
                } else {
                    p[0] += rng.uniform(-6.0, 6.0);
                    p[1] += rng.uniform(-6.0, 6.0);
                }
                let truth = surface_gap(exterior, holes, p, 15.0);
                let g = trigger_gap(p[0].hypot(p[1]), r, 15.0, || truth);
                if g != truth {
                    far += 1;
                    assert!(g > EXIT_GAP_PX && g <= truth, "bound {g} vs gap {truth}");
                }
                assert_eq!(fast.update(g), exact.update(truth));
                assert_eq!(fast, exact);
            }
            assert!(exact.pushes() > 20, "the walk must touch the block often");
            assert!(far > 1000, "the walk must also be far often");
        }
    }

    #[test]
    fn signed_distance_of_square() {
        let sq = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        assert_eq!(signed_distance(&sq, &[], [5.0, 5.0]), -5.0);
        assert_eq!(signed_distance(&sq, &[], [13.0, 5.0]), 3.0);
        let hole = vec![[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]];
        assert_eq!(signed_distance(&sq, &[hole], [5.0, 5.0]), 1.0);
    }
}
