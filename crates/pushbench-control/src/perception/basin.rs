//! Telling apart the basins of a near-symmetric shape over many frames.
//!
//! A shape that a turn of `2π/k` maps *almost* onto itself (the simplified O comes within
//! 1.7 px of itself after a half turn, a third of a pixel at 96×96) fits one frame about as
//! well at either pose: on a single frame the wrong basin wins now and then. The evidence is
//! small but consistent, so it is summed across frames: each frame whose block has moved
//! since the last comparison refines the turned pose too and adds the difference of the two
//! RMS residuals to a one-sided cumulative sum (CUSUM). When the turned pose has been better
//! by [`SWITCH_RMS`] in total, the exact likelihood of [`super::render_check`] (the frame
//! re-rendered at both poses) decides, as it does on the first frame. Frames of a block at rest repeat
//! the same evidence, so they are not counted twice; evidence for the current basin is
//! capped at [`HOLD_RMS`] so an early run of good frames cannot lock in a wrong start.

use super::template::{ShapeTemplate, turn_about_centroid};

/// Shapes within this many px of a rotation onto themselves (and not truly symmetric) are
/// checked; at 96×96 a canvas pixel is 5.3 px, and only the O (1.7 px) and Z (3.4 px) of the
/// alphabet qualify.
pub const NEAR_SYMMETRY_PX: f64 = 4.0;
/// Summed RMS advantage (0–255 units) of the turned pose that makes the track switch.
pub const SWITCH_RMS: f64 = 3.0;
/// Cap of the evidence for the current basin (0–255 RMS units).
pub const HOLD_RMS: f64 = 3.0;
/// Block motion since the last comparison that makes a frame new evidence, px (angle
/// counted at the shape's radius).
pub const NEW_EVIDENCE_PX: f64 = 0.75;

/// Running comparison of the tracked basin with the turned one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BasinCheck {
    /// Turn to the rival basin, rad (0: the shape needs no check).
    pub turn_rad: f64,
    /// Summed RMS advantage of the rival basin (positive favours it).
    pub evidence: f64,
    last_pose: Option<[f64; 3]>,
    /// Basin switches so far this episode.
    pub switches: usize,
}

impl BasinCheck {
    /// The check for `template`: active only for near-symmetric shapes.
    pub fn for_template(template: &ShapeTemplate) -> BasinCheck {
        let (k, dev) = template.symmetry.nearest;
        let active = k >= 2 && k != template.symmetry.order && dev < NEAR_SYMMETRY_PX;
        BasinCheck {
            turn_rad: if active {
                2.0 * std::f64::consts::PI / k as f64
            } else {
                0.0
            },
            ..BasinCheck::default()
        }
    }

    /// Whether the frame with the block at `pose` should be compared: the check is active
    /// and the block moved since the last comparison.
    pub fn wants(&self, pose: [f64; 3], template: &ShapeTemplate) -> bool {
        if self.turn_rad == 0.0 {
            return false;
        }
        self.last_pose.is_none_or(|q| {
            (pose[0] - q[0]).hypot(pose[1] - q[1]) + (pose[2] - q[2]).abs() * template.radius_px
                >= NEW_EVIDENCE_PX
        })
    }

    /// The rival pose of `pose` (turned about the centroid).
    pub fn rival(&self, pose: [f64; 3], template: &ShapeTemplate) -> [f64; 3] {
        turn_about_centroid(pose, template.centroid_px, self.turn_rad)
    }

    /// Adds one comparison (RMS residuals of the tracked and the rival fit); returns true
    /// when the rival has been better by [`SWITCH_RMS`] in total: the caller then decides
    /// (with the exact likelihood of [`super::render_check`] when it can) and calls
    /// [`BasinCheck::settle`].
    pub fn add(&mut self, pose: [f64; 3], tracked_rms: f64, rival_rms: f64) -> bool {
        self.last_pose = Some(pose);
        if !(tracked_rms.is_finite() && rival_rms.is_finite()) {
            return false;
        }
        self.evidence = (self.evidence + tracked_rms - rival_rms).max(-HOLD_RMS);
        self.evidence > SWITCH_RMS
    }

    /// Records a decision between the basins (`switched`: the track moved to the rival);
    /// the evidence restarts from the cap in favour of the basin now tracked.
    pub fn settle(&mut self, switched: bool) {
        self.evidence = -HOLD_RMS;
        self.last_pose = None;
        self.switches += usize::from(switched);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consistent_evidence_switches_once_and_noise_does_not() {
        let mut b = BasinCheck {
            turn_rad: std::f64::consts::PI,
            ..BasinCheck::default()
        };
        // The current basin is better on most frames: no switch however long it runs (the
        // last frame is one the current basin wins, so the evidence ends at the cap).
        for i in 0..998 {
            let x = if i % 3 == 0 { 0.8 } else { -1.0 };
            assert!(!b.add([i as f64, 0.0, 0.0], 10.0, 10.0 - x));
        }
        assert_eq!(b.evidence, -HOLD_RMS);
        // The rival is better by 1 per frame: the cap lets it trigger after 7 frames.
        let triggered: Vec<bool> = (0..7)
            .map(|i| b.add([i as f64, 1.0, 0.0], 11.0, 10.0))
            .collect();
        assert_eq!(triggered, [false, false, false, false, false, false, true]);
        b.settle(true);
        assert_eq!((b.switches, b.evidence), (1, -HOLD_RMS));
        assert!(b.wants(
            [0.0; 3],
            &ShapeTemplate::new(square(), vec![], &[]).unwrap()
        ));
    }

    fn square() -> Vec<[f64; 2]> {
        vec![[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]]
    }

    #[test]
    fn non_finite_residuals_are_ignored() {
        let mut b = BasinCheck {
            turn_rad: std::f64::consts::PI,
            ..BasinCheck::default()
        };
        assert!(!b.add([0.0; 3], f64::INFINITY, 1.0));
        assert_eq!(b.evidence, 0.0);
    }
}
