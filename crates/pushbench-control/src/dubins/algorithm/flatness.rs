//! Differential flatness of quasi-static pushing with a sticking point contact, and its
//! reduction to a Dubins car (Zhou, Hou and Mason 2019, §3–4).
//!
//! A pusher holds a point contact at body point `p` (centre of mass at the origin, `ℓ = |p|`),
//! and the contact force `f` may point anywhere in the friction cone of half-angle `atan μ`
//! around the inward normal `n`. Every force line through `p` maps, through the limit surface
//! `A = diag(1, 1, 1/c²)`, to a centre of rotation on the polar line of `p`,
//! `{r : r·p = −c²}`. The point of that line closest to the centre of mass,
//!
//! `q = −c² p / ℓ²`   (the **flat output**),
//!
//! therefore always moves along the body-fixed direction `−p̂` (from the contact towards the
//! centre of mass): it is the rear axle of a car whose heading is the body angle plus the fixed
//! offset `φ = atan2(−p̂)`. A force at signed angle `α` from `−p̂` turns that car with curvature
//!
//! `κ = −ℓ tan α / c²`,
//!
//! so the friction cone bounds the curvature, and, if the cone contains `−p̂` (the contact can
//! push straight), the system is a Dubins car with minimum turning radius
//! `r_min = c² / (ℓ tan α_edge)` for the nearer cone edge. Object poses, twists and the pusher's
//! sticking velocity all follow algebraically from the flat output's path (position, heading,
//! curvature): that is the flatness.

use pushbench_planar::geometry::{
    Point, Pose, cross, dot, norm_hypot, rotate, to_world, wrap_angle,
};

use super::limit_surface::{LimitSurface, Twist};

/// A point contact in the object's body frame (centre of mass at the origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointContact {
    /// Contact point on the boundary, px.
    pub point_px: Point,
    /// Unit inward surface normal at the contact (the direction a frictionless force takes).
    pub normal: Point,
    /// Contact friction coefficient μ ≥ 0: the cone half-angle is `atan μ`.
    pub mu: f64,
}

/// Why a contact does not reduce to a (two-sided) Dubins car.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlatnessError {
    /// Contact at the centre of mass, zero normal, or a non-finite or negative μ.
    Degenerate,
    /// The motion cone does not contain the straight push `−p̂`: the car could turn one way only.
    OneSided,
}

/// The flat pushing system of one fixed contact: the Dubins car at the flat output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatPushing {
    ls: LimitSurface,
    contact: PointContact,
    l_px: f64,
    flat_body_px: Point,
    heading_offset_rad: f64,
    alpha_lo_rad: f64,
    alpha_hi_rad: f64,
}

impl FlatPushing {
    /// The car of `contact` under limit surface `ls`; errors when the cone excludes `−p̂`.
    pub fn new(ls: LimitSurface, contact: PointContact) -> Result<FlatPushing, FlatnessError> {
        let l_px = norm_hypot(contact.point_px);
        let n_len = norm_hypot(contact.normal);
        if !(l_px > 1e-9 && n_len > 1e-12 && contact.mu.is_finite() && contact.mu >= 0.0) {
            return Err(FlatnessError::Degenerate);
        }
        let p_hat = [contact.point_px[0] / l_px, contact.point_px[1] / l_px];
        let back = [-p_hat[0], -p_hat[1]];
        let n = [contact.normal[0] / n_len, contact.normal[1] / n_len];
        // Signed angle of the normal from −p̂, then the cone's edges around it.
        let alpha_n = cross(back, n).atan2(dot(back, n));
        let half = contact.mu.atan();
        let (alpha_lo_rad, alpha_hi_rad) = (alpha_n - half, alpha_n + half);
        let limit = std::f64::consts::FRAC_PI_2 - 1e-6;
        if !(alpha_lo_rad < 0.0 && alpha_hi_rad > 0.0) {
            return Err(FlatnessError::OneSided);
        }
        let c2 = ls.c2();
        Ok(FlatPushing {
            ls,
            contact: PointContact {
                normal: n,
                ..contact
            },
            l_px,
            flat_body_px: [-c2 * p_hat[0] / l_px, -c2 * p_hat[1] / l_px],
            heading_offset_rad: back[1].atan2(back[0]),
            alpha_lo_rad: alpha_lo_rad.max(-limit),
            alpha_hi_rad: alpha_hi_rad.min(limit),
        })
    }

    /// The limit surface.
    pub fn limit_surface(&self) -> LimitSurface {
        self.ls
    }

    /// The contact (normal normalised).
    pub fn contact(&self) -> PointContact {
        self.contact
    }

    /// Distance ℓ from the centre of mass to the contact, px.
    pub fn lever_px(&self) -> f64 {
        self.l_px
    }

    /// The flat output `q = −c² p / ℓ²` in the body frame, px.
    pub fn flat_output_body_px(&self) -> Point {
        self.flat_body_px
    }

