//! The known block shape as a body-frame distance raster, the thing every fit compares the
//! frame against.
//!
//! Two fields are stored on a 0.5-px grid around the polygon: the signed distance to the
//! outline (negative inside) and the signed depth below the nearest *drawn* line (the T is
//! outlined piece by piece, so its bar/stem seam is a line too). With them the expected
//! colour of any point of a posed block is two ramps away (see [`super::fit`]), with
//! gradients, at the cost of one bilinear lookup.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

use pushbench_planar::geometry::{Point, dist};
use pushbench_planar::polygon::{centroid, closest_on_segment, point_in_polygon, signed_area};
use pushbench_sim::spec::TaskSpec;

use crate::ControlError;

/// Raster cell size, px: fine enough that bilinear lookups of the distance are exact to
/// about 0.05 px away from corners.
pub const CELL_PX: f64 = 0.5;
/// Distances are computed this far around the polygon (and clamped beyond), px: the widest
/// ramp of the coarse fit plus the outline reach.
pub const MARGIN_PX: f64 = 16.0;
/// Largest boundary deviation under a rotation for a shape to count as truly symmetric, px.
pub const SYMMETRY_TOLERANCE_PX: f64 = 0.05;

/// One lookup: distance and depth with their body-frame gradients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemplateSample {
    /// Signed distance to the outline, px (negative inside the material).
    pub sd_px: f64,
    /// Gradient of `sd_px` in the body frame (per px).
    pub grad_sd: [f64; 2],
    /// Depth below the nearest drawn line, px (positive inside, negative outside).
    pub depth_px: f64,
    /// Gradient of `depth_px` in the body frame.
    pub grad_depth: [f64; 2],
}

/// Rotational symmetry of a shape about its area centroid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Symmetry {
    /// Order `k` of the symmetry (the shape maps onto itself when turned by 2π/k); 1 = none.
    pub order: usize,
    /// The best order ≥ 2 and its largest boundary deviation, px (how nearly symmetric the
    /// shape is even when not truly: the O is within 1.7 px of its half-turn).
    pub nearest: (usize, f64),
}

/// A shape template: polygon, drawn lines and the two distance rasters.
#[derive(Debug, Clone)]
pub struct ShapeTemplate {
    /// Outer ring, body frame, px.
    pub exterior: Vec<Point>,
    /// Hole rings, body frame, px.
    pub holes: Vec<Vec<Point>>,
    /// Area, px² (holes subtracted).
    pub area_px2: f64,
    /// Area centroid, body frame, px (the origin for letters, not for the T).
    pub centroid_px: Point,
    /// Body-frame bounding box `[min_x, min_y, max_x, max_y]`, px.
    pub bbox_px: [f64; 4],
    /// Largest distance of the outline from the body origin, px.
    pub radius_px: f64,
    /// Rotational symmetry about the centroid.
    pub symmetry: Symmetry,
    origin: Point,
    nx: usize,
    ny: usize,
    /// `[sd, depth]` per cell, row-major.
    data: Vec<[f32; 2]>,
}

type Segment = [Point; 2];

fn rings_segments(exterior: &[Point], holes: &[Vec<Point>]) -> Vec<Segment> {
    let mut out = Vec::new();
    for ring in std::iter::once(exterior).chain(holes.iter().map(|h| h.as_slice())) {
        for i in 0..ring.len() {
            out.push([ring[i], ring[(i + 1) % ring.len()]]);
        }
    }
    out
}

fn seg_dist(p: Point, s: &Segment) -> f64 {
    dist(p, closest_on_segment(p, s[0], s[1]).0)
}

