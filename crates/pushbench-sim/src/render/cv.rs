//! OpenCV 4.x's `cv2.resize(INTER_LINEAR)` for 8-bit images and `cv2.drawMarker`, as the
//! opencv-python wheels gym_pusht runs on compute them.
//!
//! The resize is OpenCV's separable fixed-point bilinear (`resizeGeneric_` with
//! `HResizeLinear` / `VResizeLinear`): 11-bit coefficients, half-pixel centres, border
//! clamping, and the vertical pass rounded the way the SIMD kernel `VResizeLinearVec_32s8u`
//! rounds (each row product pre-shifted by 4 and truncated with a 16-bit high multiply).
//! That kernel, not the scalar `(a*b0 + c*b1 + 2^21) >> 22`, is what produces the wheels'
//! output, at every column (checked against cv2 4.14 for many sizes).

use super::Rgb8Image;

/// `INTER_RESIZE_COEF_BITS`: coefficients are fractions of 2048.
const COEF_SCALE: f32 = 2048.0;
const XY_SHIFT: u32 = 16;
const XY_ONE: i64 = 1 << XY_SHIFT;

/// One destination column's horizontal taps: byte offsets of its two source pixels in a
/// row and their weights (the second offset repeats the first at the right border).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Tap {
    p0: usize,
    p1: usize,
    a0: i32,
    a1: i32,
}

/// Precomputed sampling tables for one (source, destination) size pair.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct ResizePlan {
    src: (usize, usize),
    dst: (usize, usize),
    taps: Vec<Tap>,
    /// Per destination row: the two (clamped) source rows and their weights.
    yofs: Vec<[usize; 2]>,
    beta: Vec<[u16; 2]>,
}

/// `saturate_cast<short>(float)`: round half to even, then clamp.
#[inline]
fn sat_short(v: f32) -> i32 {
    (v.round_ties_even() as i32).clamp(i32::from(i16::MIN), i32::from(i16::MAX))
}

impl ResizePlan {
    pub(crate) fn new(src_w: usize, src_h: usize, dst_w: usize, dst_h: usize) -> Self {
        // cv::resize derives inv_scale = dst / src; hal::resize inverts it again.
        let scale_x = 1.0 / (dst_w as f64 / src_w as f64);
        let scale_y = 1.0 / (dst_h as f64 / src_h as f64);
        let mut taps = Vec::with_capacity(dst_w);
        for dx in 0..dst_w {
            let mut fx = ((dx as f64 + 0.5) * scale_x - 0.5) as f32;
            let mut sx = fx.floor() as i64;
            fx -= sx as f32;
            if sx < 0 {
                fx = 0.0;
                sx = 0;
            }
            if sx >= src_w as i64 - 1 {
                fx = 0.0;
                sx = src_w as i64 - 1;
            }
            let sx = sx as usize;
            let p0 = sx * 3;
            // Past the last column the weight is zero: read the same pixel, stay in bounds.
            let p1 = if sx + 1 < src_w { p0 + 3 } else { p0 };
            taps.push(Tap {
                p0,
                p1,
                a0: sat_short((1.0 - fx) * COEF_SCALE),
                a1: sat_short(fx * COEF_SCALE),
            });
        }
        let mut yofs = Vec::with_capacity(dst_h);
        let mut beta = Vec::with_capacity(dst_h);
        let last = src_h as i64 - 1;
        for dy in 0..dst_h {
            // Rows are not clamped before the weights are taken (unlike columns).
            let mut fy = ((dy as f64 + 0.5) * scale_y - 0.5) as f32;
            let sy = fy.floor() as i64;
            fy -= sy as f32;
            yofs.push([sy.clamp(0, last) as usize, (sy + 1).clamp(0, last) as usize]);
            beta.push([
                sat_short((1.0 - fy) * COEF_SCALE) as u16,
                sat_short(fy * COEF_SCALE) as u16,
            ]);
        }
        Self {
            src: (src_w, src_h),
            dst: (dst_w, dst_h),
            taps,
            yofs,
            beta,
        }
    }

