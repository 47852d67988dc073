//! The block's shape as every controller knows it: the spec's polygon in a body frame, its
//! convex pieces with outward normals, outline faces, convex hull, uniform-density mass
//! priors, and the distance queries contact selection, approach planning and contact
//! monitoring need.
//!
//! Everything here is derived from the task spec's `shape` (so it works under visibility
//! `full` and `shape`); nothing is read from the simulator. The frame is the spec's body frame
//! ([`BlockShape::from_spec`]) or that frame moved to another origin
//! ([`BlockShape::from_spec_about`], e.g. the centre of mass for the Dubins method).

use crate::ControlError;
use pushbench_planar::geometry::{Point, dot, norm, norm_hypot, sub, to_world, unit};
use pushbench_planar::polygon::{
    Polygon, centroid, convex_hull, polar_second_moment, segment_segment_distance_hypot,
    signed_area, with_positive_area,
};
use pushbench_sim::spec::ShapeSpec;

/// One edge of the block's outline, body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face {
    /// Start vertex, px.
    pub a: Point,
    /// End vertex, px.
    pub b: Point,
    /// Unit tangent from `a` to `b`.
    pub tangent: Point,
    /// Unit outward normal (away from the material).
    pub normal_out: Point,
    /// Edge length, px.
    pub length_px: f64,
}

impl Face {
    fn new(a: Point, b: Point) -> Face {
        let d = sub(b, a);
        let tangent = unit(d);
        // The outline is stored with positive signed area, so the outside is on the right.
        let normal_out = [tangent[1], -tangent[0]];
        Face {
            a,
            b,
            tangent,
            normal_out,
            length_px: norm(d),
        }
    }

    /// Point on the face at arc length `t_px` from `a`.
    pub fn point_at(&self, t_px: f64) -> Point {
        [
            self.a[0] + self.tangent[0] * t_px,
            self.a[1] + self.tangent[1] * t_px,
        ]
    }
}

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

/// The closest boundary point to a query point, with the feature it lies on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Signed distance, px (negative inside the material).
    pub distance_px: f64,
    /// The boundary point, body frame, px.
    pub point: Point,
    /// The feature it lies on.
    pub feature: Feature,
}

/// The block polygon and the quantities every controller derives from it, body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockShape {
    /// Exterior (positive signed area) and holes (negative), body frame, px.
    pub outline: Polygon,
    /// Convex pieces (what the physics collides, and coverage), positive signed area, body
    /// frame, px.
    pub pieces: Vec<Vec<Point>>,
    /// Outward unit normal of edge `i` (vertex `i` to `i + 1`) of each piece.
    pub piece_normals: Vec<Vec<Point>>,
    /// Edges of the exterior ring.
    pub faces: Vec<Face>,
    /// Convex hull of the exterior, positive signed area, body frame, px.
    pub hull: Vec<Point>,
    /// Area, px².
    pub area_px2: f64,
    /// Area centroid, body frame, px: the prior for the centre of gravity when it is withheld.
    pub area_centroid: Point,
    /// Uniform-density moment of inertia over mass about the area centroid, px²: the prior
    /// for I/m when it is withheld.
    pub uniform_inertia_ratio_px2: f64,
    /// Largest distance from the body origin to an exterior vertex, px.
    pub max_radius_px: f64,
}

impl BlockShape {
    /// Builds the shape from the spec's polygon in the spec's body frame; rejects degenerate
    /// or non-finite input.
    pub fn from_spec(spec: &ShapeSpec) -> Result<BlockShape, ControlError> {
        Self::from_spec_about(spec, None)
    }