impl ShapeTemplate {
    /// Builds the template of a polygon with holes; `drawn_lines` are the segments the
    /// renderer outlines (the rings for letters, every piece edge for the T).
    pub fn new(
        exterior: Vec<Point>,
        holes: Vec<Vec<Point>>,
        drawn_lines: &[Segment],
    ) -> Result<ShapeTemplate, ControlError> {
        if exterior.len() < 3 || exterior.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ControlError::Perception(
                "shape template needs a finite exterior of at least 3 vertices".into(),
            ));
        }
        let area =
            signed_area(&exterior).abs() - holes.iter().map(|h| signed_area(h).abs()).sum::<f64>();
        if area <= 1.0 {
            return Err(ControlError::Perception(
                "shape template has no area".into(),
            ));
        }
        let mut bbox = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for v in &exterior {
            bbox = [
                bbox[0].min(v[0]),
                bbox[1].min(v[1]),
                bbox[2].max(v[0]),
                bbox[3].max(v[1]),
            ];
        }
        let radius = exterior
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
            .fold(0.0, f64::max);
        let origin = [bbox[0] - MARGIN_PX, bbox[1] - MARGIN_PX];
        let nx = ((bbox[2] - bbox[0] + 2.0 * MARGIN_PX) / CELL_PX).ceil() as usize + 2;
        let ny = ((bbox[3] - bbox[1] + 2.0 * MARGIN_PX) / CELL_PX).ceil() as usize + 2;
        if nx * ny > 4_000_000 {
            return Err(ControlError::Perception("shape template too large".into()));
        }
        let boundary = rings_segments(&exterior, &holes);
        let dist_b = stamp_distances(&boundary, origin, nx, ny);
        let dist_l = if drawn_lines.is_empty() {
            dist_b.clone()
        } else {
            stamp_distances(drawn_lines, origin, nx, ny)
        };
        let inside = rasterise_inside(&boundary, origin, nx, ny);
        let data = (0..nx * ny)
            .map(|i| {
                if inside[i] {
                    [-dist_b[i] as f32, dist_l[i].min(dist_b[i]) as f32]
                } else {
                    [dist_b[i] as f32, -dist_b[i] as f32]
                }
            })
            .collect();
        let centroid_px = area_centroid(&exterior, &holes);
        let mut t = ShapeTemplate {
            exterior,
            holes,
            area_px2: area,
            centroid_px,
            bbox_px: bbox,
            radius_px: radius,
            symmetry: Symmetry {
                order: 1,
                nearest: (1, f64::INFINITY),
            },
            origin,
            nx,
            ny,
            data,
        };
        t.symmetry = t.find_symmetry();
        Ok(t)
    }

    /// The template of a task specification's shape (cached: every episode of a task shares
    /// it). Errors when the spec withholds the shape (`blind`).
    pub fn from_spec(spec: &TaskSpec) -> Result<Arc<ShapeTemplate>, ControlError> {
        let shape = spec.shape.as_ref().ok_or(ControlError::MissingSpec(
            "the block shape (visibility blind)",
        ))?;
        // The T is drawn as two outlined boxes; letters along their true boundary only.
        let lines: Vec<Segment> = if spec.task == "push-t" {
            shape
                .pieces
                .iter()
                .flat_map(|p| (0..p.len()).map(move |i| [p[i], p[(i + 1) % p.len()]]))
                .collect()
        } else {
            Vec::new()
        };
        cached(&shape.exterior, &shape.holes, &lines)
    }

    /// Bilinear lookup of both fields at body point `b` (px); beyond the raster the point is
    /// far outside: distance [`MARGIN_PX`], no gradient.
    #[inline]
    pub fn sample(&self, b: Point) -> TemplateSample {
        let fx = (b[0] - self.origin[0]) / CELL_PX;
        let fy = (b[1] - self.origin[1]) / CELL_PX;
        if !(fx >= 0.0 && fy >= 0.0 && fx < (self.nx - 1) as f64 && fy < (self.ny - 1) as f64) {
            return TemplateSample {
                sd_px: MARGIN_PX,
                grad_sd: [0.0, 0.0],
                depth_px: -MARGIN_PX,
                grad_depth: [0.0, 0.0],
            };
        }
        let (ix, iy) = (fx as usize, fy as usize);
        let (tx, ty) = (fx - ix as f64, fy - iy as f64);
        let i = iy * self.nx + ix;
        let (a, b1, c, d) = (
            self.data[i],
            self.data[i + 1],
            self.data[i + self.nx],
            self.data[i + self.nx + 1],
        );
        let lerp = |k: usize| {
            let (a, b1, c, d) = (a[k] as f64, b1[k] as f64, c[k] as f64, d[k] as f64);
            let top = a + (b1 - a) * tx;
            let bot = c + (d - c) * tx;
            let v = top + (bot - top) * ty;
            let gx = ((b1 - a) * (1.0 - ty) + (d - c) * ty) / CELL_PX;
            let gy = (bot - top) / CELL_PX;
            (v, [gx, gy])
        };
        let (sd, gsd) = lerp(0);
        let (dp, gdp) = lerp(1);
        TemplateSample {
            sd_px: sd,
            grad_sd: gsd,
            depth_px: dp,
            grad_depth: gdp,
        }
    }

    /// Signed distance only (cheaper when no gradient is needed), px.
    #[inline]
    pub fn sd(&self, b: Point) -> f64 {
        self.sample(b).sd_px
    }

    /// Largest boundary deviation of the shape turned by `angle_rad` about its centroid, px:
    /// exact (polygon distances) or from the raster (fast, to about 0.1 px). Stops early
    /// once the deviation exceeds `stop_px`.
    pub fn rotation_deviation(&self, angle_rad: f64, exact: bool, stop_px: f64) -> f64 {
        let (s, c) = angle_rad.sin_cos();
        let o = self.centroid_px;
        let mut worst: f64 = 0.0;
        for seg in rings_segments(&self.exterior, &self.holes) {
            for k in 0..8 {
                let t = k as f64 / 8.0;
                let v = [
                    seg[0][0] + (seg[1][0] - seg[0][0]) * t - o[0],
                    seg[0][1] + (seg[1][1] - seg[0][1]) * t - o[1],
                ];
                let r = [c * v[0] - s * v[1] + o[0], s * v[0] + c * v[1] + o[1]];
                let d = if exact {
                    exact_sd(&self.exterior, &self.holes, r).abs()
                } else {
                    self.sd(r).abs()
                };
                worst = worst.max(d);
                if worst > stop_px {
                    return worst;
                }
            }
        }
        worst
    }

    fn find_symmetry(&self) -> Symmetry {
        let mut nearest = (1, f64::INFINITY);
        let mut order = 1;
        for k in 2..=6usize {
            let angle = 2.0 * std::f64::consts::PI / k as f64;
            let dev = self.rotation_deviation(angle, false, f64::INFINITY);
            if dev < nearest.1 {
                nearest = (k, dev);
            }
            if dev < 0.5
                && self.rotation_deviation(angle, true, SYMMETRY_TOLERANCE_PX)
                    < SYMMETRY_TOLERANCE_PX
            {
                order = k;
            }
        }
        Symmetry { order, nearest }
    }

    /// The pose equivalent to `pose` under the shape's true symmetry that is closest in angle
    /// to `reference_rad` (the identity for asymmetric shapes). Turning about the centroid
    /// moves the body origin when the origin is not the centroid.
    pub fn nearest_equivalent(&self, pose: [f64; 3], reference_rad: f64) -> [f64; 3] {
        self.equivalent_under(pose, reference_rad, self.symmetry.order)
    }

    /// As [`ShapeTemplate::nearest_equivalent`] for a given symmetry order `k` (e.g. the
    /// near-symmetry of an O when the data cannot tell its half-turns apart).
    pub fn equivalent_under(&self, pose: [f64; 3], reference_rad: f64, k: usize) -> [f64; 3] {
        if k < 2 {
            return pose;
        }
        let step = 2.0 * std::f64::consts::PI / k as f64;
        let mut best = pose;
        let mut best_d = f64::INFINITY;
        for i in 0..k {
            let cand = turn_about_centroid(pose, self.centroid_px, step * i as f64);
            let d = angle_diff(cand[2], reference_rad).abs();
            if d < best_d {
                best_d = d;
                best = cand;
            }
        }
        best
    }
}

