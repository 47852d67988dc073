//! Push-Alphabet letter geometry: validity, holes, orientation, size, convex pieces, centre of
//! mass, inertia and self-overlap, for all 26 capitals.

use pushbench_planar::polygon::{bounds, centroid, clip_convex, polar_second_moment, signed_area};
use pushbench_sim::SimError;
use pushbench_sim::block::BlockGeometry;
use pushbench_sim::geometry::Point;
use pushbench_sim::letters::{
    LETTER_HEIGHT, LETTERS, SIMPLIFY_TOLERANCE, letter, letter_outline, letter_stats,
    letter_table_markdown, moment_from_boundary, moment_from_pieces,
};

fn all() -> Vec<&'static BlockGeometry> {
    LETTERS
        .iter()
        .map(|&c| letter(c).expect("letter builds"))
        .collect()
}

fn rings(g: &BlockGeometry) -> Vec<&[Point]> {
    std::iter::once(g.exterior.as_slice())
        .chain(g.holes.iter().map(Vec::as_slice))
        .collect()
}

fn area(g: &BlockGeometry) -> f64 {
    signed_area(&g.exterior) + g.holes.iter().map(|h| signed_area(h)).sum::<f64>()
}

fn cross(a: Point, b: Point, c: Point) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Closed segments ab and cd share a point.
fn touch(a: Point, b: Point, c: Point, d: Point) -> bool {
    let on = |p: Point, q: Point, r: Point| {
        r[0] >= p[0].min(q[0])
            && r[0] <= p[0].max(q[0])
            && r[1] >= p[1].min(q[1])
            && r[1] <= p[1].max(q[1])
    };
    let (d1, d2, d3, d4) = (
        cross(c, d, a),
        cross(c, d, b),
        cross(a, b, c),
        cross(a, b, d),
    );
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

fn inside(p: Point, ring: &[Point]) -> bool {
    let mut c = false;
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + n - 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            c = !c;
        }
    }
    c
}

fn in_polygon(p: Point, g: &BlockGeometry) -> bool {
    inside(p, &g.exterior) && !g.holes.iter().any(|h| inside(p, h))
}

fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]))
        .clamp(0.0, 1.0);
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

fn ring_distance(p: Point, ring: &[Point]) -> f64 {
    (0..ring.len())
        .map(|i| segment_distance(p, ring[i], ring[(i + 1) % ring.len()]))
        .fold(f64::INFINITY, f64::min)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn unknown_letters_are_errors() {
    for ch in ['a', 'z', '0', '9', ' ', '@', '[', 'Ä', 'Ω', 'é'] {
        assert_eq!(
            letter(ch),
            Err(SimError::UnknownLetter(ch.to_string())),
            "{ch:?}"
        );
        assert!(letter_outline(ch).is_err());
        assert!(letter_stats(ch).is_err());
    }
}

#[test]
fn names_mass_and_letter_list() {
    assert_eq!(
        LETTERS.iter().collect::<String>(),
        "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
    );
    for (ch, g) in LETTERS.iter().zip(all()) {
        assert_eq!(g.name, ch.to_string());
        assert_eq!(g.mass, 1.0);
        assert_eq!(g.center_of_gravity, [0.0, 0.0]);
        // Cached: the same data every call.
        assert!(std::ptr::eq(g, letter(*ch).unwrap()));
    }
}

#[test]
fn hole_counts() {
    for (ch, g) in LETTERS.iter().zip(all()) {
        let expected = match ch {
            'B' => 2,
            'A' | 'D' | 'O' | 'P' | 'Q' | 'R' => 1,
            _ => 0,
        };
        assert_eq!(g.holes.len(), expected, "{ch}");
        assert_eq!(
            letter_outline(*ch).unwrap().holes.len(),
            expected,
            "{ch} outline"
        );
    }
}

#[test]
fn valid_simple_polygons() {
    for (ch, g) in LETTERS.iter().zip(all()) {
        let rs = rings(g);
        assert!(signed_area(&g.exterior) > 0.0, "{ch}: exterior orientation");
        for h in &g.holes {
            assert!(signed_area(h) < 0.0, "{ch}: hole orientation");
            assert!(
                h.iter().all(|&p| inside(p, &g.exterior)),
                "{ch}: hole outside exterior"
            );
        }
        for (i, hi) in g.holes.iter().enumerate() {
            for (j, hj) in g.holes.iter().enumerate() {
                assert!(
                    i == j || !hi.iter().any(|&p| inside(p, hj)),
                    "{ch}: holes nested"
                );
            }
        }
        let mut segs = Vec::new();
        for (r, ring) in rs.iter().enumerate() {
            assert!(ring.len() >= 3, "{ch}: ring with {} vertices", ring.len());
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                assert!(a != b, "{ch}: duplicate vertex");
                segs.push((r, k, ring.len(), a, b));
            }
        }
        for (x, &(r1, k1, n1, a, b)) in segs.iter().enumerate() {
            for &(r2, k2, _, c, d) in &segs[x + 1..] {
                let next = r1 == r2 && (k1 + 1) % n1 == k2;
                let prev = r1 == r2 && (k2 + 1) % n1 == k1;
                if next || prev {
                    // Neighbours share exactly their common vertex: no fold-back.
                    let (p, q, s) = if next { (a, b, d) } else { (c, d, b) };
                    let dot = (q[0] - p[0]) * (s[0] - q[0]) + (q[1] - p[1]) * (s[1] - q[1]);
                    assert!(cross(p, q, s) != 0.0 || dot > 0.0, "{ch}: ring folds back");
                } else {
                    assert!(
                        !touch(a, b, c, d),
                        "{ch}: segments {r1}/{k1} and {r2}/{k2} touch"
                    );
                }
            }
        }
    }
}

