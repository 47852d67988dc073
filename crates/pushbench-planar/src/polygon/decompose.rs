//! Convex decomposition of a polygon with holes: earcut triangles merged by Hertel–Mehlhorn.
//!
//! Chipmunk collides convex polygons only (it takes the convex hull of whatever it is given),
//! and every shape costs time, so the letter becomes a few large convex pieces: triangulate
//! with holes (earcutr), then remove diagonals, longest first, whenever the two pieces they
//! separate form a convex polygon. The pieces use only polygon vertices, tile the polygon
//! exactly and are strictly convex (straight-angle vertices are dropped at the end).

use super::PolygonError;
use super::area::{centroid, signed_area};
use super::segment::{turn_cosine, turn_sine};
use crate::geometry::{Point, cmp_yx};
use std::collections::BTreeMap;

/// |sin| of a turn at or below which a vertex counts as straight (collinear).
///
/// Tiny enough that dropping such a vertex changes a piece's area by < 1e-7 px² even for
/// 140 px edges, so the pieces still tile the polygon to far better than 1e-9 relative.
pub const STRAIGHT_SINE: f64 = 1e-12;

/// Whether the path a → b → c turns left or goes straight on (no reflex angle, no fold-back).
fn convex_turn(a: Point, b: Point, c: Point) -> bool {
    let s = turn_sine(a, b, c);
    s > STRAIGHT_SINE || (s >= -STRAIGHT_SINE && turn_cosine(a, b, c) > 0.0)
}

