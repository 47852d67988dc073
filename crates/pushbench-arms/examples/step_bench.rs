use mujoco_rs::prelude::*;
use pushbench_arms::robot::Robot;
use pushbench_arms::scene::{SceneParams, mjcf};
use pushbench_sim::block::tee;
use std::sync::Arc;

fn run(name: &str, xml: &str) {
    let model = Arc::new(MjModel::from_xml_string(xml).unwrap());
    let mut d = MjData::new(model.clone());
    let m = Robot::Franka.model();
    // arm at posture, block on the table at the centre
    let n = m.joints.len();
    for i in 0..n {
        d.qpos_mut()[i + 7] = m.posture_rad[i];
        d.ctrl_mut()[i] = m.posture_rad[i];
    }
    d.qpos_mut()[3] = 1.0;
    for _ in 0..500 {
        d.step();
    }
    let t = std::time::Instant::now();
    for _ in 0..5000 {
        d.step();
    }
    let b = t.elapsed().as_secs_f64() / 5000.0 * 1e6;
    println!(
        "{name}: {b:.1} us ncon {} z {:.5}",
        d.ffi().ncon,
        d.qpos()[2]
    );
}

fn main() {
    let base = mjcf(Robot::Franka, tee(), &SceneParams::default());
    run("base", &base);
    run(
        "euler",
        &base.replace("integrator=\"implicitfast\"", "integrator=\"Euler\""),
    );
    run(
        "pyramidal",
        &base.replace("cone=\"elliptic\"", "cone=\"pyramidal\""),
    );
    run(
        "no block-table",
        &base.replace(
            "conaffinity=\"1\" priority=\"1\" friction=\"0.3",
            "conaffinity=\"0\" priority=\"1\" friction=\"0.3",
        ),
    );
    run(
        "nativeccd off",
        &base.replace(
            "<option ",
            "<option><flag nativeccd=\"disable\"/></option><option ",
        ),
    );
    run(
        "multiccd",
        &base.replace(
            "<option ",
            "<option><flag multiccd=\"enable\"/></option><option ",
        ),
    );
    run("no gravcomp", &base.replace(" gravcomp=\"1\"", ""));
}
