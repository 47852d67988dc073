//! The contact library: where on the block's boundary the disc can push, and what each
//! contact does to the block.
//!
//! Every outline face the disc can touch flat gives a family of contacts parameterised by the
//! offset `t` along the face. Its push direction is the face's inward normal (fixed in the
//! body frame) and its moment arm `τ = (c − cog) × n` varies linearly with `t`: at `τ = 0` the
//! push goes through the centre of gravity (pure translation), `τ > 0` turns the block toward
//! increasing angle, `τ < 0` the other way. A face whose arms take both signs is a Dubins car
//! (see [`super::path`]); the others are one-way turning pushes.

use pushbench_planar::geometry::{Point, add, cross, dot, scale, sub};
use pushbench_planar::push_model::Inertia;

use super::path::Radii;
use crate::model::shape::BlockShape;

/// Clearance kept from the reachable ends of a face, px (the disc would roll onto the corner).
pub const FACE_END_MARGIN_PX: f64 = 4.0;

/// The contacts of one face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceContact {
    /// Index into [`BlockShape::faces`].
    pub face: usize,
    /// Face start vertex, body frame, px.
    pub a: Point,
    /// Unit tangent (from `a`), body frame.
    pub tangent: Point,
    /// Push direction (inward normal), body frame.
    pub heading_body: Point,
    /// Outward normal, body frame.
    pub normal_out: Point,
    /// Smallest usable offset along the face, px.
    pub t_lo: f64,
    /// Largest usable offset along the face, px.
    pub t_hi: f64,
    /// Moment arm at `t = 0`, px.
    tau0: f64,
    /// dτ/dt (±1 for a straight face).
    dtau_dt: f64,
}

impl FaceContact {
    /// Moment arm `τ` at offset `t_px`, px.
    pub fn tau(&self, t_px: f64) -> f64 {
        self.tau0 + self.dtau_dt * t_px
    }

    /// Offset giving moment arm `tau_px`, clamped to the usable range, px.
    pub fn t_for_tau(&self, tau_px: f64) -> f64 {
        ((tau_px - self.tau0) / self.dtau_dt).clamp(self.t_lo, self.t_hi)
    }

    /// Range of moment arms `(min, max)` over the usable offsets, px.
    pub fn tau_range(&self) -> (f64, f64) {
        let (a, b) = (self.tau(self.t_lo), self.tau(self.t_hi));
        (a.min(b), a.max(b))
    }

    /// Contact point at offset `t_px`, body frame.
    pub fn point(&self, t_px: f64) -> Point {
        add(self.a, scale(self.tangent, t_px))
    }

    /// Disc centre touching at offset `t_px` with surface gap `gap_px`, body frame.
    pub fn disc_center(&self, t_px: f64, radius_px: f64, gap_px: f64) -> Point {
        add(self.point(t_px), scale(self.normal_out, radius_px + gap_px))
    }

    /// Offset along the face of a body-frame disc centre, px (unclamped).
    pub fn t_of(&self, center: Point) -> f64 {
        dot(sub(center, self.a), self.tangent)
    }

    /// Distance of a body-frame disc centre from the face line, px.
    pub fn normal_distance(&self, center: Point) -> f64 {
        dot(sub(center, self.a), self.normal_out)
    }

    /// Turning radii of this face as a pushed car, keeping `margin_px` of moment arm in hand
    /// for feedback; `None` when the arms do not take both signs.
    pub fn radii(&self, params: &Inertia, margin_px: f64) -> Option<Radii> {
        let (lo, hi) = self.tau_range();
        let (lo, hi) = (lo + margin_px, hi - margin_px);
        if lo >= -1.0 || hi <= 1.0 {
            return None;
        }
        let k = params.inertia_ratio_px2;
        Some(Radii {
            left_px: k / hi,
            right_px: k / lo,
        })
    }

    /// Whether pushes through the centre of gravity (τ = 0) are available here.
    pub fn has_straight(&self) -> bool {
        let (lo, hi) = self.tau_range();
        lo < 0.0 && hi > 0.0
    }
}

/// All face contacts of a block.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactLibrary {
    /// One entry per face the disc can touch flat.
    pub faces: Vec<FaceContact>,
}

impl ContactLibrary {
    /// Builds the library for a shape, centre of gravity and disc radius.
    pub fn new(shape: &BlockShape, params: &Inertia, radius_px: f64) -> ContactLibrary {
        let mut faces = Vec::new();
        for (i, f) in shape.faces.iter().enumerate() {
            if f.length_px < 2.0 * FACE_END_MARGIN_PX + 1.0 {
                continue;
            }
            // The longest run of offsets where a disc touching the face overlaps nothing else.
            let step = 0.25;
            let n = (f.length_px / step).floor() as usize;
            let mut best = (0.0, -1.0);
            let mut run_start: Option<f64> = None;
            for j in 0..=n {
                let t = (j as f64 * step).min(f.length_px);
                let c = add(f.point_at(t), scale(f.normal_out, radius_px));
                let ok = shape.signed_distance(c).0 >= radius_px - 0.05;
                match (ok, run_start) {
                    (true, None) => run_start = Some(t),
                    (false, Some(s)) => {
                        let end = t - step;
                        if end - s > best.1 - best.0 {
                            best = (s, end);
                        }
                        run_start = None;
                    }
                    _ => {}
                }
            }
            if let Some(s) = run_start
                && f.length_px - s > best.1 - best.0
            {
                best = (s, f.length_px);
            }
            let (t_lo, t_hi) = (best.0 + FACE_END_MARGIN_PX, best.1 - FACE_END_MARGIN_PX);
            if t_hi - t_lo < 1.0 {
                continue;
            }
            let heading_body = scale(f.normal_out, -1.0);
            let tau0 = cross(sub(f.a, params.cog), heading_body);
            let dtau_dt = cross(f.tangent, heading_body);
            faces.push(FaceContact {
                face: i,
                a: f.a,
                tangent: f.tangent,
                heading_body,
                normal_out: f.normal_out,
                t_lo,
                t_hi,
                tau0,
                dtau_dt,
            });
        }
        ContactLibrary { faces }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::spec::{TaskSpec, Visibility};

    #[test]
    fn tee_library() {
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
        let shape = BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap();
        let params = Inertia {
            cog: [0.0, 45.0],
            inertia_ratio_px2: 3000.0,
        };
        let lib = ContactLibrary::new(&shape, &params, 15.0);
        assert_eq!(lib.faces.len(), 8);
        // The top face is a symmetric car with both turning senses and a straight push.
        let top = lib
            .faces
            .iter()
            .find(|f| f.a[1] == 0.0 && f.tangent[1] == 0.0)
            .unwrap();
        let (lo, hi) = top.tau_range();
        assert!(
            (lo + 56.0).abs() < 1e-9 && (hi - 56.0).abs() < 1e-9,
            "{lo} {hi}"
        );
        assert!(top.radii(&params, 6.0).is_some());
        // The stem's side faces turn only one way (the bar keeps the disc below y = 45).
        let side = lib
            .faces
            .iter()
            .find(|f| f.tangent[0] == 0.0 && f.a[0] == 15.0)
            .unwrap();
        assert!(side.radii(&params, 0.0).is_none());
    }
}