    /// Builds the shape in the spec's body frame moved to `origin_px` (every vertex minus
    /// `origin_px`; `None` keeps the spec's frame); rejects degenerate or non-finite input.
    pub fn from_spec_about(
        spec: &ShapeSpec,
        origin_px: Option<Point>,
    ) -> Result<BlockShape, ControlError> {
        let finite = |poly: &[Point]| poly.iter().all(|p| p[0].is_finite() && p[1].is_finite());
        let usable = |poly: &[Point]| poly.len() >= 3 && finite(poly);
        if !usable(&spec.exterior) || origin_px.is_some_and(|o| !finite(&[o])) {
            return Err(ControlError::Invalid(
                "block outline needs at least 3 finite vertices".into(),
            ));
        }
        if spec.pieces.is_empty() || !spec.pieces.iter().all(|p| usable(p)) {
            return Err(ControlError::Invalid(
                "block pieces must be convex polygons of finite vertices".into(),
            ));
        }
        if !spec.holes.iter().all(|h| usable(h)) {
            return Err(ControlError::Invalid(
                "block holes need at least 3 finite vertices each".into(),
            ));
        }
        let moved = |ring: &[Point]| -> Vec<Point> {
            match origin_px {
                Some(o) => ring.iter().map(|p| [p[0] - o[0], p[1] - o[1]]).collect(),
                None => ring.to_vec(),
            }
        };
        let holes: Vec<Vec<Point>> = spec.holes.iter().map(|h| moved(h)).collect();
        let outline = Polygon::new(&moved(&spec.exterior), &holes);
        let exterior = outline.exterior();
        let faces: Vec<Face> = (0..exterior.len())
            .map(|i| Face::new(exterior[i], exterior[(i + 1) % exterior.len()]))
            .collect();
        let pieces: Vec<Vec<Point>> = spec
            .pieces
            .iter()
            .map(|p| with_positive_area(&moved(p)))
            .collect();
        let piece_normals = pieces
            .iter()
            .map(|vertices| {
                let n = vertices.len();
                (0..n)
                    .map(|i| {
                        let t = unit(sub(vertices[(i + 1) % n], vertices[i]));
                        [t[1], -t[0]]
                    })
                    .collect()
            })
            .collect();
        let mut area = 0.0;
        let mut first = [0.0, 0.0];
        for p in &pieces {
            let a = signed_area(p);
            let c = centroid(p);
            area += a;
            first[0] += a * c[0];
            first[1] += a * c[1];
        }
        if area.is_nan() || area <= 0.0 {
            return Err(ControlError::Invalid("block pieces have no area".into()));
        }
        let area_centroid = [first[0] / area, first[1] / area];
        let polar_origin: f64 = pieces.iter().map(|p| polar_second_moment(p)).sum();
        let polar_centroid = polar_origin - area * dot(area_centroid, area_centroid);
        let hull = convex_hull(exterior);
        let max_radius_px = exterior.iter().map(|&v| norm(v)).fold(0.0, f64::max);
        Ok(BlockShape {
            outline,
            pieces,
            piece_normals,
            faces,
            hull,
            area_px2: area,
            area_centroid,
            uniform_inertia_ratio_px2: polar_centroid / area,
            max_radius_px,
        })
    }

    /// Exterior ring (positive signed area), body frame, px.
    pub fn exterior(&self) -> &[Point] {
        self.outline.exterior()
    }

    /// Largest distance from the body origin to an exterior vertex by `hypot`, px (the Dubins
    /// method's rounding of [`BlockShape::max_radius_px`]).
    pub fn max_radius_hypot_px(&self) -> f64 {
        self.exterior()
            .iter()
            .map(|&v| norm_hypot(v))
            .fold(0.0, f64::max)
    }

    /// Signed distance from a body-frame point to the polygon (negative inside), px, with the
    /// closest boundary point.
    pub fn signed_distance(&self, p: Point) -> (f64, Point) {
        let c = self.outline.closest(p);
        if self.contains(p) {
            (-c.dist_px, c.point)
        } else {
            (c.dist_px, c.point)
        }
    }

    /// Surface gap between a disc of `radius_px` at body-frame `center` and the block, px.
    pub fn disc_gap(&self, center: Point, radius_px: f64) -> f64 {
        self.signed_distance(center).0 - radius_px
    }

