//! Universal Robots UR5e.
//!
//! Sources: kinematics from Universal Robots' "DH parameters for calculations of kinematics
//! and dynamics" (UR5e row); joint ranges from MuJoCo Menagerie's `universal_robots_ur5e`
//! (±2π, the elbow ±π as on the real arm to avoid self-collision); velocity limit 180°/s on
//! every joint (UR5e technical specification); torque limits 150 N·m (size-3 joints) and
//! 28 N·m (size-1 wrist joints) from UR's "max joint torques" article, as Menagerie quotes it;
//! link masses, centres of mass and inertias from Menagerie (its body frames are those of the
//! URDF, so they are carried into the DH-derived body frames here by the fixed transform
//! between the two frames of each link); servo gains (kp 2000 / 500, kv 400 / 100) and
//! armature 0.1 from Menagerie's `general` actuators.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

use super::{
    DhConvention, DhRow, Inertial, JOINT_DARK, Joint, Link, Robot, RobotModel, chain_from_dh,
    link_primitives, menagerie_chain, menagerie_forward,
};

const fn row(a_m: f64, d_m: f64, alpha_rad: f64) -> DhRow {
    DhRow {
        a_m,
        d_m,
        alpha_rad,
        joint: true,
    }
}

/// UR5e standard DH table (a, d, α).
pub const DH: [DhRow; 6] = [
    row(0.0, 0.1625, FRAC_PI_2),
    row(-0.425, 0.0, 0.0),
    row(-0.3922, 0.0, 0.0),
    row(0.0, 0.1333, FRAC_PI_2),
    row(0.0, 0.0997, -FRAC_PI_2),
    row(0.0, 0.0996, 0.0),
];

const TWO_PI: f64 = 2.0 * PI;
/// Joint ranges (Menagerie, its figures as written), rad.
#[allow(clippy::approx_constant)]
const RANGES: [[f64; 2]; 6] = [
    [-TWO_PI, TWO_PI],
    [-TWO_PI, TWO_PI],
    [-3.1415, 3.1415],
    [-TWO_PI, TWO_PI],
    [-TWO_PI, TWO_PI],
    [-TWO_PI, TWO_PI],
];
/// Velocity limit of every joint: 180°/s (UR5e specification), rad/s.
const VELOCITY: f64 = PI;
/// Torque limits, N·m (size 3 / size 1).
const TORQUE: [f64; 6] = [150.0, 150.0, 150.0, 28.0, 28.0, 28.0];
/// Servo stiffness (Menagerie), N·m/rad; damping is a fifth of it (Menagerie's biasprm).
const KP: [f64; 6] = [2000.0, 2000.0, 2000.0, 500.0, 500.0, 500.0];
/// Collision radii, m (UR5e link tubes: ~120 mm shoulder/elbow housings, ~90 mm wrists).
const RADIUS: [f64; 6] = [0.06, 0.055, 0.045, 0.04, 0.04, 0.04];
const JOINT_NAMES: [&str; 6] = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
];
/// UR blue, for the joint housings (Menagerie's `urblue`).
const UR_BLUE: [f64; 4] = [0.49, 0.678, 0.8, 1.0];
/// Menagerie's `linkgray`.
const LINK_GRAY: [f64; 4] = [0.82, 0.82, 0.82, 1.0];

