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
//! wrote, draws the moving ops, redraws the over layer only if a moving op wrote inside
//! it, draws the top ops, and resamples only the output pixels that read a changed source
//! pixel. Every step is a pixel-for-pixel identity with drawing all layers in order on a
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
    /// Stored pixels each `over` op wrote on the base.
    over_regions: Vec<Region>,
    /// Stored pixels where `canvas` differs from `base` (what the last frame wrote).
    dirty: Region,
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
            dirty: Region::EMPTY,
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
        restore(&mut self.canvas, &self.base, self.dirty);
        let _ = self.canvas.take_touched();
        for op in layers.moving {
            draw_op(&mut self.canvas, scratch, op);
        }
        let moved = self.canvas.take_touched();
        let covered = self.over_regions.iter().any(|r| r.intersects(&moved));
        let mut drawn = moved;
        if !self.over_cached || covered {
            for op in layers.over {
                draw_op(&mut self.canvas, scratch, op);
            }
        }
        for op in layers.top {
            draw_op(&mut self.canvas, scratch, op);
        }
        drawn = drawn.union(self.canvas.take_touched());
        let changed = self.dirty.union(drawn);
        self.dirty = drawn;
        self.resample(changed);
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
        if self.over_cached {
            let _ = self.base.take_touched();
            for op in layers.over {
                draw_op(&mut self.base, scratch, op);
                let r = self.base.take_touched();
                self.over_regions.push(r);
            }
        }
        let _ = self.base.take_touched();
        self.canvas.img.data.copy_from_slice(&self.base.img.data);
        self.dirty = Region::EMPTY;
        self.built = true;
        self.resized_valid = false;
    }

    /// Brings `resized` up to date with the canvas, which changed only inside `changed`
    /// (stored pixels) since `resized` was last valid.
    fn resample(&mut self, changed: Region) {
        let full = !self.resized_valid;
        self.resized_valid = true;
        match self.resample {
            Resample::Copy => {
                if full || !changed.is_empty() {
                    self.resized.data.copy_from_slice(&self.canvas.img.data);
                }
            }
            Resample::Halve => {
                if full || !changed.is_empty() {
                    cv::halve(&self.canvas.img, &mut self.resized);
                }
            }
            Resample::Linear => {
                let (dys, dxs) = if full {
                    (0..self.size, 0..self.size)
                } else if changed.is_empty() {
                    return;
                } else {
                    self.plan
                        .dst_window([changed.r0, changed.r1], [changed.c0, changed.c1])
                };
                if dys.is_empty() || dxs.is_empty() {
                    return;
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

/// `0..n` as a list.
fn all(n: usize) -> Vec<usize> {
    (0..n).collect()
}

/// Whether an op paints its pixels regardless of what is under them (every op but the
/// anti-aliased `Segment`, which blends).
fn is_opaque(op: &DrawOp) -> bool {
    !matches!(op, DrawOp::Segment { .. })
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
