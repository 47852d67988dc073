//! The block's geometry as the controller knows it: the spec's polygon, its faces, pieces,
//! convex hull, and distance queries in the body frame.
//!
//! Everything here is derived from the task spec's `shape` (so it works under visibility
//! `full` and `shape`); nothing is read from the simulator.

use crate::ControlError;
use pushbench_planar::geometry::{Point, dist, dot, norm, sub, unit};
use pushbench_planar::polygon::{
    centroid, closest_on_segment, convex_hull, point_in_polygon, polar_second_moment, signed_area,
    with_positive_area,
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

/// A convex piece with outward normals (positive signed area).
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// Vertices, body frame, px.
    pub vertices: Vec<Point>,
    /// Outward unit normal of edge `i` (from vertex `i` to `i + 1`).
    pub normals: Vec<Point>,
}

/// The block polygon and the quantities the controller derives from it.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockShape {
    /// Outline with positive signed area, body frame, px.
    pub exterior: Vec<Point>,
    /// Hole outlines, body frame, px.
    pub holes: Vec<Vec<Point>>,
    /// Convex pieces (what the physics collides), positive signed area.
    pub pieces: Vec<Piece>,
    /// Convex pieces as plain vertex lists (for coverage), body frame, px.
    pub piece_vertices: Vec<Vec<Point>>,
    /// Edges of the outline.
    pub faces: Vec<Face>,
    /// Convex hull of the outline, positive signed area, px.
    pub hull: Vec<Point>,
    /// Area, px².
    pub area_px2: f64,
    /// Area centroid, body frame, px: the prior for the centre of gravity when it is withheld.
    pub area_centroid: Point,
    /// Uniform-density moment of inertia over mass about the area centroid, px²: the prior
    /// for I/m when it is withheld.
    pub uniform_inertia_ratio_px2: f64,
    /// Largest distance from the body origin to a vertex, px.
    pub max_radius_px: f64,
}

impl BlockShape {
    /// Builds the shape from the spec's polygon; rejects degenerate or non-finite input.
    pub fn from_spec(spec: &ShapeSpec) -> Result<BlockShape, ControlError> {
        let finite = |poly: &[Point]| poly.iter().all(|p| p[0].is_finite() && p[1].is_finite());
        if spec.exterior.len() < 3 || !finite(&spec.exterior) {
            return Err(ControlError::Invalid(
                "block outline needs at least 3 finite vertices".into(),
            ));
        }
        if spec.pieces.is_empty() || spec.pieces.iter().any(|p| p.len() < 3 || !finite(p)) {
            return Err(ControlError::Invalid(
                "block pieces must be convex polygons of finite vertices".into(),
            ));
        }
        let exterior = with_positive_area(&spec.exterior);
        let holes: Vec<Vec<Point>> = spec.holes.iter().map(|h| with_positive_area(h)).collect();
        let faces: Vec<Face> = (0..exterior.len())
            .map(|i| Face::new(exterior[i], exterior[(i + 1) % exterior.len()]))
            .collect();
        let pieces: Vec<Piece> = spec
            .pieces
            .iter()
            .map(|p| {
                let vertices = with_positive_area(p);
                let n = vertices.len();
                let normals = (0..n)
                    .map(|i| {
                        let t = unit(sub(vertices[(i + 1) % n], vertices[i]));
                        [t[1], -t[0]]
                    })
                    .collect();
                Piece { vertices, normals }
            })
            .collect();
        let piece_vertices = pieces.iter().map(|p| p.vertices.clone()).collect();
        let mut area = 0.0;
        let mut first = [0.0, 0.0];
        for p in &pieces {
            let a = signed_area(&p.vertices);
            let c = centroid(&p.vertices);
            area += a;
            first[0] += a * c[0];
            first[1] += a * c[1];
        }
        if area.is_nan() || area <= 0.0 {
            return Err(ControlError::Invalid("block pieces have no area".into()));
        }
        let area_centroid = [first[0] / area, first[1] / area];
        let polar_origin: f64 = pieces
            .iter()
            .map(|p| polar_second_moment(&p.vertices))
            .sum();
        let polar_centroid = polar_origin - area * dot(area_centroid, area_centroid);
        let hull = convex_hull(&exterior);
        let max_radius_px = exterior.iter().map(|&v| norm(v)).fold(0.0, f64::max);
        Ok(BlockShape {
            exterior,
            holes,
            pieces,
            piece_vertices,
            faces,
            hull,
            area_px2: area,
            area_centroid,
            uniform_inertia_ratio_px2: polar_centroid / area,
            max_radius_px,
        })
    }

