//! The planar world's fixed numbers, gym_pusht 0.1.8's (`PushTEnv._setup`, `step`): one
//! definition for the world, the controllers' models and the renderers.

/// The arena, `[x0, y0, x1, y1]` px (y down): the 512 × 512 window gym_pusht draws.
pub const ARENA: [f64; 4] = [0.0, 0.0, 512.0, 512.0];
/// Side of the square arena, px: what a camera frame spans.
pub const ARENA_SIDE_PX: f64 = ARENA[2] - ARENA[0];
/// Wall segments (a, b), px, each of radius [`WALL_RADIUS_PX`], in gym_pusht's order.
pub const WALLS: [([f64; 2], [f64; 2]); 4] = [
    ([5.0, 506.0], [5.0, 5.0]),
    ([5.0, 5.0], [506.0, 5.0]),
    ([506.0, 5.0], [506.0, 506.0]),
    ([5.0, 506.0], [506.0, 506.0]),
];
/// Wall segment radius, px.
pub const WALL_RADIUS_PX: f64 = 2.0;
/// The walls' centre lines on both axes, px: the segments of [`WALLS`] lie at 5 and 506.
pub const WALL_LINES_PX: [f64; 2] = [5.0, 506.0];
/// The walls' inner faces on both axes, px: segment line 5 (or 506) ± radius 2.
pub const WALL_INNER: [f64; 2] = [
    WALL_LINES_PX[0] + WALL_RADIUS_PX,
    WALL_LINES_PX[1] - WALL_RADIUS_PX,
];
/// How far the walls' inner faces stand inside the arena's low and high edges, px (7 and 8):
/// what a controller told only the arena box places the walls with.
pub const WALL_INSET_PX: [f64; 2] = [WALL_INNER[0] - ARENA[0], ARENA[2] - WALL_INNER[1]];
/// The walls' inner faces `[x_min, y_min, x_max, y_max]` (px) for an arena box as a task spec
/// states it: the box inset by [`WALL_INSET_PX`].
pub fn walls_inside(arena: [f64; 4]) -> [f64; 4] {
    let [lo, hi] = WALL_INSET_PX;
    [arena[0] + lo, arena[1] + lo, arena[2] - hi, arena[3] - hi]
}
/// Pusher disc radius, px.
pub const PUSHER_RADIUS_PX: f64 = 15.0;
/// PD gains of the pusher (gym_pusht's `k_p` 1/s², `k_v` 1/s):
/// acceleration = kp·(target − p) + kv·(0 − v).
pub const PD_GAINS: [f64; 2] = [100.0, 20.0];
/// Physics substep, s.
pub const DT_S: f64 = 0.01;
/// Physics substeps per control step (control at 10 Hz).
pub const SUBSTEPS: usize = 10;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_lie_on_their_lines_and_insets_match_the_arena() {
        let [lo, hi] = WALL_LINES_PX;
        for (a, b) in WALLS {
            for p in [a, b] {
                assert!(p.iter().all(|&v| v == lo || v == hi), "{p:?}");
            }
        }
        assert_eq!(WALL_INNER, [7.0, 504.0]);
        assert_eq!(WALL_INSET_PX, [7.0, 8.0]);
        assert_eq!(walls_inside(ARENA), [7.0, 7.0, 504.0, 504.0]);
    }
}