#[test]
fn upright_on_screen() {
    // Span of the exterior's vertices within `band` px of the top or bottom, as a fraction
    // of the width, and the mean x of that band relative to the box centre.
    fn band(g: &BlockGeometry, top: bool, band: f64) -> (f64, f64) {
        let b = bounds(&g.exterior);
        let pts: Vec<Point> = g
            .exterior
            .iter()
            .copied()
            .filter(|p| {
                if top {
                    p[1] < b[1] + band
                } else {
                    p[1] > b[3] - band
                }
            })
            .collect();
        let pb = bounds(&pts);
        let w = b[2] - b[0];
        (
            (pb[2] - pb[0]) / w,
            ((pb[0] + pb[2]) / 2.0 - (b[0] + b[2]) / 2.0) / w,
        )
    }
    let a = letter('A').unwrap();
    let (top, mid) = band(a, true, 10.0);
    assert!(
        top < 0.3 && mid.abs() < 0.05,
        "A apex at the top: {top} {mid}"
    );
    assert!(band(a, false, 10.0).0 > 0.9, "A feet at the bottom");
    let t = letter('T').unwrap();
    assert!(band(t, true, 5.0).0 > 0.95, "T bar at the top");
    let (bottom, mid) = band(t, false, 10.0);
    assert!(
        bottom < 0.25 && mid.abs() < 0.05,
        "T stem at the bottom: {bottom} {mid}"
    );
    let l = letter('L').unwrap();
    assert!(band(l, false, 5.0).0 > 0.95, "L foot at the bottom");
    let (top, mid) = band(l, true, 10.0);
    assert!(
        top < 0.3 && mid < -0.3,
        "L stem at the top left: {top} {mid}"
    );
    let v = letter('V').unwrap();
    assert!(
        band(v, true, 5.0).0 > 0.9 && band(v, false, 10.0).0 < 0.3,
        "V point at the bottom"
    );
    // The centre of mass of L is below and left of its box centre; of T above.
    let lb = bounds(&l.exterior);
    assert!((lb[0] + lb[2]) / 2.0 > 0.0 && (lb[1] + lb[3]) / 2.0 < 0.0);
    let tb = bounds(&t.exterior);
    assert!((tb[1] + tb[3]) / 2.0 > 0.0);
}

