//! The planar world's fixed numbers, gym_pusht 0.1.8's (`PushTEnv._setup`, `step`): one
//! definition for the world, the controllers' models and the renderers.

/// The arena, `[x0, y0, x1, y1]` px (y down): the 512 × 512 window gym_pusht draws.
pub const ARENA: [f64; 4] = [0.0, 0.0, 512.0, 512.0];
/// Wall segments (a, b), px, each of radius [`WALL_RADIUS_PX`], in gym_pusht's order.
pub const WALLS: [([f64; 2], [f64; 2]); 4] = [
    ([5.0, 506.0], [5.0, 5.0]),
    ([5.0, 5.0], [506.0, 5.0]),
    ([506.0, 5.0], [506.0, 506.0]),
    ([5.0, 506.0], [506.0, 506.0]),
];
/// Wall segment radius, px.
pub const WALL_RADIUS_PX: f64 = 2.0;
/// The walls' inner faces on both axes, px: segment line 5 (or 506) ± radius 2.
pub const WALL_INNER: [f64; 2] = [7.0, 504.0];
/// Pusher disc radius, px.
pub const PUSHER_RADIUS_PX: f64 = 15.0;
/// PD gains of the pusher (gym_pusht's `k_p` 1/s², `k_v` 1/s):
/// acceleration = kp·(target − p) + kv·(0 − v).
pub const PD_GAINS: [f64; 2] = [100.0, 20.0];
/// Physics substep, s.
pub const DT_S: f64 = 0.01;
/// Physics substeps per control step (control at 10 Hz).
pub const SUBSTEPS: usize = 10;
