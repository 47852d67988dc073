//! Checks the method's model against the benchmark world: a disc pushing a letter's corner
//! moves it along the limit-surface twist `A·w` of the force through the corner.

use pushbench_control::dubins::adapter::frame::ComFrameShape;
use pushbench_control::dubins::adapter::sites::contact_sites;
use pushbench_planar::geometry::{body_twist_between, to_world};
use pushbench_sim::env::{Env, EnvConfig, Task};
use pushbench_sim::spec::{TaskSpec, Visibility};

#[test]
fn corner_push_follows_limit_surface() {
    for letter in ['L', 'E', 'T', 'A'] {
        let task = Task::Alphabet(letter);
        let spec = TaskSpec::for_task(task, Visibility::Full).unwrap();
        let shape = ComFrameShape::from_spec(&spec).unwrap();
        let sites = contact_sites(&shape, 15.0, 5f64.to_radians());
        assert!(!sites.is_empty(), "{letter}: no sites");
        let ls = shape.limit_surface;
        for site in &sites {
            for frac in [0.3, 0.5, 0.7] {
                let angle = site.cone_lo_rad + frac * (site.cone_hi_rad - site.cone_lo_rad);
                let f = [angle.cos(), angle.sin()];
                let pose = [256.0, 256.0, 0.3];
                // Pusher touching the corner along f.
                let pb = site.pusher_body_px(angle, 15.0, 0.05);
                let pw = to_world(pose, pb);
                let mut env = Env::new(EnvConfig::benchmark(task)).unwrap();
                env.reset_to_state([pw[0], pw[1], pose[0], pose[1], pose[2]], Some(0))
                    .unwrap();
                let before = env.obs();
                // Push a little along the world force direction.
                let fw = pushbench_planar::geometry::rotate(f, pose[2]);
                let target = [pw[0] + 3.0 * fw[0], pw[1] + 3.0 * fw[1]];
                let after = env.step(target).unwrap().obs;
                let t = body_twist_between(
                    [before[2], before[3], before[4]],
                    [
                        after[2],
                        after[3],
                        before[4] + pushbench_planar::geometry::wrap_angle(after[4] - before[4]),
                    ],
                );
                let pred = ls.twist_of_point_force(site.point_px, f);
                // Compare directions in the metric (v, c·ω).
                let c = ls.c_px();
                let a = [t[0], t[1], c * t[2]];
                let b = [pred[0], pred[1], c * pred[2]];
                let na = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                let nb = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
                let cos = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (na * nb);
                eprintln!(
                    "{letter} corner {} frac {frac}: w/v observed {:.5} predicted {:.5} cos {cos:.5}",
                    site.vertex,
                    t[2] / t[0].hypot(t[1]),
                    pred[2] / pred[0].hypot(pred[1])
                );
                assert!(na > 0.2, "{letter}: block did not move");
                assert!(cos > 0.999, "{letter} corner {}: cos {cos}", site.vertex);
            }
        }
    }
}

#[test]
fn step_model_predicts_the_world() {
    use pushbench_control::dubins::adapter::command::StepModel;
    for letter in ['L', 'B', 'W'] {
        let task = Task::Alphabet(letter);
        let spec = TaskSpec::for_task(task, Visibility::Full).unwrap();
        let shape = ComFrameShape::from_spec(&spec).unwrap();
        let pm = pushbench_control::pusher::from_spec(&spec, 15.0);
        let model = StepModel {
            shape: &shape,
            pusher: &pm,
            radius_px: 15.0,
        };
        for site in contact_sites(&shape, 15.0, 5f64.to_radians()) {
            let angle = 0.5 * (site.cone_lo_rad + site.cone_hi_rad);
            let pose = [256.0, 256.0, 1.1];
            let pw = to_world(pose, site.pusher_body_px(angle, 15.0, 1.0));
            let mut env = Env::new(EnvConfig::benchmark(task)).unwrap();
            env.reset_to_state([pw[0], pw[1], pose[0], pose[1], pose[2]], Some(0))
                .unwrap();
            let fw = pushbench_planar::geometry::rotate([angle.cos(), angle.sin()], pose[2]);
            // Three steps of a push along a bending line of targets, model state carried over.
            let o = env.obs();
            let (mut p, mut v, mut bv) = ([o[0], o[1]], [0.0, 0.0], [0.0; 3]);
            let mut mpose = [o[2], o[3], pose[2]];
            for k in 1..=3 {
                let d = 10.0 * k as f64;
                let target = [
                    pw[0] + d * fw[0] - 0.2 * d * fw[1],
                    pw[1] + d * fw[1] + 0.2 * d * fw[0],
                ];
                let st = model.simulate(mpose, bv, p, v, target);
                let o = env.step(target).unwrap().obs;
                let th = mpose[2] + pushbench_planar::geometry::wrap_angle(o[4] - mpose[2]);
                let err = (st.pose[0] - o[2]).hypot(st.pose[1] - o[3]);
                assert!(
                    err < 0.3,
                    "{letter} corner {}: position error {err}",
                    site.vertex
                );
                assert!((st.pose[2] - th).abs() < 5e-3, "{letter}: angle error");
                (p, v, bv, mpose) = (st.p, st.v, st.block_vel, [o[2], o[3], th]);
            }
        }
    }
}

#[test]
fn uniform_pressure_c_is_the_radius_of_gyration_for_every_letter() {
    use pushbench_control::dubins::algorithm::LimitSurface;
    for letter in pushbench_sim::letters::LETTERS {
        let spec = TaskSpec::for_task(Task::Alphabet(letter), Visibility::Full).unwrap();
        let shape = spec.shape.as_ref().unwrap();
        let uniform =
            LimitSurface::uniform_polygon(&shape.exterior, &shape.holes, [0.0, 0.0]).unwrap();
        let gyr = LimitSurface::from_moment(spec.moment.unwrap(), spec.mass.unwrap()).unwrap();
        assert!((uniform.c_px() / gyr.c_px() - 1.0).abs() < 1e-9, "{letter}");
    }
}
