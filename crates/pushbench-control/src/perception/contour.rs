//! Polygons from fraction images and back: marching squares, Douglas–Peucker, nesting, and
//! an ear-clipping triangulation for convex pieces. Used by shape recovery.

use pushbench_sim::geometry::{Point, signed_area};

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

/// Perpendicular distance of `p` from the line through `a` and `b`.
fn line_dist(p: Point, a: Point, b: Point) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l = d[0].hypot(d[1]);
    if l < 1e-12 {
        return (p[0] - a[0]).hypot(p[1] - a[1]);
    }
    ((p[0] - a[0]) * d[1] - (p[1] - a[1]) * d[0]).abs() / l
}

fn dp(points: &[Point], tol: f64, out: &mut Vec<Point>) {
    let n = points.len();
    if n < 3 {
        out.extend_from_slice(&points[..n.saturating_sub(1)]);
        return;
    }
    let (a, b) = (points[0], points[n - 1]);
    let (mut worst, mut at) = (0.0, 0);
    for (i, &p) in points.iter().enumerate().take(n - 1).skip(1) {
        let d = line_dist(p, a, b);
        if d > worst {
            worst = d;
            at = i;
        }
    }
    if worst > tol {
        dp(&points[..=at], tol, out);
        dp(&points[at..], tol, out);
    } else {
        out.push(a);
    }
}

/// Douglas–Peucker simplification of a closed ring to within `tol` (px), split at the two
/// mutually farthest vertices.
pub fn simplify_ring(ring: &[Point], tol: f64) -> Vec<Point> {
    let n = ring.len();
    if n < 4 {
        return ring.to_vec();
    }
    let far = (1..n)
        .max_by(|&i, &j| {
            let di = (ring[i][0] - ring[0][0]).hypot(ring[i][1] - ring[0][1]);
            let dj = (ring[j][0] - ring[0][0]).hypot(ring[j][1] - ring[0][1]);
            di.total_cmp(&dj)
        })
        .unwrap_or(n / 2);
    let mut first: Vec<Point> = ring[..=far].to_vec();
    let mut second: Vec<Point> = ring[far..].to_vec();
    second.push(ring[0]);
    let mut out = Vec::new();
    dp(&first, tol, &mut out);
    dp(&second, tol, &mut out);
    first.clear();
    if out.len() < 3 { ring.to_vec() } else { out }
}

