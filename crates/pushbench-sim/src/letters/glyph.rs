//! DejaVu Sans glyph outlines as fine polylines in the screen frame (px, y down).
//!
//! The font's quadratic (and, should any appear, cubic) curves are flattened with a proven
//! chord-error bound well below the simplification tolerance, so the polyline is the glyph for
//! all practical purposes and every later step works on straight segments only.

use crate::SimError;
use crate::geometry::Point;
use pushbench_planar::geometry::norm_hypot;
use pushbench_planar::polygon::bounds;
use ttf_parser::{Face, OutlineBuilder};

/// Largest distance allowed between a curve and its flattening chord, px at final size.
pub const FLATTEN_TOLERANCE_PX: f64 = 1e-3;

/// One outline segment in font units (y up), starting where the previous one ended.
#[derive(Debug, Clone, Copy)]
enum Segment {
    Line(Point),
    Quad(Point, Point),
    Cubic(Point, Point, Point),
}

/// A contour as its start point plus segments, font units.
#[derive(Debug, Default)]
struct Contour {
    start: Point,
    segments: Vec<Segment>,
}

/// Collects ttf-parser's outline callbacks into contours.
#[derive(Debug, Default)]
struct Collector {
    contours: Vec<Contour>,
}

impl OutlineBuilder for Collector {
    fn move_to(&mut self, x: f32, y: f32) {
        self.contours.push(Contour {
            start: [f64::from(x), f64::from(y)],
            segments: Vec::new(),
        });
    }

    fn line_to(&mut self, x: f32, y: f32) {
        if let Some(c) = self.contours.last_mut() {
            c.segments.push(Segment::Line([f64::from(x), f64::from(y)]));
        }
    }

    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        if let Some(c) = self.contours.last_mut() {
            c.segments.push(Segment::Quad(
                [f64::from(x1), f64::from(y1)],
                [f64::from(x), f64::from(y)],
            ));
        }
    }

    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        if let Some(c) = self.contours.last_mut() {
            c.segments.push(Segment::Cubic(
                [f64::from(x1), f64::from(y1)],
                [f64::from(x2), f64::from(y2)],
                [f64::from(x), f64::from(y)],
            ));
        }
    }

    fn close(&mut self) {}
}

/// `a - 2b + c`, the (half) second difference that bounds a Bézier's curvature.
fn second_difference(a: Point, b: Point, c: Point) -> Point {
    [a[0] - 2.0 * b[0] + c[0], a[1] - 2.0 * b[1] + c[1]]
}

/// Uniform parameter steps so that the chord error is at most `tol`.
///
/// A chord over a parameter interval of length h deviates from a curve by at most
/// max|B''|·h²/8, so n = ceil(sqrt(max|B''| / (8·tol))) steps suffice.
fn steps(max_second_derivative: f64, tol: f64) -> usize {
    let n = (max_second_derivative / (8.0 * tol)).sqrt().ceil();
    if n.is_finite() && n >= 1.0 {
        n as usize
    } else {
        1
    }
}

