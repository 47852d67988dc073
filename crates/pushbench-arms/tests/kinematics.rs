//! Forward kinematics against the manufacturers' published DH tables, against MuJoCo's own
//! forward kinematics of the generated scene, and against MuJoCo Menagerie's models.

use std::sync::Arc;

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Matrix4, Vector3};
use pushbench_arms::kinematics::flange;
use pushbench_arms::robot::{Robot, dh_forward, menagerie_chain, menagerie_forward};
use pushbench_arms::scene::{SceneParams, base_pose, mjcf, names};
use pushbench_sim::block::tee;

/// Deterministic joint vectors spread over each joint's range (a small LCG).
fn samples(robot: Robot, n: usize) -> Vec<Vec<f64>> {
    let mut s: u64 = 0x5eed_0001;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            robot
                .model()
                .joints
                .iter()
                .map(|j| j.range_rad[0] + next() * (j.range_rad[1] - j.range_rad[0]))
                .collect()
        })
        .collect()
}

fn to_matrix(t: &Isometry3<f64>) -> Matrix4<f64> {
    t.to_homogeneous()
}

#[test]
fn fk_equals_published_dh_tables() {
    for robot in Robot::ALL {
        let (conv, rows) = robot.dh();
        let mut worst = 0.0f64;
        for q in samples(robot, 500)
            .iter()
            .chain([vec![0.0; robot.dof()]].iter())
        {
            let ours = to_matrix(&flange(robot.model(), q));
            let dh = dh_forward(conv, rows, q);
            worst = worst.max((ours - dh).amax());
        }
        println!("{robot:?}: max |FK − DH| = {worst:.2e}");
        assert!(
            worst < 1e-9,
            "{robot:?}: FK differs from the DH table by {worst:e}"
        );
    }
}

#[test]
fn fk_at_zero_matches_the_published_figures() {
    // UR5e at zero: flange at (a2 + a3, −(d4 + d6), d1 − d5) in the DH base frame.
    let p = flange(Robot::Ur5e.model(), &[0.0; 6]).translation.vector;
    let expect = Vector3::new(-0.425 - 0.3922, -(0.1333 + 0.0996), 0.1625 - 0.0997);
    assert!((p - expect).amax() < 1e-12, "{p:?}");
    // Panda at zero: flange at (0.088, 0, 0.333 + 0.316 + 0.384 − 0.107).
    let p = flange(Robot::Franka.model(), &[0.0; 7]).translation.vector;
    let expect = Vector3::new(0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107);
    assert!((p - expect).amax() < 1e-12, "{p:?}");
}

#[test]
fn mujoco_scene_kinematics_equal_the_dh_tables() {
    for robot in Robot::ALL {
        let xml = mjcf(robot, tee(), &SceneParams::default());
        let model = Arc::new(MjModel::from_xml_string(&xml).expect("scene compiles"));
        let mut data = MjData::new(model.clone());
        let site = model
            .name_to_id(MjtObjBase::mjOBJ_SITE, names::FLANGE_SITE)
            .unwrap();
        let adr: Vec<usize> = robot
            .model()
            .joints
            .iter()
            .map(|j| {
                let id = model.name_to_id(MjtObjBase::mjOBJ_JOINT, j.name).unwrap();
                model.jnt_qposadr()[id] as usize
            })
            .collect();
        let base = base_pose(robot);
        let (conv, rows) = robot.dh();
        let mut worst = 0.0f64;
        for q in samples(robot, 200) {
            for (a, v) in adr.iter().zip(&q) {
                data.qpos_mut()[*a] = *v;
            }
            data.forward();
            let p = data.site_xpos()[site];
            let m = data.site_xmat()[site];
            let in_base = base.inverse_transform_point(&nalgebra::Point3::new(p[0], p[1], p[2]));
            let r = base.rotation.inverse().to_rotation_matrix().matrix()
                * nalgebra::Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
            let dh = dh_forward(conv, rows, &q);
            let dp = (in_base.coords - dh.fixed_view::<3, 1>(0, 3)).amax();
            let dr = (r - dh.fixed_view::<3, 3>(0, 0)).amax();
            worst = worst.max(dp).max(dr);
        }
        println!("{robot:?}: max |MuJoCo − DH| = {worst:.2e}");
        assert!(
            worst < 1e-9,
            "{robot:?}: MuJoCo's flange differs from DH by {worst:e}"
        );
    }
}

#[test]
fn fk_matches_menagerie_trees() {
    for (robot, tol_m) in [(Robot::Franka, 0.5e-3), (Robot::Ur5e, 2e-3)] {
        let chain = menagerie_chain(robot);
        let mut worst = 0.0f64;
        for q in samples(robot, 500) {
            let m = *menagerie_forward(&chain, &q).last().unwrap();
            let ours = flange(robot.model(), &q);
            worst = worst.max((m.translation.vector - ours.translation.vector).norm());
        }
        println!(
            "{robot:?}: max |FK − Menagerie tree| = {:.3} mm",
            worst * 1e3
        );
        assert!(worst < tol_m, "{robot:?}: {worst} m");
    }
}
