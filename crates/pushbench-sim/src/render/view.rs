//! One output size's frames, made incrementally: only the canvas pixels the resize reads,
//! the layers that do not move drawn once, and only what changed redrawn and resampled.
//!
//! A frame of size `s` depends on the 512 canvas only through the source pixels cv2's
//! `INTER_LINEAR` reads (two rows and two columns per output pixel: about 192 × 192 of
//! them at 96 px). The canvas is kept as just those pixels ([`pygame::Surface`] with a
//! sampled layout), and the rasterisers write only them, by the same pixel rules.
//!
//! Between frames of one environment the goal and the walls stay put. [`View`] keeps a
//! *base* (white, the layers under the moving shapes, then the opaque layers over them) and
//! the last canvas. A new frame restores from the base only the pixels the last frame
//! wrote, draws the moving ops, copies the over layer's pixels back from the base where a
//! moving op wrote over them (the over layer is opaque and last, so the base holds the
//! final value there), draws the top ops, and resamples only the output pixels that read
//! a changed source pixel. Dirty pixels are tracked per op as rectangles, so a pusher far
//! from the block does not make one box over the arena. Every step is a pixel-for-pixel identity with drawing all layers in order on a
//! fresh white canvas (`tests/render_fast.rs` checks it on thousands of random states).

use super::pygame::{Region, Surface};
use super::{CANVAS_SIZE, DrawOp, Layers, Rgb8Image, cv, draw_action_marker, draw_op};

/// How this size's frame is taken from the canvas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Resample {
    /// The canvas itself (`cv2.resize` to the same size copies).
    Copy,
    /// OpenCV's exact-halving area path.
    Halve,
    /// Bilinear through the view's compacted plan.
    Linear,
}

/// The cached state of one output size.
#[derive(Debug, Clone)]
pub(crate) struct View {
    size: usize,
    resample: Resample,
    /// The resize plan over the stored pixels (`Linear` only).
    plan: cv::ResizePlan,
    rows: [Vec<u16>; 2],
    /// White, `under`, then `over` when `over` is cached.
    base: Surface,
    /// The last frame's canvas.
    canvas: Surface,
    /// Whether `base` and `canvas` have been drawn.
    built: bool,
    /// The layers the base was drawn from.
    under: Vec<DrawOp>,
    over: Vec<DrawOp>,
    /// Whether `over` is in the base (only opaque ops can be).
    over_cached: bool,
    /// Stored pixels each `over` op writes (bounding boxes).
    over_regions: Vec<Region>,
    /// Per stored pixel: whether the `over` layer paints it.
    over_mask: Vec<bool>,
    /// Stored pixels where `canvas` may differ from `base` (what the last frame wrote).
    dirty: Vec<Region>,
    /// Scratch list of the regions a frame writes.
    drawn: Vec<Region>,
    /// Whether `resized` holds the resample of `canvas`.
    resized_valid: bool,
    resized: Rgb8Image,
    /// `resized` plus the action marker.
    marked: Rgb8Image,
}

impl View {
    /// A view for `size × size` frames of the 512 canvas (`size` ≥ 1).
    pub(crate) fn new(size: usize) -> View {
        let n = CANVAS_SIZE;
        let (resample, plan, keep_rows, keep_cols) = if size == n {
            (Resample::Copy, cv::ResizePlan::default(), all(n), all(n))
        } else if cv::is_halving(n, n, size, size) {
            (Resample::Halve, cv::ResizePlan::default(), all(n), all(n))
        } else {
            let (rows, cols, plan) = cv::ResizePlan::new(n, n, size, size).compacted();
            (Resample::Linear, plan, rows, cols)
        };
        let mut base = Surface::default();
        base.set_layout(n, n, Some(&keep_rows), Some(&keep_cols));
        View {
            size,
            resample,
            plan,
            rows: Default::default(),
            canvas: base.clone(),
            base,
            built: false,
            under: Vec::new(),
            over: Vec::new(),
            over_cached: false,
            over_regions: Vec::new(),
            over_mask: Vec::new(),
            dirty: Vec::new(),
            drawn: Vec::new(),
            resized_valid: false,
            resized: Rgb8Image::filled(size, size, [0; 3]),
            marked: Rgb8Image::default(),
        }
    }

    /// The output size, px.
    pub(crate) fn size(&self) -> usize {
        self.size
    }

    /// The frame of `layers`, with the action marker at `action` if given.
    pub(crate) fn frame(
        &mut self,
        scratch: &mut super::pygame::Scratch,
        layers: &Layers<'_>,
        action: Option<[f64; 2]>,
    ) -> &Rgb8Image {
        if !self.built || self.under != layers.under || self.over != layers.over {
            self.rebuild_base(scratch, layers);
        }
        // Back to the base where the last frame drew, then this frame's moving layers.
        for r in &self.dirty {
            restore(&mut self.canvas, &self.base, *r);
        }
        let _ = self.canvas.take_touched();
        // What this frame writes, op by op: the block and the pusher far apart stay two
        // small regions, not one bounding box over the arena.
        let drawn = &mut self.drawn;
        drawn.clear();
        for op in layers.moving {
            draw_op(&mut self.canvas, scratch, op);
            push_nonempty(drawn, self.canvas.take_touched());
        }
        if self.over_cached {
            // The over layer is opaque and drawn last on the base, so wherever it paints,
            // the full sequence ends with the base's pixel: put those back under the
            // moving shapes (inside what they wrote, so no region grows).
            for d in drawn.iter() {
                for o in &self.over_regions {
                    let r = d.intersection(o);
                    if !r.is_empty() {
                        copy_masked(&mut self.canvas, &self.base, &self.over_mask, r);
                    }
                }
            }
        } else {
            for op in layers.over {
                draw_op(&mut self.canvas, scratch, op);
                push_nonempty(drawn, self.canvas.take_touched());
            }
        }
        for op in layers.top {
            draw_op(&mut self.canvas, scratch, op);
            push_nonempty(drawn, self.canvas.take_touched());
        }
        merge(drawn);
        // The output changed where the last frame's or this frame's drawing is.
        std::mem::swap(&mut self.dirty, drawn);
        drawn.extend_from_slice(&self.dirty);
        merge(drawn);
        let changed = std::mem::take(drawn);
        self.resample(&changed);
        self.drawn = changed;
        match action {
            None => &self.resized,
            Some(a) => {
                self.marked.clone_from(&self.resized);
                draw_action_marker(&mut self.marked, a);
                &self.marked
            }
        }
    }

