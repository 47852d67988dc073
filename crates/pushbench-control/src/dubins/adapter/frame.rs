//! The block as the adapter sees it: the shared [`BlockShape`] in the centre-of-mass frame the
//! method works in, with the limit surface of uniform pressure and the pose conversions
//! between the observation's body origin and the centre of mass.

use pushbench_planar::geometry::{Point, Pose, to_world};
use pushbench_sim::spec::TaskSpec;

use crate::ControlError;
use crate::dubins::algorithm::LimitSurface;
use crate::model::shape::BlockShape;

/// The block polygon in its centre-of-mass frame, and the limit surface of uniform pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct ComFrameShape {
    /// The polygon, pieces and distance queries, centre-of-mass frame, px.
    pub geometry: BlockShape,
    /// Centre of mass in the spec's body frame (the observation's origin), px.
    pub com_in_body_px: Point,
    /// `c = ρ` of uniform pressure over the polygon.
    pub limit_surface: LimitSurface,
    /// Largest distance of a vertex from the centre of mass, px.
    pub radius_px: f64,
}

impl ComFrameShape {
    /// Builds the shape from the spec (needs the polygon: `MissingSpec` under `blind`).
    pub fn from_spec(spec: &TaskSpec) -> Result<ComFrameShape, ControlError> {
        let shape = spec
            .shape
            .as_ref()
            .ok_or(ControlError::MissingSpec("the block polygon"))?;
        let com = spec.center_of_gravity.unwrap_or([0.0, 0.0]);
        let geometry = BlockShape::from_spec_about(shape, Some(com))?;
        // Uniform pressure: c = ρ from the polygon itself. When the spec gives the block's
        // mass and moment, c = √(I/m) instead: the same number for a uniform letter, and the
        // right one for gym_pusht's T, whose moment (3000) is not its polygon's.
        let outline = &geometry.outline;
        let uniform =
            LimitSurface::uniform_polygon(outline.exterior(), outline.holes(), [0.0, 0.0])
                .ok_or_else(|| ControlError::Invalid("block polygon has no area".into()))?;
        let limit_surface = match (spec.moment, spec.mass) {
            (Some(i), Some(m)) => LimitSurface::from_moment(i, m).unwrap_or(uniform),
            _ => uniform,
        };
        let radius_px = geometry.max_radius_hypot_px();
        Ok(ComFrameShape {
            geometry,
            com_in_body_px: com,
            limit_surface,
            radius_px,
        })
    }

    /// The observation's pose (body origin) turned into the centre-of-mass pose.
    pub fn com_pose(&self, origin_pose: Pose) -> Pose {
        let c = to_world(origin_pose, self.com_in_body_px);
        [c[0], c[1], origin_pose[2]]
    }

    /// The centre-of-mass pose turned back into the body-origin pose.
    pub fn origin_pose(&self, com_pose: Pose) -> Pose {
        let c = to_world(com_pose, [-self.com_in_body_px[0], -self.com_in_body_px[1]]);
        [c[0], c[1], com_pose[2]]
    }
}
