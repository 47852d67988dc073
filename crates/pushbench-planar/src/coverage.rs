//! Coverage: the share of the goal footprint that the block covers, exactly.
//!
//! gym_pusht computes `goal.intersection(block).area / goal.area` with shapely over the
//! MultiPolygons of the block's shapes. The pieces of a block have disjoint interiors, so the
//! intersection area is the sum over piece pairs of convex-polygon intersections, which is
//! exact up to rounding (within 1e-12 of shapely on the fixtures) and needs no general
//! polygon boolean operations.

use crate::geometry::Point;
use crate::polygon::{bounds, clip_convex_into, signed_area};

/// Area of the overlap of two sets of convex pieces (each set interior-disjoint), px².
pub fn overlap_area(a: &[Vec<Point>], b: &[Vec<Point>]) -> f64 {
    overlap_area_with(a, b, &mut OverlapScratch::default())
}

/// The buffers [`overlap_area_with`] clips in, kept between calls so that a coverage
/// computed every step allocates nothing once they have grown.
#[derive(Debug, Clone, Default)]
pub struct OverlapScratch {
    bounds: Vec<[f64; 4]>,
    clipped: Vec<Point>,
    pass: Vec<Point>,
}

/// [`overlap_area`] in `scratch`'s buffers: the same arithmetic in the same order, so the
/// same bits.
pub fn overlap_area_with(a: &[Vec<Point>], b: &[Vec<Point>], scratch: &mut OverlapScratch) -> f64 {
    let OverlapScratch {
        bounds: bb,
        clipped,
        pass,
    } = scratch;
    bb.clear();
    bb.extend(b.iter().map(|p| bounds(p)));
    let mut area = 0.0;
    for pa in a {
        let ba = bounds(pa);
        for (pb, bbox) in b.iter().zip(bb.iter()) {
            if ba[0] > bbox[2] || bbox[0] > ba[2] || ba[1] > bbox[3] || bbox[1] > ba[3] {
                continue;
            }
            clip_convex_into(pa, pb, clipped, pass);
            if clipped.len() >= 3 {
                area += signed_area(clipped).abs();
            }
        }
    }
    area
}

/// Total area of interior-disjoint pieces, px².
pub fn pieces_area(pieces: &[Vec<Point>]) -> f64 {
    pieces.iter().map(|p| signed_area(p).abs()).sum()
}

/// Coverage of `goal` by `block`: overlap area over goal area, in [0, 1].
pub fn coverage(block: &[Vec<Point>], goal: &[Vec<Point>]) -> f64 {
    overlap_area(goal, block) / pieces_area(goal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_shifted_square_covers_half() {
        let goal = vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]];
        // The block as two interior-disjoint pieces, shifted right by 1.
        let block = vec![
            vec![[1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 2.0]],
            vec![[2.0, 0.0], [3.0, 0.0], [3.0, 2.0], [2.0, 2.0]],
        ];
        assert!((coverage(&block, &goal) - 0.5).abs() < 1e-15);
        assert_eq!(pieces_area(&block), 4.0);
        assert_eq!(overlap_area(&goal, &goal), 4.0);
    }
}