    pub(crate) fn matches(&self, src_w: usize, src_h: usize, dst_w: usize, dst_h: usize) -> bool {
        self.src == (src_w, src_h) && self.dst == (dst_w, dst_h)
    }

    /// The same plan over a source that keeps only the rows and columns it reads, stored
    /// in order: returns those logical rows and columns (ascending) and the plan indexing
    /// the compact source.
    pub(crate) fn compacted(&self) -> (Vec<usize>, Vec<usize>, ResizePlan) {
        let mut rows: Vec<usize> = self.yofs.iter().flatten().copied().collect();
        rows.sort_unstable();
        rows.dedup();
        let mut cols: Vec<usize> = self
            .taps
            .iter()
            .flat_map(|t| [t.p0 / 3, t.p1 / 3])
            .collect();
        cols.sort_unstable();
        cols.dedup();
        let at = |keep: &[usize], i: usize| keep.binary_search(&i).expect("kept above");
        let plan = ResizePlan {
            src: (cols.len(), rows.len()),
            dst: self.dst,
            taps: self
                .taps
                .iter()
                .map(|t| Tap {
                    p0: at(&cols, t.p0 / 3) * 3,
                    p1: at(&cols, t.p1 / 3) * 3,
                    ..*t
                })
                .collect(),
            yofs: self
                .yofs
                .iter()
                .map(|&[a, b]| [at(&rows, a), at(&rows, b)])
                .collect(),
            beta: self.beta.clone(),
        };
        (rows, cols, plan)
    }

    /// The destination rows and columns that read a source pixel inside the rectangle
    /// `rows × cols` (source indices, inclusive): what must be recomputed when only those
    /// source pixels changed.
    pub(crate) fn dst_window(
        &self,
        rows: [usize; 2],
        cols: [usize; 2],
    ) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        // Both taps are non-decreasing along the destination, so the readers are a run.
        let dy0 = self.yofs.partition_point(|y| y[1] < rows[0]);
        let dy1 = self.yofs.partition_point(|y| y[0] <= rows[1]);
        let dx0 = self.taps.partition_point(|t| t.p1 / 3 < cols[0]);
        let dx1 = self.taps.partition_point(|t| t.p0 / 3 <= cols[1]);
        (dy0..dy1.max(dy0), dx0..dx1.max(dx0))
    }

    /// Horizontal pass of one source row into `out` (`dst_w * 3` values).
    ///
    /// Stores `sum >> 4`, the only form the vertical kernel uses; sums are at most
    /// 255 · 2048, so the shifted value always fits in 15 bits.
    fn hpass(&self, src: &Rgb8Image, row: usize, dxs: std::ops::Range<usize>, out: &mut [u16]) {
        // SWAR: the three channels ride in 21-bit lanes of one u64, so each tap is one
        // multiply. A lane holds at most 255 · (a0 + a1) ≤ 255 · 2049 < 2^21: no carries.
        const MASK: u64 = (1 << 21) - 1;
        let w = src.width * 3;
        let s = &src.data[row * w..(row + 1) * w];
        let lanes = |p: usize| {
            let px: &[u8; 3] = s[p..p + 3].try_into().expect("3 bytes");
            u64::from(px[0]) | (u64::from(px[1]) << 21) | (u64::from(px[2]) << 42)
        };
        for (o, t) in out.chunks_exact_mut(3).zip(&self.taps[dxs]) {
            let sum = lanes(t.p0) * t.a0 as u64 + lanes(t.p1) * t.a1 as u64;
            o[0] = ((sum & MASK) >> 4) as u16;
            o[1] = (((sum >> 21) & MASK) >> 4) as u16;
            o[2] = (((sum >> 42) & MASK) >> 4) as u16;
        }
    }
}

/// Reusable state for [`resize_into`]: the plan and two horizontal-pass rows.
#[derive(Debug, Clone, Default)]
pub(crate) struct ResizeScratch {
    pub(crate) plan: ResizePlan,
    pub(crate) rows: [Vec<u16>; 2],
}

impl ResizeScratch {
    /// Makes the plan fit the given sizes, recomputing it only when they change.
    pub(crate) fn prepare(&mut self, src_w: usize, src_h: usize, dst_w: usize, dst_h: usize) {
        if !self.plan.matches(src_w, src_h, dst_w, dst_h) {
            self.plan = ResizePlan::new(src_w, src_h, dst_w, dst_h);
        }
    }
}

