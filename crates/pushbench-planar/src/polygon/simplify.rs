//! Topology-preserving Douglas–Peucker simplification of a polygon with holes.
//!
//! Each ring is first simplified on its own (kept vertices are a subset of the input, so no
//! point moves). Then, as long as the simplified rings are not a valid polygon (two segments
//! touch, a ring folds back on itself, flips orientation or a hole leaves the exterior), every
//! offending segment gets back the input vertex farthest from it, exactly the split
//! Douglas–Peucker would make next. This ends, at worst at the (valid) input itself.

use super::PolygonError;
use super::area::signed_area;
use super::ring::point_in_ring;
use super::segment::{segment_distance, segments_touch, turn_cosine, turn_sine};
use crate::geometry::{Point, cmp_xy};

/// The input vertex strictly between kept indices `s` and `e` (cyclic) farthest from chord
/// `s e`, with its distance; `None` when they are neighbours.
fn farthest(ring: &[Point], s: usize, e: usize) -> Option<(usize, f64)> {
    let n = ring.len();
    let span = (e + n - s) % n;
    let span = if span == 0 { n } else { span };
    let mut best: Option<(usize, f64)> = None;
    for k in 1..span {
        let i = (s + k) % n;
        let d = segment_distance(ring[i], ring[s], ring[e]);
        if best.is_none_or(|(_, bd)| d > bd) {
            best = Some((i, d));
        }
    }
    best
}

/// Plain Douglas–Peucker of a closed ring with tolerance `tol` px: which vertices to keep (at
/// least three). The anchors are the leftmost (then topmost) vertex and the vertex farthest
/// from it; no topology check (see [`simplify_rings`] for that).
pub fn douglas_peucker(ring: &[Point], tol: f64) -> Vec<bool> {
    let n = ring.len();
    if n <= 3 {
        return vec![true; n];
    }
    // Anchors: the leftmost (then topmost) vertex, and the vertex farthest from it.
    let a = (0..n)
        .min_by(|&i, &j| cmp_xy(&ring[i], &ring[j]))
        .unwrap_or(0);
    let b = (0..n)
        .max_by(|&i, &j| {
            let di = (ring[i][0] - ring[a][0]).hypot(ring[i][1] - ring[a][1]);
            let dj = (ring[j][0] - ring[a][0]).hypot(ring[j][1] - ring[a][1]);
            di.total_cmp(&dj).then(j.cmp(&i))
        })
        .unwrap_or(0);
    let mut keep = douglas_peucker_anchored(ring, a, b, tol);
    if keep.iter().filter(|&&k| k).count() < 3 {
        let extra = [farthest(ring, a, b), farthest(ring, b, a)]
            .into_iter()
            .flatten()
            .max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((i, _)) = extra {
            keep[i] = true;
        }
    }
    keep
}

/// Douglas–Peucker of a closed ring between the anchor vertices `a` and `b` (both kept), each
/// of the two arcs between them split at its vertex farthest from the chord while that is
/// more than `tol` px away: which vertices to keep. [`douglas_peucker`] picks its anchors
/// itself; a caller that knows two corners (the farthest pair of a contour) passes them.
pub fn douglas_peucker_anchored(ring: &[Point], a: usize, b: usize, tol: f64) -> Vec<bool> {
    let mut keep = vec![false; ring.len()];
    keep[a] = true;
    keep[b] = true;
    let mut stack = vec![(a, b), (b, a)];
    while let Some((s, e)) = stack.pop() {
        if let Some((i, d)) = farthest(ring, s, e)
            && d > tol
        {
            keep[i] = true;
            stack.push((s, i));
            stack.push((i, e));
        }
    }
    keep
}

/// [`douglas_peucker`]'s kept vertices of one ring, in ring order (no topology check: for
/// a ring on its own, or several far enough apart that `tol` cannot make them touch).
pub fn simplify_ring(ring: &[Point], tol: f64) -> Vec<Point> {
    ring.iter()
        .zip(douglas_peucker(ring, tol))
        .filter(|(_, k)| *k)
        .map(|(p, _)| *p)
        .collect()
}

/// Kept vertex indices of each ring, in ring order.
fn kept_indices(keep: &[Vec<bool>]) -> Vec<Vec<usize>> {
    keep.iter()
        .map(|k| {
            k.iter()
                .enumerate()
                .filter(|(_, k)| **k)
                .map(|(i, _)| i)
                .collect()
        })
        .collect()
}

