//! Polygons from fraction images: marching squares, straight-edged outlines from staircase
//! contours, and nesting rings into regions. Used by shape recovery; simplification and
//! convex pieces are `pushbench_planar::polygon`'s (the letters' own).

use pushbench_planar::geometry::{Point, dist};
use pushbench_planar::polygon::{
    douglas_peucker_anchored, point_in_ring, signed_area, simplify_ring,
};

/// Closed iso-contours of `field` (row-major, `w × h`, pixel centres at integer coordinates)
/// at `level`, in image coordinates. The field is treated as below `level` outside the image,
/// so every contour closes. Saddles are resolved by the cell's mean. Crossings are placed by
/// linear interpolation.
pub fn iso_contours(field: &[f32], w: usize, h: usize, level: f32) -> Vec<Vec<Point>> {
    contours(field, w, h, level, None)
}

/// Inverse of the tent-kernel CDF of half width `h` (see [`super::palette::ramp`]).
fn inverse_ramp(p: f64, h: f64) -> f64 {
    let p = p.clamp(0.0, 1.0);
    if p <= 0.5 {
        -h + h * (2.0 * p).sqrt()
    } else {
        h - h * (2.0 * (1.0 - p)).sqrt()
    }
}

/// Iso-0.5 contours of a painted-fraction image sampled every `pitch_px` world px, with
/// crossings placed as the resize made them: a mixed pixel (a fraction strictly inside the
/// unit interval) has its edge within the resize's tent (half width `ramp_px`) of its sample point, at
/// the offset its fraction says; between two pure pixels the edge is anywhere in the gap and
/// goes half way. Linear interpolation over the 5-px gap of a 96-px frame would misplace
/// every edge that a mixed pixel pins down.
pub fn fraction_contours(
    field: &[f32],
    w: usize,
    h: usize,
    pitch_px: f64,
    ramp_px: f64,
) -> Vec<Vec<Point>> {
    contours(field, w, h, 0.5, Some((pitch_px, ramp_px)))
}

fn contours(
    field: &[f32],
    w: usize,
    h: usize,
    level: f32,
    tent: Option<(f64, f64)>,
) -> Vec<Vec<Point>> {
    // Padded accessor: one ring of outside cells around the image.
    let at = |x: isize, y: isize| -> f32 {
        if x < 0 || y < 0 || x >= w as isize || y >= h as isize {
            f32::NEG_INFINITY
        } else {
            field[y as usize * w + x as usize]
        }
    };
    // Edge keys: (x, y, 0) the horizontal edge from (x, y) to (x+1, y); (x, y, 1) vertical.
    let key = |x: isize, y: isize, v: u8| -> (isize, isize, u8) { (x, y, v) };
    let point = |k: (isize, isize, u8)| -> Point {
        let (x, y, v) = k;
        let (a, b, p0, p1) = if v == 0 {
            (
                at(x, y),
                at(x + 1, y),
                [x as f64, y as f64],
                [x as f64 + 1.0, y as f64],
            )
        } else {
            (
                at(x, y),
                at(x, y + 1),
                [x as f64, y as f64],
                [x as f64, y as f64 + 1.0],
            )
        };
        let t = if let (Some((pitch, hw)), true) = (tent, a.is_finite() && b.is_finite()) {
            // Distance along the edge from the first sample, in grid steps.
            let (fa, fb) = (f64::from(a), f64::from(b));
            let mixed = |f: f64| f > 0.01 && f < 0.99;
            let mut est = Vec::with_capacity(2);
            if fa > fb {
                if mixed(fa) {
                    est.push(inverse_ramp(fa, hw) / pitch);
                }
                if mixed(fb) {
                    est.push(1.0 + inverse_ramp(fb, hw) / pitch);
                }
            } else {
                if mixed(fa) {
                    est.push(-inverse_ramp(fa, hw) / pitch);
                }
                if mixed(fb) {
                    est.push(1.0 - inverse_ramp(fb, hw) / pitch);
                }
            }
            if est.is_empty() {
                0.5
            } else {
                (est.iter().sum::<f64>() / est.len() as f64).clamp(0.0, 1.0)
            }
        } else if a.is_finite() && b.is_finite() && (b - a).abs() > 1e-9 {
            f64::from((level - a) / (b - a)).clamp(0.0, 1.0)
        } else if a.is_finite() {
            // Toward the outside border: put the crossing half way.
            0.5
        } else {
            0.5
        };
        [p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])]
    };
    let mut segs: Vec<[(isize, isize, u8); 2]> = Vec::new();
    for y in -1..h as isize {
        for x in -1..w as isize {
            let tl = at(x, y) > level;
            let tr = at(x + 1, y) > level;
            let br = at(x + 1, y + 1) > level;
            let bl = at(x, y + 1) > level;
            let top = key(x, y, 0);
            let bottom = key(x, y + 1, 0);
            let left = key(x, y, 1);
            let right = key(x + 1, y, 1);
            let case = (tl as u8) | (tr as u8) << 1 | (br as u8) << 2 | (bl as u8) << 3;
            match case {
                0 | 15 => {}
                1 | 14 => segs.push([left, top]),
                2 | 13 => segs.push([top, right]),
                3 | 12 => segs.push([left, right]),
                4 | 11 => segs.push([right, bottom]),
                6 | 9 => segs.push([top, bottom]),
                7 | 8 => segs.push([left, bottom]),
                5 | 10 => {
                    let vals = [at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1)];
                    let mean = if vals.iter().all(|v| v.is_finite()) {
                        vals.iter().sum::<f32>() / 4.0
                    } else {
                        f32::NEG_INFINITY
                    };
                    let centre_in = mean > level;
                    // case 5: tl and br inside.
                    if (case == 5) == centre_in {
                        segs.push([left, bottom]);
                        segs.push([top, right]);
                    } else {
                        segs.push([left, top]);
                        segs.push([right, bottom]);
                    }
                }
                _ => {}
            }
        }
    }
    // Link segments that share an edge crossing into rings.
    let mut by_edge: std::collections::HashMap<(isize, isize, u8), Vec<usize>> =
        std::collections::HashMap::new();
    for (i, s) in segs.iter().enumerate() {
        by_edge.entry(s[0]).or_default().push(i);
        by_edge.entry(s[1]).or_default().push(i);
    }
    let mut used = vec![false; segs.len()];
    let mut rings = Vec::new();
    for start in 0..segs.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let first = segs[start][0];
        let mut cur = segs[start][1];
        let mut ring = vec![point(first)];
        let mut guard = 0;
        while cur != first && guard < segs.len() + 2 {
            guard += 1;
            ring.push(point(cur));
            let next = by_edge
                .get(&cur)
                .and_then(|v| v.iter().copied().find(|&j| !used[j]));
            let Some(j) = next else { break };
            used[j] = true;
            cur = if segs[j][0] == cur {
                segs[j][1]
            } else {
                segs[j][0]
            };
        }
        if ring.len() >= 3 {
            rings.push(ring);
        }
    }
    rings
}

