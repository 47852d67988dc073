use pushbench_arms::controller::CartesianParams;
use pushbench_arms::robot::Robot;
use pushbench_arms::scene::SceneParams;
use pushbench_arms::world::ArmWorld;
use pushbench_sim::block::tee;

fn main() {
    for robot in Robot::ALL {
        for (name, x) in [("centred", 256.0), ("off-centre", 301.0)] {
            let mut w = ArmWorld::new(
                robot,
                tee(),
                SceneParams::default(),
                CartesianParams::default(),
            )
            .unwrap();
            let y0 = if x == 256.0 {
                256.0 + 120.0 + 15.0 + 3.0
            } else {
                256.0 + 30.0 + 15.0 + 3.0
            };
            w.place([x, y0], [256.0, 256.0, 0.0], 0.2).unwrap();
            let start = w.block_pose_px();
            let mut t = [x, y0];
            let mut max_tilt: f64 = 0.0;
            let mut min_gap: f64 = 1e9;
            for _ in 0..13 {
                t[1] -= 10.0;
                w.step(t);
                max_tilt = max_tilt.max(w.block_tilt_rad());
                min_gap = min_gap.min(w.stick_block_gap_mm(50.0));
            }
            let end = w.block_pose_px();
            println!(
                "{robot:?} {name}: moved ({:.1}, {:.1}) px, turned {:.2} deg, max tilt {:.3} deg, min gap {:.2} mm, z {:.3} mm",
                end[0] - start[0],
                end[1] - start[1],
                (end[2] - start[2]).to_degrees(),
                max_tilt.to_degrees(),
                min_gap,
                w.block_position_m()[2] * 1000.0
            );
        }
    }
}