/// Segments `(ring, k)` (from kept vertex k to k+1) of the simplified rings that break validity.
fn conflicts(rings: &[Vec<Point>], kept: &[Vec<usize>]) -> Vec<(usize, usize)> {
    let simple: Vec<Vec<Point>> = rings
        .iter()
        .zip(kept)
        .map(|(r, k)| k.iter().map(|&i| r[i]).collect())
        .collect();
    let mut bad = Vec::new();
    // Segment list with bounding boxes for a cheap reject.
    let mut segs = Vec::new();
    for (r, ring) in simple.iter().enumerate() {
        let m = ring.len();
        for k in 0..m {
            let (a, b) = (ring[k], ring[(k + 1) % m]);
            segs.push((r, k, a, b));
        }
    }
    for x in 0..segs.len() {
        let (r1, k1, a, b) = segs[x];
        for &(r2, k2, c, d) in &segs[x + 1..] {
            if a[0].max(b[0]) < c[0].min(d[0])
                || c[0].max(d[0]) < a[0].min(b[0])
                || a[1].max(b[1]) < c[1].min(d[1])
                || c[1].max(d[1]) < a[1].min(b[1])
            {
                continue;
            }
            let m = simple[r1].len();
            let adjacent = r1 == r2 && ((k1 + 1) % m == k2 || (k2 + 1) % m == k1);
            let hit = if adjacent {
                // Neighbours share one vertex; they are bad only if they double back on each
                // other (overlap along a line).
                let (p, q, s) = if (k1 + 1) % m == k2 {
                    (a, b, d)
                } else {
                    (c, d, b)
                };
                turn_sine(p, q, s) == 0.0 && turn_cosine(p, q, s) < 0.0
            } else {
                segments_touch(a, b, c, d)
            };
            if hit {
                bad.push((r1, k1));
                bad.push((r2, k2));
            }
        }
    }
    // Whole-ring conditions: same orientation as the input, holes inside the exterior and
    // outside each other (with no touching segments, one vertex decides).
    for (r, ring) in simple.iter().enumerate() {
        let orig = signed_area(&rings[r]);
        let now = signed_area(ring);
        let mut ok = now != 0.0 && (now > 0.0) == (orig > 0.0);
        if r > 0 {
            ok &= point_in_ring(ring[0], &simple[0]);
            for (o, other) in simple.iter().enumerate().skip(1) {
                if o != r && point_in_ring(ring[0], other) {
                    ok = false;
                    bad.extend((0..other.len()).map(|k| (o, k)));
                }
            }
            if !point_in_ring(ring[0], &simple[0]) {
                bad.extend((0..simple[0].len()).map(|k| (0, k)));
            }
        }
        if !ok {
            bad.extend((0..ring.len()).map(|k| (r, k)));
        }
    }
    bad.sort_unstable();
    bad.dedup();
    bad
}

/// Simplifies `rings` (exterior first, then holes) with tolerance `tol` px, keeping topology.
///
/// The input must itself be a valid polygon with holes; every output ring keeps at least three
/// of its input vertices, in order.
pub fn simplify_rings(rings: &[Vec<Point>], tol: f64) -> Result<Vec<Vec<Point>>, PolygonError> {
    let mut keep: Vec<Vec<bool>> = rings.iter().map(|r| douglas_peucker(r, tol)).collect();
    loop {
        let kept = kept_indices(&keep);
        let bad = conflicts(rings, &kept);
        if bad.is_empty() {
            return Ok(rings
                .iter()
                .zip(&kept)
                .map(|(r, k)| k.iter().map(|&i| r[i]).collect())
                .collect());
        }
        let mut progressed = false;
        for (r, k) in bad {
            let ks = &kept[r];
            let (s, e) = (ks[k], ks[(k + 1) % ks.len()]);
            if let Some((i, _)) = farthest(&rings[r], s, e)
                && !keep[r][i]
            {
                keep[r][i] = true;
                progressed = true;
            }
        }
        if !progressed {
            return Err(PolygonError::Unresolvable);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plain Douglas–Peucker would drop the 1.9 px bump and leave the small hole in it
    /// outside the exterior; the topology check puts the bump back.
    #[test]
    fn keeps_a_hole_inside_a_shallow_bump() {
        let exterior = vec![
            [0.0, 0.0],
            [48.0, 0.0],
            [50.0, -1.9],
            [52.0, 0.0],
            [100.0, 0.0],
            [100.0, 100.0],
            [0.0, 100.0],
        ];
        let hole = vec![[49.7, -1.1], [50.3, -1.1], [50.3, -0.8], [49.7, -0.8]];
        let plain = douglas_peucker(&exterior, 2.0);
        assert!(!plain[2], "plain DP drops the bump");
        let out = simplify_rings(&[exterior, hole], 2.0).unwrap();
        assert!(out[0].contains(&[50.0, -1.9]));
        assert!(out[1].len() >= 3);
        assert!(out[1].iter().all(|&p| point_in_ring(p, &out[0])));
    }

    #[test]
    fn collinear_runs_collapse_to_corners() {
        let ring: Vec<Point> = (0..10)
            .map(|i| [i as f64, 0.0])
            .chain((0..10).map(|i| [9.0, i as f64]))
            .chain((0..10).map(|i| [9.0 - i as f64, 9.0]))
            .chain((0..10).map(|i| [0.0, 9.0 - i as f64]))
            .collect();
        let out = simplify_ring(&ring, 0.1);
        assert!(out.len() <= 8, "{out:?}");
        assert_eq!(signed_area(&out), signed_area(&ring));
    }

    #[test]
    fn rings_keep_three_vertices() {
        let flat = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [20.0, 0.5],
            [10.0, 1.0],
            [0.0, 1.0],
        ];
        let out = simplify_rings(&[flat], 2.0).unwrap();
        assert_eq!(out[0].len(), 3);
        assert!(signed_area(&out[0]) != 0.0);
    }
}
