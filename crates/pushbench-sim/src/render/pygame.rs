//! pygame 2.6.1's `src_c/draw.c` rasterisers, re-expressed in Rust.
//!
//! Each function reproduces the pixel rules of its pygame counterpart, including its
//! integer/float mix and clipping to the surface (the surface's clip rectangle is the whole
//! image here). Only what gym_pusht's `DrawOptions` reaches is covered: filled polygons,
//! filled circles, `lines` of any width, and single anti-aliased lines.
//!
//! They draw onto a [`Surface`], which may store only the pixels somebody will read (see
//! there).

use super::Rgb8Image;

/// Scratch buffers reused across draw calls, so rasterising allocates nothing per op.
#[derive(Debug, Default, Clone)]
pub(crate) struct Scratch {
    /// Integer vertices of the polygon being filled.
    pub(crate) pts: Vec<[i32; 2]>,
    /// Scanline intersections (`x_intersect` in draw.c).
    xs: Vec<i32>,
    /// The polygon's non-horizontal edges.
    edges: Vec<[i32; 4]>,
}

impl Rgb8Image {
    /// Fills `x1..=x2` of row `y`; both ends must already be inside the image.
    #[inline]
    pub(crate) fn fill_span(&mut self, y: usize, x1: usize, x2: usize, c: [u8; 3]) {
        let row = y * self.width * 3;
        let span = &mut self.data[row + x1 * 3..row + (x2 + 1) * 3];
        // Four pixels per store: the 3-byte pattern repeats every 12 bytes.
        let pattern = [
            c[0], c[1], c[2], c[0], c[1], c[2], c[0], c[1], c[2], c[0], c[1], c[2],
        ];
        let mut chunks = span.chunks_exact_mut(12);
        for chunk in &mut chunks {
            chunk.copy_from_slice(&pattern);
        }
        let rest = chunks.into_remainder();
        let n = rest.len();
        rest.copy_from_slice(&pattern[..n]);
    }
}

/// No storage slot: the row or column is not kept.
const NONE: u32 = u32::MAX;

/// A rectangle of storage pixels, inclusive on both ends; empty when `r0 > r1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Region {
    pub(crate) r0: usize,
    pub(crate) r1: usize,
    pub(crate) c0: usize,
    pub(crate) c1: usize,
}

impl Region {
    /// The region holding no pixel.
    pub(crate) const EMPTY: Region = Region {
        r0: usize::MAX,
        r1: 0,
        c0: usize::MAX,
        c1: 0,
    };

    /// Whether no pixel is inside.
    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.r0 > self.r1
    }

    /// Grows to include columns `c0..=c1` of row `r`.
    #[inline]
    fn include(&mut self, r: usize, c0: usize, c1: usize) {
        self.r0 = self.r0.min(r);
        self.r1 = self.r1.max(r);
        self.c0 = self.c0.min(c0);
        self.c1 = self.c1.max(c1);
    }

    /// The smallest region holding both.
    pub(crate) fn union(self, o: Region) -> Region {
        Region {
            r0: self.r0.min(o.r0),
            r1: self.r1.max(o.r1),
            c0: self.c0.min(o.c0),
            c1: self.c1.max(o.c1),
        }
    }

    /// The pixels in both.
    pub(crate) fn intersection(&self, o: &Region) -> Region {
        let r = Region {
            r0: self.r0.max(o.r0),
            r1: self.r1.min(o.r1),
            c0: self.c0.max(o.c0),
            c1: self.c1.min(o.c1),
        };
        if r.r0 > r.r1 || r.c0 > r.c1 {
            Region::EMPTY
        } else {
            r
        }
    }

    /// Whether the two share a pixel.
    pub(crate) fn intersects(&self, o: &Region) -> bool {
        !self.is_empty()
            && !o.is_empty()
            && self.r0 <= o.r1
            && o.r0 <= self.r1
            && self.c0 <= o.c1
            && o.c0 <= self.c1
    }
}

impl Default for Region {
    fn default() -> Self {
        Region::EMPTY
    }
}

