//! The pusher drive a controller assumes: the spec's, or gym_pusht's where it is withheld.
//!
//! The model itself is [`pushbench_planar::pusher`] (the same one the world steps with); this
//! only reads its parameters from the task spec.

use pushbench_planar::constants::{DT_S, PD_GAINS, SUBSTEPS};
use pushbench_planar::pusher::PusherModel;
use pushbench_sim::spec::TaskSpec;

/// The drive of the spec's PD gains, substep and substeps when all three are stated and
/// sensible (kp > 0, kv ≥ 0, dt > 0, at least one substep), else gym_pusht's; with the disc
/// radius `radius_px` (which controllers read from the spec themselves), speed-limited when the
/// spec states a `pusher_max_speed`.
pub fn from_spec(spec: &TaskSpec, radius_px: f64) -> PusherModel {
    let model = match (spec.pd_gains, spec.dt, spec.substeps) {
        (Some([kp, kv]), Some(dt), Some(n)) if kp > 0.0 && kv >= 0.0 && dt > 0.0 && n > 0 => {
            PusherModel::new([kp, kv], dt, n, radius_px)
        }
        _ => PusherModel::new(PD_GAINS, DT_S, SUBSTEPS as u32, radius_px),
    };
    match spec.pusher_max_speed {
        Some(v) if v > 0.0 => model.with_max_speed(v),
        _ => model,
    }
}

/// How far (px) an observed pusher position may lie from the drive's prediction while the
/// drive still counts as known: gym_pusht's disc is kinematic, so its model is exact to
/// rounding (1e-6 px); an arm's tip tracks its reference point through the arm's dynamics, and
/// contacts push it off, by a fraction of a millimetre (docs/arms.md), so 1 px there.
pub fn tracking_tolerance_px(spec: &TaskSpec) -> f64 {
    if spec.embodiment.is_some() { 1.0 } else { 1e-6 }
}
