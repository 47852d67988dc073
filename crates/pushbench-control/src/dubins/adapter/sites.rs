//! Contact sites on the letter boundary and the motion cone each one offers the method.
//!
//! The world's contact is frictionless, so a disc pusher resting on a flat edge can only push
//! along that edge's normal: a zero-width cone. At a convex corner, however, the disc touches
//! the corner itself and its force may point anywhere in the corner's normal cone (between the
//! two adjacent edge normals), depending only on where the disc sits around the corner. A
//! corner is therefore a fixed point contact with a cone of force directions: exactly the
//! sticking contact of the method, with the corner's normal cone standing in for the friction
//! cone. Each site keeps the part of that cone where the disc touches nothing but the corner;
//! its bisector and half-angle give the method's contact normal and prior `μ = tan(half)`.

use pushbench_sim::geometry::Point;

use super::frame::ComFrameShape;
use crate::dubins::algorithm::{FlatPushing, LimitSurface, PointContact};
use crate::model::shape::Feature;
use pushbench_planar::geometry::cross;
use pushbench_planar::geometry::{norm_hypot, wrap_angle};

/// A convex exterior corner a disc can push, with its usable cone of force directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSite {
    /// Index of the corner in the exterior ring.
    pub vertex: usize,
    /// The corner, centre-of-mass frame, px.
    pub point_px: Point,
    /// Lower edge of the usable cone: body-frame angle of the inward force direction, rad.
    pub cone_lo_rad: f64,
    /// Upper edge of the usable cone (`> cone_lo_rad`), rad.
    pub cone_hi_rad: f64,
}

impl ContactSite {
    /// Unit inward force direction at body-frame angle `angle_rad`.
    pub fn direction(angle_rad: f64) -> Point {
        [angle_rad.cos(), angle_rad.sin()]
    }

    /// The method's contact for this site after identification: the usable cone less
    /// `margin_rad` on each side, with both edges scaled by the identified `gain` about the
    /// straight push (so the cone keeps containing it); its bisector is the contact normal and
    /// its half-angle sets `μ`.
    pub fn identified_contact(&self, margin_rad: f64, gain: f64) -> Option<PointContact> {
        let back = (-self.point_px[1]).atan2(-self.point_px[0]);
        let lo = gain * (wrap_angle(self.cone_lo_rad - back) + margin_rad);
        let hi = gain * (wrap_angle(self.cone_hi_rad - back) - margin_rad);
        if !(lo < 0.0 && hi > 0.0) {
            return None;
        }
        Some(PointContact {
            point_px: self.point_px,
            normal: ContactSite::direction(back + 0.5 * (lo + hi)),
            mu: (0.5 * (hi - lo)).tan(),
        })
    }

    /// The flat system of this site (see [`ContactSite::identified_contact`]).
    pub fn flat(&self, ls: LimitSurface, margin_rad: f64, gain: f64) -> Option<FlatPushing> {
        FlatPushing::new(ls, self.identified_contact(margin_rad, gain)?).ok()
    }

    /// Where the pusher's centre sits (body frame) to push along `angle_rad` with its surface
    /// `gap_px` from the corner (negative gap = pressing in).
    pub fn pusher_body_px(&self, angle_rad: f64, radius_px: f64, gap_px: f64) -> Point {
        let f = ContactSite::direction(angle_rad);
        let d = radius_px + gap_px;
        [self.point_px[0] - d * f[0], self.point_px[1] - d * f[1]]
    }
}

/// Angular resolution of the clearance scan, rad.
const SCAN_STEP_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// The convex exterior corners where a disc of `radius_px` can push towards the centre of mass
/// (the straight push lies inside the usable cone by at least `min_half_rad` on both sides).
pub fn contact_sites(shape: &ComFrameShape, radius_px: f64, min_half_rad: f64) -> Vec<ContactSite> {
    let ext = shape.geometry.exterior();
    let n = ext.len();
    let mut out = Vec::new();
    for i in 0..n {
        let (prev, v, next) = (ext[(i + n - 1) % n], ext[i], ext[(i + 1) % n]);
        let e0 = [v[0] - prev[0], v[1] - prev[1]];
        let e1 = [next[0] - v[0], next[1] - v[1]];
        let turn = cross(e0, e1).atan2(e0[0] * e1[0] + e0[1] * e1[1]);
        if turn <= 1e-6 || norm_hypot(v) < 1e-6 {
            continue; // reflex or straight corner, or the corner is the centre of mass
        }
        // Inward normals (interior on the left of a counter-clockwise ring).
        let a0 = e0[0].atan2(-e0[1]);
        let back = wrap_angle((-v[1]).atan2(-v[0]) - a0);
        if !(back > 0.0 && back < turn) {
            continue;
        }
        // Keep the contiguous directions around the straight push where the disc touches only
        // this corner, both in contact and at the approach standoff.
        let touches_only_corner = |rel: f64| {
            let f = ContactSite::direction(a0 + rel);
            [0.5, 6.0].iter().all(|&gap| {
                let d = radius_px + gap;
                let c = shape
                    .geometry
                    .closest_feature([v[0] - d * f[0], v[1] - d * f[1]]);
                c.distance_px >= d - 0.05
                    || matches!(c.feature, Feature::Vertex { ring: 0, index } if index == i)
            })
        };
        if !touches_only_corner(back) {
            continue;
        }
        let mut lo = back;
        while lo - SCAN_STEP_RAD > 0.0 && touches_only_corner(lo - SCAN_STEP_RAD) {
            lo -= SCAN_STEP_RAD;
        }
        let mut hi = back;
        while hi + SCAN_STEP_RAD < turn && touches_only_corner(hi + SCAN_STEP_RAD) {
            hi += SCAN_STEP_RAD;
        }
        if (back - lo).min(hi - back) < min_half_rad {
            continue;
        }
        out.push(ContactSite {
            vertex: i,
            point_px: v,
            cone_lo_rad: a0 + lo,
            cone_hi_rad: a0 + hi,
        });
    }
    out
}
