//! Convex hull of a point set.

use super::segment::orient;
use crate::geometry::{Point, cmp_xy};

/// Convex hull by Andrew's monotone chain, px: positive signed area, no repeated or collinear
/// vertices, starting at the lowest-x (then lowest-y) point. Fewer than three distinct points
/// come back deduplicated and sorted.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points.to_vec();
    pts.sort_by(cmp_xy);
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<Point> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && orient(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<Point> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && orient(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::signed_area;

    #[test]
    fn hull_of_a_tee_and_degenerate_sets() {
        // An arrow: its two notch vertices and the repeated tip are not on the hull.
        let arrow = [
            [0.0, -20.0],
            [40.0, 0.0],
            [0.0, 20.0],
            [10.0, 0.0],
            [40.0, 0.0],
            [-5.0, 0.0],
        ];
        let h = convex_hull(&arrow);
        assert_eq!(h, vec![[-5.0, 0.0], [0.0, -20.0], [40.0, 0.0], [0.0, 20.0]]);
        assert!(signed_area(&h) > 0.0);
        // Collinear and repeated points collapse.
        let line = convex_hull(&[[2.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]);
        assert_eq!(line, vec![[0.0, 0.0], [2.0, 0.0]]);
    }
}