/// Total-least-squares line through points: (centroid, unit direction).
fn fit_line(points: &[Point]) -> (Point, Point) {
    let n = points.len().max(1) as f64;
    let c = [
        points.iter().map(|p| p[0]).sum::<f64>() / n,
        points.iter().map(|p| p[1]).sum::<f64>() / n,
    ];
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let d = [p[0] - c[0], p[1] - c[1]];
        sxx += d[0] * d[0];
        sxy += d[0] * d[1];
        syy += d[1] * d[1];
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    (c, [angle.cos(), angle.sin()])
}

/// A staircase-free polygon from a fine contour: Douglas–Peucker at `tol` between the
/// contour's two mutually farthest vertices picks the corners ([`douglas_peucker_anchored`]:
/// the farthest pair are true corners, where the leftmost vertex of a chamfered corner need
/// not be), then every edge is replaced by the least-squares line
/// through the contour points it stands for and the corners become the intersections of
/// neighbouring lines.
///
/// Why: a contour of a 96-px frame zigzags along slanted edges (pure pixels leave the edge
/// anywhere in a 5-px gap); plain simplification keeps the zigzag's extremes, the line fit
/// averages them out.
pub fn regularize_ring(ring: &[Point], tol: f64) -> Vec<Point> {
    let n = ring.len();
    if n < 6 {
        return ring.to_vec();
    }
    // The vertex farthest from the first one, and the vertex farthest from that.
    let farthest_from = |a: usize| {
        (0..n)
            .filter(|&i| i != a)
            .max_by(|&i, &j| dist(ring[i], ring[a]).total_cmp(&dist(ring[j], ring[a])))
            .unwrap_or(a)
    };
    let start = farthest_from(0);
    let far = farthest_from(start);
    let keep = douglas_peucker_anchored(ring, start, far, tol);
    // Corners in ring order from `start`.
    let idx: Vec<usize> = (0..n)
        .map(|k| (start + k) % n)
        .filter(|&i| keep[i])
        .collect();
    let m = idx.len();
    if m < 3 {
        return simplify_ring(ring, tol);
    }
    // The contour points from corner k to corner k + 1 (cyclic, both ends included).
    let run = |k: usize| -> Vec<Point> {
        let (a, b) = (idx[k], idx[(k + 1) % m]);
        let len = (b + n - a) % n;
        (0..=len).map(|j| ring[(a + j) % n]).collect()
    };
    let lines: Vec<(Point, Point)> = (0..m).map(|k| fit_line(&run(k))).collect();
    let mut out = Vec::with_capacity(m);
    for k in 0..m {
        let corner = ring[idx[k]];
        let (p1, d1) = lines[(k + m - 1) % m];
        let (p2, d2) = lines[k];
        let det = d1[0] * d2[1] - d1[1] * d2[0];
        let v = if det.abs() > 0.15 {
            let t = ((p2[0] - p1[0]) * d2[1] - (p2[1] - p1[1]) * d2[0]) / det;
            let x = [p1[0] + t * d1[0], p1[1] + t * d1[1]];
            if dist(x, corner) < 3.0 * tol {
                x
            } else {
                corner
            }
        } else {
            // Nearly collinear neighbours: the corner projected onto the mean line.
            let t = (corner[0] - p2[0]) * d2[0] + (corner[1] - p2[1]) * d2[1];
            [p2[0] + t * d2[0], p2[1] + t * d2[1]]
        };
        out.push(v);
    }
    out
}

