//! Denavit–Hartenberg tables, as the manufacturers publish them, and the joint chain they give.

use nalgebra::{Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3};

/// Which DH convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH, Universal Robots' tables: `Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`.
    Standard,
    /// Modified (proximal, Craig's) DH, Franka's table: `Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)`.
    Modified,
}

/// One row of a DH table (metres, radians). `joint == false` marks a fixed row (Franka's
/// flange row, `d = 0.107 m`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Link length `a`, m.
    pub a_m: f64,
    /// Link offset `d`, m.
    pub d_m: f64,
    /// Link twist `α`, rad.
    pub alpha_rad: f64,
    /// Whether the row's θ is a joint variable (otherwise θ = 0).
    pub joint: bool,
}

fn rot_x(a: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a),
    )
}

fn trans(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

/// The joint chain of a DH table: each joint's fixed origin (parent body → body at zero
/// angle, the joint then turning about the body's z) and the last body → flange transform.
pub fn chain_from_dh(
    convention: DhConvention,
    rows: &[DhRow],
) -> (Vec<Isometry3<f64>>, Isometry3<f64>) {
    let joints: Vec<&DhRow> = rows.iter().filter(|r| r.joint).collect();
    match convention {
        DhConvention::Modified => {
            // Rx(α) Tx(a) Rz(θ) Tz(d) = [Rx(α) Tx(a) Tz(d)] Rz(θ): Tz commutes with Rz.
            let origin =
                |r: &DhRow| rot_x(r.alpha_rad) * trans(r.a_m, 0.0, 0.0) * trans(0.0, 0.0, r.d_m);
            let origins = joints.iter().map(|r| origin(r)).collect();
            let flange = rows
                .iter()
                .filter(|r| !r.joint)
                .fold(Isometry3::identity(), |acc, r| acc * origin(r));
            (origins, flange)
        }
        DhConvention::Standard => {
            // Rz(θ_i) [Tz(d_i) Tx(a_i) Rx(α_i)]: row i's fixed part leads to joint i+1.
            let fixed =
                |r: &DhRow| trans(0.0, 0.0, r.d_m) * trans(r.a_m, 0.0, 0.0) * rot_x(r.alpha_rad);
            let mut origins = vec![Isometry3::identity()];
            origins.extend(joints[..joints.len() - 1].iter().map(|r| fixed(r)));
            let flange = fixed(joints[joints.len() - 1]);
            (origins, flange)
        }
    }
}

/// Base → flange as the published table computes it: the product of the rows' 4 × 4 DH
/// matrices (written out element by element, independent of [`chain_from_dh`]).
pub fn dh_forward(convention: DhConvention, rows: &[DhRow], q_rad: &[f64]) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    let mut qi = q_rad.iter();
    for r in rows {
        let theta = if r.joint {
            *qi.next().unwrap_or(&0.0)
        } else {
            0.0
        };
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = r.alpha_rad.sin_cos();
        let m = match convention {
            DhConvention::Standard => Matrix4::new(
                ct,
                -st * ca,
                st * sa,
                r.a_m * ct, //
                st,
                ct * ca,
                -ct * sa,
                r.a_m * st, //
                0.0,
                sa,
                ca,
                r.d_m, //
                0.0,
                0.0,
                0.0,
                1.0,
            ),
            DhConvention::Modified => Matrix4::new(
                ct,
                -st,
                0.0,
                r.a_m, //
                st * ca,
                ct * ca,
                -sa,
                -sa * r.d_m, //
                st * sa,
                ct * sa,
                ca,
                ca * r.d_m, //
                0.0,
                0.0,
                0.0,
                1.0,
            ),
        };
        t *= m;
    }
    t
}