/// The vertical pass of one row, rounded as OpenCV's SIMD kernel `VResizeLinearVec_32s8u`
/// does: a 16-bit high multiply of each pre-shifted row, a saturating sum, then
/// `(s + 2) >> 2` packed to `u8`.
fn vpass(out: &mut [u8], r0: &[u16], r1: &[u16], b0: u16, b1: u16) {
    #[inline(always)]
    fn one(x0: u16, x1: u16, b0: u16, b1: u16) -> u8 {
        // `v_mul_hi` on 16-bit lanes. Rows and weights are never negative, so the unsigned
        // high multiply equals OpenCV's signed one, and the sum (at most 1020) cannot
        // saturate; then `v_rshr_pack_u<2>`: (s + 2) >> 2 clamped to u8.
        let m0 = ((u32::from(x0) * u32::from(b0)) >> 16) as u16;
        let m1 = ((u32::from(x1) * u32::from(b1)) >> 16) as u16;
        ((m0 + m1 + 2) >> 2).min(255) as u8
    }
    const LANES: usize = 16;
    let n = out.len().min(r0.len()).min(r1.len());
    let (out, r0, r1) = (&mut out[..n], &r0[..n], &r1[..n]);
    let mut oc = out.chunks_exact_mut(LANES);
    let mut c0 = r0.chunks_exact(LANES);
    let mut c1 = r1.chunks_exact(LANES);
    for ((o, a), b) in (&mut oc).zip(&mut c0).zip(&mut c1) {
        let o: &mut [u8; LANES] = o.try_into().expect("lane chunk");
        let a: &[u16; LANES] = a.try_into().expect("lane chunk");
        let b: &[u16; LANES] = b.try_into().expect("lane chunk");
        for i in 0..LANES {
            o[i] = one(a[i], b[i], b0, b1);
        }
    }
    let tail = oc
        .into_remainder()
        .iter_mut()
        .zip(c0.remainder())
        .zip(c1.remainder());
    for ((o, &a), &b) in tail {
        *o = one(a, b, b0, b1);
    }
}

/// True when OpenCV would take its exact-halving `INTER_AREA` path.
pub(crate) fn is_halving(src_w: usize, src_h: usize, dst_w: usize, dst_h: usize) -> bool {
    src_w == 2 * dst_w && src_h == 2 * dst_h
}

/// `cv2.resize(src, (w, h))` with the default `INTER_LINEAR` into `dst` (resized as needed).
pub(crate) fn resize_into(
    src: &Rgb8Image,
    dst_w: usize,
    dst_h: usize,
    dst: &mut Rgb8Image,
    scratch: &mut ResizeScratch,
) {
    dst.width = dst_w;
    dst.height = dst_h;
    dst.data.resize(dst_w * dst_h * 3, 0);
    if dst_w == 0 || dst_h == 0 || src.width == 0 || src.height == 0 {
        return;
    }
    if (dst_w, dst_h) == (src.width, src.height) {
        // cv::resize copies when the size does not change.
        dst.data.copy_from_slice(&src.data);
        return;
    }
    if is_halving(src.width, src.height, dst_w, dst_h) {
        // Exact halving: OpenCV switches INTER_LINEAR to its fast INTER_AREA path.
        halve(src, dst);
        return;
    }
    scratch.prepare(src.width, src.height, dst_w, dst_h);
    let ResizeScratch { plan, rows } = scratch;
    resize_window(plan, src, dst, 0..dst_h, 0..dst_w, rows);
}

