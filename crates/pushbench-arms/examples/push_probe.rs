use pushbench_arms::controller::CartesianParams;
use pushbench_arms::robot::Robot;
use pushbench_arms::scene::SceneParams;
use pushbench_arms::world::ArmWorld;
use pushbench_sim::block::tee;

fn main() {
    for robot in Robot::ALL {
        let mut w = ArmWorld::new(
            robot,
            tee(),
            SceneParams::default(),
            CartesianParams::default(),
        )
        .unwrap();
        let t0 = std::time::Instant::now();
        // Block T at (256, 300), tip below it at (256, 420) (pushing toward -y, i.e. up the image).
        w.place([256.0, 440.0], [256.0, 256.0, 0.0], 0.2).unwrap();
        println!(
            "ncon {} nefc {} solver iters {:?}",
            w.data().ffi().ncon,
            w.data().ffi().nefc,
            w.data().ffi().solver_niter
        );
        println!(
            "{robot:?} mass {:.3} kg, block {:?} tilt {:.2e}, z {:.3e} tip {:?}",
            w.block_mass_kg(),
            w.block_pose_px(),
            w.block_tilt_rad(),
            w.block_position_m()[2],
            w.tip_px()
        );
        // Straight push at 100 mm/s: targets move 10 px per step upward.
        let mut errs = vec![];
        let mut target = [256.0, 440.0];
        for k in 0..30 {
            target[1] -= 10.0;
            let mut local = vec![];
            w.step_physics_with(target, 50, |w| {
                let t = w.tip_px();
                let r = w.reference_px();
                local.push(((t[0] - r[0]).powi(2) + (t[1] - r[1]).powi(2)).sqrt());
            });
            if k >= 3 {
                errs.extend(local);
            }
        }
        let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
        let max = errs.iter().cloned().fold(0.0, f64::max);
        let wall = t0.elapsed().as_secs_f64();
        let t1 = std::time::Instant::now();
        let s0 = w.time_s();
        for _ in 0..50 {
            w.step([256.0, 300.0]);
        }
        let dt = t1.elapsed().as_secs_f64();
        println!(
            "  steady: {:.1} sim s in {:.3} s => {:.0}x, ncon {}",
            w.time_s() - s0,
            dt,
            (w.time_s() - s0) / dt,
            w.data().ffi().ncon
        );
        println!(
            "  tracking rms {rms:.3} mm max {max:.3} mm; block {:?} tilt {:.3}, z {:.4} mm; sim {:.1}s wall {:.2}s => {:.0}x; tip z {:.2} mm gap {:.2}",
            w.block_pose_px(),
            w.block_tilt_rad(),
            w.block_position_m()[2] * 1000.0,
            w.time_s(),
            wall,
            w.time_s() / wall,
            w.tip_m()[2] * 1000.0,
            w.stick_block_gap_mm(50.0)
        );
    }
}