    /// The closest boundary point to body-frame point `p`, with the sign of the distance and
    /// the feature, distances by `hypot` (the Dubins method's rounding).
    pub fn closest_feature(&self, p: Point) -> Closest {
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

    /// Signed distance from body point `p` to the material (negative inside), px, by
    /// [`BlockShape::closest_feature`].
    pub fn signed_distance_hypot(&self, p: Point) -> f64 {
        self.closest_feature(p).distance_px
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

    /// Exterior vertices placed at `pose` (of this shape's body origin), world frame, px.
    pub fn exterior_world(&self, pose: [f64; 3]) -> Vec<Point> {
        self.exterior().iter().map(|&v| to_world(pose, v)).collect()
    }

    /// Convex pieces placed at `pose` (of this shape's body origin), world frame, px.
    pub fn pieces_world(&self, pose: [f64; 3]) -> Vec<Vec<Point>> {
        self.pieces
            .iter()
            .map(|p| p.iter().map(|&v| to_world(pose, v)).collect())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::letters::LETTERS;
    use pushbench_sim::spec::{TaskSpec, Visibility};

    fn shape(task: Task) -> BlockShape {
        let spec = TaskSpec::for_task(task, Visibility::Shape).unwrap();
        BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap()
    }

    #[test]
    fn tee_shape_quantities() {
        let s = shape(Task::PushT);
        assert!((s.area_px2 - 6300.0).abs() < 1e-9);
        assert_eq!(s.faces.len(), 8);
        assert!((s.area_centroid[1] - 256500.0 / 6300.0).abs() < 1e-9);
        // Top face (y = 0) has outward normal −y.
        let top = s
            .faces
            .iter()
            .find(|f| f.a[1] == 0.0 && f.b[1] == 0.0)
            .unwrap();
        assert!((top.normal_out[1] + 1.0).abs() < 1e-12);
        assert!((s.signed_distance([0.0, -10.0]).0 - 10.0).abs() < 1e-12);
        assert!((s.signed_distance([0.0, 10.0]).0 + 10.0).abs() < 1e-12);
        assert_eq!(s.hull.len(), 6);
        // The T's moment about its area centroid, closed form: bar 120×30 and stem 30×90.
        let (bar, stem) = (120.0 * 30.0, 30.0 * 90.0);
        let c = s.area_centroid[1];
        let j = bar * (120.0f64.powi(2) + 30.0f64.powi(2)) / 12.0
            + bar * (15.0 - c).powi(2)
            + stem * (30.0f64.powi(2) + 90.0f64.powi(2)) / 12.0
            + stem * (75.0 - c).powi(2);
        assert!((s.uniform_inertia_ratio_px2 - j / 6300.0).abs() < 1e-9);
    }

    #[test]
    fn letters_are_centred_and_holes_are_not_material() {
        for ch in LETTERS {
            let s = shape(Task::Alphabet(ch));
            assert!(s.area_centroid[0].abs() < 1e-9 && s.area_centroid[1].abs() < 1e-9);
            assert!(signed_area(s.exterior()) > 0.0);
            for (piece, normals) in s.pieces.iter().zip(&s.piece_normals) {
                assert!(signed_area(piece) > 0.0);
                // Outward: the piece's own centroid is behind every edge.
                let c = centroid(piece);
                for (i, n) in normals.iter().enumerate() {
                    assert!(dot(sub(c, piece[i]), *n) < 0.0, "{ch}");
                }
            }
            for hole in s.outline.holes() {
                let c = centroid(hole);
                assert!(!s.contains(c) && s.inside_exterior(c), "{ch}");
                assert!(s.signed_distance(c).0 > 0.0, "{ch}");
            }
        }
    }

    #[test]
    fn moved_frame_shifts_every_vertex() {
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
        let s = spec.shape.as_ref().unwrap();
        let body = BlockShape::from_spec(s).unwrap();
        let com = BlockShape::from_spec_about(s, Some([0.0, 45.0])).unwrap();
        for (a, b) in body.exterior().iter().zip(com.exterior()) {
            assert_eq!([a[0], a[1] - 45.0], *b);
        }
        assert!((com.area_centroid[1] - (body.area_centroid[1] - 45.0)).abs() < 1e-9);
        let f = com.closest_feature([0.0, -60.0]);
        assert!((f.distance_px - 15.0).abs() < 1e-12);
        assert!(matches!(f.feature, Feature::Edge { ring: 0, .. }));
        assert!(com.segment_is_clear([-100.0, -80.0], [100.0, -80.0], 30.0));
        assert!(!com.segment_is_clear([-100.0, -80.0], [100.0, -80.0], 40.0));
        assert!((com.segment_clearance([-100.0, -80.0], [100.0, -80.0]) - 35.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_or_non_finite_specs_are_errors() {
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Shape).unwrap();
        let good = spec.shape.clone().unwrap();
        let mut bad = good.clone();
        bad.exterior.truncate(2);
        assert!(BlockShape::from_spec(&bad).is_err());
        let mut bad = good.clone();
        bad.pieces[0][1][0] = f64::NAN;
        assert!(BlockShape::from_spec(&bad).is_err());
        let mut bad = good.clone();
        bad.pieces.clear();
        assert!(BlockShape::from_spec(&bad).is_err());
        let mut bad = good.clone();
        bad.holes.push(vec![[0.0, 0.0]]);
        assert!(BlockShape::from_spec(&bad).is_err());
        assert!(BlockShape::from_spec_about(&good, Some([f64::INFINITY, 0.0])).is_err());
        let mut flat = good;
        flat.pieces = vec![vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]];
        assert!(BlockShape::from_spec(&flat).is_err());
    }
}