/// The `INTER_LINEAR` resize of `src` by `plan`, for the destination pixels in
/// `dys × dxs` only (the rest of `dst`, already `plan`'s size, is left alone).
pub(crate) fn resize_window(
    plan: &ResizePlan,
    src: &Rgb8Image,
    dst: &mut Rgb8Image,
    dys: std::ops::Range<usize>,
    dxs: std::ops::Range<usize>,
    rows: &mut [Vec<u16>; 2],
) {
    let n = dxs.len() * 3;
    for r in rows.iter_mut() {
        r.resize(n, 0);
    }
    let mut cached: [Option<usize>; 2] = [None, None];
    let row_bytes = dst.width * 3;
    let (x0, x1) = (dxs.start * 3, dxs.end * 3);
    for dy in dys {
        let ([y0, y1], [b0, b1]) = (plan.yofs[dy], plan.beta[dy]);
        // Keep the two most recent source rows: consecutive output rows share them.
        for (k, &sy) in [y0, y1].iter().enumerate() {
            if cached[k] == Some(sy) {
                continue;
            }
            let other = 1 - k;
            if cached[other] == Some(sy) {
                let (a, b) = rows.split_at_mut(1);
                if k == 0 {
                    a[0].copy_from_slice(&b[0]);
                } else {
                    b[0].copy_from_slice(&a[0]);
                }
            } else {
                plan.hpass(src, sy, dxs.clone(), &mut rows[k]);
            }
            cached[k] = Some(sy);
        }
        vpass(
            &mut dst.data[dy * row_bytes + x0..dy * row_bytes + x1],
            &rows[0],
            &rows[1],
            b0,
            b1,
        );
    }
}

/// OpenCV's `resizeAreaFast_` for a 2×2 box: the rounded mean of four pixels.
pub(crate) fn halve(src: &Rgb8Image, dst: &mut Rgb8Image) {
    let sw = src.width * 3;
    for dy in 0..dst.height {
        let r0 = &src.data[2 * dy * sw..(2 * dy + 1) * sw];
        let r1 = &src.data[(2 * dy + 1) * sw..(2 * dy + 2) * sw];
        let out = &mut dst.data[dy * dst.width * 3..(dy + 1) * dst.width * 3];
        for dx in 0..dst.width {
            for c in 0..3 {
                let i = dx * 6 + c;
                let sum = u32::from(r0[i])
                    + u32::from(r0[i + 3])
                    + u32::from(r1[i])
                    + u32::from(r1[i + 3]);
                out[dx * 3 + c] = ((sum + 2) >> 2) as u8;
            }
        }
    }
}

// ------------------------------------------------------------------------------------
// drawing.cpp
// ------------------------------------------------------------------------------------

/// `ICV_HLINE` with the caller's clamping: `xl..=xr` of row `y`.
#[inline]
fn hline(img: &mut Rgb8Image, y: i64, xl: i64, xr: i64, c: [u8; 3]) {
    if xl > xr {
        return;
    }
    img.fill_span(y as usize, xl as usize, xr as usize, c);
}

#[inline]
fn put(img: &mut Rgb8Image, x: i64, y: i64, c: [u8; 3]) {
    if x >= 0 && y >= 0 && (x as usize) < img.width && (y as usize) < img.height {
        let i = (y as usize * img.width + x as usize) * 3;
        img.data[i..i + 3].copy_from_slice(&c);
    }
}

/// `cv::clipLine(Size2l, ...)`: clips to `[0, w-1] x [0, h-1]`; false when outside.
fn clip_line(w: i64, h: i64, p1: &mut [i64; 2], p2: &mut [i64; 2]) -> bool {
    if w <= 0 || h <= 0 {
        return false;
    }
    let (right, bottom) = (w - 1, h - 1);
    let code = |p: &[i64; 2]| {
        i32::from(p[0] < 0)
            + i32::from(p[0] > right) * 2
            + i32::from(p[1] < 0) * 4
            + i32::from(p[1] > bottom) * 8
    };
    let mut c1 = code(p1);
    let mut c2 = code(p2);
    if (c1 & c2) == 0 && (c1 | c2) != 0 {
        if c1 & 12 != 0 {
            let a = if c1 < 8 { 0 } else { bottom };
            p1[0] += (a - p1[1]) * (p2[0] - p1[0]) / (p2[1] - p1[1]);
            p1[1] = a;
            c1 = i32::from(p1[0] < 0) + i32::from(p1[0] > right) * 2;
        }
        if c2 & 12 != 0 {
            let a = if c2 < 8 { 0 } else { bottom };
            p2[0] += (a - p2[1]) * (p2[0] - p1[0]) / (p2[1] - p1[1]);
            p2[1] = a;
            c2 = i32::from(p2[0] < 0) + i32::from(p2[0] > right) * 2;
        }
        if (c1 & c2) == 0 && (c1 | c2) != 0 {
            if c1 != 0 {
                let a = if c1 == 1 { 0 } else { right };
                p1[1] += (a - p1[0]) * (p2[1] - p1[1]) / (p2[0] - p1[0]);
                p1[0] = a;
                c1 = 0;
            }
            if c2 != 0 {
                let a = if c2 == 1 { 0 } else { right };
                p2[1] += (a - p2[0]) * (p2[1] - p1[1]) / (p2[0] - p1[0]);
                p2[0] = a;
                c2 = 0;
            }
        }
    }
    (c1 | c2) == 0
}

