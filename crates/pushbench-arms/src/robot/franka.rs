//! Franka Emika Panda (FER).
//!
//! Sources: kinematics, joint limits, velocity and torque limits from Franka's "Robot and
//! interface specifications" (FCI documentation, Panda); link masses, centres of mass and
//! inertias from MuJoCo Menagerie's `franka_emika_panda/panda.xml` (whose body frames are the
//! modified-DH frames, so the figures carry over unchanged); servo gains, armature and damping
//! from the same Menagerie model (its `general` actuators: kp 4500/3500/2000, kv = kp / 10).

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use nalgebra::{Matrix3, Vector3};

use super::{
    DhConvention, DhRow, Inertial, JOINT_DARK, Joint, LINK_WHITE, Link, Robot, RobotModel,
    chain_from_dh, link_primitives,
};

const fn row(a_m: f64, d_m: f64, alpha_rad: f64) -> DhRow {
    DhRow {
        a_m,
        d_m,
        alpha_rad,
        joint: true,
    }
}

/// Franka's modified DH table (a, d, α) for joints 1–7 and the flange row (d = 0.107 m).
pub const DH: [DhRow; 8] = [
    row(0.0, 0.333, 0.0),
    row(0.0, 0.0, -FRAC_PI_2),
    row(0.0, 0.316, FRAC_PI_2),
    row(0.0825, 0.0, FRAC_PI_2),
    row(-0.0825, 0.384, -FRAC_PI_2),
    row(0.0, 0.0, FRAC_PI_2),
    row(0.088, 0.0, FRAC_PI_2),
    DhRow {
        a_m: 0.0,
        d_m: 0.107,
        alpha_rad: 0.0,
        joint: false,
    },
];

/// Joint limits (Franka datasheet), rad.
const RANGES: [[f64; 2]; 7] = [
    [-2.8973, 2.8973],
    [-1.7628, 1.7628],
    [-2.8973, 2.8973],
    [-3.0718, -0.0698],
    [-2.8973, 2.8973],
    [-0.0175, 3.7525],
    [-2.8973, 2.8973],
];
/// Velocity limits (Franka datasheet), rad/s.
const VELOCITY: [f64; 7] = [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100];
/// Torque limits (Franka datasheet), N·m.
const TORQUE: [f64; 7] = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
/// Position-servo stiffness (Menagerie), N·m/rad; damping is a tenth of it (Menagerie).
const KP: [f64; 7] = [4500.0, 4500.0, 3500.0, 3500.0, 2000.0, 2000.0, 2000.0];
/// Collision radii of the links, m (sized to the Panda's ~110–120 mm link diameter).
const RADIUS: [f64; 7] = [0.06, 0.06, 0.055, 0.055, 0.05, 0.045, 0.045];
const NAMES: [(&str, &str); 7] = [
    ("joint1", "link1"),
    ("joint2", "link2"),
    ("joint3", "link3"),
    ("joint4", "link4"),
    ("joint5", "link5"),
    ("joint6", "link6"),
    ("joint7", "link7"),
];

/// Menagerie's `fullinertia` order: ixx iyy izz ixy ixz iyz.
fn full(mass_kg: f64, com: [f64; 3], i: [f64; 6]) -> Inertial {
    Inertial {
        mass_kg,
        com_m: Vector3::from(com),
        inertia_kg_m2: Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]),
    }
}

/// Menagerie's link0..link7 inertials (mass kg, com m, fullinertia kg·m²).
fn inertials() -> [Inertial; 8] {
    [
        full(
            0.629769,
            [-0.041018, -0.00014, 0.049974],
            [0.00315, 0.00388, 0.004285, 8.2904e-7, 0.00015, 8.2299e-6],
        ),
        full(
            4.970684,
            [0.003875, 0.002081, -0.04762],
            [
                0.70337,
                0.70661,
                0.0091170,
                -0.00013900,
                0.0067720,
                0.019169,
            ],
        ),
        full(
            0.646926,
            [-0.003141, -0.02872, 0.003495],
            [
                0.0079620, 2.8110e-2, 2.5995e-2, -3.925e-3, 1.0254e-2, 7.04e-4,
            ],
        ),
        full(
            3.228604,
            [2.7518e-2, 3.9252e-2, -6.6502e-2],
            [
                3.7242e-2, 3.6155e-2, 1.083e-2, -4.761e-3, -1.1396e-2, -1.2805e-2,
            ],
        ),
        full(
            3.587895,
            [-5.317e-2, 1.04419e-1, 2.7454e-2],
            [
                2.5853e-2, 1.9552e-2, 2.8323e-2, 7.796e-3, -1.332e-3, 8.641e-3,
            ],
        ),
        full(
            1.225946,
            [-1.1953e-2, 4.1065e-2, -3.8437e-2],
            [
                3.5549e-2, 2.9474e-2, 8.627e-3, -2.117e-3, -4.037e-3, 2.29e-4,
            ],
        ),
        full(
            1.666555,
            [6.0149e-2, -1.4117e-2, -1.0517e-2],
            [1.964e-3, 4.354e-3, 5.433e-3, 1.09e-4, -1.158e-3, 3.41e-4],
        ),
        full(
            0.735522,
            [1.0517e-2, -4.252e-3, 6.1597e-2],
            [
                1.2516e-2, 1.0027e-2, 4.815e-3, -4.28e-4, -1.196e-3, -7.41e-4,
            ],
        ),
    ]
}

/// The Panda's description.
pub fn model() -> RobotModel {
    let (origins, flange) = chain_from_dh(DhConvention::Modified, &DH);
    let inertials = inertials();
    let joints = (0..7)
        .map(|i| {
            let next = if i + 1 < 7 { origins[i + 1] } else { flange };
            Joint {
                name: NAMES[i].0,
                origin: origins[i],
                range_rad: RANGES[i],
                velocity_limit_rad_s: VELOCITY[i],
                torque_limit_nm: TORQUE[i],
                kp_nm_per_rad: KP[i],
                kv_nm_s_per_rad: KP[i] / 10.0,
                armature_kg_m2: 0.1,
                damping_nm_s_per_rad: 1.0,
                link: Link {
                    name: NAMES[i].1,
                    inertial: inertials[i + 1].clone(),
                    geoms: link_primitives(&next, RADIUS[i], JOINT_DARK, LINK_WHITE),
                },
            }
        })
        .collect();
    RobotModel {
        robot: Robot::Franka,
        base: Link {
            name: "link0",
            inertial: inertials[0].clone(),
            geoms: link_primitives(&origins[0], 0.07, JOINT_DARK, LINK_WHITE),
        },
        joints,
        flange,
        // Menagerie's `home` keyframe (its -1.57079, 1.57079, -0.7853 as π/2, π/4): the flange
        // points down in front of the base.
        posture_rad: vec![0.0, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, -FRAC_PI_4],
    }
}
