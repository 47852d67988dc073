//! The MuJoCo model of an arms world, written as MJCF text: the table with the planar arena
//! and its rails, the block (the task's polygon extruded to a prism, one mesh geom per convex
//! piece), and the arm with its pushing stick.
//!
//! Units: metres, kilograms, seconds, radians (MuJoCo's SI). Every number is a named constant
//! or a field of [`SceneParams`] / the robot's description; `docs/arms.md` lists them.

use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use pushbench_planar::constants::{WALL_RADIUS_PX, WALLS};
use pushbench_sim::block::BlockGeometry;

use crate::frames::{planar_to_table, planar_vector_to_table};
use crate::robot::{Inertial, Primitive, Robot};

/// Physical parameters of the scene (defaults: [`SceneParams::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneParams {
    /// Height of the extruded block, m.
    pub block_height_m: f64,
    /// Block density (uniform; the mass follows from the letter's area), kg/m³.
    pub block_density_kg_m3: f64,
    /// Block–table sliding friction coefficient.
    pub table_friction: f64,
    /// Stick–block sliding friction coefficient.
    pub stick_friction: f64,
    /// Block–rail sliding friction coefficient.
    pub rail_friction: f64,
    /// Rail height above the table, m.
    pub rail_height_m: f64,
    /// Stick: flange to the tip's bottom face, m.
    pub stick_length_m: f64,
    /// Stick shaft radius, m.
    pub stick_radius_m: f64,
    /// Stick mass (shaft and tip), kg.
    pub stick_mass_kg: f64,
    /// Tip disc radius, m (the planar pusher's 15 px).
    pub tip_radius_m: f64,
    /// Tip disc thickness, m.
    pub tip_thickness_m: f64,
    /// Height of the tip's bottom face above the table while pushing, m.
    pub tip_height_m: f64,
    /// Physics time step, s.
    pub timestep_s: f64,
}

impl Default for SceneParams {
    fn default() -> Self {
        SceneParams {
            block_height_m: 0.025,
            // ABS / PLA-like plastic, ~1.0–1.25 g/cm³: a 3-D printed letter.
            block_density_kg_m3: 1000.0,
            table_friction: 0.3,
            stick_friction: 0.2,
            rail_friction: 0.1,
            rail_height_m: 0.03,
            stick_length_m: 0.25,
            stick_radius_m: 0.008,
            stick_mass_kg: 0.15,
            tip_radius_m: 0.015,
            tip_thickness_m: 0.01,
            tip_height_m: 0.005,
            timestep_s: 0.002,
        }
    }
}

/// Table top extent around the arena centre (m): x half-width, and y from the near to the far
/// edge (the robot stands beyond the far rail).
pub const TABLE_X_HALF_M: f64 = 0.55;
/// Table near edge (toward the camera), m.
pub const TABLE_Y_NEAR_M: f64 = -0.45;
/// Table top thickness, m.
pub const TABLE_THICKNESS_M: f64 = 0.04;

/// Where a robot's base stands (table frame): position (m) and yaw (rad), its x axis pointing
/// to the arena centre from beyond the far rail. Chosen so that every point of the arena is
/// reachable with the tool vertical and the joints clear of their limits (`tests/reach.rs`).
/// The Panda stands on a stand beside the table, its base 0.15 m below the table top (its
/// reach with a vertical tool at table height is too short to cover the arena from the top);
/// the UR5e stands on the table.
pub fn base_pose(robot: Robot) -> Isometry3<f64> {
    let (y, z) = match robot {
        Robot::Franka => (0.256 + 0.23, -0.15),
        Robot::Ur5e => (0.256 + 0.25, 0.0),
    };
    Isometry3::from_parts(
        Translation3::new(0.0, y, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -FRAC_PI_2),
    )
}

/// The table's far edge (m): behind the UR5e's base, or just short of the Panda's stand.
pub fn table_far_edge_m(robot: Robot) -> f64 {
    match robot {
        Robot::Franka => 0.38,
        Robot::Ur5e => 0.75,
    }
}

/// The Panda's stand: a box under its base down to the floor (half extents and centre, m,
/// table frame); `None` for the UR5e, which stands on the table.
pub fn stand_box(robot: Robot) -> Option<([f64; 3], [f64; 3])> {
    match robot {
        Robot::Franka => {
            let b = base_pose(robot).translation.vector;
            let top = b.z;
            let bottom = -0.75;
            Some((
                [0.1, 0.1, (top - bottom) / 2.0],
                [b.x, b.y, (top + bottom) / 2.0],
            ))
        }
        Robot::Ur5e => None,
    }
}

/// Flange → the tip's bottom-face centre (the controlled point): along the flange's z axis.
pub fn flange_to_tip(params: &SceneParams) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, params.stick_length_m)
}