fn dp_indices(points: &[Point], lo: usize, hi: usize, tol: f64, out: &mut Vec<usize>) {
    if hi <= lo + 1 {
        return;
    }
    let (a, b) = (points[lo], points[hi]);
    let (mut worst, mut at) = (0.0, lo);
    for (i, &p) in points.iter().enumerate().take(hi).skip(lo + 1) {
        let d = line_dist(p, a, b);
        if d > worst {
            worst = d;
            at = i;
        }
    }
    if worst > tol {
        dp_indices(points, lo, at, tol, out);
        out.push(at);
        dp_indices(points, at, hi, tol, out);
    }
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

/// A staircase-free polygon from a fine contour: Douglas–Peucker at `tol` picks the
/// corners, then every edge is replaced by the least-squares line through the contour points
/// it stands for and the corners become the intersections of neighbouring lines.
///
/// Why: a contour of a 96-px frame zigzags along slanted edges (pure pixels leave the edge
/// anywhere in a 5-px gap); plain simplification keeps the zigzag's extremes, the line fit
/// averages them out.
pub fn regularize_ring(ring: &[Point], tol: f64) -> Vec<Point> {
    let n = ring.len();
    if n < 6 {
        return ring.to_vec();
    }
    // Start at the vertex farthest from the first one so that it is a corner.
    let start = (1..n)
        .max_by(|&i, &j| {
            let di = (ring[i][0] - ring[0][0]).hypot(ring[i][1] - ring[0][1]);
            let dj = (ring[j][0] - ring[0][0]).hypot(ring[j][1] - ring[0][1]);
            di.total_cmp(&dj)
        })
        .unwrap_or(0);
    let pts: Vec<Point> = (0..=n).map(|k| ring[(start + k) % n]).collect();
    let far = (1..n)
        .max_by(|&i, &j| {
            let di = (pts[i][0] - pts[0][0]).hypot(pts[i][1] - pts[0][1]);
            let dj = (pts[j][0] - pts[0][0]).hypot(pts[j][1] - pts[0][1]);
            di.total_cmp(&dj)
        })
        .unwrap_or(n / 2);
    let mut idx = vec![0];
    dp_indices(&pts, 0, far, tol, &mut idx);
    idx.push(far);
    dp_indices(&pts, far, n, tol, &mut idx);
    let m = idx.len();
    if m < 3 {
        return simplify_ring(ring, tol);
    }
    let lines: Vec<(Point, Point)> = (0..m)
        .map(|k| {
            let (a, b) = (idx[k], if k + 1 < m { idx[k + 1] } else { n });
            fit_line(&pts[a..=b])
        })
        .collect();
    let mut out = Vec::with_capacity(m);
    for k in 0..m {
        let corner = pts[idx[k]];
        let (p1, d1) = lines[(k + m - 1) % m];
        let (p2, d2) = lines[k];
        let det = d1[0] * d2[1] - d1[1] * d2[0];
        let v = if det.abs() > 0.15 {
            let t = ((p2[0] - p1[0]) * d2[1] - (p2[1] - p1[1]) * d2[0]) / det;
            let x = [p1[0] + t * d1[0], p1[1] + t * d1[1]];
            if (x[0] - corner[0]).hypot(x[1] - corner[1]) < 3.0 * tol {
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

/// Whether `p` lies inside `ring` (even-odd).
pub fn ring_contains(ring: &[Point], p: Point) -> bool {
    let mut inside = false;
    let n = ring.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (ring[i], ring[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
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
        .filter(|(_, r)| ring_contains(&exterior, r[0]))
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
                .filter(|(j, (a, o))| *j != i && *a > rings[i].0 && ring_contains(o, r[0]))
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
                .filter(|(_, o)| ring_contains(&rings[**o].1, r[0]))
                .min_by(|a, b| rings[*a.1].0.total_cmp(&rings[*b.1].0))
                .map(|(k, _)| k)
            {
                out[k].1.push(r.clone());
            }
        }
    }
    out
}

/// `ring` with the orientation of positive signed area.
pub fn positive(mut ring: Vec<Point>) -> Vec<Point> {
    if signed_area(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn in_triangle(p: Point, a: Point, b: Point, c: Point) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// Convex pieces (triangles) of a polygon with holes: the holes are bridged into the exterior
/// (each from its rightmost vertex to a visible exterior vertex), then ears are clipped.
pub fn triangulate(exterior: &[Point], holes: &[Vec<Point>]) -> Vec<Vec<Point>> {
    let mut poly = positive(exterior.to_vec());
    let mut hs: Vec<Vec<Point>> = holes
        .iter()
        .map(|h| {
            let mut h = positive(h.clone());
            h.reverse();
            h
        })
        .collect();
    // Bridge holes in order of their rightmost x, largest first.
    hs.sort_by(|a, b| {
        let ax = a.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        let bx = b.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
        bx.total_cmp(&ax)
    });
    for h in hs {
        let (hi, hp) = h
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1[0].total_cmp(&b.1[0]))
            .unwrap_or((0, h[0]));
        // The nearest polygon vertex whose bridge crosses no edge.
        let mut best: Option<(f64, usize)> = None;
        for (i, &v) in poly.iter().enumerate() {
            let d = (v[0] - hp[0]).hypot(v[1] - hp[1]);
            if best.is_some_and(|(bd, _)| bd <= d) {
                continue;
            }
            let blocked = segments_cross_any(hp, v, &poly) || segments_cross_any(hp, v, &h);
            if !blocked {
                best = Some((d, i));
            }
        }
        let Some((_, pi)) = best else { continue };
        let mut merged = Vec::with_capacity(poly.len() + h.len() + 2);
        merged.extend_from_slice(&poly[..=pi]);
        for k in 0..=h.len() {
            merged.push(h[(hi + k) % h.len()]);
        }
        merged.push(poly[pi]);
        merged.extend_from_slice(&poly[pi + 1..]);
        poly = merged;
    }
    // Ear clipping.
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let mut tris = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * poly.len() * poly.len() + 100 {
        guard += 1;
        let n = idx.len();
        let mut clipped = false;
        for k in 0..n {
            let (ia, ib, ic) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            let (a, b, c) = (poly[ia], poly[ib], poly[ic]);
            if cross(a, b, c) <= 1e-9 {
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                j != ia
                    && j != ib
                    && j != ic
                    && poly[j] != a
                    && poly[j] != b
                    && poly[j] != c
                    && in_triangle(poly[j], a, b, c)
            });
            if blocked {
                continue;
            }
            tris.push(vec![a, b, c]);
            idx.remove(k);
            clipped = true;
            break;
        }
        if !clipped {
            // Degenerate remainder (collinear runs): drop the flattest vertex.
            let n = idx.len();
            let k = (0..n)
                .min_by(|&i, &j| {
                    let f = |k: usize| {
                        cross(
                            poly[idx[(k + n - 1) % n]],
                            poly[idx[k]],
                            poly[idx[(k + 1) % n]],
                        )
                        .abs()
                    };
                    f(i).total_cmp(&f(j))
                })
                .unwrap_or(0);
            idx.remove(k);
        }
    }
    if idx.len() == 3 {
        let t = vec![poly[idx[0]], poly[idx[1]], poly[idx[2]]];
        if cross(t[0], t[1], t[2]).abs() > 1e-9 {
            tris.push(t);
        }
    }
    tris
}

fn is_convex(poly: &[Point]) -> bool {
    let n = poly.len();
    (0..n).all(|i| cross(poly[i], poly[(i + 1) % n], poly[(i + 2) % n]) >= -1e-9)
}

/// Hertel–Mehlhorn: merges neighbouring convex pieces (counter-clockwise in the positive
/// orientation, sharing an edge) while their union stays convex, so a triangulation becomes
/// a few convex pieces (the T's two boxes rather than a dozen triangles).
pub fn merge_convex(mut pieces: Vec<Vec<Point>>) -> Vec<Vec<Point>> {
    loop {
        let mut merged = false;
        'outer: for i in 0..pieces.len() {
            for j in i + 1..pieces.len() {
                if let Some(u) = union_if_convex(&pieces[i], &pieces[j]) {
                    pieces[i] = u;
                    pieces.swap_remove(j);
                    merged = true;
                    break 'outer;
                }
            }
        }
        if !merged {
            return pieces;
        }
    }
}

fn union_if_convex(a: &[Point], b: &[Point]) -> Option<Vec<Point>> {
    let (na, nb) = (a.len(), b.len());
    for i in 0..na {
        let (p, q) = (a[i], a[(i + 1) % na]);
        for j in 0..nb {
            // The shared edge runs the other way round in the neighbour.
            if b[j] == q && b[(j + 1) % nb] == p {
                let mut u = Vec::with_capacity(na + nb - 2);
                for k in 0..na {
                    u.push(a[(i + 1 + k) % na]);
                }
                // a from q round to p, then b after p round to before q.
                for k in 2..nb {
                    u.push(b[(j + k) % nb]);
                }
                return is_convex(&u).then_some(u);
            }
        }
    }
    None
}

fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = cross(c, d, a);
    let d2 = cross(c, d, b);
    let d3 = cross(a, b, c);
    let d4 = cross(a, b, d);
    ((d1 > 1e-9 && d2 < -1e-9) || (d1 < -1e-9 && d2 > 1e-9))
        && ((d3 > 1e-9 && d4 < -1e-9) || (d3 < -1e-9 && d4 > 1e-9))
}

fn segments_cross_any(a: Point, b: Point, ring: &[Point]) -> bool {
    (0..ring.len()).any(|i| segments_cross(a, b, ring[i], ring[(i + 1) % ring.len()]))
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
    fn triangulates_a_square_with_a_hole() {
        let ext = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let hole = vec![[3.0, 3.0], [7.0, 3.0], [7.0, 7.0], [3.0, 7.0]];
        let tris = triangulate(&ext, std::slice::from_ref(&hole));
        let area: f64 = tris.iter().map(|t| signed_area(t).abs()).sum();
        assert!((area - 84.0).abs() < 1e-6, "{area}");
    }

    #[test]
    fn merges_a_triangulated_tee_into_boxes() {
        let tee = vec![
            [-60.0, 0.0],
            [60.0, 0.0],
            [60.0, 30.0],
            [15.0, 30.0],
            [15.0, 120.0],
            [-15.0, 120.0],
            [-15.0, 30.0],
            [-60.0, 30.0],
        ];
        let tris = triangulate(&tee, &[]);
        let pieces = merge_convex(tris);
        let area: f64 = pieces.iter().map(|t| signed_area(t).abs()).sum();
        assert!((area - 6300.0).abs() < 1e-6, "{area}");
        assert!(pieces.len() <= 3, "{} pieces", pieces.len());
    }

    #[test]
    fn simplifies_collinear_points() {
        let ring: Vec<Point> = (0..10)
            .map(|i| [i as f64, 0.0])
            .chain((0..10).map(|i| [9.0, i as f64]))
            .chain((0..10).map(|i| [9.0 - i as f64, 9.0]))
            .chain((0..10).map(|i| [0.0, 9.0 - i as f64]))
            .collect();
        assert!(simplify_ring(&ring, 0.1).len() <= 8);
    }
}