/// `pose` turned by `delta_rad` about the body point `c` (which stays fixed in the world).
pub fn turn_about_centroid(pose: [f64; 3], c: Point, delta_rad: f64) -> [f64; 3] {
    let (s, co) = pose[2].sin_cos();
    let cw = [
        pose[0] + co * c[0] - s * c[1],
        pose[1] + s * c[0] + co * c[1],
    ];
    let th = pose[2] + delta_rad;
    let (s2, c2) = th.sin_cos();
    [
        cw[0] - (c2 * c[0] - s2 * c[1]),
        cw[1] - (s2 * c[0] + c2 * c[1]),
        th,
    ]
}

/// The rigid motion `a ∘ b` (first `b`, then `a`) of two poses `[x px, y px, θ rad]`.
pub fn compose(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    let (s, c) = a[2].sin_cos();
    [
        a[0] + c * b[0] - s * b[1],
        a[1] + s * b[0] + c * b[1],
        a[2] + b[2],
    ]
}

/// The inverse rigid motion of a pose.
pub fn invert(a: [f64; 3]) -> [f64; 3] {
    let (s, c) = a[2].sin_cos();
    [-(c * a[0] + s * a[1]), s * a[0] - c * a[1], -a[2]]
}

/// `a − b` wrapped to (−π, π], rad.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    let d = (a - b).rem_euclid(tau);
    if d > std::f64::consts::PI { d - tau } else { d }
}

