//! MuJoCo Menagerie's kinematic trees of the two arms, as figures (body positions and
//! orientations, joint axes, the flange site): the reference the kinematics are checked
//! against, and the frames in which Menagerie states the UR5e's link inertias.
//!
//! Sources: `franka_emika_panda/panda.xml` (bodies link1–link7, link8 = flange) and
//! `universal_robots_ur5e/ur5e.xml` (bodies shoulder_link–wrist_3_link, `attachment_site` =
//! flange) of MuJoCo Menagerie.

use nalgebra::{Isometry3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};

use super::Robot;

/// One Menagerie body: its `pos`, `quat` (w, x, y, z) in the parent body and its hinge axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MenagerieBody {
    /// Body name in the Menagerie file.
    pub name: &'static str,
    /// `pos`, m.
    pub pos: [f64; 3],
    /// `quat` (w, x, y, z), unnormalised as written.
    pub quat: [f64; 4],
    /// The hinge's `axis` in the body frame.
    pub axis: [f64; 3],
}

/// A Menagerie arm: the root body's pose in the model's world, the jointed bodies, the flange.
#[derive(Debug, Clone, PartialEq)]
pub struct MenagerieChain {
    /// World → root (fixed base) body.
    pub root: ([f64; 3], [f64; 4]),
    /// The jointed bodies, base to flange.
    pub bodies: Vec<MenagerieBody>,
    /// Last body → flange (`pos`, `quat`).
    pub flange: ([f64; 3], [f64; 4]),
}

fn iso(pos: [f64; 3], quat: [f64; 4]) -> Isometry3<f64> {
    let q = UnitQuaternion::from_quaternion(Quaternion::new(quat[0], quat[1], quat[2], quat[3]));
    Isometry3::from_parts(Translation3::new(pos[0], pos[1], pos[2]), q)
}

const fn body(name: &'static str, pos: [f64; 3], quat: [f64; 4], axis: [f64; 3]) -> MenagerieBody {
    MenagerieBody {
        name,
        pos,
        quat,
        axis,
    }
}

const ID: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];

/// The Menagerie tree of a robot.
pub fn menagerie_chain(robot: Robot) -> MenagerieChain {
    match robot {
        Robot::Franka => MenagerieChain {
            root: ([0.0; 3], ID),
            bodies: vec![
                body("link1", [0.0, 0.0, 0.333], ID, Z),
                body("link2", [0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0], Z),
                body("link3", [0.0, -0.316, 0.0], [1.0, 1.0, 0.0, 0.0], Z),
                body("link4", [0.0825, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], Z),
                body("link5", [-0.0825, 0.384, 0.0], [1.0, -1.0, 0.0, 0.0], Z),
                body("link6", [0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], Z),
                body("link7", [0.088, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], Z),
            ],
            flange: ([0.0, 0.0, 0.107], ID),
        },
        Robot::Ur5e => MenagerieChain {
            root: ([0.0; 3], [0.0, 0.0, 0.0, -1.0]),
            bodies: vec![
                body("shoulder_link", [0.0, 0.0, 0.163], ID, Z),
                body("upper_arm_link", [0.0, 0.138, 0.0], [1.0, 0.0, 1.0, 0.0], Y),
                body("forearm_link", [0.0, -0.131, 0.425], ID, Y),
                body("wrist_1_link", [0.0, 0.0, 0.392], [1.0, 0.0, 1.0, 0.0], Y),
                body("wrist_2_link", [0.0, 0.127, 0.0], ID, Z),
                body("wrist_3_link", [0.0, 0.0, 0.1], ID, Y),
            ],
            flange: ([0.0, 0.1, 0.0], [-1.0, 1.0, 0.0, 0.0]),
        },
    }
}

/// World frames of the Menagerie bodies at joint angles `q_rad`, then the flange's (last).
pub fn menagerie_forward(chain: &MenagerieChain, q_rad: &[f64]) -> Vec<Isometry3<f64>> {
    let mut t = iso(chain.root.0, chain.root.1);
    let mut frames = Vec::with_capacity(chain.bodies.len() + 1);
    for (b, &q) in chain.bodies.iter().zip(q_rad) {
        let axis = Unit::new_normalize(Vector3::from(b.axis));
        t = t * iso(b.pos, b.quat) * UnitQuaternion::from_axis_angle(&axis, q);
        frames.push(t);
    }
    frames.push(t * iso(chain.flange.0, chain.flange.1));
    frames
}