/// A pygame surface of a logical size whose pixels are stored only on chosen rows and
/// columns.
///
/// A small observation is a resize of the 512 canvas that reads only some of its rows and
/// columns (about 2 × 96 of each at 96 px), so only those are stored (compactly, in
/// order) and written. Every pixel rule, clipping included, still works on the logical
/// canvas: a stored pixel ends up exactly as on a fully drawn canvas. With every row and
/// column kept it is a plain canvas. The surface also records which stored pixels were
/// written ([`Surface::take_touched`]), so a caller can undo or resample just those.
#[derive(Debug, Clone, Default)]
pub(crate) struct Surface {
    /// The stored pixels: `rows kept × columns kept`.
    pub(crate) img: Rgb8Image,
    w: i32,
    h: i32,
    /// Logical row → storage row, or `NONE`.
    row_slot: Vec<u32>,
    /// Logical column → storage column, or `NONE`.
    col_slot: Vec<u32>,
    /// For each logical column `x` (and `w`): the first storage column at or after `x`.
    col_from: Vec<u32>,
    /// The stored logical rows, ascending (storage row `k` is logical row `rows[k]`).
    rows: Vec<i32>,
    /// For each logical row `y` (and `h`): the first storage row at or after `y`.
    row_from: Vec<u32>,
    touched: Region,
}

impl Surface {
    /// Sets a `w × h` logical surface that keeps the given logical rows and columns
    /// (ascending, no repeats; `None` keeps all). Pixel values are left as they are.
    pub(crate) fn set_layout(
        &mut self,
        w: usize,
        h: usize,
        rows: Option<&[usize]>,
        cols: Option<&[usize]>,
    ) {
        fn slots(n: usize, keep: Option<&[usize]>, out: &mut Vec<u32>) -> usize {
            out.clear();
            match keep {
                None => out.extend((0..n).map(|i| i as u32)),
                Some(keep) => {
                    out.resize(n, NONE);
                    for (slot, &i) in keep.iter().enumerate() {
                        out[i] = slot as u32;
                    }
                }
            }
            keep.map_or(n, <[usize]>::len)
        }
        self.w = w as i32;
        self.h = h as i32;
        let stored_rows = slots(h, rows, &mut self.row_slot);
        let stored_cols = slots(w, cols, &mut self.col_slot);
        self.col_from.clear();
        let mut next = 0u32;
        for x in 0..=w {
            self.col_from.push(next);
            if x < w && self.col_slot[x] != NONE {
                next += 1;
            }
        }
        self.rows.clear();
        self.row_from.clear();
        for y in 0..=h {
            self.row_from.push(self.rows.len() as u32);
            if y < h && self.row_slot[y] != NONE {
                self.rows.push(y as i32);
            }
        }
        self.img.width = stored_cols;
        self.img.height = stored_rows;
        self.img.data.resize(stored_cols * stored_rows * 3, 0);
        self.touched = Region::EMPTY;
    }

    /// Fills every stored pixel with `c` (not recorded as touched).
    pub(crate) fn fill(&mut self, c: [u8; 3]) {
        if c[0] == c[1] && c[1] == c[2] {
            self.img.data.fill(c[0]); // memset: white canvases are the common case
        } else {
            for px in self.img.data.chunks_exact_mut(3) {
                px.copy_from_slice(&c);
            }
        }
    }

    /// The stored pixels written since the last call (or since the layout was set).
    pub(crate) fn take_touched(&mut self) -> Region {
        std::mem::replace(&mut self.touched, Region::EMPTY)
    }

    #[inline]
    fn width(&self) -> i32 {
        self.w
    }

    #[inline]
    fn height(&self) -> i32 {
        self.h
    }

    /// The storage rows holding logical rows `y0..=y1` (inside the surface).
    #[inline]
    fn stored_rows(&self, y0: i32, y1: i32) -> std::ops::Range<usize> {
        if y1 < y0 {
            return 0..0;
        }
        self.row_from[y0 as usize] as usize..self.row_from[y1 as usize + 1] as usize
    }

    /// The logical row of storage row `k`.
    #[inline]
    fn stored_row(&self, k: usize) -> i32 {
        self.rows[k]
    }