    /// Redraws the base from `layers` and marks the whole frame stale.
    fn rebuild_base(&mut self, scratch: &mut super::pygame::Scratch, layers: &Layers<'_>) {
        self.under.clear();
        self.under.extend_from_slice(layers.under);
        self.over.clear();
        self.over.extend_from_slice(layers.over);
        self.over_cached = layers.over.iter().all(is_opaque);
        self.base.fill([255; 3]);
        for op in layers.under {
            draw_op(&mut self.base, scratch, op);
        }
        self.over_regions.clear();
        self.over_mask.clear();
        if self.over_cached {
            // Which stored pixels the over layer paints: opaque ops leave the same pixel
            // on a black and on a white surface exactly where they paint.
            let probe = &mut self.canvas;
            probe.fill([0; 3]);
            for op in layers.over {
                draw_op(probe, scratch, op);
            }
            let on_black = probe.img.data.clone();
            probe.fill([255; 3]);
            let _ = probe.take_touched();
            for op in layers.over {
                draw_op(probe, scratch, op);
                push_nonempty(&mut self.over_regions, probe.take_touched());
            }
            self.over_mask.extend(
                on_black
                    .chunks_exact(3)
                    .zip(probe.img.data.chunks_exact(3))
                    .map(|(a, b)| a == b),
            );
            let _ = self.base.take_touched();
            for op in layers.over {
                draw_op(&mut self.base, scratch, op);
            }
        }
        let _ = self.base.take_touched();
        self.canvas.img.data.copy_from_slice(&self.base.img.data);
        self.dirty.clear();
        self.built = true;
        self.resized_valid = false;
    }

    /// Brings `resized` up to date with the canvas, which changed only inside `changed`
    /// (stored pixels) since `resized` was last valid.
    fn resample(&mut self, changed: &[Region]) {
        let full = !self.resized_valid;
        self.resized_valid = true;
        if !full && changed.is_empty() {
            return;
        }
        match self.resample {
            Resample::Copy => self.resized.data.copy_from_slice(&self.canvas.img.data),
            Resample::Halve => cv::halve(&self.canvas.img, &mut self.resized),
            Resample::Linear if full => cv::resize_window(
                &self.plan,
                &self.canvas.img,
                &mut self.resized,
                0..self.size,
                0..self.size,
                &mut self.rows,
            ),
            Resample::Linear => {
                for r in changed {
                    let (dys, dxs) = self.plan.dst_window([r.r0, r.r1], [r.c0, r.c1]);
                    if dys.is_empty() || dxs.is_empty() {
                        continue;
                    }
                    cv::resize_window(
                        &self.plan,
                        &self.canvas.img,
                        &mut self.resized,
                        dys,
                        dxs,
                        &mut self.rows,
                    );
                }
            }
        }
    }
}

/// Appends `r` unless it is empty.
fn push_nonempty(list: &mut Vec<Region>, r: Region) {
    if !r.is_empty() {
        list.push(r);
    }
}

/// Replaces overlapping regions by their bounding boxes until none overlap (fewer, larger
/// regions: each pixel is then restored and resampled once).
fn merge(list: &mut Vec<Region>) {
    let mut i = 0;
    while i < list.len() {
        let mut grew = false;
        let mut j = i + 1;
        while j < list.len() {
            if list[i].intersects(&list[j]) {
                let r = list.swap_remove(j);
                list[i] = list[i].union(r);
                grew = true;
            } else {
                j += 1;
            }
        }
        // A grown box may now overlap one already passed: look again from the start.
        i = if grew { 0 } else { i + 1 };
    }
}

/// `0..n` as a list.
fn all(n: usize) -> Vec<usize> {
    (0..n).collect()
}

/// Whether an op paints its pixels regardless of what is under them (every op but the
/// anti-aliased `Segment`, which blends).
fn is_opaque(op: &DrawOp) -> bool {
    !matches!(op, DrawOp::Segment { .. })
}

/// Copies the stored pixels of `region` that `mask` marks from `base` into `canvas`.
fn copy_masked(canvas: &mut Surface, base: &Surface, mask: &[bool], region: Region) {
    let w = base.img.width;
    for r in region.r0..=region.r1 {
        for c in region.c0..=region.c1 {
            if mask[r * w + c] {
                let i = (r * w + c) * 3;
                canvas.img.data[i..i + 3].copy_from_slice(&base.img.data[i..i + 3]);
            }
        }
    }
}

/// Copies the stored pixels of `region` from `base` into `canvas` (same layout).
fn restore(canvas: &mut Surface, base: &Surface, region: Region) {
    if region.is_empty() {
        return;
    }
    let stride = base.img.width * 3;
    let (x0, x1) = (region.c0 * 3, (region.c1 + 1) * 3);
    for r in region.r0..=region.r1 {
        let span = r * stride + x0..r * stride + x1;
        canvas.img.data[span.clone()].copy_from_slice(&base.img.data[span]);
    }
}