    /// Signed distance from a body-frame point to the polygon (negative inside), px, with the
    /// closest boundary point.
    pub fn signed_distance(&self, p: Point) -> (f64, Point) {
        let mut best = (f64::INFINITY, p);
        for ring in std::iter::once(&self.exterior).chain(self.holes.iter()) {
            let n = ring.len();
            for i in 0..n {
                let (q, _) = closest_on_segment(p, ring[i], ring[(i + 1) % n]);
                let d = dist(p, q);
                if d < best.0 {
                    best = (d, q);
                }
            }
        }
        let inside = point_in_polygon(p, &self.exterior, &self.holes);
        if inside { (-best.0, best.1) } else { best }
    }

    /// Surface gap between a disc of `radius_px` at body-frame `center` and the block, px.
    pub fn disc_gap(&self, center: Point, radius_px: f64) -> f64 {
        self.signed_distance(center).0 - radius_px
    }

    /// Signed distance to the convex hull (negative inside), px: a cheap conservative bound.
    pub fn hull_distance(&self, p: Point) -> f64 {
        let n = self.hull.len();
        let mut outside = f64::NEG_INFINITY;
        let mut edge = f64::INFINITY;
        for i in 0..n {
            let a = self.hull[i];
            let b = self.hull[(i + 1) % n];
            let t = unit(sub(b, a));
            let nout = [t[1], -t[0]];
            outside = outside.max(dot(sub(p, a), nout));
            edge = edge.min(dist(p, closest_on_segment(p, a, b).0));
        }
        if outside > 0.0 { edge } else { outside }
    }

    /// The outline inflated outward by `offset_px` along vertex bisectors (approximate Minkowski
    /// sum of the hull with a disc, as a polygon). Used for approach paths.
    pub fn inflated_hull(&self, offset_px: f64) -> Vec<Point> {
        let n = self.hull.len();
        let mut out = Vec::with_capacity(2 * n);
        for i in 0..n {
            let prev = self.hull[(i + n - 1) % n];
            let v = self.hull[i];
            let next = self.hull[(i + 1) % n];
            let t0 = unit(sub(v, prev));
            let t1 = unit(sub(next, v));
            let n0 = [t0[1], -t0[0]];
            let n1 = [t1[1], -t1[0]];
            // Two points per corner (on each adjacent edge's offset line), then the mitre
            // between them, so every corner is covered by at least `offset_px` (the arc's chord
            // is pushed out by 1/cos(half angle)).
            let bis = unit([n0[0] + n1[0], n0[1] + n1[1]]);
            let half = (dot(n0, n1).clamp(-1.0, 1.0).acos()) / 2.0;
            let mitre = offset_px / half.cos().max(0.3);
            out.push([v[0] + n0[0] * offset_px, v[1] + n0[1] * offset_px]);
            out.push([v[0] + bis[0] * mitre, v[1] + bis[1] * mitre]);
            out.push([v[0] + n1[0] * offset_px, v[1] + n1[1] * offset_px]);
        }
        convex_hull(&out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::spec::{TaskSpec, Visibility};

    #[test]
    fn tee_shape_quantities() {
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Shape).unwrap();
        let s = BlockShape::from_spec(spec.shape.as_ref().unwrap()).unwrap();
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
    }
}
