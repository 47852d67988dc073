//! gym_pusht's look, in pure Rust: pygame's debug drawing and OpenCV's resize and marker.
//!
//! gym_pusht 0.1.8 makes a frame in three steps, and this module mirrors each one:
//! 1. a white 512×512 pygame canvas with the goal polygons in light green, then Chipmunk's
//!    `cpSpaceDebugDraw` replayed through pymunk's pygame `DrawOptions` ([`draw_canvas`],
//!    fed an ordered list of [`DrawOp`]s that the world produces);
//! 2. `cv2.resize(.., INTER_LINEAR)` to the observation or visualisation size
//!    ([`resize_linear`]);
//! 3. for `render()`, a red `cv2.drawMarker` cross at the last action
//!    ([`draw_action_marker`]).
//!
//! The rasterisers follow pygame 2.6.1's `draw.c` and OpenCV 4.x's `resize.cpp` /
//! `drawing.cpp` pixel for pixel, so frames match gym_pusht's exactly (see
//! `tests/render.rs`). [`Renderer`] makes frames incrementally (see `view.rs`): it stores
//! only the canvas pixels the resize reads, keeps the layers that do not move
//! ([`Layers`]), and redraws and resamples only what changed, with output identical to
//! drawing the whole canvas (`tests/render_fast.rs`).
//!
//! [`DrawOp`] (de)serialises as `{"op": "Circle", "center": [x, y], ...}`, the form
//! `tools/record_frames.py` records from gym_pusht. In gym_pusht's frames Chipmunk calls
//! back shapes first (block polygons, pusher circle, wall fat segments, in its spatial
//! index's order), then one `Segment` per contact point; the goal polygons precede all.

mod cv;
mod pygame;
mod view;

use serde::{Deserialize, Serialize};

/// `pygame.Color("LightGreen")`: the goal polygons.
pub const LIGHT_GREEN: [u8; 3] = [144, 238, 144];
/// `pygame.Color("LightGray")`: the walls.
pub const LIGHT_GRAY: [u8; 3] = [211, 211, 211];
/// `pygame.Color("LightSlateGray")`: the block.
pub const LIGHT_SLATE_GRAY: [u8; 3] = [119, 136, 153];
/// `pygame.Color("RoyalBlue")`: the pusher.
pub const ROYAL_BLUE: [u8; 3] = [65, 105, 225];
/// pymunk's default `collision_point_color`, used for the contact segments.
pub const CONTACT_RED: [u8; 3] = [231, 76, 60];
/// The action marker's colour as gym_pusht passes it to cv2 (the image is RGB).
pub const MARKER_RED: [u8; 3] = [255, 0, 0];
/// Side of gym_pusht's square canvas, px.
pub const CANVAS_SIZE: usize = 512;

/// pymunk_override's `light_color`: `min(1.2·c, 255)` per channel in `float32`, then
/// `SpaceDebugColor.as_int` (Python `round`, half to even).
///
/// Fill interiors use it (block faces, the pusher's inner disc), so the block's face is
/// (143, 163, 184) and the pusher's centre (78, 126, 255).
pub fn light_color(c: [u8; 4]) -> [u8; 4] {
    c.map(|v| (1.2f32 * f32::from(v)).min(255.0).round_ties_even() as u8)
}

/// A plain row-major RGB image, 3 bytes per pixel, no padding.
///
/// Kept dependency-free on purpose: PNG or GIF encoding happens elsewhere.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Rgb8Image {
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// `height * width * 3` bytes, top row first, `[r, g, b]` per pixel.
    pub data: Vec<u8>,
}

impl Rgb8Image {
    /// A `width × height` image filled with `rgb`.
    pub fn filled(width: usize, height: usize, rgb: [u8; 3]) -> Self {
        let mut data = Vec::with_capacity(width * height * 3);
        for _ in 0..width * height {
            data.extend_from_slice(&rgb);
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// Wraps existing RGB bytes; `None` if the length is not `width * height * 3`.
    pub fn from_raw(width: usize, height: usize, data: Vec<u8>) -> Option<Self> {
        (data.len() == width * height * 3).then_some(Self {
            width,
            height,
            data,
        })
    }

    /// The raw bytes (row-major RGB), e.g. for an encoder or a numpy array.
    pub fn as_raw(&self) -> &[u8] {
        &self.data
    }

    /// The pixel at column `x`, row `y`. Panics outside the image.
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside the image"
        );
        let i = (y * self.width + x) * 3;
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }
}

