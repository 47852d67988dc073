//! The ellipsoidal limit surface of quasi-static planar sliding (Zhou, Hou and Mason 2019, §2).
//!
//! The limit surface maps a body-frame wrench `w = (f_x, f_y, m)` applied to a sliding object to
//! the direction of its body twist `t = (v_x, v_y, ω)`. With the ellipsoidal model
//! `H(w) = wᵀ A w`, the twist is normal to the surface: `t ∝ ∇H = 2 A w`. For an isotropic
//! pressure distribution `A = diag(1, 1, 1/c²)` (up to scale), where `c` is a length that sets how
//! much a moment turns the object compared with how much a force translates it.
//!
//! **Choice of `c`.** For a uniform pressure distribution over the polygon we take `c = ρ`, the
//! radius of gyration about the centre of mass: `c² = ∫ r² dA / A = I / m`. It is the standard
//! choice, and in this benchmark's world it is exact rather than an approximation: the block's
//! velocity is zeroed every physics substep (`damping = 0`), so each contact impulse `J` moves
//! it by `M⁻¹ J` with `M = diag(m, m, I)`, i.e. `t ∝ diag(1, 1, m/I) w`.

use pushbench_planar::geometry::{Point, cross};
use pushbench_planar::polygon::{polar_second_moment, signed_area};

/// A body twist `[v_x px/s, v_y px/s, ω rad/s]` (any common scale), body frame.
pub type Twist = [f64; 3];
/// A body wrench `[f_x, f_y, m]` (force units, force·px), body frame.
pub type Wrench = [f64; 3];

/// The ellipsoidal limit surface `H(w) = wᵀ diag(1, 1, 1/c²) w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitSurface {
    c_px: f64,
}

impl LimitSurface {
    /// A limit surface with characteristic length `c_px` (must be finite and positive).
    pub fn new(c_px: f64) -> Option<LimitSurface> {
        (c_px.is_finite() && c_px > 0.0).then_some(LimitSurface { c_px })
    }

    /// `c = ρ = √(I / m)`: the radius of gyration from a moment about the centre of mass.
    pub fn from_moment(moment: f64, mass: f64) -> Option<LimitSurface> {
        if !(moment > 0.0 && mass > 0.0) {
            return None;
        }
        LimitSurface::new((moment / mass).sqrt())
    }

    /// `c = ρ` of a uniform pressure distribution over a polygon with holes, about `centre`
    /// (its centre of mass): `c² = ∫ r² dA / A`.
    pub fn uniform_polygon(
        exterior: &[Point],
        holes: &[Vec<Point>],
        centre: Point,
    ) -> Option<LimitSurface> {
        let shift = |ring: &[Point]| -> Vec<Point> {
            ring.iter()
                .map(|p| [p[0] - centre[0], p[1] - centre[1]])
                .collect()
        };
        let ext = shift(exterior);
        let mut area = signed_area(&ext).abs();
        let mut second = polar_second_moment(&ext);
        for h in holes {
            let h = shift(h);
            area -= signed_area(&h).abs();
            second -= polar_second_moment(&h);
        }
        if !(area > 0.0 && second > 0.0) {
            return None;
        }
        LimitSurface::new((second / area).sqrt())
    }

    /// The characteristic length `c`, px.
    pub fn c_px(&self) -> f64 {
        self.c_px
    }

    /// `c²`, px².
    pub fn c2(&self) -> f64 {
        self.c_px * self.c_px
    }

    /// `H(w) = wᵀ A w`: the limit surface is `H = 1` (for a suitably scaled wrench).
    pub fn value(&self, w: Wrench) -> f64 {
        w[0] * w[0] + w[1] * w[1] + w[2] * w[2] / self.c2()
    }

    /// The twist direction `A w` produced by wrench `w` (normal to the limit surface).
    pub fn twist(&self, w: Wrench) -> Twist {
        [w[0], w[1], w[2] / self.c2()]
    }

    /// The wrench direction `A⁻¹ t` that produces twist `t` (inverse of [`LimitSurface::twist`]).
    pub fn wrench(&self, t: Twist) -> Wrench {
        [t[0], t[1], t[2] * self.c2()]
    }

    /// The twist produced by a force `force` applied at body point `point_px`.
    pub fn twist_of_point_force(&self, point_px: Point, force: Point) -> Twist {
        self.twist([force[0], force[1], cross(point_px, force)])
    }

    /// The centre of rotation of a twist (body frame, px), `None` for a pure translation.
    pub fn center_of_rotation(t: Twist) -> Option<Point> {
        if t[2].abs() < 1e-12 * (t[0].abs() + t[1].abs()).max(1e-300) {
            return None;
        }
        // v + ω ẑ×r = 0  ⇒  r = ẑ×v / ω.
        Some([-t[1] / t[2], t[0] / t[2]])
    }
}