/// Menagerie's inertials in Menagerie's body frames: mass kg, pos m, inertial quat (w, x, y,
/// z), diaginertia kg·m².
#[allow(clippy::type_complexity)]
const MENAGERIE_INERTIALS: [(f64, [f64; 3], [f64; 4], [f64; 3]); 6] = [
    (
        3.7,
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0102675, 0.0102675, 0.00666],
    ),
    (
        8.393,
        [0.0, 0.0, 0.2125],
        [1.0, 0.0, 0.0, 0.0],
        [0.133886, 0.133886, 0.0151074],
    ),
    (
        2.275,
        [0.0, 0.0, 0.196],
        [1.0, 0.0, 0.0, 0.0],
        [0.0311796, 0.0311796, 0.004095],
    ),
    (
        1.219,
        [0.0, 0.127, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0025599, 0.0025599, 0.0021942],
    ),
    (
        1.219,
        [0.0, 0.0, 0.1],
        [1.0, 0.0, 0.0, 0.0],
        [0.0025599, 0.0025599, 0.0021942],
    ),
    (
        0.1889,
        [0.0, 0.0771683, 0.0],
        [1.0, 0.0, 0.0, 1.0],
        [0.000132134, 9.90863e-05, 9.90863e-05],
    ),
];

/// A Menagerie inertial moved into another frame of the same link: `c` maps Menagerie's body
/// frame into this one (`p_this = c · p_menagerie`).
fn carry(c: &Isometry3<f64>, m: &(f64, [f64; 3], [f64; 4], [f64; 3])) -> Inertial {
    let q =
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(m.2[0], m.2[1], m.2[2], m.2[3]));
    let r_in = q.to_rotation_matrix();
    let i_m =
        r_in.matrix() * Matrix3::from_diagonal(&Vector3::from(m.3)) * r_in.matrix().transpose();
    let r = c.rotation.to_rotation_matrix();
    let inertia = r.matrix() * i_m * r.matrix().transpose();
    Inertial {
        mass_kg: m.0,
        com_m: (c * nalgebra::Point3::from(Vector3::from(m.1))).coords,
        // Symmetrise away rounding of the rotation.
        inertia_kg_m2: (inertia + inertia.transpose()) * 0.5,
    }
}

/// The UR5e's description.
pub fn model() -> RobotModel {
    let (origins, flange) = chain_from_dh(DhConvention::Standard, &DH);
    // Body frames at q = 0, ours (DH-derived) and Menagerie's, to carry the inertials over.
    let menagerie = menagerie_forward(&menagerie_chain(Robot::Ur5e), &[0.0; 6]);
    let mut ours = Vec::with_capacity(6);
    let mut t = Isometry3::identity();
    for o in &origins {
        t *= o;
        ours.push(t);
    }
    let joints = (0..6)
        .map(|i| {
            let next = if i + 1 < 6 { origins[i + 1] } else { flange };
            let c = ours[i].inverse() * menagerie[i];
            Joint {
                name: JOINT_NAMES[i],
                origin: origins[i],
                range_rad: RANGES[i],
                velocity_limit_rad_s: VELOCITY,
                torque_limit_nm: TORQUE[i],
                kp_nm_per_rad: KP[i],
                kv_nm_s_per_rad: KP[i] / 5.0,
                armature_kg_m2: 0.1,
                damping_nm_s_per_rad: 0.0,
                link: Link {
                    name: menagerie_chain(Robot::Ur5e).bodies[i].name,
                    inertial: carry(&c, &MENAGERIE_INERTIALS[i]),
                    geoms: link_primitives(&next, RADIUS[i], UR_BLUE, LINK_GRAY),
                },
            }
        })
        .collect();
    RobotModel {
        robot: Robot::Ur5e,
        base: Link {
            name: "base",
            inertial: Inertial {
                mass_kg: 4.0,
                com_m: Vector3::zeros(),
                inertia_kg_m2: Matrix3::from_diagonal(&Vector3::new(
                    0.00443333156,
                    0.00443333156,
                    0.0072,
                )),
            },
            geoms: vec![super::Primitive::Cylinder {
                from: nalgebra::Point3::new(0.0, 0.0, 0.0),
                to: nalgebra::Point3::new(0.0, 0.0, 0.09),
                radius_m: 0.075,
                rgba: JOINT_DARK,
            }],
        },
        joints,
        flange,
        // Menagerie's `home` keyframe: tool down, arm folded over the base's front.
        posture_rad: vec![
            -FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0,
        ],
    }
}
