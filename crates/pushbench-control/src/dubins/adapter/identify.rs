//! Online identification of the method's friction parameter μ by probing.
//!
//! The benchmark's contact is frictionless, so μ has no physical value to read from the spec;
//! what the method needs is the cone of force directions a contact can actually deliver. The
//! adapter starts from the corner's geometric prior (its normal cone) and, at the start of the
//! first engagement of each corner, pushes briefly at commanded force angles off the straight
//! push. Each probe's observed motion (the car's turn per px of travel) is mapped back through
//! the flat model to the force angle that produced it; the ratio realised/commanded, `g`
//! (mean, clamped to [0.5, 1]), scales the prior cone's edges about the straight push. The
//! identified cone's half-angle is the method's μ (`μ = tan(half-angle)`), and its edges set
//! the Dubins radii for the rest of the episode.

use crate::dubins::algorithm::FlatPushing;
use pushbench_planar::geometry::{Pose, wrap_angle};

/// One probe: what was commanded and what the object did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// Commanded force angle from the straight push, rad.
    pub commanded_rad: f64,
    /// Object (centre of mass) pose before the probe.
    pub before: Pose,
    /// Object pose after it.
    pub after: Pose,
}

/// The force angle that explains a probe's motion under the flat model, or `None` when the
/// object hardly moved (nothing to learn).
pub fn realised_force_angle(flat: &FlatPushing, probe: &Probe) -> Option<f64> {
    let a = flat.car_pose(probe.before);
    let b = flat.car_pose(probe.after);
    let travel = (b[0] - a[0]).hypot(b[1] - a[1]);
    if travel < 0.5 {
        return None;
    }
    let kappa = wrap_angle(b[2] - a[2]) / travel;
    Some(flat.force_angle_for_curvature(kappa))
}

/// The identified cone gain `g` (realised over commanded force angle, mean of the probes
/// that moved the object, clamped to [0.5, 1]); 1 when no probe was informative.
pub fn fit_gain(flat: &FlatPushing, probes: &[Probe]) -> f64 {
    let ratios: Vec<f64> = probes
        .iter()
        .filter(|p| p.commanded_rad.abs() > 2f64.to_radians())
        .filter_map(|p| realised_force_angle(flat, p).map(|r| r / p.commanded_rad))
        .collect();
    if ratios.is_empty() {
        return 1.0;
    }
    (ratios.iter().sum::<f64>() / ratios.len() as f64).clamp(0.5, 1.0)
}