/// Earcut triangles as vertex-index triples with positive signed area (shoelace sense).
fn triangulate(points: &[Point], ring_starts: &[usize]) -> Result<Vec<[usize; 3]>, PolygonError> {
    let coords: Vec<f64> = points.iter().flat_map(|p| [p[0], p[1]]).collect();
    let indices = earcutr::earcut(&coords, ring_starts, 2)
        .map_err(|e| PolygonError::Earcut(format!("{e:?}")))?;
    let mut tris: Vec<[usize; 3]> = indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        // Hole bridges duplicate vertices; a triangle that uses one twice has no area.
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
        .collect();
    let area = |t: &[usize; 3]| signed_area(&[points[t[0]], points[t[1]], points[t[2]]]);
    // earcut emits all triangles in one orientation; make it the positive one.
    if tris.iter().map(area).sum::<f64>() < 0.0 {
        tris.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Ok(tris)
}

/// Merges triangles into convex pieces (Hertel–Mehlhorn), returned as index cycles.
fn hertel_mehlhorn(points: &[Point], tris: Vec<[usize; 3]>) -> Vec<Vec<usize>> {
    let mut pieces: Vec<Option<Vec<usize>>> = tris.into_iter().map(|t| Some(t.to_vec())).collect();
    // Directed edge → piece that has it. An edge seen twice in one direction cannot be a
    // proper diagonal and is left alone.
    let mut owner: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut ambiguous = Vec::new();
    for (p, piece) in pieces.iter().enumerate() {
        let piece = piece.as_ref().map(Vec::as_slice).unwrap_or_default();
        for k in 0..piece.len() {
            let e = (piece[k], piece[(k + 1) % piece.len()]);
            if owner.insert(e, p).is_some() {
                ambiguous.push(e);
            }
        }
    }
    for e in ambiguous {
        owner.remove(&e);
    }
    let len =
        |(u, v): (usize, usize)| (points[u][0] - points[v][0]).hypot(points[u][1] - points[v][1]);
    let mut diagonals: Vec<(usize, usize)> = owner
        .keys()
        .filter(|&&(u, v)| u < v && owner.contains_key(&(v, u)))
        .copied()
        .collect();
    diagonals.sort_by(|&a, &b| len(b).total_cmp(&len(a)).then(a.cmp(&b)));
    for (u, v) in diagonals {
        let (Some(&pa), Some(&pb)) = (owner.get(&(u, v)), owner.get(&(v, u))) else {
            continue;
        };
        if pa == pb {
            continue;
        }
        let (Some(a), Some(b)) = (pieces[pa].as_ref(), pieces[pb].as_ref()) else {
            continue;
        };
        // a has u → v, b has v → u. Merged cycle: a from v round to u, then b strictly
        // between u and v.
        let ia = a.iter().position(|&x| x == v).unwrap_or(0);
        let ib = b.iter().position(|&x| x == u).unwrap_or(0);
        let mut merged: Vec<usize> = (0..a.len()).map(|k| a[(ia + k) % a.len()]).collect();
        merged.extend((1..b.len() - 1).map(|k| b[(ib + k) % b.len()]));
        let m = merged.len();
        let at = |k: usize| points[merged[k % m]];
        let iu = a.len() - 1;
        let mut unique = merged.clone();
        unique.sort_unstable();
        unique.dedup();
        if unique.len() != m
            || !convex_turn(at(m - 1), at(0), at(1))
            || !convex_turn(at(iu + m - 1), at(iu), at(iu + 1))
        {
            continue;
        }
        owner.remove(&(u, v));
        owner.remove(&(v, u));
        for k in 0..m {
            owner.insert((merged[k], merged[(k + 1) % m]), pa);
        }
        pieces[pa] = Some(merged);
        pieces[pb] = None;
    }
    pieces.into_iter().flatten().collect()
}

/// Drops straight-angle vertices until every remaining turn is strictly convex or reflex.
fn drop_straight(mut poly: Vec<Point>) -> Vec<Point> {
    let mut k = 0;
    while poly.len() >= 3 && k < poly.len() {
        let n = poly.len();
        let (a, b, c) = (poly[(k + n - 1) % n], poly[k], poly[(k + 1) % n]);
        if turn_sine(a, b, c).abs() <= STRAIGHT_SINE {
            poly.remove(k);
            k = k.saturating_sub(1);
        } else {
            k += 1;
        }
    }
    poly
}

/// Strictly convex pieces whose union is the polygon, interiors disjoint, positive signed area,
/// each starting at its topmost-then-leftmost vertex, ordered by centroid (top to bottom, then
/// left to right).
pub fn convex_pieces(
    exterior: &[Point],
    holes: &[Vec<Point>],
) -> Result<Vec<Vec<Point>>, PolygonError> {
    let mut points: Vec<Point> = exterior.to_vec();
    let mut starts = Vec::with_capacity(holes.len());
    for h in holes {
        starts.push(points.len());
        points.extend_from_slice(h);
    }
    let tris = triangulate(&points, &starts)?;
    let polygon_area =
        signed_area(exterior).abs() - holes.iter().map(|h| signed_area(h).abs()).sum::<f64>();
    let tri_area: f64 = tris
        .iter()
        .map(|t| signed_area(&[points[t[0]], points[t[1]], points[t[2]]]))
        .sum();
    if (tri_area - polygon_area).abs() > 1e-10 * polygon_area {
        return Err(PolygonError::Triangulation {
            tri_area_px2: tri_area,
            polygon_area_px2: polygon_area,
        });
    }
    let mut pieces: Vec<Vec<Point>> = hertel_mehlhorn(&points, tris)
        .into_iter()
        .map(|cycle| drop_straight(cycle.into_iter().map(|i| points[i]).collect()))
        .filter(|p| p.len() >= 3 && signed_area(p) > 1e-12 * polygon_area)
        .collect();
    for p in &mut pieces {
        let n = p.len();
        if (0..n).any(|k| turn_sine(p[(k + n - 1) % n], p[k], p[(k + 1) % n]) <= STRAIGHT_SINE) {
            return Err(PolygonError::NonConvexPiece);
        }
        let first = (0..n).min_by(|&i, &j| cmp_yx(&p[i], &p[j])).unwrap_or(0);
        p.rotate_left(first);
    }
    pieces.sort_by(|a, b| cmp_yx(&centroid(a), &centroid(b)));
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::clip_convex;

    #[test]
    fn square_with_square_hole() {
        let exterior = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        let hole = vec![[3.0, 3.0], [3.0, 7.0], [7.0, 7.0], [7.0, 3.0]];
        let pieces = convex_pieces(&exterior, std::slice::from_ref(&hole)).unwrap();
        let total: f64 = pieces.iter().map(|p| signed_area(p)).sum();
        assert!((total - 84.0).abs() < 1e-12);
        // A frame needs at least four convex pieces; Hertel–Mehlhorn gets that here.
        assert_eq!(pieces.len(), 4);
        for (i, p) in pieces.iter().enumerate() {
            for q in &pieces[i + 1..] {
                assert!(signed_area(&clip_convex(p, q)).abs() < 1e-12);
            }
        }
    }
}