/// One drawing call, in world coordinates (px, y down), in the order gym_pusht makes it.
///
/// The variants other than [`DrawOp::GoalPolygon`] mirror pymunk's `SpaceDebugDrawOptions`
/// callbacks one to one, with the arguments Chipmunk passes (`fill` is the shape's
/// `color` as `SpaceDebugColor.as_int()`; outline colours are unused by gym_pusht's
/// `DrawOptions` and omitted). Rounding to pixels happens here, as `to_pygame` does it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op")]
pub enum DrawOp {
    /// A goal polygon that `PushTEnv._draw` fills itself, before `debug_draw`.
    GoalPolygon {
        /// Vertices, world px (not closed).
        verts: Vec<[f64; 2]>,
    },
    /// A polygon filled with `fill` and no edges: the inside of a letter block, whose
    /// outline is drawn along the true boundary only (not along every convex piece).
    FilledPolygon {
        /// Vertices, world px (not closed).
        verts: Vec<[f64; 2]>,
        /// Fill colour, used as given.
        fill: [u8; 4],
    },
    /// `draw_circle`: a filled disc of `fill` with a `light_color` disc 4 px smaller.
    Circle {
        /// Centre, world px.
        center: [f64; 2],
        /// Body angle, rad (gym_pusht's override does not draw it).
        angle: f64,
        /// Radius, px.
        radius: f64,
        /// Shape colour.
        fill: [u8; 4],
    },
    /// `draw_polygon`: filled in `light_color(fill)`, each edge a 2-px fat segment of `fill`.
    Polygon {
        /// Vertices, world px (not closed), as Chipmunk lists them.
        verts: Vec<[f64; 2]>,
        /// Chipmunk's rounding radius (the override always uses 2).
        radius: f64,
        /// Shape colour.
        fill: [u8; 4],
    },
    /// `draw_fat_segment`: a thick line with a quad and round caps.
    FatSegment {
        /// First end, world px.
        a: [f64; 2],
        /// Second end, world px.
        b: [f64; 2],
        /// Half thickness, px.
        radius: f64,
        /// Shape colour.
        fill: [u8; 4],
    },
    /// `draw_segment`: a 1-px anti-aliased line (Chipmunk's contact markers).
    Segment {
        /// First end, world px.
        a: [f64; 2],
        /// Second end, world px.
        b: [f64; 2],
        /// Line colour.
        color: [u8; 4],
    },
    /// `draw_dot`: a filled disc (constraints; unused by Push-T).
    Dot {
        /// Radius, px.
        size: f64,
        /// Centre, world px.
        pos: [f64; 2],
        /// Dot colour.
        color: [u8; 4],
    },
}

/// Python's `round(float)` to an int: half to even.
#[inline]
fn py_round(v: f64) -> i32 {
    v.round_ties_even() as i32
}

/// `to_pygame`: world px to integer surface px.
#[inline]
fn to_px(p: [f64; 2]) -> [i32; 2] {
    [py_round(p[0]), py_round(p[1])]
}

#[inline]
fn rgb(c: [u8; 4]) -> [u8; 3] {
    [c[0], c[1], c[2]]
}

/// One frame's ops grouped by how they change between frames, in drawing order
/// (`under`, `moving`, `over`, `top`).
///
/// The grouping only lets [`Renderer`] reuse work: the frame is always exactly that of the
/// concatenated list. `under` and `over` that equal the previous frame's are drawn once
/// (`over` only if every op in it is opaque, i.e. not a `Segment`).
#[derive(Debug, Clone, Copy, Default)]
pub struct Layers<'a> {
    /// Drawn first, usually constant over an episode: the goal polygons.
    pub under: &'a [DrawOp],
    /// The shapes that move: block and pusher.
    pub moving: &'a [DrawOp],
    /// Usually constant, drawn over the moving shapes: the walls (static shapes come after
    /// the dynamic ones in Chipmunk's debug draw).
    pub over: &'a [DrawOp],
    /// Drawn last: the contact markers.
    pub top: &'a [DrawOp],
}

