//! The dynamic arms: reach over the arena, tip tracking, pushing, and the block's contact
//! behaviour (resting, turning, rails), measured in MuJoCo.

use pushbench_arms::controller::CartesianParams;
use pushbench_arms::robot::Robot;
use pushbench_arms::scene::SceneParams;
use pushbench_arms::world::ArmWorld;
use pushbench_sim::block::tee;
use pushbench_sim::letters::letter;

fn world(robot: Robot) -> ArmWorld {
    ArmWorld::new(
        robot,
        tee(),
        SceneParams::default(),
        CartesianParams::default(),
    )
    .unwrap()
}

#[test]
fn ik_reaches_the_whole_arena_with_the_tool_vertical() {
    // A 17 × 17 grid over the arena inside the rails' faces (7..504 px) at the pushing height.
    for robot in Robot::ALL {
        let w = world(robot);
        let m = robot.model();
        let mut margin = f64::INFINITY;
        for gy in 0..17 {
            for gx in 0..17 {
                let p = [8.0 + 31.0 * gx as f64, 8.0 + 31.0 * gy as f64];
                let q = w
                    .ik_for_tip(p)
                    .unwrap_or_else(|e| panic!("{robot:?} at {p:?}: {e}"));
                for (qi, j) in q.iter().zip(&m.joints) {
                    margin = margin.min((qi - j.range_rad[0]).min(j.range_rad[1] - qi));
                }
            }
        }
        println!(
            "{robot:?}: all 289 grid points reached; smallest joint-limit margin {margin:.3} rad"
        );
        assert!(margin >= 0.05 - 1e-12);
    }
}

#[test]
fn tip_tracks_a_100_mm_per_s_straight_push() {
    for robot in Robot::ALL {
        let mut w = world(robot);
        // Tip below the T's stem, pushing it 250 mm up the arena at 100 mm/s (10 px per step).
        let mut target = [256.0, 420.0];
        w.place(target, [256.0, 256.0, 0.0], 0.2).unwrap();
        let mut errors = Vec::new();
        for step in 0..25 {
            target[1] -= 10.0;
            let mut local = Vec::new();
            w.step_physics_with(target, 50, |w| {
                let t = w.tip_m();
                let r = w.reference_px();
                let tip = w.tip_px();
                let planar = (tip[0] - r[0]).hypot(tip[1] - r[1]);
                let height = (t[2] - w.params().tip_height_m) * 1000.0;
                local.push(planar.hypot(height));
            });
            // The first 0.3 s are the reference's own start-up from rest.
            if step >= 3 {
                errors.extend(local);
            }
        }
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        let max = errors.iter().cloned().fold(0.0, f64::max);
        let moved = 256.0 - w.block_pose_px()[1];
        println!(
            "{robot:?}: tip tracking RMS {rms:.3} mm, max {max:.3} mm; block pushed {moved:.0} mm"
        );
        assert!(rms <= 1.0 && max <= 3.0, "{robot:?}: rms {rms}, max {max}");
        assert!(moved > 150.0, "the push moved the block only {moved} mm");
    }
}

/// Pushes the T from a start tip point straight up (−y) by `travel_px` at 100 mm/s;
/// returns (turn deg, max tilt deg, min gap mm, max |z| mm).
fn push_up(robot: Robot, tip_x: f64, tip_y: f64, travel_px: f64) -> (f64, f64, f64, f64) {
    let mut w = world(robot);
    w.place([tip_x, tip_y], [256.0, 256.0, 0.0], 0.2).unwrap();
    let start = w.block_pose_px();
    let mut target = [tip_x, tip_y];
    let (mut tilt, mut gap, mut z) = (0.0f64, f64::INFINITY, 0.0f64);
    for _ in 0..(travel_px / 10.0) as usize {
        target[1] -= 10.0;
        w.step(target);
        tilt = tilt.max(w.block_tilt_rad());
        gap = gap.min(w.stick_block_gap_mm(50.0));
        z = z.max(w.block_position_m()[2].abs() * 1000.0);
    }
    let end = w.block_pose_px();
    ((end[2] - start[2]).to_degrees(), tilt.to_degrees(), gap, z)
}

#[test]
fn a_centred_push_translates_and_an_off_centre_push_turns() {
    for robot in Robot::ALL {
        // Centred: on the stem's axis (through the centre of mass), 3 mm below its end.
        let (turn, tilt, gap, z) = push_up(robot, 256.0, 256.0 + 120.0 + 18.0, 130.0);
        println!(
            "{robot:?} centred: turn {turn:.2}°, tilt ≤ {tilt:.2}°, gap ≥ {gap:.2} mm, |z| ≤ {z:.3} mm"
        );
        assert!(turn.abs() < 5.0, "centred push turned {turn}°");
        assert!(tilt < 1.0 && z < 0.5 && gap > -1.0);
        // Off-centre: under the bar, 45 mm right of the axis.
        let (turn, tilt, gap, z) = push_up(robot, 301.0, 256.0 + 30.0 + 18.0, 130.0);
        println!(
            "{robot:?} off-centre: turn {turn:.2}°, tilt ≤ {tilt:.2}°, gap ≥ {gap:.2} mm, |z| ≤ {z:.3} mm"
        );
        assert!(turn.abs() > 30.0, "off-centre push turned only {turn}°");
        assert!(tilt < 1.0 && z < 0.5 && gap > -1.0);
    }
}

#[test]
fn a_resting_block_neither_jitters_nor_sinks() {
    for robot in Robot::ALL {
        let mut w = ArmWorld::new(
            robot,
            letter('B').unwrap(),
            SceneParams::default(),
            CartesianParams::default(),
        )
        .unwrap();
        w.place([100.0, 100.0], [300.0, 300.0, 0.4], 0.2).unwrap();
        let start = w.block_pose_px();
        let (mut speed, mut z): (f64, f64) = (0.0, 0.0);
        w.step_physics_with([100.0, 100.0], 1500, |w| {
            let (v, om) = w.block_velocity();
            speed = speed
                .max(v[0].hypot(v[1]).hypot(v[2]) * 1000.0)
                .max(om[0].hypot(om[1]).hypot(om[2]) * 100.0);
            z = z.max(w.block_position_m()[2].abs() * 1000.0);
        });
        let end = w.block_pose_px();
        let drift = (end[0] - start[0]).hypot(end[1] - start[1]);
        println!(
            "{robot:?}: 3 s at rest: drift {drift:.2e} mm, turn {:.2e} rad, max speed {speed:.2e} mm/s, |z| ≤ {z:.4} mm",
            end[2] - start[2]
        );
        assert!(drift < 0.01 && (end[2] - start[2]).abs() < 1e-4 && speed < 1.0 && z < 0.1);
    }
}

#[test]
fn the_rails_stop_a_pushed_block() {
    for robot in Robot::ALL {
        let mut w = world(robot);
        // Push the T's stem end toward the far rail (planar y = 5) and keep pushing past it.
        let mut target = [256.0, 256.0 + 138.0];
        w.place(target, [256.0, 256.0, 0.0], 0.2).unwrap();
        for _ in 0..40 {
            target[1] = (target[1] - 10.0).max(60.0);
            w.step(target);
        }
        let pose = w.block_pose_px();
        println!(
            "{robot:?}: block stopped at y = {:.2} px, tilt {:.2}°",
            pose[1],
            w.block_tilt_rad().to_degrees()
        );
        // The bar's top edge (the body origin) stays inside the rail's inner face (y = 7 px).
        assert!(pose[1] > 6.5, "block went through the rail: {pose:?}");
    }
}