/// Collision groups: static scene (table, rails), block, arm. The block collides with
/// everything; the table and the rails only with the block (the stick passes the rails as the
/// planar pusher passes the walls; the links' primitives are envelopes, and the controller
/// keeps the tip above the table); arm links never with each other.
const TABLE_CONTYPE: u32 = 1;
const TABLE_CONAFFINITY: u32 = 1;
const BLOCK_CONTYPE: u32 = 1;
const BLOCK_CONAFFINITY: u32 = 1 | 2 | 4;
const RAIL_CONTYPE: u32 = 4;
const RAIL_CONAFFINITY: u32 = 0;
const ARM_CONTYPE: u32 = 2;
const ARM_CONAFFINITY: u32 = 0;

/// Colours (RGBA 0..1), the planar look's where it has one.
/// Arena surface: the planar frame's white.
pub const ARENA_RGBA: [f64; 4] = [1.0, 1.0, 1.0, 1.0];
/// Table outside the arena: a mid grey.
pub const TABLE_RGBA: [f64; 4] = [0.55, 0.53, 0.5, 1.0];
/// Rails: LightGray (211, 211, 211), the planar walls'.
pub const RAIL_RGBA: [f64; 4] = [211.0 / 255.0, 211.0 / 255.0, 211.0 / 255.0, 1.0];
/// Block: LightSlateGray (119, 136, 153).
pub const BLOCK_RGBA: [f64; 4] = [119.0 / 255.0, 136.0 / 255.0, 153.0 / 255.0, 1.0];
/// Goal: LightGreen (144, 238, 144).
pub const GOAL_RGBA: [f64; 4] = [144.0 / 255.0, 238.0 / 255.0, 144.0 / 255.0, 1.0];
/// Tip disc: RoyalBlue (65, 105, 225), the planar pusher's.
pub const TIP_RGBA: [f64; 4] = [65.0 / 255.0, 105.0 / 255.0, 225.0 / 255.0, 1.0];
/// The Panda's stand: a dark grey.
pub const STAND_RGBA: [f64; 4] = [0.35, 0.35, 0.37, 1.0];
/// Stick shaft: a dark grey.
pub const STICK_RGBA: [f64; 4] = [0.3, 0.3, 0.32, 1.0];

/// Names of the model elements the world looks up.
pub mod names {
    /// The block's body.
    pub const BLOCK: &str = "block";
    /// The stick's body (child of the last link, at the flange).
    pub const STICK: &str = "stick";
    /// The tip disc geom.
    pub const TIP_GEOM: &str = "tip";
    /// The stick shaft geom.
    pub const SHAFT_GEOM: &str = "shaft";
    /// The site at the tip's bottom-face centre.
    pub const TIP_SITE: &str = "tip_site";
    /// The site at the flange.
    pub const FLANGE_SITE: &str = "flange";
}

fn f(v: f64) -> String {
    // Shortest round-trip decimal: MuJoCo's strtod reads back the same f64.
    format!("{v:?}")
}

fn v3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", f(v.x), f(v.y), f(v.z))
}

fn quat(q: &UnitQuaternion<f64>) -> String {
    format!("{} {} {} {}", f(q.w), f(q.i), f(q.j), f(q.k))
}

fn rgba(c: [f64; 4]) -> String {
    format!("{} {} {} {}", f(c[0]), f(c[1]), f(c[2]), f(c[3]))
}

fn inertial(i: &Inertial) -> String {
    let m = &i.inertia_kg_m2;
    format!(
        r#"<inertial mass="{}" pos="{}" fullinertia="{} {} {} {} {} {}"/>"#,
        f(i.mass_kg),
        v3(&i.com_m),
        f(m[(0, 0)]),
        f(m[(1, 1)]),
        f(m[(2, 2)]),
        f(m[(0, 1)]),
        f(m[(0, 2)]),
        f(m[(1, 2)])
    )
}

fn primitive(p: &Primitive, params: &SceneParams) -> String {
    let arm = format!(
        r#"contype="{ARM_CONTYPE}" conaffinity="{ARM_CONAFFINITY}" priority="1" friction="{} 0.005 0.0001" solref="0.005 1""#,
        f(params.stick_friction)
    );
    let (kind, from, to, r, c) = match p {
        Primitive::Capsule {
            from,
            to,
            radius_m,
            rgba,
        } => ("capsule", from, to, radius_m, rgba),
        Primitive::Cylinder {
            from,
            to,
            radius_m,
            rgba,
        } => ("cylinder", from, to, radius_m, rgba),
    };
    format!(
        r#"<geom type="{kind}" fromto="{} {}" size="{}" rgba="{}" {arm}/>"#,
        v3(&from.coords),
        v3(&to.coords),
        f(*r),
        rgba(*c)
    )
}

