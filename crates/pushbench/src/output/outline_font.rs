//! Anti-aliased text on frames: DejaVu Sans glyph outlines (ttf-parser) filled by tiny-skia.
//!
//! Used for the captions of the letters contact sheet, so they are set in the font the
//! letters themselves come from (plotters draws the charts' text with the same DejaVu Sans;
//! the per-frame video overlay uses [`super::bitmap_font`], which needs no rasterizer).

use pushbench_sim::render::Rgb8Image;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Transform};
use ttf_parser::{Face, OutlineBuilder};

struct Builder<'a> {
    path: &'a mut PathBuilder,
    scale: f32,
    x: f32,
    y: f32,
}

impl OutlineBuilder for Builder<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        self.path
            .move_to(self.x + x * self.scale, self.y - y * self.scale);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.path
            .line_to(self.x + x * self.scale, self.y - y * self.scale);
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        self.path.quad_to(
            self.x + x1 * self.scale,
            self.y - y1 * self.scale,
            self.x + x * self.scale,
            self.y - y * self.scale,
        );
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        self.path.cubic_to(
            self.x + x1 * self.scale,
            self.y - y1 * self.scale,
            self.x + x2 * self.scale,
            self.y - y2 * self.scale,
            self.x + x * self.scale,
            self.y - y * self.scale,
        );
    }
    fn close(&mut self) {
        self.path.close();
    }
}

fn face() -> Face<'static> {
    // The embedded font always parses; an error here would be a broken `dejavu` crate.
    Face::parse(dejavu::sans::regular(), 0).expect("embedded DejaVu Sans parses")
}

/// Draws `text` with its baseline at (`x`, `y`) px, `size_px` em height, colour `rgb`.
pub fn draw_text(img: &mut Rgb8Image, text: &str, x: f32, y: f32, size_px: f32, rgb: [u8; 3]) {
    let face = face();
    let scale = size_px / f32::from(face.units_per_em());
    let mut path = PathBuilder::new();
    let mut pen = x;
    for c in text.chars() {
        let Some(glyph) = face.glyph_index(c) else {
            pen += size_px * 0.5;
            continue;
        };
        let mut b = Builder {
            path: &mut path,
            scale,
            x: pen,
            y,
        };
        face.outline_glyph(glyph, &mut b);
        pen += face
            .glyph_hor_advance(glyph)
            .map_or(size_px * 0.5, |a| f32::from(a) * scale);
    }
    let Some(path) = path.finish() else { return };
    fill_path(img, &path, rgb);
}

/// Fills a tiny-skia path onto an RGB image with anti-aliasing (alpha-blended).
fn fill_path(img: &mut Rgb8Image, path: &tiny_skia::Path, rgb: [u8; 3]) {
    let (w, h) = (img.width as u32, img.height as u32);
    let Some(mut mask) = Pixmap::new(w, h) else {
        return;
    };
    let mut paint = Paint::default();
    paint.set_color_rgba8(255, 255, 255, 255);
    paint.anti_alias = true;
    mask.fill_path(path, &paint, FillRule::Winding, Transform::identity(), None);
    for (i, px) in mask.pixels().iter().enumerate() {
        let a = u16::from(px.alpha());
        if a == 0 {
            continue;
        }
        for (dst, &src) in img.data[i * 3..i * 3 + 3].iter_mut().zip(&rgb) {
            *dst = ((u16::from(*dst) * (255 - a) + u16::from(src) * a + 127) / 255) as u8;
        }
    }
}
