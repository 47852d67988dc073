//! The two arms as plain data: the manufacturers' published kinematics (DH tables), joint
//! position / velocity / torque limits, link inertias and actuator gains, each figure with its
//! source (see `docs/arms.md` for the table of sources).
//!
//! Every robot is a serial chain of revolute joints. Body `i` (the link moved by joint `i`)
//! sits at `parent · joint[i].origin · Rz(q_i)`: a fixed transform from the parent body's
//! frame, then the joint's rotation about the body's own z axis. The flange follows the last
//! body by a fixed transform. The base frame is the robot's own base frame (Franka: link0;
//! UR: the DH `base` frame, which is the URDF's `base_link` turned π about z, and the world
//! frame of Menagerie's model).

mod dh;
mod franka;
mod menagerie;
mod ur5e;

pub use dh::{DhConvention, DhRow, chain_from_dh, dh_forward};
pub use menagerie::{MenagerieBody, MenagerieChain, menagerie_chain, menagerie_forward};

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use serde::Serialize;

use crate::ArmError;

/// Which arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Robot {
    /// Franka Emika Panda (FER), 7 DoF.
    Franka,
    /// Universal Robots UR5e, 6 DoF.
    Ur5e,
}

impl Robot {
    /// Both arms, in the order the docs list them.
    pub const ALL: [Robot; 2] = [Robot::Franka, Robot::Ur5e];

    /// Parses `franka` (or `panda`) and `ur5e`.
    pub fn parse(name: &str) -> Result<Robot, ArmError> {
        match name {
            "franka" | "panda" => Ok(Robot::Franka),
            "ur5e" => Ok(Robot::Ur5e),
            other => Err(ArmError::Invalid(format!(
                "unknown robot {other:?} (expected franka or ur5e)"
            ))),
        }
    }

    /// The lower-case name (`franka`, `ur5e`).
    pub fn name(&self) -> &'static str {
        match self {
            Robot::Franka => "franka",
            Robot::Ur5e => "ur5e",
        }
    }

    /// The robot's full description (built once).
    pub fn model(&self) -> &'static RobotModel {
        static FRANKA: std::sync::OnceLock<RobotModel> = std::sync::OnceLock::new();
        static UR5E: std::sync::OnceLock<RobotModel> = std::sync::OnceLock::new();
        match self {
            Robot::Franka => FRANKA.get_or_init(franka::model),
            Robot::Ur5e => UR5E.get_or_init(ur5e::model),
        }
    }

    /// The published DH table and its convention (the kinematics' source of truth).
    pub fn dh(&self) -> (DhConvention, &'static [DhRow]) {
        match self {
            Robot::Franka => (DhConvention::Modified, &franka::DH),
            Robot::Ur5e => (DhConvention::Standard, &ur5e::DH),
        }
    }

    /// Number of joints (7 or 6).
    pub fn dof(&self) -> usize {
        self.model().joints.len()
    }
}

/// One revolute joint and the body it moves.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Joint name (the manufacturer's / Menagerie's).
    pub name: &'static str,
    /// Parent body frame → this body's frame at zero angle (metres).
    pub origin: Isometry3<f64>,
    /// Position limits `[min, max]`, rad.
    pub range_rad: [f64; 2],
    /// Velocity limit, rad/s.
    pub velocity_limit_rad_s: f64,
    /// Torque limit, N·m.
    pub torque_limit_nm: f64,
    /// Position-servo stiffness, N·m/rad.
    pub kp_nm_per_rad: f64,
    /// Position-servo damping, N·m·s/rad.
    pub kv_nm_s_per_rad: f64,
    /// Reflected rotor inertia, kg·m².
    pub armature_kg_m2: f64,
    /// Viscous joint damping, N·m·s/rad.
    pub damping_nm_s_per_rad: f64,
    /// The link this joint moves.
    pub link: Link,
}

/// A rigid link: its inertia and its collision/visual primitives, in the body frame.
#[derive(Debug, Clone)]
pub struct Link {
    /// Link name (Menagerie's body name).
    pub name: &'static str,
    /// Mass and inertia.
    pub inertial: Inertial,
    /// Collision and visual geometry (primitives sized to the link).
    pub geoms: Vec<Primitive>,
}

/// Mass properties in a body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass, body frame, m.
    pub com_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
}

/// A collision/visual primitive in a body frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// A capsule between two points (m) of the given radius (m).
    Capsule {
        /// One end of the axis, m.
        from: Point3<f64>,
        /// The other end, m.
        to: Point3<f64>,
        /// Radius, m.
        radius_m: f64,
        /// RGBA colour, 0..1.
        rgba: [f64; 4],
    },
    /// A cylinder between two points (m) of the given radius (m).
    Cylinder {
        /// One end cap's centre, m.
        from: Point3<f64>,
        /// The other end cap's centre, m.
        to: Point3<f64>,
        /// Radius, m.
        radius_m: f64,
        /// RGBA colour, 0..1.
        rgba: [f64; 4],
    },
}

/// A robot: its joint chain, base and flange, and the figures the controller uses.
#[derive(Debug, Clone)]
pub struct RobotModel {
    /// Which robot.
    pub robot: Robot,
    /// The fixed base link (mass properties and primitives in the base frame).
    pub base: Link,
    /// The joints, base to flange.
    pub joints: Vec<Joint>,
    /// Last body → flange (the tool mounting face), m.
    pub flange: Isometry3<f64>,
    /// The posture the IK's null space is drawn to (and its seed), rad: a tool-down
    /// configuration in front of the base.
    pub posture_rad: Vec<f64>,
}

impl RobotModel {
    /// Position limits of every joint, rad.
    pub fn ranges(&self) -> Vec<[f64; 2]> {
        self.joints.iter().map(|j| j.range_rad).collect()
    }
}

/// Light grey and dark grey, the colours of both arms' links and joint housings (RGBA, 0..1).
pub(crate) const LINK_WHITE: [f64; 4] = [0.93, 0.93, 0.93, 1.0];
pub(crate) const JOINT_DARK: [f64; 4] = [0.25, 0.25, 0.25, 1.0];

/// The primitives of a link sized from its chain: a joint housing (cylinder along the body's
/// z axis at its origin) and a capsule from the origin to the next joint's (or the flange's)
/// origin when that is not the same point.
pub(crate) fn link_primitives(
    next_origin: &Isometry3<f64>,
    radius_m: f64,
    housing_rgba: [f64; 4],
    link_rgba: [f64; 4],
) -> Vec<Primitive> {
    let half = radius_m;
    let mut geoms = vec![Primitive::Cylinder {
        from: Point3::new(0.0, 0.0, -half),
        to: Point3::new(0.0, 0.0, half),
        radius_m: radius_m * 1.02,
        rgba: housing_rgba,
    }];
    let end = Point3::from(next_origin.translation.vector);
    if end.coords.norm() > 1e-3 {
        geoms.push(Primitive::Capsule {
            from: Point3::origin(),
            to: end,
            radius_m: radius_m * 0.9,
            rgba: link_rgba,
        });
    }
    geoms
}