/// The largest ring as the exterior and the rings inside it (above `min_area`) as holes.
pub fn nest(rings: Vec<Vec<Point>>, min_area: f64) -> Option<(Vec<Point>, Vec<Vec<Point>>)> {
    let mut rings: Vec<(f64, Vec<Point>)> = rings
        .into_iter()
        .map(|r| (signed_area(&r).abs(), r))
        .filter(|(a, _)| *a >= min_area)
        .collect();
    rings.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut it = rings.into_iter();
    let (_, exterior) = it.next()?;
    let holes = it
        .filter(|(_, r)| point_in_ring(r[0], &exterior))
        .map(|(_, r)| r)
        .collect();
    Some((exterior, holes))
}

/// Every outer ring (not inside another) with the rings directly inside it as holes, for
/// regions in several pieces (a goal cut into fragments by the block lying on it).
pub fn nest_all(rings: Vec<Vec<Point>>, min_area: f64) -> Vec<(Vec<Point>, Vec<Vec<Point>>)> {
    let rings: Vec<(f64, Vec<Point>)> = rings
        .into_iter()
        .map(|r| (signed_area(&r).abs(), r))
        .filter(|(a, _)| *a >= min_area)
        .collect();
    // Depth = how many other rings contain this one: even = outer, odd = hole.
    let depth: Vec<usize> = rings
        .iter()
        .enumerate()
        .map(|(i, (_, r))| {
            rings
                .iter()
                .enumerate()
                .filter(|(j, (a, o))| *j != i && *a > rings[i].0 && point_in_ring(r[0], o))
                .count()
        })
        .collect();
    let mut out: Vec<(Vec<Point>, Vec<Vec<Point>>)> = Vec::new();
    let mut outer_idx = Vec::new();
    for (i, (_, r)) in rings.iter().enumerate() {
        if depth[i].is_multiple_of(2) {
            outer_idx.push(i);
            out.push((r.clone(), Vec::new()));
        }
    }
    for (i, (_, r)) in rings.iter().enumerate() {
        if !depth[i].is_multiple_of(2) {
            // The smallest outer ring containing it.
            if let Some(k) = outer_idx
                .iter()
                .enumerate()
                .filter(|(_, o)| point_in_ring(r[0], &rings[**o].1))
                .min_by(|a, b| rings[*a.1].0.total_cmp(&rings[*b.1].0))
                .map(|(k, _)| k)
            {
                out[k].1.push(r.clone());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_of_a_square_blob() {
        let (w, h) = (10, 10);
        let mut f = vec![0f32; w * h];
        for y in 3..7 {
            for x in 2..8 {
                f[y * w + x] = 1.0;
            }
        }
        let rings = iso_contours(&f, w, h, 0.5);
        assert_eq!(rings.len(), 1);
        let a = signed_area(&rings[0]).abs();
        // 6×4 pixels, the contour runs half way between pixel centres: (6)·(4) − corners.
        assert!((a - 23.5).abs() < 1.0, "{a}");
    }

    #[test]
    fn regularizes_a_staircase_square() {
        // A 40 × 40 square whose top edge zigzags by ±0.5 px.
        let mut ring: Vec<Point> = (0..=40)
            .map(|i| [i as f64, if i % 2 == 0 { 0.0 } else { 0.5 }])
            .collect();
        ring.extend((1..=40).map(|i| [40.0, i as f64]));
        ring.extend((1..40).map(|i| [40.0 - i as f64, 40.0]));
        ring.extend((0..40).map(|i| [0.0, 40.0 - i as f64]));
        let out = regularize_ring(&ring, 1.0);
        assert_eq!(out.len(), 4, "{out:?}");
        let area = signed_area(&out).abs();
        assert!((area - 40.0 * 39.75).abs() < 15.0, "{area}");
    }
}