    /// The storage byte offset of pixel `(x, y)`, if it is inside and stored.
    #[inline]
    fn slot(&self, x: i32, y: i32) -> Option<(usize, usize)> {
        if !self.inside(x, y) {
            return None;
        }
        let (r, c) = (self.row_slot[y as usize], self.col_slot[x as usize]);
        (r != NONE && c != NONE).then_some((r as usize, c as usize))
    }

    /// `set_at`: one pixel, ignored outside the surface.
    #[inline]
    fn set_at(&mut self, x: i32, y: i32, c: [u8; 3]) {
        if let Some((r, col)) = self.slot(x, y) {
            self.put(r, col, c);
        }
    }

    /// Writes stored pixel `(r, col)`.
    #[inline]
    fn put(&mut self, r: usize, col: usize, c: [u8; 3]) {
        let i = (r * self.img.width + col) * 3;
        self.img.data[i..i + 3].copy_from_slice(&c);
        self.touched.include(r, col, col);
    }

    /// Reads stored pixel `(r, col)`.
    #[inline]
    fn get(&self, r: usize, col: usize) -> [u8; 3] {
        let i = (r * self.img.width + col) * 3;
        [self.img.data[i], self.img.data[i + 1], self.img.data[i + 2]]
    }

    /// `set_at(x, y)` for every `y` in `y1..=y2`: a vertical run, clipped.
    #[inline]
    fn vline_clip(&mut self, x: i32, y1: i32, y2: i32, c: [u8; 3]) {
        if x < 0 || x >= self.width() {
            return;
        }
        let col = self.col_slot[x as usize];
        if col == NONE {
            return; // the whole run is in a column nobody reads
        }
        for y in y1.max(0)..=y2.min(self.height() - 1) {
            let r = self.row_slot[y as usize];
            if r != NONE {
                self.put(r as usize, col as usize, c);
            }
        }
    }

    /// `inside_clip`: the clip rectangle is the whole surface.
    #[inline]
    fn inside(&self, x: i32, y: i32) -> bool {
        x >= 0 && y >= 0 && x < self.width() && y < self.height()
    }

    /// `drawhorzlineclipbounding`: a horizontal run, ends in either order, clipped.
    #[inline]
    fn hline_clip(&mut self, x1: i32, y: i32, x2: i32, c: [u8; 3]) {
        let (w, h) = (self.width(), self.height());
        if y < 0 || y >= h {
            return;
        }
        let r = self.row_slot[y as usize];
        if r == NONE {
            return;
        }
        let (lo, hi) = if x2 < x1 { (x2, x1) } else { (x1, x2) };
        let (lo, hi) = (lo.max(0), hi.min(w - 1));
        if hi < 0 || lo >= w {
            return;
        }
        let (c0, c1) = (
            self.col_from[lo as usize] as usize,
            self.col_from[hi as usize + 1] as usize,
        );
        if c0 >= c1 {
            return; // no stored column in the run
        }
        self.img.fill_span(r as usize, c0, c1 - 1, c);
        self.touched.include(r as usize, c0, c1 - 1);
    }
}