#[test]
fn height_before_and_after_simplification() {
    for ch in LETTERS {
        let o = letter_outline(ch).unwrap();
        let all: Vec<Point> = std::iter::once(&o.exterior)
            .chain(&o.holes)
            .flatten()
            .copied()
            .collect();
        let b = bounds(&all);
        assert!(
            (b[3] - b[1] - LETTER_HEIGHT).abs() < 1e-9,
            "{ch}: outline height {}",
            b[3] - b[1]
        );
        let g = letter(ch).unwrap();
        let s = bounds(&g.exterior);
        let h = s[3] - s[1];
        assert!(
            (LETTER_HEIGHT - 2.0 * SIMPLIFY_TOLERANCE..=LETTER_HEIGHT + 1e-9).contains(&h),
            "{ch}: simplified height {h}"
        );
        assert!(
            s[0] >= b[0] - 1e-9 && s[2] <= b[2] + 1e-9,
            "{ch}: simplified wider than outline"
        );
        // Douglas–Peucker: every outline vertex lies within the tolerance of the simplified ring.
        for (fine, simple) in std::iter::once(&o.exterior).chain(&o.holes).zip(rings(g)) {
            for &p in fine {
                let d = ring_distance(p, simple);
                assert!(
                    d <= SIMPLIFY_TOLERANCE + 1e-9,
                    "{ch}: outline vertex {d} px from simplified"
                );
            }
        }
        // The outline is fine: far more vertices than the simplified polygon wherever there are curves.
        assert!(o.exterior.len() >= g.exterior.len());
    }
}

#[test]
fn centroid_at_origin() {
    for (ch, g) in LETTERS.iter().zip(all()) {
        let (mut sx, mut sy, mut a) = (0.0, 0.0, 0.0);
        for r in rings(g) {
            let (ar, c) = (signed_area(r), centroid(r));
            sx += ar * c[0];
            sy += ar * c[1];
            a += ar;
        }
        let c = [sx / a, sy / a];
        assert!(
            c[0].abs() < 1e-9 && c[1].abs() < 1e-9,
            "{ch}: centroid {c:?}"
        );
        // The pieces agree.
        let (mut px, mut py, mut pa) = (0.0, 0.0, 0.0);
        for p in &g.pieces {
            let (ar, c) = (signed_area(p), centroid(p));
            px += ar * c[0];
            py += ar * c[1];
            pa += ar;
        }
        assert!(
            (px / pa).abs() < 1e-9 && (py / pa).abs() < 1e-9,
            "{ch}: pieces centroid"
        );
    }
}

#[test]
fn pieces_tile_the_polygon() {
    for (ch, g) in LETTERS.iter().zip(all()) {
        let total = area(g);
        let sum: f64 = g.pieces.iter().map(|p| signed_area(p)).sum();
        assert!(
            rel(sum, total) < 1e-9,
            "{ch}: pieces {sum} vs polygon {total}"
        );
        for (i, p) in g.pieces.iter().enumerate() {
            let n = p.len();
            assert!(
                n >= 3 && signed_area(p) > 1e-6,
                "{ch}: degenerate piece {i}"
            );
            for k in 0..n {
                let (a, b, c) = (p[(k + n - 1) % n], p[k], p[(k + 1) % n]);
                assert!(a != b, "{ch}: duplicate vertex in piece {i}");
                let s = cross(a, b, c)
                    / ((b[0] - a[0]).hypot(b[1] - a[1]) * (c[0] - b[0]).hypot(c[1] - b[1]));
                assert!(
                    s > 1e-12,
                    "{ch}: piece {i} not strictly convex at {k} (sine {s})"
                );
            }
            assert!(
                in_polygon(centroid(p), g),
                "{ch}: piece {i} centroid outside the letter"
            );
            for q in &g.pieces[i + 1..] {
                let overlap = signed_area(&clip_convex(p, q)).abs();
                assert!(
                    overlap < 1e-9 * total,
                    "{ch}: pieces overlap by {overlap} px²"
                );
            }
        }
        // Deterministic order: by centroid, top to bottom then left to right.
        for w in g.pieces.windows(2) {
            let (a, b) = (centroid(&w[0]), centroid(&w[1]));
            assert!(
                a[1] < b[1] || (a[1] == b[1] && a[0] <= b[0]),
                "{ch}: piece order"
            );
        }
    }
}

