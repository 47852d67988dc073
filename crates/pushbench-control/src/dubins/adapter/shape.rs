//! The block as the adapter sees it: the spec's polygon in the centre-of-mass frame, with the
//! distance queries that contact selection, approach planning and contact monitoring need.

use pushbench_planar::geometry::{Point, Pose, norm_hypot, to_world};
use pushbench_planar::polygon::{Polygon, segment_segment_distance_hypot};
use pushbench_sim::spec::TaskSpec;

use crate::ControlError;
use crate::dubins::algorithm::LimitSurface;

/// Which boundary feature of the polygon is closest to a query point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feature {
    /// Vertex `index` of ring `ring` (0 = exterior, 1.. = holes).
    Vertex {
        /// Ring index.
        ring: usize,
        /// Vertex index in the ring.
        index: usize,
    },
    /// The edge from vertex `index` to `index + 1` of ring `ring`.
    Edge {
        /// Ring index.
        ring: usize,
        /// Index of the edge's first vertex.
        index: usize,
    },
}

/// The closest boundary point to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Signed distance, px (negative inside the material).
    pub distance_px: f64,
    /// The boundary point, body frame, px.
    pub point: Point,
    /// The feature it lies on.
    pub feature: Feature,
}

/// The block polygon in its centre-of-mass frame, and the limit surface of uniform pressure.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockShape {
    /// Exterior (counter-clockwise in the pose algebra: positive shoelace area) and holes, px.
    pub outline: Polygon,
    /// Convex pieces (for coverage), px.
    pub pieces: Vec<Vec<Point>>,
    /// Centre of mass in the spec's body frame (the observation's origin), px.
    pub com_in_body_px: Point,
    /// `c = ρ` of uniform pressure over the polygon.
    pub limit_surface: LimitSurface,
    /// Largest distance of a vertex from the centre of mass, px.
    pub radius_px: f64,
}

impl BlockShape {
    /// Builds the shape from the spec (needs the polygon: `MissingSpec` under `blind`).
    pub fn from_spec(spec: &TaskSpec) -> Result<BlockShape, ControlError> {
        let shape = spec
            .shape
            .as_ref()
            .ok_or(ControlError::MissingSpec("the block polygon"))?;
        let com = spec.center_of_gravity.unwrap_or([0.0, 0.0]);
        let shift = |r: &[Point]| -> Vec<Point> {
            r.iter().map(|p| [p[0] - com[0], p[1] - com[1]]).collect()
        };
        let exterior = shift(&shape.exterior);
        if exterior.len() < 3 || exterior.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ControlError::Invalid(
                "block polygon has fewer than 3 finite vertices".into(),
            ));
        }
        let holes: Vec<Vec<Point>> = shape.holes.iter().map(|h| shift(h)).collect();
        let outline = Polygon::new(&exterior, &holes);
        let pieces: Vec<Vec<Point>> = shape.pieces.iter().map(|p| shift(p)).collect();
        // Uniform pressure: c = ρ from the polygon itself. When the spec gives the block's
        // mass and moment, c = √(I/m) instead: the same number for a uniform letter, and the
        // right one for gym_pusht's T, whose moment (3000) is not its polygon's.
        let uniform =
            LimitSurface::uniform_polygon(outline.exterior(), outline.holes(), [0.0, 0.0])
                .ok_or_else(|| ControlError::Invalid("block polygon has no area".into()))?;
        let limit_surface = match (spec.moment, spec.mass) {
            (Some(i), Some(m)) => LimitSurface::from_moment(i, m).unwrap_or(uniform),
            _ => uniform,
        };
        let radius_px = outline
            .exterior()
            .iter()
            .map(|&v| norm_hypot(v))
            .fold(0.0, f64::max);
        Ok(BlockShape {
            outline,
            pieces,
            com_in_body_px: com,
            limit_surface,
            radius_px,
        })
    }

    /// Exterior ring, px.
    pub fn exterior(&self) -> &[Point] {
        self.outline.exterior()
    }

    /// The closest boundary point to body-frame point `p`, with the sign of the distance.
    pub fn closest(&self, p: Point) -> Closest {
        let c = self.outline.closest_hypot(p);
        let n = self.outline.rings[c.ring].len();
        let feature = if c.t <= 1e-9 {
            Feature::Vertex {
                ring: c.ring,
                index: c.edge,
            }
        } else if c.t >= 1.0 - 1e-9 {
            Feature::Vertex {
                ring: c.ring,
                index: (c.edge + 1) % n,
            }
        } else {
            Feature::Edge {
                ring: c.ring,
                index: c.edge,
            }
        };
        Closest {
            distance_px: if self.contains(p) {
                -c.dist_px
            } else {
                c.dist_px
            },
            point: c.point,
            feature,
        }
    }

    /// Signed distance from body point `p` to the material (negative inside), px.
    pub fn signed_distance(&self, p: Point) -> f64 {
        self.closest(p).distance_px
    }

    /// Whether body point `p` is inside the material (exterior minus holes).
    pub fn contains(&self, p: Point) -> bool {
        self.outline.contains(p)
    }

    /// Whether body point `p` is inside the exterior ring (material or a hole).
    pub fn inside_exterior(&self, p: Point) -> bool {
        self.outline.inside_exterior(p)
    }

    /// Distance from the segment `a`–`b` (body frame) to the polygon boundary, px (0 when it
    /// crosses the boundary or lies inside the material).
    pub fn segment_clearance(&self, a: Point, b: Point) -> f64 {
        if self.contains(a) || self.contains(b) {
            return 0.0;
        }
        let mut d = f64::INFINITY;
        for pts in &self.outline.rings {
            let n = pts.len();
            for i in 0..n {
                d = d.min(segment_segment_distance_hypot(
                    a,
                    b,
                    pts[i],
                    pts[(i + 1) % n],
                ));
                if d <= 0.0 {
                    return 0.0;
                }
            }
        }
        d
    }

    /// Whether the segment `a`–`b` (body frame) keeps at least `min_px` from the material and
    /// its boundary (cheaper than [`BlockShape::segment_clearance`]: stops at the first offender).
    pub fn segment_is_clear(&self, a: Point, b: Point, min_px: f64) -> bool {
        if self.contains(a) || self.contains(b) {
            return false;
        }
        let lo = [a[0].min(b[0]) - min_px, a[1].min(b[1]) - min_px];
        let hi = [a[0].max(b[0]) + min_px, a[1].max(b[1]) + min_px];
        for pts in &self.outline.rings {
            let n = pts.len();
            for i in 0..n {
                let (c, d) = (pts[i], pts[(i + 1) % n]);
                if c[0].max(d[0]) < lo[0]
                    || c[0].min(d[0]) > hi[0]
                    || c[1].max(d[1]) < lo[1]
                    || c[1].min(d[1]) > hi[1]
                {
                    continue;
                }
                if segment_segment_distance_hypot(a, b, c, d) < min_px {
                    return false;
                }
            }
        }
        true
    }

    /// Exterior vertices in world coordinates for an object (centre of mass) pose.
    pub fn exterior_world(&self, com_pose: Pose) -> Vec<Point> {
        self.exterior()
            .iter()
            .map(|&v| to_world(com_pose, v))
            .collect()
    }

    /// Convex pieces in world coordinates for an object (centre of mass) pose.
    pub fn pieces_world(&self, com_pose: Pose) -> Vec<Vec<Point>> {
        self.pieces
            .iter()
            .map(|p| p.iter().map(|&v| to_world(com_pose, v)).collect())
            .collect()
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