/// `pygame.draw.polygon(surf, c, pts)` with width 0 (`draw_fillpoly`).
///
/// Scanline fill over integer rows with pygame's half-open edge rule (an edge covers
/// `y1 <= y < y2`, plus the bottom row), intersections truncated toward zero, and a final
/// pass that paints interior horizontal edges the scan misses.
pub(crate) fn fill_polygon(
    img: &mut Surface,
    pts: &[[i32; 2]],
    edges: &mut Vec<[i32; 4]>,
    xs: &mut Vec<i32>,
    c: [u8; 3],
) {
    let n = pts.len();
    if n < 3 {
        return; // pygame raises ValueError for fewer than 3 points.
    }
    let miny = pts.iter().map(|p| p[1]).min().unwrap_or(0);
    let maxy = pts.iter().map(|p| p[1]).max().unwrap_or(0);
    if miny == maxy {
        let minx = pts.iter().map(|p| p[0]).min().unwrap_or(0);
        let maxx = pts.iter().map(|p| p[0]).max().unwrap_or(0);
        img.hline_clip(minx, miny, maxx, c);
        return;
    }
    // Each non-horizontal edge as (x1, y1, x2, y2) with y1 < y2, as draw.c orders it per row.
    edges.clear();
    for i in 0..n {
        let prev = if i == 0 { n - 1 } else { i - 1 };
        let (pa, pb) = (pts[prev], pts[i]);
        if pa[1] < pb[1] {
            edges.push([pa[0], pa[1], pb[0], pb[1]]);
        } else if pa[1] > pb[1] {
            edges.push([pb[0], pb[1], pa[0], pa[1]]);
        }
    }
    // Rows outside the image draw nothing, and rows not stored are never read: the scan
    // visits only the stored rows in range.
    let y_start = miny.max(0);
    let y_end = maxy.min(img.height() - 1);
    let rows = img.stored_rows(y_start, y_end);
    for k in rows {
        let y = img.stored_row(k);
        xs.clear();
        for &[x1, y1, x2, y2] in edges.iter() {
            if (y >= y1 && y < y2) || (y == maxy && y2 == maxy) {
                let (yf, x1f, y1f) = (f64::from(y), f64::from(x1), f64::from(y1));
                let x = (yf - y1f) * (f64::from(x2) - x1f) / (f64::from(y2) - y1f) + x1f;
                xs.push(x as i32);
            }
        }
        xs.sort_unstable();
        for pair in xs.chunks_exact(2) {
            img.hline_clip(pair[0], y, pair[1], c);
        }
    }
    for i in 0..n {
        let prev = if i == 0 { n - 1 } else { i - 1 };
        let y = pts[i][1];
        if miny < y && pts[prev][1] == y && y < maxy {
            img.hline_clip(pts[i][0], y, pts[prev][0], c);
        }
    }
}

/// `pygame.draw.circle(surf, c, (x0, y0), radius)` with width 0 (`draw_circle_filled`).
///
/// Includes `circle()`'s early exits: nothing for `radius < 1` or a centre farther than
/// `radius` outside the clip rectangle.
pub(crate) fn fill_circle(img: &mut Surface, x0: i32, y0: i32, radius: i32, c: [u8; 3]) {
    let (w, h) = (img.width(), img.height());
    if radius < 1 {
        return;
    }
    if x0 > w + radius || x0 < -radius || y0 > h + radius || y0 < -radius {
        return;
    }
    let mut f = 1 - radius;
    let mut ddf_x = 0;
    let mut ddf_y = -2 * radius;
    let mut x = 0;
    let mut y = radius;
    while x < y {
        if f >= 0 {
            y -= 1;
            ddf_y += 2;
            f += ddf_y;
        }
        x += 1;
        ddf_x += 2;
        f += ddf_x + 1;
        // pygame only draws the y-rows when y is about to step down.
        if f >= 0 {
            img.hline_clip(x0 - x, y0 + y - 1, x0 + x - 1, c);
            img.hline_clip(x0 - x, y0 - y, x0 + x - 1, c);
        }
        img.hline_clip(x0 - y, y0 + x - 1, x0 + y - 1, c);
        img.hline_clip(x0 - y, y0 - x, x0 + y - 1, c);
    }
}