impl<'a> Layers<'a> {
    /// Every op in `moving`: nothing cached.
    pub fn flat(ops: &'a [DrawOp]) -> Layers<'a> {
        Layers {
            moving: ops,
            ..Layers::default()
        }
    }

    /// Splits an op list in gym_pusht's order: the first `n_under` ops (goal polygons),
    /// the trailing run of `Segment`s (contact markers), the `n_over` ops before that run
    /// (the static shapes), and the moving shapes in between. Short lists give short
    /// layers; the concatenation is always `ops`.
    pub fn split(ops: &'a [DrawOp], n_under: usize, n_over: usize) -> Layers<'a> {
        let n_top = ops
            .iter()
            .rev()
            .take_while(|op| matches!(op, DrawOp::Segment { .. }))
            .count();
        let shapes_end = ops.len() - n_top;
        let under_end = n_under.min(shapes_end);
        let over_start = shapes_end.saturating_sub(n_over).max(under_end);
        Layers {
            under: &ops[..under_end],
            moving: &ops[under_end..over_start],
            over: &ops[over_start..shapes_end],
            top: &ops[shapes_end..],
        }
    }

    /// All ops in drawing order.
    pub fn iter(&self) -> impl Iterator<Item = &'a DrawOp> + 'a {
        let Layers {
            under,
            moving,
            over,
            top,
        } = *self;
        under.iter().chain(moving).chain(over).chain(top)
    }
}

/// How many output sizes a [`Renderer`] keeps cached (an observation, a video frame and
/// one more).
const CACHED_SIZES: usize = 3;

/// Reusable rendering state: a full canvas for [`Renderer::canvas`] and, per output size,
/// the sampled canvas, its static layers and the last frame.
///
/// Use one per thread (or environment) and call [`Renderer::frame_layers`] or
/// [`Renderer::frame`] repeatedly; after the first frame of a size it allocates nothing,
/// draws only the canvas pixels that size's resize reads, and redraws only what changed.
#[derive(Debug, Clone, Default)]
pub struct Renderer {
    full: pygame::Surface,
    scratch: pygame::Scratch,
    /// Most recently used last.
    views: Vec<view::View>,
    empty: Rgb8Image,
}

impl Renderer {
    /// A renderer with empty buffers (they grow on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Rasterises `ops` onto a fresh white 512×512 canvas, as `PushTEnv._draw` does.
    pub fn canvas(&mut self, ops: &[DrawOp]) -> &Rgb8Image {
        self.full.set_layout(CANVAS_SIZE, CANVAS_SIZE, None, None);
        self.full.fill([255; 3]);
        for op in ops {
            draw_op(&mut self.full, &mut self.scratch, op);
        }
        &self.full.img
    }

    /// A `size × size` frame: the canvas resized like `_get_img`, with the action marker
    /// when `action` is given (gym_pusht draws it only in `render()`, after a step).
    pub fn frame(&mut self, ops: &[DrawOp], size: usize, action: Option<[f64; 2]>) -> &Rgb8Image {
        self.frame_layers(&Layers::flat(ops), size, action)
    }

    /// [`Renderer::frame`] of the ops of `layers` in order, reusing what did not change
    /// since this renderer's last frame of that size. A `size` of 0 gives an empty image.
    pub fn frame_layers(
        &mut self,
        layers: &Layers<'_>,
        size: usize,
        action: Option<[f64; 2]>,
    ) -> &Rgb8Image {
        if size == 0 {
            return &self.empty;
        }
        match self.views.iter().position(|v| v.size() == size) {
            Some(i) if i + 1 != self.views.len() => {
                let v = self.views.remove(i);
                self.views.push(v);
            }
            Some(_) => {}
            None => {
                if self.views.len() == CACHED_SIZES {
                    self.views.remove(0);
                }
                self.views.push(view::View::new(size));
            }
        }
        let view = self.views.last_mut().expect("pushed above");
        view.frame(&mut self.scratch, layers, action)
    }
}

/// Replays one op through gym_pusht's `DrawOptions` logic onto `img`.
fn draw_op(img: &mut pygame::Surface, scratch: &mut pygame::Scratch, op: &DrawOp) {
    match op {
        DrawOp::GoalPolygon { verts } => {
            closed_polygon_points(scratch, verts);
            pygame::fill_scratch_polygon(img, scratch, LIGHT_GREEN);
        }
        DrawOp::FilledPolygon { verts, fill } => {
            closed_polygon_points(scratch, verts);
            pygame::fill_scratch_polygon(img, scratch, rgb(*fill));
        }
        DrawOp::Circle {
            center,
            radius,
            fill,
            ..
        } => {
            let [x, y] = to_px(*center);
            pygame::fill_circle(img, x, y, py_round(*radius), rgb(*fill));
            pygame::fill_circle(img, x, y, py_round(radius - 4.0), rgb(light_color(*fill)));
        }
        DrawOp::Polygon { verts, fill, .. } => {
            closed_polygon_points(scratch, verts);
            pygame::fill_scratch_polygon(img, scratch, rgb(light_color(*fill)));
            // pymunk_override forces radius = 2 whatever Chipmunk passes.
            let n = verts.len();
            for i in 0..n {
                fat_segment(img, scratch, verts[i], verts[(i + 1) % n], 2.0, rgb(*fill));
            }
        }
        DrawOp::FatSegment { a, b, radius, fill } => {
            fat_segment(img, scratch, *a, *b, *radius, rgb(*fill))
        }
        DrawOp::Segment { a, b, color } => {
            let (p, q) = (to_px(*a), to_px(*b));
            pygame::aaline(
                img,
                [p[0] as f32, p[1] as f32],
                [q[0] as f32, q[1] as f32],
                rgb(*color),
            );
        }
        DrawOp::Dot { size, pos, color } => {
            let [x, y] = to_px(*pos);
            pygame::fill_circle(img, x, y, py_round(*size), rgb(*color));
        }
    }
}

/// `[to_pygame(v) for v in verts] + [first]` into the scratch point list.
fn closed_polygon_points(scratch: &mut pygame::Scratch, verts: &[[f64; 2]]) {
    scratch.pts.clear();
    scratch.pts.extend(verts.iter().map(|&v| to_px(v)));
    if let Some(&first) = scratch.pts.first() {
        scratch.pts.push(first);
    }
}

/// pymunk_override's `draw_fat_segment`: `lines` of width `round(2r)`, then (for widths
/// above 2) a quad offset by the rounded |normal| and a disc at each rounded end.
fn fat_segment(
    img: &mut pygame::Surface,
    scratch: &mut pygame::Scratch,
    a: [f64; 2],
    b: [f64; 2],
    radius: f64,
    c: [u8; 3],
) {
    let (p1, p2) = (to_px(a), to_px(b));
    let width = py_round((radius * 2.0).max(1.0));
    pygame::line_width(img, p1[0], p1[1], p2[0], p2[1], width, c);
    if width <= 2 {
        return;
    }
    // Both components are absolute values, exactly as the override computes them.
    let o = [(p2[1] - p1[1]).abs(), (p2[0] - p1[0]).abs()];
    if o == [0, 0] {
        return;
    }
    let scale = radius / f64::from(o[0] * o[0] + o[1] * o[1]).powf(0.5);
    let o = [
        py_round(f64::from(o[0]) * scale),
        py_round(f64::from(o[1]) * scale),
    ];
    scratch.pts.clear();
    scratch.pts.extend_from_slice(&[
        [p1[0] - o[0], p1[1] - o[1]],
        [p1[0] + o[0], p1[1] + o[1]],
        [p2[0] + o[0], p2[1] + o[1]],
        [p2[0] - o[0], p2[1] - o[1]],
    ]);
    pygame::fill_scratch_polygon(img, scratch, c);
    let r = py_round(radius);
    pygame::fill_circle(img, p1[0], p1[1], r, c);
    pygame::fill_circle(img, p2[0], p2[1], r, c);
}

/// The raw 512×512 canvas of `PushTEnv._draw` for an ordered op list.
pub fn draw_canvas(ops: &[DrawOp]) -> Rgb8Image {
    let mut r = Renderer::new();
    r.canvas(ops);
    r.full.img
}

/// `cv2.resize(img, (w, h))` with the default `INTER_LINEAR`, bit-exact for 8-bit RGB.
///
/// Downscales are plain bilinear too (OpenCV only averages for an exact halving, which is
/// reproduced as well); the same size returns a copy.
pub fn resize_linear(img: &Rgb8Image, w: usize, h: usize) -> Rgb8Image {
    let mut out = Rgb8Image::default();
    cv::resize_into(img, w, h, &mut out, &mut cv::ResizeScratch::default());
    out
}

/// The red action cross `_get_img` draws on `render()` frames.
///
/// As gym_pusht: centre `(action / 512 · [h, w]).astype(int32)` (x scaled by the height,
/// truncated toward zero), `cv2.drawMarker(MARKER_CROSS, markerSize=int(8/96·s),
/// thickness=int(1/96·s))` with `s = min(w, h)`. Thick OpenCV lines are filled quads with
/// round caps, so the 680-px cross is 9 px wide. The action is taken as `f64`; a
/// `float32` action in Python is divided in `float32` first, which can move the centre by
/// a pixel in rare boundary cases.
pub fn draw_action_marker(img: &mut Rgb8Image, action: [f64; 2]) {
    let s = img.width.min(img.height) as f64;
    let x = (action[0] / 512.0 * img.height as f64) as i32;
    let y = (action[1] / 512.0 * img.width as f64) as i32;
    let size = (8.0 / 96.0 * s) as i32;
    let thickness = (1.0 / 96.0 * s) as i32;
    cv::marker_cross(img, [x, y], size, thickness, MARKER_RED);
}

/// A complete gym_pusht frame: canvas, resize to `size × size`, then the action marker if
/// `action` is given. `frame(ops, 96, None)` is the pixel observation and
/// `frame(ops, 680, last_action)` is `render()`.
pub fn frame(ops: &[DrawOp], size: usize, action: Option<[f64; 2]>) -> Rgb8Image {
    Renderer::new().frame(ops, size, action).clone()
}
