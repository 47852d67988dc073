//! The pusher drive a controller assumes: the spec's, or gym_pusht's where it is withheld.
//!
//! The model itself is [`pushbench_planar::pusher`] (the same one the world steps with); this
//! only reads its parameters from the task spec.

use pushbench_planar::constants::{DT_S, PD_GAINS, SUBSTEPS};
use pushbench_planar::pusher::PusherModel;
use pushbench_sim::spec::TaskSpec;

/// The drive of the spec's PD gains, substep and substeps when all three are stated and
/// sensible (kp > 0, kv ≥ 0, dt > 0, at least one substep), else gym_pusht's; with the disc
/// radius `radius_px` (which controllers read from the spec themselves).
pub fn from_spec(spec: &TaskSpec, radius_px: f64) -> PusherModel {
    match (spec.pd_gains, spec.dt, spec.substeps) {
        (Some([kp, kv]), Some(dt), Some(n)) if kp > 0.0 && kv >= 0.0 && dt > 0.0 && n > 0 => {
            PusherModel::new([kp, kv], dt, n, radius_px)
        }
        _ => PusherModel::new(PD_GAINS, DT_S, SUBSTEPS as u32, radius_px),
    }
}