/// pygame's `clip_line` (Liang–Barsky in doubles, rounding half away from zero).
/// Returns false when the segment misses the clip rectangle.
fn clip_line(img: &Surface, x1: &mut i32, y1: &mut i32, x2: &mut i32, y2: &mut i32) -> bool {
    let (cw, ch) = (img.width(), img.height());
    let p1 = *x1 - *x2;
    let p2 = -p1;
    let p3 = *y1 - *y2;
    let p4 = -p3;
    let q1 = *x1;
    let q2 = cw - *x1;
    let q3 = *y1;
    let q4 = ch - *y1;
    let (old_x1, old_y1) = (*x1, *y1);
    let mut nmax = 0.0f64;
    let mut pmin = 1.0f64;
    if (p1 == 0 && q1 < 0) || (p2 == 0 && q2 < 0) || (p3 == 0 && q3 < 0) || (p4 == 0 && q4 < 0) {
        return false;
    }
    let mut narrow = |p: i32, q_a: i32, q_b: i32, p_b: i32| {
        let r1 = f64::from(q_a) / f64::from(p);
        let r2 = f64::from(q_b) / f64::from(p_b);
        if p < 0 {
            nmax = nmax.max_c(r1);
            pmin = pmin.min_c(r2);
        } else {
            nmax = nmax.max_c(r2);
            pmin = pmin.min_c(r1);
        }
    };
    if p1 != 0 {
        narrow(p1, q1, q2, p2);
    }
    if p3 != 0 {
        narrow(p3, q3, q4, p4);
    }
    if nmax > pmin {
        return false;
    }
    let round_away = |v: f64| (if v < 0.0 { v - 0.5 } else { v + 0.5 }) as i32;
    *x1 = old_x1 + round_away(f64::from(p2) * nmax);
    *y1 = old_y1 + round_away(f64::from(p4) * nmax);
    *x2 = old_x1 + round_away(f64::from(p2) * pmin);
    *y2 = old_y1 + round_away(f64::from(p4) * pmin);
    true
}

/// `if (r > nmax) nmax = r;` and friends, written so NaN behaves as in C (no update).
trait CMinMax {
    fn max_c(self, r: Self) -> Self;
    fn min_c(self, r: Self) -> Self;
}

impl CMinMax for f64 {
    #[inline]
    fn max_c(self, r: f64) -> f64 {
        if r > self { r } else { self }
    }
    #[inline]
    fn min_c(self, r: f64) -> f64 {
        if r < self { r } else { self }
    }
}

#[inline]
fn sign(x: i32, y: i32) -> i32 {
    if x > 0 {
        1
    } else if x < 0 {
        -1
    } else {
        y
    }
}

/// `pygame.draw.lines(surf, c, False, [p1, p2], width)` for one segment (`draw_line_width`).
///
/// A Bresenham walk that paints a `width`-pixel run across the minor axis at each step
/// (rows for steep lines, columns otherwise), after pygame's own clipping and its
/// peculiar continuation past the clipped end.
pub(crate) fn line_width(
    img: &mut Surface,
    mut x1: i32,
    mut y1: i32,
    mut x2: i32,
    mut y2: i32,
    width: i32,
    c: [u8; 3],
) {
    if width < 1 {
        return;
    }
    let (end_x, end_y) = (x2, y2);
    // Thickness grows along x for steep lines (flat top/bottom ends).
    let xinc = (x1 - x2).abs() <= (y1 - y2).abs();
    let dx = (x2 - x1).abs();
    let sx = if x1 < x2 { 1 } else { -1 };
    let dy = (y2 - y1).abs();
    let sy = if y1 < y2 { 1 } else { -1 };
    let mut err = (if dx > dy { dx } else { -dy }) / 2;
    if !clip_line(img, &mut x1, &mut y1, &mut x2, &mut y2) {
        return;
    }
    if width == 1 {
        line(img, x1, y1, x2, y2, c);
        return;
    }
    let (mut left_top, mut right_bottom) = if xinc {
        (x1 - (width - 1) / 2, x1 + width / 2)
    } else {
        (y1 - (width - 1) / 2, y1 + width / 2)
    };
    let paint = |img: &mut Surface, x1: i32, y1: i32, lt: i32, rb: i32| {
        if xinc {
            img.hline_clip(lt, y1, rb, c);
        } else {
            img.vline_clip(x1, lt, rb, c);
        }
    };
    while sign(x1 - x2, sx) != sx || sign(y1 - y2, sy) != sy {
        paint(img, x1, y1, left_top, right_bottom);
        let e2 = err;
        if e2 > -dx {
            err -= dy;
            x1 += sx;
            if xinc {
                left_top += sx;
                right_bottom += sx;
            }
        }
        if e2 < dy {
            err += dx;
            y1 += sy;
            if !xinc {
                left_top += sy;
                right_bottom += sy;
            }
        }
    }
    if xinc {
        while y1 != end_y && (img.inside(left_top, y1) || img.inside(right_bottom, y1)) {
            img.hline_clip(left_top, y1, right_bottom, c);
            let e2 = err;
            if e2 > -dx {
                err -= dy;
                left_top += sx;
                right_bottom += sx;
            }
            if e2 < dy {
                err += dx;
                y1 += sy;
            }
        }
        img.hline_clip(left_top, y1, right_bottom, c);
    } else {
        while x1 != end_x && (img.inside(x1, left_top) || img.inside(x1, right_bottom)) {
            img.vline_clip(x1, left_top, right_bottom, c);
            let e2 = err;
            if e2 > -dx {
                err -= dy;
                x1 += sx;
            }
            if e2 < dy {
                err += dx;
                left_top += sy;
                right_bottom += sy;
            }
        }
        img.vline_clip(x1, left_top, right_bottom, c);
    }
}

