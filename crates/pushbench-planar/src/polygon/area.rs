//! Area measures of polygons (vertex lists without a repeated closing vertex), px.
//!
//! Signed areas follow the shoelace formula, so a polygon listed counter-clockwise in a y-up
//! frame has positive area; in the y-down screen frame the same list appears clockwise.

use super::ring::edges;
use crate::geometry::Point;

/// Signed area (shoelace formula), px².
pub fn signed_area(poly: &[Point]) -> f64 {
    let twice = edges(poly).fold(0.0, |acc, ([x0, y0], [x1, y1])| acc + (x0 * y1 - x1 * y0));
    0.5 * twice
}

/// Area centroid of a simple polygon (either winding), px.
pub fn centroid(poly: &[Point]) -> Point {
    let (mut cx, mut cy, mut twice) = (0.0, 0.0, 0.0);
    for ([x0, y0], [x1, y1]) in edges(poly) {
        let cross = x0 * y1 - x1 * y0;
        twice += cross;
        cx += (x0 + x1) * cross;
        cy += (y0 + y1) * cross;
    }
    [cx / (3.0 * twice), cy / (3.0 * twice)]
}

/// Second moment of area about the origin, ∫(x² + y²) dA, of a simple polygon, px⁴.
///
/// Sign-corrected so that either winding gives a positive value; multiply by the density
/// (mass / area) to get the moment of inertia about the origin.
pub fn polar_second_moment(poly: &[Point]) -> f64 {
    let mut acc = 0.0;
    for ([x0, y0], [x1, y1]) in edges(poly) {
        let cross = x0 * y1 - x1 * y0;
        acc += cross * (x0 * x0 + x0 * x1 + x1 * x1 + y0 * y0 + y0 * y1 + y1 * y1);
    }
    let value = acc / 12.0;
    if signed_area(poly) < 0.0 {
        -value
    } else {
        value
    }
}

/// Area of a polygon with holes, px² (absolute ring areas, holes subtracted).
pub fn area_with_holes(exterior: &[Point], holes: &[Vec<Point>]) -> f64 {
    signed_area(exterior).abs() - holes.iter().map(|h| signed_area(h).abs()).sum::<f64>()
}

/// Area centroid of a polygon with holes, px.
pub fn centroid_with_holes(exterior: &[Point], holes: &[Vec<Point>]) -> Point {
    let a = signed_area(exterior).abs();
    let c = centroid(exterior);
    let (mut sx, mut sy, mut total) = (a * c[0], a * c[1], a);
    for h in holes {
        let ah = signed_area(h).abs();
        let ch = centroid(h);
        sx -= ah * ch[0];
        sy -= ah * ch[1];
        total -= ah;
    }
    [sx / total, sy / total]
}

/// ∫(x² + y²) dA about the origin of a polygon with holes, by boundary integrals, px⁴.
pub fn polar_moment_with_holes(exterior: &[Point], holes: &[Vec<Point>]) -> f64 {
    polar_second_moment(exterior) - holes.iter().map(|h| polar_second_moment(h)).sum::<f64>()
}

/// Axis-aligned bounding box `[min_x, min_y, max_x, max_y]`, px.
pub fn bounds(poly: &[Point]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in poly {
        b[0] = b[0].min(p[0]);
        b[1] = b[1].min(p[1]);
        b[2] = b[2].max(p[0]);
        b[3] = b[3].max(p[1]);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_area_centroid_moment() {
        let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        assert_eq!(signed_area(&sq), 4.0);
        assert_eq!(centroid(&sq), [1.0, 1.0]);
        // ∫(x²+y²) over [0,2]² = 2·(8/3·2) = 32/3.
        assert!((polar_second_moment(&sq) - 32.0 / 3.0).abs() < 1e-12);
        let rev: Vec<_> = sq.iter().rev().copied().collect();
        assert!((polar_second_moment(&rev) - 32.0 / 3.0).abs() < 1e-12);
        assert_eq!(bounds(&sq), [0.0, 0.0, 2.0, 2.0]);
    }

    #[test]
    fn frame_with_hole() {
        let ext = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]].to_vec();
        let hole = vec![[1.0, 1.0], [1.0, 2.0], [2.0, 2.0], [2.0, 1.0]];
        assert_eq!(area_with_holes(&ext, std::slice::from_ref(&hole)), 15.0);
        let c = centroid_with_holes(&ext, std::slice::from_ref(&hole));
        // (16·2 − 1·1.5) / 15 on both axes.
        assert!((c[0] - 30.5 / 15.0).abs() < 1e-12 && (c[1] - 30.5 / 15.0).abs() < 1e-12);
    }
}