#[test]
fn inertia_from_pieces_matches_boundary() {
    for (ch, g) in LETTERS.iter().zip(all()) {
        let total = area(g);
        let density = g.mass / total;
        // Per piece about its own centroid, plus the parallel-axis term.
        let pieces: f64 = g
            .pieces
            .iter()
            .map(|p| {
                let c = centroid(p);
                let local: Vec<Point> = p.iter().map(|v| [v[0] - c[0], v[1] - c[1]]).collect();
                density * polar_second_moment(&local)
                    + density * signed_area(p) * (c[0] * c[0] + c[1] * c[1])
            })
            .sum();
        // Boundary integral over the exterior minus the holes, about the origin (= CoM).
        let boundary = density
            * (polar_second_moment(&g.exterior)
                - g.holes.iter().map(|h| polar_second_moment(h)).sum::<f64>());
        assert!(rel(pieces, boundary) < 1e-9, "{ch}: {pieces} vs {boundary}");
        assert!(
            rel(g.moment, boundary) < 1e-9,
            "{ch}: stored moment {}",
            g.moment
        );
        assert!(
            rel(moment_from_pieces(g), boundary) < 1e-9
                && rel(moment_from_boundary(g), boundary) < 1e-9
        );
        // Sanity: a letter is at least as hard to turn as a disc of the same area.
        assert!(g.moment > total / (2.0 * std::f64::consts::PI), "{ch}");
    }
}

#[test]
fn self_overlap_shrinks_with_offset() {
    let offsets = [0.0, 2.0, 4.0, 8.0, 16.0];
    let directions = [
        [1.0, 0.0],
        [0.0, 1.0],
        [
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ],
    ];
    for (ch, g) in LETTERS.iter().zip(all()) {
        let total = area(g);
        for dir in directions {
            let overlaps: Vec<f64> = offsets
                .iter()
                .map(|&d| {
                    let mut sum = 0.0;
                    for p in &g.pieces {
                        for q in &g.pieces {
                            let moved: Vec<Point> = q
                                .iter()
                                .map(|v| [v[0] + d * dir[0], v[1] + d * dir[1]])
                                .collect();
                            sum += signed_area(&clip_convex(p, &moved)).abs();
                        }
                    }
                    sum / total
                })
                .collect();
            assert!(
                (overlaps[0] - 1.0).abs() < 1e-9,
                "{ch}: overlap at 0 is {}",
                overlaps[0]
            );
            for w in overlaps.windows(2) {
                assert!(
                    w[1] < w[0],
                    "{ch} {dir:?}: overlap not decreasing {overlaps:?}"
                );
            }
        }
    }
}

#[test]
fn stats_match_geometry() {
    for (ch, g) in LETTERS.iter().zip(all()) {
        let s = letter_stats(*ch).unwrap();
        assert_eq!(s.letter, *ch);
        assert_eq!(s.holes, g.holes.len());
        assert_eq!(s.pieces, g.pieces.len());
        assert!(rel(s.area_px2, area(g)) < 1e-12);
        assert_eq!(s.moment, g.moment);
        assert_eq!(s.bbox, bounds(&g.exterior));
    }
}

/// Prints the table of `docs/letters.md`:
/// `cargo test -p pushbench-sim --test letters -- --nocapture print_table`.
#[test]
fn print_table() {
    let table = letter_table_markdown().unwrap();
    println!("{table}");
    let docs = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/letters.md"
    ))
    .unwrap();
    assert!(
        docs.contains(&table),
        "docs/letters.md is out of date: paste the table printed above into it"
    );
}