/// pygame's 1-px `draw_line` (Bresenham, with straight-line fast paths).
pub(crate) fn line(img: &mut Surface, mut x1: i32, mut y1: i32, x2: i32, y2: i32, c: [u8; 3]) {
    if x1 == x2 && y1 == y2 {
        img.set_at(x1, y1, c);
        return;
    }
    if y1 == y2 {
        let d = if x1 < x2 { 1 } else { -1 };
        for k in 0..=(x1 - x2).abs() {
            img.set_at(x1 + d * k, y1, c);
        }
        return;
    }
    if x1 == x2 {
        let d = if y1 < y2 { 1 } else { -1 };
        for k in 0..=(y1 - y2).abs() {
            img.set_at(x1, y1 + d * k, c);
        }
        return;
    }
    let dx = (x2 - x1).abs();
    let sx = if x1 < x2 { 1 } else { -1 };
    let dy = (y2 - y1).abs();
    let sy = if y1 < y2 { 1 } else { -1 };
    let mut err = (if dx > dy { dx } else { -dy }) / 2;
    while x1 != x2 || y1 != y2 {
        img.set_at(x1, y1, c);
        let e2 = err;
        if e2 > -dx {
            err -= dy;
            x1 += sx;
        }
        if e2 < dy {
            err += dx;
            y1 += sy;
        }
    }
    img.set_at(x2, y2, c);
}

/// `get_antialiased_color` with blending: `brightness` of `c` over the current pixel,
/// computed in `f32` and truncated, as pygame does.
#[inline]
fn aa_put(img: &mut Surface, x: i32, y: i32, c: [u8; 3], brightness: f32) {
    let Some((r, col)) = img.slot(x, y) else {
        return;
    };
    let bg = img.get(r, col);
    let mix =
        |fg: u8, bg: u8| (brightness * f32::from(fg) + (1.0 - brightness) * f32::from(bg)) as u8;
    img.put(
        r,
        col,
        [mix(c[0], bg[0]), mix(c[1], bg[1]), mix(c[2], bg[2])],
    );
}

