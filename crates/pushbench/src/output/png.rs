//! PNG files: frames and figures, written atomically.

use std::path::Path;

use anyhow::Context;
use image::ImageEncoder;
use pushbench_sim::render::Rgb8Image;

use super::atomic;

/// Encodes an RGB buffer (`width`×`height` px, row-major) as PNG and writes it atomically.
pub fn write_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> anyhow::Result<()> {
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .with_context(|| format!("encoding {}", path.display()))?;
    atomic::write(path, &png)
}

/// Writes a frame or figure as PNG (atomically, see [`write_png`]).
pub fn write_image(path: &Path, img: &Rgb8Image) -> anyhow::Result<()> {
    write_png(path, img.width as u32, img.height as u32, &img.data)
}
