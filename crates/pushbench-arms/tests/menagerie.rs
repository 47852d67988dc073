//! Forward kinematics against MuJoCo Menagerie's models, as the PyPI `mujoco` bindings load
//! them (fixture recorded by tools/record_menagerie_fk.py): the flange within 0.5 mm (Panda,
//! whose Menagerie frames are the DH frames) and 2 mm (UR5e, whose Menagerie model rounds the
//! link offsets to the millimetre), the tool axis within 1 mrad.

use nalgebra::{Matrix3, Vector3};
use pushbench_arms::kinematics::flange;
use pushbench_arms::robot::Robot;
use serde_json::Value;

#[test]
fn fk_matches_menagerie_models_loaded_by_mujoco() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/arms/menagerie_fk.json"
    );
    let fixture: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for (robot, tol_m) in [(Robot::Franka, 0.5e-3), (Robot::Ur5e, 2e-3)] {
        let samples = fixture["robots"][robot.name()]["samples"]
            .as_array()
            .unwrap();
        assert_eq!(samples.len(), 200);
        let (mut worst_p, mut worst_axis) = (0.0f64, 0.0f64);
        for s in samples {
            let q: Vec<f64> = s["q"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let p: Vec<f64> = s["position"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let r: Vec<f64> = s["rotation"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|row| row.as_array().unwrap().iter().map(|v| v.as_f64().unwrap()))
                .collect();
            let r = Matrix3::from_row_slice(&r);
            let ours = flange(robot.model(), &q);
            worst_p =
                worst_p.max((ours.translation.vector - Vector3::new(p[0], p[1], p[2])).norm());
            let z_ours = ours.rotation * Vector3::z();
            let z_men = r * Vector3::z();
            worst_axis = worst_axis.max(z_ours.angle(&z_men));
        }
        println!(
            "{robot:?}: max flange distance to Menagerie {:.3} mm, tool axis {:.2e} rad",
            worst_p * 1e3,
            worst_axis
        );
        assert!(worst_p < tol_m, "{robot:?}: {worst_p} m");
        assert!(worst_axis < 1e-3, "{robot:?}: axis {worst_axis} rad");
    }
}