/// `pygame.draw.aaline` / one segment of `aalines` with `blend=1` (pygame 2.6's Xiaolin
/// Wu variant, `draw_aaline`), in `f32` like the C code.
pub(crate) fn aaline(img: &mut Surface, from: [f32; 2], to: [f32; 2], c: [u8; 3]) {
    let [mut from_x, mut from_y] = from;
    let [mut to_x, mut to_y] = to;
    let mut dx = to_x - from_x;
    let mut dy = to_y - from_y;

    if f64::from(dx.abs()) < 0.0001 && f64::from(dy.abs()) < 0.0001 {
        let x = (f64::from(from_x) + 0.5).floor() as i32;
        let y = (f64::from(from_y) + 0.5).floor() as i32;
        aa_put(img, x, y, c, 1.0);
        return;
    }

    let mut clip_left = -1.0f32;
    let mut clip_right = clip_left + img.width() as f32 + 1.0;
    let mut clip_top = -1.0f32;
    let mut clip_bottom = clip_top + img.height() as f32 + 1.0;

    let steep = dx.abs() < dy.abs();
    if steep {
        std::mem::swap(&mut from_x, &mut from_y);
        std::mem::swap(&mut to_x, &mut to_y);
        std::mem::swap(&mut dx, &mut dy);
        std::mem::swap(&mut clip_left, &mut clip_top);
        std::mem::swap(&mut clip_right, &mut clip_bottom);
    }
    if dx < 0.0 {
        std::mem::swap(&mut from_x, &mut to_x);
        std::mem::swap(&mut from_y, &mut to_y);
        dx = -dx;
        dy = -dy;
    }
    if to_x <= clip_left || from_x >= clip_right {
        return;
    }
    let gradient = dy / dx;
    if from_x < clip_left {
        from_y += gradient * (clip_left - from_x);
        from_x = clip_left;
    }
    if to_x > clip_right {
        to_y += gradient * (clip_right - to_x);
        to_x = clip_right;
    }
    if gradient > 0.0 {
        if to_y <= clip_top || from_y >= clip_bottom {
            return;
        }
        if from_y < clip_top {
            from_x += (clip_top - from_y) / gradient;
            from_y = clip_top;
        }
        if to_y > clip_bottom {
            to_x += (clip_bottom - to_y) / gradient;
            to_y = clip_bottom;
        }
    } else {
        if from_y <= clip_top || to_y >= clip_bottom {
            return;
        }
        if to_y < clip_top {
            to_x += (clip_top - to_y) / gradient;
            to_y = clip_top;
        }
        if from_y > clip_bottom {
            from_x += (clip_bottom - from_y) / gradient;
            from_y = clip_bottom;
        }
    }
    // Shifted one pixel down so that truncation acts as floor; drawn one higher.
    from_y += 1.0;
    to_y += 1.0;

    // Plots at (major, minor) in the un-swapped frame.
    let plot = |img: &mut Surface, major: i32, minor: i32, b: f32| {
        if steep {
            aa_put(img, minor, major, c, b);
        } else {
            aa_put(img, major, minor, c, b);
        }
    };

    let mut x_pixel_start = from_x as i32;
    let mut intersect_y = from_y + gradient * (x_pixel_start as f32 - from_x);
    let y_endpoint = intersect_y;
    if to_x > clip_left + 1.0 {
        let x_gap = (1 + x_pixel_start) as f32 - from_x;
        let brightness = y_endpoint - (y_endpoint as i32) as f32;
        let minor = y_endpoint as i32;
        if ((y_endpoint as i32) as f32) < y_endpoint {
            plot(img, x_pixel_start, minor, brightness * x_gap);
        }
        plot(img, x_pixel_start, minor - 1, (1.0 - brightness) * x_gap);
        intersect_y += gradient;
        x_pixel_start += 1;
    }
    let x_pixel_end = f64::from(to_x).ceil() as i32;
    if from_x < clip_right - 1.0 {
        let y_endpoint = to_y + gradient * (x_pixel_end as f32 - to_x);
        let x_gap = (1 - x_pixel_end) as f32 + to_x;
        let brightness = y_endpoint - (y_endpoint as i32) as f32;
        let minor = y_endpoint as i32;
        if ((y_endpoint as i32) as f32) < y_endpoint {
            plot(img, x_pixel_end, minor, brightness * x_gap);
        }
        plot(img, x_pixel_end, minor - 1, (1.0 - brightness) * x_gap);
    }
    for x in x_pixel_start..x_pixel_end {
        let y = intersect_y as i32;
        let brightness = 1.0 - intersect_y + y as f32;
        plot(img, x, y - 1, brightness);
        if (y as f32) < intersect_y {
            plot(img, x, y, 1.0 - brightness);
        }
        intersect_y += gradient;
    }
}

/// `fill_polygon` over the integer points already in `scratch.pts`.
pub(crate) fn fill_scratch_polygon(img: &mut Surface, scratch: &mut Scratch, c: [u8; 3]) {
    let Scratch { pts, xs, edges } = scratch;
    fill_polygon(img, pts, edges, xs, c);
}