/// `Line` via `LineIterator` (8-connected, left to right): thin `cv::line`.
fn line8(img: &mut Rgb8Image, mut p1: [i64; 2], mut p2: [i64; 2], c: [u8; 3]) {
    let (w, h) = (img.width as i64, img.height as i64);
    let outside = |p: &[i64; 2]| p[0] < 0 || p[0] >= w || p[1] < 0 || p[1] >= h;
    if (outside(&p1) || outside(&p2)) && !clip_line(w, h, &mut p1, &mut p2) {
        return;
    }
    let mut dx = p2[0] - p1[0];
    let mut dy = p2[1] - p1[1];
    if dx < 0 {
        dx = -dx;
        dy = -dy;
        p1 = p2;
    }
    // Steps along the major (`minus`) and minor (`plus`) axes, in (x, y).
    let mut step_y = [0i64, 1];
    if dy < 0 {
        dy = -dy;
        step_y = [0, -1];
    }
    let mut step_x = [1i64, 0];
    if dy > dx {
        std::mem::swap(&mut dx, &mut dy);
        std::mem::swap(&mut step_x, &mut step_y);
    }
    let mut err = dx - (dy + dy);
    let plus_delta = dx + dx;
    let minus_delta = -(dy + dy);
    let mut p = p1;
    for _ in 0..=dx {
        put(img, p[0], p[1], c);
        let neg = err < 0;
        err += minus_delta + if neg { plus_delta } else { 0 };
        p[0] += step_x[0] + if neg { step_y[0] } else { 0 };
        p[1] += step_x[1] + if neg { step_y[1] } else { 0 };
    }
}

/// `Line2`: the 8-connected outline of a polygon edge in 16.16 fixed point.
fn line2(img: &mut Rgb8Image, mut p1: [i64; 2], mut p2: [i64; 2], c: [u8; 3]) {
    let (w, h) = (img.width as i64, img.height as i64);
    if !clip_line(w << XY_SHIFT, h << XY_SHIFT, &mut p1, &mut p2) {
        return;
    }
    let dx = p2[0] - p1[0];
    let dy = p2[1] - p1[1];
    let ax = dx.abs();
    let ay = dy.abs();
    let (x_step, y_step, mut ecount);
    if ax > ay {
        let dy = if dx < 0 { -dy } else { dy };
        if dx < 0 {
            std::mem::swap(&mut p1, &mut p2);
        }
        x_step = XY_ONE;
        y_step = (dy << XY_SHIFT) / (ax | 1);
        ecount = (p2[0] - p1[0]) >> XY_SHIFT;
    } else {
        let dx = if dy < 0 { -dx } else { dx };
        if dy < 0 {
            std::mem::swap(&mut p1, &mut p2);
        }
        x_step = (dx << XY_SHIFT) / (ay | 1);
        y_step = XY_ONE;
        ecount = (p2[1] - p1[1]) >> XY_SHIFT;
    }
    p1[0] += XY_ONE >> 1;
    p1[1] += XY_ONE >> 1;
    put(
        img,
        (p2[0] + (XY_ONE >> 1)) >> XY_SHIFT,
        (p2[1] + (XY_ONE >> 1)) >> XY_SHIFT,
        c,
    );
    if ax > ay {
        p1[0] >>= XY_SHIFT;
        while ecount >= 0 {
            put(img, p1[0], p1[1] >> XY_SHIFT, c);
            p1[0] += 1;
            p1[1] += y_step;
            ecount -= 1;
        }
    } else {
        p1[1] >>= XY_SHIFT;
        while ecount >= 0 {
            put(img, p1[0] >> XY_SHIFT, p1[1], c);
            p1[0] += x_step;
            p1[1] += 1;
            ecount -= 1;
        }
    }
}

