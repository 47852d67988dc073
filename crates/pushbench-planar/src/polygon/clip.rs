//! Intersection of convex polygons: what exact coverage is built from.

use super::area::signed_area;
use crate::geometry::Point;

/// Intersection of two convex polygons (Sutherland–Hodgman), either winding.
///
/// Returns an empty list when they do not overlap. Exact up to floating-point rounding,
/// which is what the coverage metric needs (shapely computes the same area).
pub fn clip_convex(subject: &[Point], clip: &[Point]) -> Vec<Point> {
    let mut output = Vec::new();
    clip_convex_into(subject, clip, &mut output, &mut Vec::new());
    output
}

/// [`clip_convex`] into `output` (cleared first), with `scratch` as the second buffer of the
/// clipping passes: no allocation once both have grown to the pieces' size. Same arithmetic,
/// same result.
pub fn clip_convex_into(
    subject: &[Point],
    clip: &[Point],
    output: &mut Vec<Point>,
    scratch: &mut Vec<Point>,
) {
    output.clear();
    let n = clip.len();
    if n < 3 || subject.len() < 3 {
        return;
    }
    output.extend_from_slice(subject);
    let orientation = if signed_area(clip) >= 0.0 { 1.0 } else { -1.0 };
    let (mut input, mut out) = (scratch, output);
    // `out` holds the current polygon; the passes alternate between the two buffers, and
    // an odd number of passes leaves the result in `scratch`, copied back at the end.
    let mut swapped = false;
    for i in 0..n {
        if out.is_empty() {
            break;
        }
        let a = clip[i];
        let b = clip[(i + 1) % n];
        let side = |p: &Point| {
            orientation * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]))
        };
        std::mem::swap(&mut input, &mut out);
        swapped = !swapped;
        out.clear();
        let m = input.len();
        for j in 0..m {
            let p = input[j];
            let q = input[(j + 1) % m];
            let sp = side(&p);
            let sq = side(&q);
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
    }
    if swapped {
        // `out` is the caller's `scratch`; `input` is the caller's `output`.
        input.clear();
        input.extend_from_slice(out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_overlapping_squares() {
        let a = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let b = [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]];
        assert!((signed_area(&clip_convex(&a, &b)).abs() - 1.0).abs() < 1e-12);
        let far = [[5.0, 5.0], [6.0, 5.0], [6.0, 6.0]];
        assert!(signed_area(&clip_convex(&a, &far)).abs() < 1e-12);
    }
}