/// Flattens one contour to a polyline (font units), without the closing duplicate.
fn flatten(contour: &Contour, tol: f64) -> Vec<Point> {
    let mut out = vec![contour.start];
    let mut p0 = contour.start;
    for seg in &contour.segments {
        match *seg {
            Segment::Line(p) => {
                out.push(p);
                p0 = p;
            }
            Segment::Quad(p1, p2) => {
                // B''(t) = 2·(p0 − 2p1 + p2).
                let n = steps(2.0 * norm_hypot(second_difference(p0, p1, p2)), tol);
                for k in 1..=n {
                    let t = k as f64 / n as f64;
                    let u = 1.0 - t;
                    out.push([
                        u * u * p0[0] + 2.0 * u * t * p1[0] + t * t * p2[0],
                        u * u * p0[1] + 2.0 * u * t * p1[1] + t * t * p2[1],
                    ]);
                }
                p0 = p2;
            }
            Segment::Cubic(p1, p2, p3) => {
                // B''(t) = 6·((1−t)(p0 − 2p1 + p2) + t(p1 − 2p2 + p3)).
                let m = norm_hypot(second_difference(p0, p1, p2))
                    .max(norm_hypot(second_difference(p1, p2, p3)));
                let n = steps(6.0 * m, tol);
                for k in 1..=n {
                    let t = k as f64 / n as f64;
                    let u = 1.0 - t;
                    let (a, b, c, d) = (u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t);
                    out.push([
                        a * p0[0] + b * p1[0] + c * p2[0] + d * p3[0],
                        a * p0[1] + b * p1[1] + c * p2[1] + d * p3[1],
                    ]);
                }
                p0 = p3;
            }
        }
    }
    // Drop the closing duplicate and any repeated points (zero-length segments).
    let mut ring: Vec<Point> = Vec::with_capacity(out.len());
    for p in out {
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

/// The glyph of `ch` in DejaVu Sans (Book) as closed polylines, px, y down.
///
/// Uniformly scaled so that the bounding box of all rings is exactly `height` px tall, with its
/// top-left corner at (0, 0). Ring orientation is whatever the font gives (after the flip).
pub(crate) fn glyph_rings(ch: char, height: f64) -> Result<Vec<Vec<Point>>, SimError> {
    let face = Face::parse(dejavu::sans::regular(), 0)
        .map_err(|e| SimError::Geometry(format!("cannot parse DejaVu Sans: {e}")))?;
    let id = face
        .glyph_index(ch)
        .ok_or_else(|| SimError::Geometry(format!("DejaVu Sans has no glyph for {ch:?}")))?;
    let mut collector = Collector::default();
    face.outline_glyph(id, &mut collector)
        .ok_or_else(|| SimError::Geometry(format!("glyph {ch:?} has no outline")))?;
    // The curves pass through their on-curve end points, so the on-curve bounding box is no
    // taller than the glyph: its height gives an upper bound of the final scale, hence a
    // font-unit tolerance that is safe at final size.
    let on_curve: Vec<Point> = collector
        .contours
        .iter()
        .flat_map(|c| {
            std::iter::once(c.start).chain(c.segments.iter().map(|s| match *s {
                Segment::Line(p) | Segment::Quad(_, p) | Segment::Cubic(_, _, p) => p,
            }))
        })
        .collect();
    let b = bounds(&on_curve);
    if b[3] - b[1] <= 0.0 || !b[3].is_finite() || !b[1].is_finite() {
        return Err(SimError::Geometry(format!("glyph {ch:?} is empty")));
    }
    let max_scale = height / (b[3] - b[1]);
    let tol = FLATTEN_TOLERANCE_PX / max_scale;
    let rings: Vec<Vec<Point>> = collector
        .contours
        .iter()
        .map(|c| flatten(c, tol))
        .filter(|r| r.len() >= 3)
        .collect();
    let all: Vec<Point> = rings.iter().flatten().copied().collect();
    let b = bounds(&all);
    let scale = height / (b[3] - b[1]);
    // Screen frame: x right, y down; the top of the glyph (largest font y) goes to y = 0.
    Ok(rings
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|[x, y]| [(x - b[0]) * scale, (b[3] - y) * scale])
                .collect()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn distance_to_ring(p: Point, ring: &[Point]) -> f64 {
        let n = ring.len();
        (0..n)
            .map(|i| pushbench_planar::polygon::segment_distance(p, ring[i], ring[(i + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    }

    /// Dense samples of every curve lie within the flattening tolerance of the polyline.
    #[test]
    fn flattening_meets_its_tolerance() {
        let face = Face::parse(dejavu::sans::regular(), 0).unwrap();
        for ch in ['O', 'S', 'Q', 'J'] {
            let mut c = Collector::default();
            face.outline_glyph(face.glyph_index(ch).unwrap(), &mut c)
                .unwrap();
            let tol = 0.05; // font units
            for contour in &c.contours {
                let ring = flatten(contour, tol);
                let mut p0 = contour.start;
                for seg in &contour.segments {
                    if let Segment::Quad(p1, p2) = *seg {
                        for k in 0..=256 {
                            let t = f64::from(k) / 256.0;
                            let u = 1.0 - t;
                            let p = [
                                u * u * p0[0] + 2.0 * u * t * p1[0] + t * t * p2[0],
                                u * u * p0[1] + 2.0 * u * t * p1[1] + t * t * p2[1],
                            ];
                            assert!(distance_to_ring(p, &ring) <= tol * (1.0 + 1e-9), "{ch}");
                        }
                    }
                    p0 = match *seg {
                        Segment::Line(p) | Segment::Quad(_, p) | Segment::Cubic(_, _, p) => p,
                    };
                }
            }
        }
    }

    #[test]
    fn rings_are_scaled_and_flipped() {
        let rings = glyph_rings('L', 140.0).unwrap();
        let all: Vec<Point> = rings.iter().flatten().copied().collect();
        let b = bounds(&all);
        assert_eq!([b[0], b[1]], [0.0, 0.0]);
        assert!((b[3] - 140.0).abs() < 1e-12);
        // The foot of the L is at the bottom: the widest row of vertices has the largest y.
        let bottom: Vec<Point> = all.iter().copied().filter(|p| p[1] > 139.0).collect();
        assert!(bounds(&bottom)[2] - bounds(&bottom)[0] > 0.9 * b[2]);
    }
}