/// `FillConvexPoly` for non-antialiased lines, vertices in 16.16 fixed point.
fn fill_convex_poly(img: &mut Rgb8Image, v: &[[i64; 2]], c: [u8; 3]) {
    #[derive(Clone, Copy)]
    struct Edge {
        idx: usize,
        di: usize,
        x: i64,
        dx: i64,
        ye: i64,
    }
    let npts = v.len();
    if npts == 0 {
        return;
    }
    let delta = XY_ONE >> 1;
    let (w, h) = (img.width as i64, img.height as i64);
    let mut p0 = v[npts - 1];
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (v[0][0], v[0][0], v[0][1], v[0][1]);
    let mut imin = 0;
    for (i, &p) in v.iter().enumerate() {
        if p[1] < ymin {
            ymin = p[1];
            imin = i;
        }
        ymax = ymax.max(p[1]);
        xmax = xmax.max(p[0]);
        xmin = xmin.min(p[0]);
        line2(img, p0, p, c);
        p0 = p;
    }
    let xmin = (xmin + delta) >> XY_SHIFT;
    let xmax = (xmax + delta) >> XY_SHIFT;
    let ymin = (ymin + delta) >> XY_SHIFT;
    let ymax = (ymax + delta) >> XY_SHIFT;
    if npts < 3 || xmax < 0 || ymax < 0 || xmin >= w || ymin >= h {
        return;
    }
    let ymax = ymax.min(h - 1);
    let mut edge = [
        Edge {
            idx: imin,
            di: 1,
            x: -XY_ONE,
            dx: 0,
            ye: ymin,
        },
        Edge {
            idx: imin,
            di: npts - 1,
            x: -XY_ONE,
            dx: 0,
            ye: ymin,
        },
    ];
    let mut edges = npts as i64;
    let mut y = ymin;
    loop {
        for e in edge.iter_mut() {
            if y < e.ye {
                continue;
            }
            let mut idx0 = e.idx;
            let mut idx = (idx0 + e.di) % npts;
            loop {
                let remaining = edges;
                edges -= 1;
                if remaining <= 0 {
                    break;
                }
                let ty = (v[idx][1] + delta) >> XY_SHIFT;
                if ty > y {
                    let (xs, xe) = (v[idx0][0], v[idx][0]);
                    e.ye = ty;
                    e.dx = ((xe - xs) * 2 + (ty - y)) / (2 * (ty - y));
                    e.x = xs;
                    e.idx = idx;
                    break;
                }
                idx0 = idx;
                idx = (idx + e.di) % npts;
            }
        }
        if edges < 0 {
            break;
        }
        if y >= 0 {
            let (l, r) = if edge[0].x > edge[1].x {
                (1, 0)
            } else {
                (0, 1)
            };
            let xx1 = (edge[l].x + delta) >> XY_SHIFT;
            let xx2 = (edge[r].x + delta) >> XY_SHIFT;
            if xx2 >= 0 && xx1 < w {
                hline(img, y, xx1.max(0), xx2.min(w - 1), c);
            }
        }
        edge[0].x += edge[0].dx;
        edge[1].x += edge[1].dx;
        y += 1;
        if y > ymax {
            break;
        }
    }
}