fn mesh_vertices(piece: &[[f64; 2]], height_m: f64) -> String {
    let mut s = String::new();
    for z in [0.0, height_m] {
        for &v in piece {
            let t = planar_vector_to_table(v);
            let _ = write!(s, "{} {} {} ", f(t[0]), f(t[1]), f(z));
        }
    }
    s.trim_end().to_string()
}

/// The MJCF of the whole scene for `robot` and `block`.
pub fn mjcf(robot: Robot, block: &BlockGeometry, params: &SceneParams) -> String {
    let model = robot.model();
    let mut x = String::new();
    let _ = writeln!(x, r#"<mujoco model="pushbench-{}">"#, robot.name());
    let _ = writeln!(
        x,
        r#"  <compiler angle="radian" autolimits="true" inertiafromgeom="auto"/>"#
    );
    let _ = writeln!(
        x,
        r#"  <option timestep="{}" integrator="implicitfast" cone="elliptic" impratio="1" iterations="20" ls_iterations="10"/>"#,
        f(params.timestep_s)
    );
    let _ = writeln!(x, "  <asset>");
    for (i, piece) in block.pieces.iter().enumerate() {
        let _ = writeln!(
            x,
            r#"    <mesh name="piece{i}" vertex="{}"/>"#,
            mesh_vertices(piece, params.block_height_m)
        );
    }
    let _ = writeln!(x, "  </asset>");
    let _ = writeln!(x, "  <worldbody>");

    // Table: a box whose top face is z = 0.
    let cx = 0.0;
    let far = table_far_edge_m(robot);
    let cy = (TABLE_Y_NEAR_M + far) / 2.0;
    let table_friction = format!("{} 0.005 0.0001", f(params.table_friction));
    let _ = writeln!(
        x,
        r#"    <geom name="table" type="box" pos="{} {} {}" size="{} {} {}" rgba="{}" contype="{TABLE_CONTYPE}" conaffinity="{TABLE_CONAFFINITY}" priority="1" friction="{table_friction}"/>"#,
        f(cx),
        f(cy),
        f(-TABLE_THICKNESS_M / 2.0),
        f(TABLE_X_HALF_M),
        f((far - TABLE_Y_NEAR_M) / 2.0),
        f(TABLE_THICKNESS_M / 2.0),
        rgba(TABLE_RGBA)
    );
    if let Some((half, c)) = stand_box(robot) {
        let _ = writeln!(
            x,
            r#"    <geom name="stand" type="box" pos="{} {} {}" size="{} {} {}" rgba="{}" contype="0" conaffinity="0"/>"#,
            f(c[0]),
            f(c[1]),
            f(c[2]),
            f(half[0]),
            f(half[1]),
            f(half[2]),
            rgba(STAND_RGBA)
        );
    }
    // Rails: boxes along the planar wall segments, as wide as the walls (2 × 2 px).
    for (i, (a, b)) in WALLS.iter().enumerate() {
        let pa = planar_to_table(*a);
        let pb = planar_to_table(*b);
        let mid = [(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0];
        let dx = pb[0] - pa[0];
        let dy = pb[1] - pa[1];
        let len = (dx * dx + dy * dy).sqrt();
        let yaw = dy.atan2(dx);
        let half_w = WALL_RADIUS_PX / 1000.0;
        let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let _ = writeln!(
            x,
            r#"    <geom name="rail{i}" type="box" pos="{} {} {}" quat="{}" size="{} {} {}" rgba="{}" contype="{RAIL_CONTYPE}" conaffinity="{RAIL_CONAFFINITY}" priority="1" friction="{} 0.005 0.0001"/>"#,
            f(mid[0]),
            f(mid[1]),
            f(params.rail_height_m / 2.0),
            quat(&q),
            f(len / 2.0 + half_w),
            f(half_w),
            f(params.rail_height_m / 2.0),
            rgba(RAIL_RGBA),
            f(params.rail_friction)
        );
    }

    // Block: a free body, one mesh geom (convex prism) per convex piece, uniform density.
    let _ = writeln!(x, r#"    <body name="{}" pos="0 0 0">"#, names::BLOCK);
    let _ = writeln!(x, r#"      <freejoint name="block_free"/>"#);
    for i in 0..block.pieces.len() {
        let _ = writeln!(
            x,
            r#"      <geom name="piece{i}" type="mesh" mesh="piece{i}" density="{}" rgba="{}" contype="{BLOCK_CONTYPE}" conaffinity="{BLOCK_CONAFFINITY}" friction="0.5 0.005 0.0001"/>"#,
            f(params.block_density_kg_m3),
            rgba(crate::scene::BLOCK_RGBA)
        );
    }
    let _ = writeln!(x, "    </body>");

    // Arm: base, then one body per joint; the stick on the flange.
    let base = base_pose(robot);
    let _ = writeln!(
        x,
        r#"    <body name="{}" pos="{}" quat="{}">"#,
        model.base.name,
        v3(&base.translation.vector),
        quat(&base.rotation)
    );
    let _ = writeln!(x, "      {}", inertial(&model.base.inertial));
    for g in &model.base.geoms {
        let _ = writeln!(x, "      {}", primitive(g, params));
    }
    let mut indent = String::from("      ");
    for j in &model.joints {
        let _ = writeln!(
            x,
            r#"{indent}<body name="{}" pos="{}" quat="{}" gravcomp="1">"#,
            j.link.name,
            v3(&j.origin.translation.vector),
            quat(&j.origin.rotation)
        );
        indent.push_str("  ");
        let _ = writeln!(x, "{indent}{}", inertial(&j.link.inertial));
        let _ = writeln!(
            x,
            r#"{indent}<joint name="{}" type="hinge" axis="0 0 1" range="{} {}" armature="{}" damping="{}" actuatorgravcomp="true"/>"#,
            j.name,
            f(j.range_rad[0]),
            f(j.range_rad[1]),
            f(j.armature_kg_m2),
            f(j.damping_nm_s_per_rad)
        );
        for g in &j.link.geoms {
            let _ = writeln!(x, "{indent}{}", primitive(g, params));
        }
    }
    // The stick: a body fixed at the flange, shaft along the flange's z, tip disc at its end.
    let fl = &model.flange;
    let _ = writeln!(
        x,
        r#"{indent}<site name="{}" pos="{}" quat="{}" size="0.005"/>"#,
        names::FLANGE_SITE,
        v3(&fl.translation.vector),
        quat(&fl.rotation)
    );
    let _ = writeln!(
        x,
        r#"{indent}<body name="{}" pos="{}" quat="{}" gravcomp="1">"#,
        names::STICK,
        v3(&fl.translation.vector),
        quat(&fl.rotation)
    );
    let len = params.stick_length_m;
    let t = params.tip_thickness_m;
    let stick_inertia = Inertial {
        mass_kg: params.stick_mass_kg,
        com_m: Vector3::new(0.0, 0.0, len * 0.6),
        inertia_kg_m2: nalgebra::Matrix3::from_diagonal(&Vector3::new(
            params.stick_mass_kg * len * len / 12.0,
            params.stick_mass_kg * len * len / 12.0,
            params.stick_mass_kg * params.tip_radius_m.powi(2) / 2.0,
        )),
    };
    let _ = writeln!(x, "{indent}  {}", inertial(&stick_inertia));
    let shaft = Primitive::Cylinder {
        from: Point3::new(0.0, 0.0, 0.0),
        to: Point3::new(0.0, 0.0, len - t),
        radius_m: params.stick_radius_m,
        rgba: STICK_RGBA,
    };
    let tip = Primitive::Cylinder {
        from: Point3::new(0.0, 0.0, len - t),
        to: Point3::new(0.0, 0.0, len),
        radius_m: params.tip_radius_m,
        rgba: TIP_RGBA,
    };
    let shaft_xml = primitive(&shaft, params).replacen(
        "<geom ",
        &format!(r#"<geom name="{}" "#, names::SHAFT_GEOM),
        1,
    );
    let tip_xml = primitive(&tip, params).replacen(
        "<geom ",
        &format!(r#"<geom name="{}" "#, names::TIP_GEOM),
        1,
    );
    let _ = writeln!(x, "{indent}  {shaft_xml}");
    let _ = writeln!(x, "{indent}  {tip_xml}");
    let _ = writeln!(
        x,
        r#"{indent}  <site name="{}" pos="0 0 {}" size="0.003"/>"#,
        names::TIP_SITE,
        f(len)
    );
    let _ = writeln!(x, "{indent}</body>");
    for _ in &model.joints {
        indent.truncate(indent.len() - 2);
        let _ = writeln!(x, "{indent}</body>");
    }
    let _ = writeln!(x, "    </body>");
    let _ = writeln!(x, "  </worldbody>");

    // Position servos with the published-scale gains: force = kp (ctrl − q) − kv q̇.
    let _ = writeln!(x, "  <actuator>");
    for j in &model.joints {
        let _ = writeln!(
            x,
            r#"    <general name="{}" joint="{}" gaintype="fixed" biastype="affine" gainprm="{}" biasprm="0 {} {}" ctrlrange="{} {}" forcerange="{} {}"/>"#,
            j.name,
            j.name,
            f(j.kp_nm_per_rad),
            f(-j.kp_nm_per_rad),
            f(-j.kv_nm_s_per_rad),
            f(j.range_rad[0]),
            f(j.range_rad[1]),
            f(-j.torque_limit_nm),
            f(j.torque_limit_nm)
        );
    }
    let _ = writeln!(x, "  </actuator>");
    let _ = writeln!(x, "</mujoco>");
    x
}