fn area_centroid(exterior: &[Point], holes: &[Vec<Point>]) -> Point {
    let ae = signed_area(exterior).abs();
    let ce = centroid(exterior);
    let (mut sx, mut sy, mut a) = (ce[0] * ae, ce[1] * ae, ae);
    for h in holes {
        let ah = signed_area(h).abs();
        let ch = centroid(h);
        sx -= ch[0] * ah;
        sy -= ch[1] * ah;
        a -= ah;
    }
    [sx / a, sy / a]
}

/// Exact signed distance to a polygon with holes (slow; for checks and symmetry), px.
pub fn exact_sd(exterior: &[Point], holes: &[Vec<Point>], p: Point) -> f64 {
    let d = rings_segments(exterior, holes)
        .iter()
        .map(|s| seg_dist(p, s))
        .fold(f64::INFINITY, f64::min);
    if point_in_polygon(p, exterior, holes) {
        -d
    } else {
        d
    }
}

/// Per-cell distance to the nearest segment, clamped at [`MARGIN_PX`]: each segment only
/// visits the cells within the margin of it.
fn stamp_distances(segs: &[Segment], origin: Point, nx: usize, ny: usize) -> Vec<f64> {
    let mut d = vec![MARGIN_PX; nx * ny];
    for s in segs {
        let lo = [
            s[0][0].min(s[1][0]) - MARGIN_PX,
            s[0][1].min(s[1][1]) - MARGIN_PX,
        ];
        let hi = [
            s[0][0].max(s[1][0]) + MARGIN_PX,
            s[0][1].max(s[1][1]) + MARGIN_PX,
        ];
        let x0 = (((lo[0] - origin[0]) / CELL_PX).floor().max(0.0)) as usize;
        let y0 = (((lo[1] - origin[1]) / CELL_PX).floor().max(0.0)) as usize;
        let x1 = ((((hi[0] - origin[0]) / CELL_PX).ceil()) as usize).min(nx - 1);
        let y1 = ((((hi[1] - origin[1]) / CELL_PX).ceil()) as usize).min(ny - 1);
        for iy in y0..=y1 {
            let py = origin[1] + iy as f64 * CELL_PX;
            for ix in x0..=x1 {
                let p = [origin[0] + ix as f64 * CELL_PX, py];
                let v = seg_dist(p, s);
                let c = &mut d[iy * nx + ix];
                if v < *c {
                    *c = v;
                }
            }
        }
    }
    d
}

