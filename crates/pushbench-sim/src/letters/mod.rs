//! Push-Alphabet letters: the capitals A–Z of DejaVu Sans (Book) as block geometry.
//!
//! Pipeline, per letter (see `docs/letters.md`): parse the embedded font with ttf-parser,
//! flatten the curves to within [`FLATTEN_TOLERANCE_PX`] px, flip to the screen frame (y down),
//! scale to a [`LETTER_HEIGHT`] px tall bounding box, sort contours into the exterior and its
//! holes by containment, simplify with a topology-preserving Douglas–Peucker of
//! [`SIMPLIFY_TOLERANCE`] px, put the body origin at the area centroid of that final polygon,
//! then cut it into convex pieces (earcut + Hertel–Mehlhorn) for Chipmunk. Mass 1 is spread
//! uniformly; the moment comes from the exact boundary integral (exterior minus holes).
//!
//! Letters are built on first use and cached for the life of the process.

mod glyph;

use crate::SimError;
use crate::block::BlockGeometry;
use crate::geometry::Point;
use pushbench_planar::polygon::{
    area_with_holes, bounds, centroid, centroid_with_holes, convex_pieces, point_in_ring,
    polar_moment_with_holes, polar_second_moment, signed_area, simplify_rings, with_negative_area,
    with_positive_area,
};
use std::sync::OnceLock;

pub use glyph::FLATTEN_TOLERANCE_PX;

/// The 26 Push-Alphabet letters, in order; each is a valid argument of [`letter`].
pub const LETTERS: [char; 26] = [
    'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H', 'I', 'J', 'K', 'L', 'M', 'N', 'O', 'P', 'Q', 'R', 'S',
    'T', 'U', 'V', 'W', 'X', 'Y', 'Z',
];

/// Bounding-box height of every letter before simplification, px (the T is 120 px tall).
pub const LETTER_HEIGHT: f64 = 140.0;

/// Douglas–Peucker tolerance of the simplification, px: few vertices (at most 35 per letter)
/// for Chipmunk and coverage, at a shape error of at most 2 px.
pub const SIMPLIFY_TOLERANCE: f64 = 2.0;

/// A letter's outline before simplification (fine polyline), in the letter's body frame.
///
/// Exposed so tests and figures can compare the simplified block against the real glyph.
#[derive(Debug, Clone, PartialEq)]
pub struct LetterOutline {
    /// Outer ring, px, positive signed area (shoelace), no closing duplicate.
    pub exterior: Vec<Point>,
    /// Hole rings, px, negative signed area, ordered top to bottom.
    pub holes: Vec<Vec<Point>>,
}

/// Summary numbers of one letter, for docs, tables and figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LetterStats {
    /// The capital.
    pub letter: char,
    /// Area of the simplified polygon (holes subtracted), px².
    pub area_px2: f64,
    /// Number of holes.
    pub holes: usize,
    /// Number of convex pieces (Chipmunk shapes).
    pub pieces: usize,
    /// Vertices of the simplified exterior and holes together.
    pub vertices: usize,
    /// Moment of inertia about the centre of mass for mass 1, px².
    pub moment: f64,
    /// Body-frame bounding box `[min_x, min_y, max_x, max_y]` of the simplified polygon, px.
    pub bbox: [f64; 4],
}

/// Everything built for one letter.
#[derive(Debug)]
struct Built {
    geometry: BlockGeometry,
    outline: LetterOutline,
}

static CACHE: [OnceLock<Result<Built, SimError>>; 26] = [const { OnceLock::new() }; 26];

/// Index of `ch` in [`LETTERS`], or the error for anything else.
fn slot(ch: char) -> Result<usize, SimError> {
    if ch.is_ascii_uppercase() {
        Ok(usize::from(ch as u8 - b'A'))
    } else {
        Err(SimError::UnknownLetter(ch.to_string()))
    }
}

fn built(ch: char) -> Result<&'static Built, SimError> {
    CACHE[slot(ch)?]
        .get_or_init(|| build(ch))
        .as_ref()
        .map_err(Clone::clone)
}

/// The block geometry of capital `ch` ('A'..='Z'), built once and cached.
///
/// Body origin = area centroid = centre of gravity; mass 1; pieces are strictly convex and
/// tile the polygon. Anything other than an ASCII capital gives [`SimError::UnknownLetter`].
pub fn letter(ch: char) -> Result<&'static BlockGeometry, SimError> {
    built(ch).map(|b| &b.geometry)
}

/// The unsimplified (finely flattened) outline of `ch` in the same body frame as [`letter`].
///
/// Its bounding box is exactly [`LETTER_HEIGHT`] px tall.
pub fn letter_outline(ch: char) -> Result<&'static LetterOutline, SimError> {
    built(ch).map(|b| &b.outline)
}

/// Summary numbers of `ch` (area, holes, pieces, moment, bounding box) for docs and figures.
pub fn letter_stats(ch: char) -> Result<LetterStats, SimError> {
    let g = letter(ch)?;
    Ok(LetterStats {
        letter: ch,
        area_px2: area_with_holes(&g.exterior, &g.holes),
        holes: g.holes.len(),
        pieces: g.pieces.len(),
        vertices: g.exterior.len() + g.holes.iter().map(Vec::len).sum::<usize>(),
        moment: g.moment,
        bbox: bounds(&g.exterior),
    })
}