    /// The car heading minus the object angle, `φ = atan2(−p̂)`, rad.
    pub fn heading_offset_rad(&self) -> f64 {
        self.heading_offset_rad
    }

    /// Cone edges as signed force angles from `−p̂`, `(α_lo < 0, α_hi > 0)`, rad.
    pub fn cone_rad(&self) -> (f64, f64) {
        (self.alpha_lo_rad, self.alpha_hi_rad)
    }

    /// The car pose `[q_x, q_y, ψ]` of an object at `object_pose`.
    pub fn car_pose(&self, object_pose: Pose) -> Pose {
        let q = to_world(object_pose, self.flat_body_px);
        [q[0], q[1], object_pose[2] + self.heading_offset_rad]
    }

    /// The object pose whose car is at `car_pose` (inverse of [`FlatPushing::car_pose`]).
    pub fn object_pose(&self, car_pose: Pose) -> Pose {
        let theta = car_pose[2] - self.heading_offset_rad;
        let r = rotate(self.flat_body_px, theta);
        [car_pose[0] - r[0], car_pose[1] - r[1], theta]
    }

    /// Curvature of the car (1/px, positive = turning towards +angle) for force angle `alpha_rad`.
    pub fn curvature_for_force_angle(&self, alpha_rad: f64) -> f64 {
        -self.l_px * alpha_rad.tan() / self.ls.c2()
    }

    /// The force angle (rad from `−p̂`) that turns the car with curvature `kappa` (1/px).
    pub fn force_angle_for_curvature(&self, kappa: f64) -> f64 {
        (-self.ls.c2() * kappa / self.l_px).atan()
    }

    /// Curvature bounds `(κ_min < 0, κ_max > 0)` (1/px) that the cone allows.
    pub fn curvature_bounds(&self) -> (f64, f64) {
        // κ decreases with α: the upper cone edge gives the most negative curvature.
        (
            self.curvature_for_force_angle(self.alpha_hi_rad),
            self.curvature_for_force_angle(self.alpha_lo_rad),
        )
    }

    /// Minimum turning radii `(left, right)` = `(1/κ_max, 1/|κ_min|)`, px: the two cone edges.
    pub fn turning_radii_px(&self) -> (f64, f64) {
        let (lo, hi) = self.curvature_bounds();
        (1.0 / hi, 1.0 / lo.abs())
    }

    /// The two-sided Dubins radius `r_min = 1 / min(|κ_min|, κ_max)`, px.
    pub fn min_turning_radius_px(&self) -> f64 {
        let (lo, hi) = self.curvature_bounds();
        1.0 / lo.abs().min(hi)
    }

    /// Unit force direction (body frame) at signed angle `alpha_rad` from `−p̂`.
    pub fn force_direction(&self, alpha_rad: f64) -> Point {
        let l = self.l_px;
        rotate(
            [-self.contact.point_px[0] / l, -self.contact.point_px[1] / l],
            alpha_rad,
        )
    }

    /// The object's body twist per px of flat-output travel when the car turns with `kappa`.
    pub fn object_twist_per_px(&self, kappa: f64) -> Twist {
        let alpha = self.force_angle_for_curvature(kappa);
        let t = self
            .ls
            .twist_of_point_force(self.contact.point_px, self.force_direction(alpha));
        // The flat output moves at |f·p̂| = cos α per unit force; scale to unit travel.
        let speed = alpha.cos();
        [t[0] / speed, t[1] / speed, t[2] / speed]
    }

    /// The velocity of the contact point (body frame, px per px of flat-output travel) under
    /// sticking: what the pusher must do to keep the contact fixed on the object.
    pub fn pusher_velocity_per_px(&self, kappa: f64) -> Point {
        let t = self.object_twist_per_px(kappa);
        let p = self.contact.point_px;
        [t[0] - t[2] * p[1], t[1] + t[2] * p[0]]
    }

    /// [`FlatPushing::pusher_velocity_per_px`] in the contact frame: `[along the inward normal,
    /// along the normal turned by +90°]`. This is the command the method issues to the pusher.
    pub fn contact_frame_command(&self, kappa: f64) -> [f64; 2] {
        let v = self.pusher_velocity_per_px(kappa);
        let n = self.contact.normal;
        [dot(v, n), dot(v, [-n[1], n[0]])]
    }

    /// Whether a force at `alpha_rad` lies inside the cone (no slipping under the model).
    pub fn sticks(&self, alpha_rad: f64) -> bool {
        (self.alpha_lo_rad..=self.alpha_hi_rad).contains(&alpha_rad)
    }

    /// The signed angle (rad from `−p̂`) of a body-frame force direction.
    pub fn angle_of_force(&self, force: Point) -> f64 {
        let b = self.force_direction(0.0);
        wrap_angle(cross(b, force).atan2(dot(b, force)))
    }
}
