//! The two frames of an arms world and the maps between them.
//!
//! - Planar arena frame: px, x right, y down (the planar task's image frame), angles turning
//!   x toward y; the arena is `[0, 512] × [0, 512]` px. Actions and `state` observations use it.
//! - Table frame: metres, z up, origin on the table top at the arena's centre (256, 256) px,
//!   x along planar x, y along planar −y (toward the image's top, where the robot stands).
//!
//! 1 px = 1 mm, so a planar point `(x, y)` is `((x − 256) / 1000, (256 − y) / 1000, 0)` m and a
//! planar angle θ is the table yaw −θ (the y flip turns a rotation into its mirror).

/// The arena centre, px: the table frame's origin.
pub const ARENA_CENTER_PX: [f64; 2] = [256.0, 256.0];
/// Millimetres (= px) per metre.
pub const MM_PER_M: f64 = 1000.0;

/// A planar point (px) on the table (m, z = 0).
pub fn planar_to_table(p_px: [f64; 2]) -> [f64; 3] {
    [
        (p_px[0] - ARENA_CENTER_PX[0]) / MM_PER_M,
        (ARENA_CENTER_PX[1] - p_px[1]) / MM_PER_M,
        0.0,
    ]
}

/// A table point (m) projected on the table, in the planar frame (px).
pub fn table_to_planar(p_m: [f64; 3]) -> [f64; 2] {
    [
        p_m[0] * MM_PER_M + ARENA_CENTER_PX[0],
        ARENA_CENTER_PX[1] - p_m[1] * MM_PER_M,
    ]
}

/// A planar body-frame vector (px) as a table body-frame vector (m, z = 0).
pub fn planar_vector_to_table(v_px: [f64; 2]) -> [f64; 2] {
    [v_px[0] / MM_PER_M, -v_px[1] / MM_PER_M]
}

/// A planar angle (rad) as a table yaw about z (rad).
pub fn planar_angle_to_yaw(theta_rad: f64) -> f64 {
    -theta_rad
}

/// A table yaw (rad) as a planar angle (rad).
pub fn yaw_to_planar_angle(yaw_rad: f64) -> f64 {
    -yaw_rad
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_planar::geometry::transform_point;

    #[test]
    fn body_points_map_consistently() {
        // A body point placed by a planar pose lands where the table pose puts its image.
        let pose = [300.0, 120.0, 0.7];
        let v = [40.0, -25.0];
        let w = planar_to_table(transform_point(pose, v));
        let p = planar_to_table([pose[0], pose[1]]);
        let yaw = planar_angle_to_yaw(pose[2]);
        let vt = planar_vector_to_table(v);
        let (s, c) = yaw.sin_cos();
        let expect = [p[0] + c * vt[0] - s * vt[1], p[1] + s * vt[0] + c * vt[1]];
        assert!((w[0] - expect[0]).abs() < 1e-15 && (w[1] - expect[1]).abs() < 1e-15);
        let back = table_to_planar(w);
        let direct = transform_point(pose, v);
        assert!((back[0] - direct[0]).abs() < 1e-12 && (back[1] - direct[1]).abs() < 1e-12);
        assert_eq!(yaw_to_planar_angle(yaw), pose[2]);
    }
}