/// The table of all 26 letters in Markdown (area, holes, pieces, vertices, moment, size), as
/// `docs/letters.md` shows it; regenerate with `cargo run -p pushbench-sim --example letter_table`.
pub fn letter_table_markdown() -> Result<String, SimError> {
    let mut out = String::from(
        "| letter | area (px²) | holes | pieces | vertices | moment about CoM (px², mass 1) | width × height (px) |\n\
         | :-: | --: | --: | --: | --: | --: | --: |\n",
    );
    for ch in LETTERS {
        let s = letter_stats(ch)?;
        out.push_str(&format!(
            "| {} | {:.1} | {} | {} | {} | {:.1} | {:.1} × {:.1} |\n",
            s.letter,
            s.area_px2,
            s.holes,
            s.pieces,
            s.vertices,
            s.moment,
            s.bbox[2] - s.bbox[0],
            s.bbox[3] - s.bbox[1]
        ));
    }
    Ok(out)
}

/// Moment about the centre of gravity summed over the convex pieces, each about its own
/// centroid plus the parallel-axis term (what Chipmunk adds up shape by shape).
pub fn moment_from_pieces(g: &BlockGeometry) -> f64 {
    let area: f64 = g.pieces.iter().map(|p| signed_area(p).abs()).sum();
    let density = g.mass / area;
    g.pieces
        .iter()
        .map(|p| {
            let c = centroid(p);
            let local: Vec<Point> = p.iter().map(|v| [v[0] - c[0], v[1] - c[1]]).collect();
            let m = density * signed_area(p).abs();
            let d = [c[0] - g.center_of_gravity[0], c[1] - g.center_of_gravity[1]];
            density * polar_second_moment(&local) + m * (d[0] * d[0] + d[1] * d[1])
        })
        .sum()
}

/// Moment about the centre of gravity from boundary integrals over the exterior minus holes,
/// independent of the decomposition.
pub fn moment_from_boundary(g: &BlockGeometry) -> f64 {
    let shift = |r: &[Point]| -> Vec<Point> {
        r.iter()
            .map(|v| [v[0] - g.center_of_gravity[0], v[1] - g.center_of_gravity[1]])
            .collect()
    };
    let exterior = shift(&g.exterior);
    let holes: Vec<Vec<Point>> = g.holes.iter().map(|h| shift(h)).collect();
    g.mass / area_with_holes(&exterior, &holes) * polar_moment_with_holes(&exterior, &holes)
}

/// Translates every ring by `-c`.
fn shifted(rings: &[Vec<Point>], c: Point) -> Vec<Vec<Point>> {
    rings
        .iter()
        .map(|r| r.iter().map(|v| [v[0] - c[0], v[1] - c[1]]).collect())
        .collect()
}

/// Builds one letter from the font (uncached).
fn build(ch: char) -> Result<Built, SimError> {
    let rings = glyph::glyph_rings(ch, LETTER_HEIGHT)?;
    // Containment depth sorts rings: even = outer boundary, odd = hole.
    let depth: Vec<usize> = (0..rings.len())
        .map(|i| {
            (0..rings.len())
                .filter(|&j| j != i && point_in_ring(rings[i][0], &rings[j]))
                .count()
        })
        .collect();
    let outers: Vec<usize> = (0..rings.len()).filter(|&i| depth[i] == 0).collect();
    if outers.len() != 1 || depth.iter().any(|&d| d > 1) {
        return Err(SimError::Geometry(format!(
            "letter {ch:?} has {} outer contours and nesting depth {}; expected one outer ring with holes",
            outers.len(),
            depth.iter().max().copied().unwrap_or(0)
        )));
    }
    let mut fine = vec![with_positive_area(&rings[outers[0]])];
    let mut holes: Vec<Vec<Point>> = (0..rings.len())
        .filter(|&i| depth[i] == 1)
        .map(|i| with_negative_area(&rings[i]))
        .collect();
    holes.sort_by(|a, b| {
        let (ca, cb) = (centroid(a), centroid(b));
        ca[1].total_cmp(&cb[1]).then(ca[0].total_cmp(&cb[0]))
    });
    fine.extend(holes);

    let mut simple = simplify_rings(&fine, SIMPLIFY_TOLERANCE)?;
    // Origin at the area centroid of the final polygon; a second pass removes the rounding
    // left by the first.
    let mut offset = [0.0, 0.0];
    for _ in 0..2 {
        let c = centroid_with_holes(&simple[0], &simple[1..]);
        simple = shifted(&simple, c);
        offset = [offset[0] + c[0], offset[1] + c[1]];
    }
    let fine = shifted(&fine, offset);
    let exterior = simple[0].clone();
    let holes = simple[1..].to_vec();
    let pieces = convex_pieces(&exterior, &holes)?;
    let mut geometry = BlockGeometry {
        name: ch.to_string(),
        exterior,
        holes,
        pieces,
        mass: 1.0,
        moment: 0.0,
        center_of_gravity: [0.0, 0.0],
    };
    geometry.moment = moment_from_boundary(&geometry);
    Ok(Built {
        geometry,
        outline: LetterOutline {
            exterior: fine[0].clone(),
            holes: fine[1..].to_vec(),
        },
    })
}