/// `Circle(img, center, radius, color, fill=1)`: OpenCV's filled midpoint circle.
fn fill_circle(img: &mut Rgb8Image, center: [i64; 2], radius: i64, c: [u8; 3]) {
    let (w, h) = (img.width as i64, img.height as i64);
    let (mut err, mut dx, mut dy, mut plus, mut minus) =
        (0i64, radius, 0i64, 1i64, (radius << 1) - 1);
    let inside = center[0] >= radius
        && center[0] < w - radius
        && center[1] >= radius
        && center[1] < h - radius;
    while dx >= dy {
        let (y11, y12, y21, y22) = (
            center[1] - dy,
            center[1] + dy,
            center[1] - dx,
            center[1] + dx,
        );
        let (mut x11, mut x12, mut x21, mut x22) = (
            center[0] - dx,
            center[0] + dx,
            center[0] - dy,
            center[0] + dy,
        );
        if inside {
            hline(img, y11, x11, x12, c);
            hline(img, y12, x11, x12, c);
            hline(img, y21, x21, x22, c);
            hline(img, y22, x21, x22, c);
        } else if x11 < w && x12 >= 0 && y21 < h && y22 >= 0 {
            x11 = x11.max(0);
            x12 = x12.min(w - 1);
            if (0..h).contains(&y11) {
                hline(img, y11, x11, x12, c);
            }
            if (0..h).contains(&y12) {
                hline(img, y12, x11, x12, c);
            }
            if x21 < w && x22 >= 0 {
                x21 = x21.max(0);
                x22 = x22.min(w - 1);
                if (0..h).contains(&y21) {
                    hline(img, y21, x21, x22, c);
                }
                if (0..h).contains(&y22) {
                    hline(img, y22, x21, x22, c);
                }
            }
        }
        dy += 1;
        err += plus;
        plus += 2;
        let mask = if err <= 0 { 0 } else { -1 };
        err -= minus & mask;
        dx += mask;
        minus -= mask & 2;
    }
}

/// `cv::line(img, p0, p1, color, thickness, LINE_8)` (`ThickLine` with both caps).
///
/// Thickness above 1 becomes a filled quad (`FillConvexPoly`) with a filled circle at
/// each end; at most 1 it is a plain 8-connected Bresenham line.
pub(crate) fn thick_line(
    img: &mut Rgb8Image,
    p0: [i32; 2],
    p1: [i32; 2],
    thickness: i32,
    c: [u8; 3],
) {
    let mut p0 = [i64::from(p0[0]) << XY_SHIFT, i64::from(p0[1]) << XY_SHIFT];
    let p1 = [i64::from(p1[0]) << XY_SHIFT, i64::from(p1[1]) << XY_SHIFT];
    let half = XY_ONE >> 1;
    if thickness <= 1 {
        let r = |p: [i64; 2]| [(p[0] + half) >> XY_SHIFT, (p[1] + half) >> XY_SHIFT];
        line8(img, r(p0), r(p1), c);
        return;
    }
    let inv = 1.0 / XY_ONE as f64;
    let dx = (p0[0] - p1[0]) as f64 * inv;
    let dy = (p1[1] - p0[1]) as f64 * inv;
    let mut r = dx * dx + dy * dy;
    let odd = i64::from(thickness & 1);
    let thick = i64::from(thickness) << (XY_SHIFT - 1);
    if r.abs() > f64::EPSILON {
        r = (thick as f64 + odd as f64 * XY_ONE as f64 * 0.5) / r.sqrt();
        let dpx = (dy * r).round_ties_even() as i64;
        let dpy = (dx * r).round_ties_even() as i64;
        let pt = [
            [p0[0] + dpx, p0[1] + dpy],
            [p0[0] - dpx, p0[1] - dpy],
            [p1[0] - dpx, p1[1] - dpy],
            [p1[0] + dpx, p1[1] + dpy],
        ];
        fill_convex_poly(img, &pt, c);
    }
    for _ in 0..2 {
        let center = [(p0[0] + half) >> XY_SHIFT, (p0[1] + half) >> XY_SHIFT];
        fill_circle(img, center, (thick + half) >> XY_SHIFT, c);
        p0 = p1;
    }
}

/// `cv2.drawMarker(img, pos, color, MARKER_CROSS, size, thickness)`.
pub(crate) fn marker_cross(
    img: &mut Rgb8Image,
    pos: [i32; 2],
    size: i32,
    thickness: i32,
    c: [u8; 3],
) {
    let half = size / 2;
    let [x, y] = pos;
    thick_line(img, [x - half, y], [x + half, y], thickness, c);
    thick_line(img, [x, y - half], [x, y + half], thickness, c);
}