/// Even-odd inside test for every cell centre, one scanline per raster row.
fn rasterise_inside(segs: &[Segment], origin: Point, nx: usize, ny: usize) -> Vec<bool> {
    let mut inside = vec![false; nx * ny];
    let mut xs: Vec<f64> = Vec::new();
    for iy in 0..ny {
        let y = origin[1] + iy as f64 * CELL_PX;
        xs.clear();
        for s in segs {
            let (a, b) = (s[0], s[1]);
            if (a[1] > y) != (b[1] > y) {
                xs.push(a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
            }
        }
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let from = ((pair[0] - origin[0]) / CELL_PX).ceil().max(0.0) as usize;
            let to = ((pair[1] - origin[0]) / CELL_PX).floor();
            if to < 0.0 {
                continue;
            }
            let to = (to as usize).min(nx - 1);
            for ix in from..=to {
                inside[iy * nx + ix] = true;
            }
        }
    }
    inside
}

type Cache = Mutex<HashMap<u64, Arc<ShapeTemplate>>>;

fn cached(
    exterior: &[Point],
    holes: &[Vec<Point>],
    lines: &[Segment],
) -> Result<Arc<ShapeTemplate>, ControlError> {
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for v in exterior {
        v[0].to_bits().hash(&mut h);
        v[1].to_bits().hash(&mut h);
    }
    for ring in holes {
        ring.len().hash(&mut h);
        for v in ring {
            v[0].to_bits().hash(&mut h);
            v[1].to_bits().hash(&mut h);
        }
    }
    for s in lines {
        for v in s {
            v[0].to_bits().hash(&mut h);
            v[1].to_bits().hash(&mut h);
        }
    }
    let key = h.finish();
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(t) = cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
        return Ok(t);
    }
    let t = Arc::new(ShapeTemplate::new(
        exterior.to_vec(),
        holes.to_vec(),
        lines,
    )?);
    if let Ok(mut c) = cache.lock() {
        c.insert(key, t.clone());
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_sim::env::Task;
    use pushbench_sim::spec::Visibility;

    #[test]
    fn raster_matches_exact_distance() {
        let spec = TaskSpec::for_task(Task::Alphabet('B'), Visibility::Full).unwrap();
        let t = ShapeTemplate::from_spec(&spec).unwrap();
        for i in 0..200 {
            let p = [
                -50.0 + (i as f64 * 7.31) % 100.0,
                -70.0 + (i as f64 * 3.77) % 140.0,
            ];
            let exact = exact_sd(&t.exterior, &t.holes, p);
            if exact.abs() < MARGIN_PX - 1.0 {
                assert!(
                    (t.sd(p) - exact).abs() < 0.3,
                    "{p:?}: {} vs {exact}",
                    t.sd(p)
                );
            }
        }
    }

    #[test]
    fn symmetry_of_letters() {
        for (ch, order) in [('I', 2), ('N', 2), ('O', 1), ('A', 1), ('H', 1)] {
            let spec = TaskSpec::for_task(Task::Alphabet(ch), Visibility::Full).unwrap();
            let t = ShapeTemplate::from_spec(&spec).unwrap();
            assert_eq!(t.symmetry.order, order, "{ch}: {:?}", t.symmetry);
        }
        let spec = TaskSpec::for_task(Task::PushT, Visibility::Full).unwrap();
        assert_eq!(ShapeTemplate::from_spec(&spec).unwrap().symmetry.order, 1);
    }

    #[test]
    fn pose_algebra() {
        let a = [3.0, -2.0, 0.7];
        let b = [10.0, 5.0, -1.9];
        let id = compose(a, invert(a));
        assert!(id.iter().all(|v| v.abs() < 1e-12), "{id:?}");
        let ab = compose(a, b);
        let p = [1.5, 2.5];
        let direct = crate::perception::fit::to_world(ab, p);
        let nested = crate::perception::fit::to_world(a, crate::perception::fit::to_world(b, p));
        assert!((direct[0] - nested[0]).abs() < 1e-12 && (direct[1] - nested[1]).abs() < 1e-12);
    }

    #[test]
    fn turning_about_the_centroid_keeps_it() {
        let p = turn_about_centroid([10.0, 20.0, 0.3], [0.0, 45.0], 1.0);
        let q = turn_about_centroid(p, [0.0, 45.0], -1.0);
        assert!((q[0] - 10.0).abs() < 1e-9 && (q[1] - 20.0).abs() < 1e-9);
    }
}
