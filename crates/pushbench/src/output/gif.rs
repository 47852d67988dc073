//! Episode videos: an animated GIF per episode, streamed to disk while the episode runs.
//!
//! Frames are the renderer's look at the video size (680 px by default, gym_pusht's
//! visualisation) with the action marker, plus step and coverage burned into the top-left
//! corner. The frames are flat-coloured, so a fixed palette (a 6×6×6 cube plus the scene's
//! own colours and their blends) and a precomputed nearest-colour table quantise them
//! without any per-video analysis; only the rectangle that changed since the previous
//! frame is stored, and unchanged frames extend the previous frame's delay.

use std::borrow::Cow;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ::gif::{DisposalMethod, Encoder, Frame, Repeat};
use anyhow::Context;
use pushbench_harness::{Moment, StepHook, World};
use pushbench_sim::render::Rgb8Image;

use super::bitmap_font::{GLYPH_H_PX, draw_text, text_width_px};
use super::raster::fill_rect;

/// Default video frame side, px (gym_pusht's 680 px visualisation).
pub const DEFAULT_VIDEO_SIZE_PX: usize = 680;
/// Delay of one control step, centiseconds (10 Hz control: real time).
const STEP_DELAY_CS: u16 = 10;
/// Scene colours that must quantise exactly: white, black, pygame's LightGray,
/// LightSlateGray (block), RoyalBlue (pusher), LightGreen (goal), red (marker, failures).
const KEY_COLOURS: [[u8; 3]; 7] = [
    [255, 255, 255],
    [0, 0, 0],
    [211, 211, 211],
    [119, 136, 153],
    [65, 105, 225],
    [144, 238, 144],
    [255, 0, 0],
];
/// Bits kept per channel by the nearest-colour table.
const LUT_BITS: u32 = 5;

/// The fixed palette: key colours, their pairwise 50 % blends, then a 6×6×6 cube (≤ 256).
fn palette() -> &'static (Vec<[u8; 3]>, Vec<u8>) {
    static PALETTE: OnceLock<(Vec<[u8; 3]>, Vec<u8>)> = OnceLock::new();
    PALETTE.get_or_init(|| {
        let mut colours: Vec<[u8; 3]> = KEY_COLOURS.to_vec();
        for (i, a) in KEY_COLOURS.iter().enumerate() {
            for b in &KEY_COLOURS[i + 1..] {
                colours.push([0, 1, 2].map(|c| ((u16::from(a[c]) + u16::from(b[c])) / 2) as u8));
            }
        }
        for r in 0..6u8 {
            for g in 0..6u8 {
                for b in 0..6u8 {
                    colours.push([r * 51, g * 51, b * 51]);
                }
            }
        }
        colours.truncate(256);
        let levels = 1usize << LUT_BITS;
        let mut lut = vec![0u8; levels * levels * levels];
        for (i, slot) in lut.iter_mut().enumerate() {
            let centre = |v: usize| ((v << (8 - LUT_BITS)) + (1 << (7 - LUT_BITS))) as i32;
            let q = [
                centre(i >> (2 * LUT_BITS)),
                centre((i >> LUT_BITS) & (levels - 1)),
                centre(i & (levels - 1)),
            ];
            let nearest = colours
                .iter()
                .enumerate()
                .min_by_key(|(_, c)| (0..3).map(|k| (i32::from(c[k]) - q[k]).pow(2)).sum::<i32>())
                .map_or(0, |(j, _)| j);
            *slot = nearest as u8;
        }
        (colours, lut)
    })
}

/// Palette index of one colour: exact for key colours, nearest-table otherwise.
fn index_of(rgb: &[u8]) -> u8 {
    if let Some(k) = KEY_COLOURS.iter().position(|c| c == rgb) {
        return k as u8;
    }
    let (_, lut) = palette();
    let q = |v: u8| usize::from(v >> (8 - LUT_BITS));
    lut[(q(rgb[0]) << (2 * LUT_BITS)) | (q(rgb[1]) << LUT_BITS) | q(rgb[2])]
}

/// Palette indices of RGB pixels. Flat frames are long runs of one colour, so the last
/// lookup is remembered.
fn quantise(rgb: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(rgb.len() / 3);
    let mut last: Option<(&[u8], u8)> = None;
    for px in rgb.chunks_exact(3) {
        let i = match last {
            Some((p, i)) if p == px => i,
            _ => index_of(px),
        };
        last = Some((px, i));
        out.push(i);
    }
    out
}

/// Records one episode as a GIF into a temporary file; [`GifRecorder::finish`] keeps or
/// discards it.
pub struct GifRecorder {
    size_px: usize,
    label: String,
    tmp_path: PathBuf,
    encoder: Option<Encoder<BufWriter<File>>>,
    previous: Vec<u8>,
    pending: Option<(Frame<'static>, u16)>,
    frames: usize,
    error: Option<String>,
}

impl GifRecorder {
    /// Starts a recording into `tmp_path` (frames `size_px` square), headed by `label`.
    pub fn create(tmp_path: &Path, size_px: usize, label: &str) -> anyhow::Result<GifRecorder> {
        let side = u16::try_from(size_px)
            .ok()
            .filter(|&s| s > 0)
            .context("--video-size must be 1..=65535 px")?;
        let (colours, _) = palette();
        let flat: Vec<u8> = colours.iter().flatten().copied().collect();
        let file =
            File::create(tmp_path).with_context(|| format!("creating {}", tmp_path.display()))?;
        let mut encoder = Encoder::new(BufWriter::new(file), side, side, &flat)
            .with_context(|| format!("starting GIF {}", tmp_path.display()))?;
        encoder.set_repeat(Repeat::Infinite)?;
        Ok(GifRecorder {
            size_px,
            label: label.to_uppercase(),
            tmp_path: tmp_path.to_path_buf(),
            encoder: Some(encoder),
            previous: Vec::new(),
            pending: None,
            frames: 0,
            error: None,
        })
    }

    /// Adds one frame: the current state with its overlay.
    pub fn push(&mut self, env: &mut World) {
        if self.error.is_some() {
            return;
        }
        let mut img = env.figure_frame(self.size_px);
        if img.width != self.size_px
            || img.height != self.size_px
            || img.data.len() != self.size_px * self.size_px * 3
        {
            self.error = Some(format!(
                "renderer returned a {}x{} frame, expected {}",
                img.width, img.height, self.size_px
            ));
            return;
        }
        let lines = [
            self.label.clone(),
            format!("STEP {}", env.steps()),
            format!("COVERAGE {:.3}", env.coverage()),
        ];
        overlay(&mut img, &lines);
        let indexed = quantise(&img.data);
        if let Err(e) = self.add_indexed(indexed) {
            self.error = Some(e.to_string());
        }
    }

    fn add_indexed(&mut self, indexed: Vec<u8>) -> anyhow::Result<()> {
        let w = self.size_px;
        let bbox = if self.previous.is_empty() {
            Some((0, 0, w - 1, w - 1))
        } else {
            changed_box(&self.previous, &indexed, w)
        };
        match bbox {
            None => {
                if let Some((_, delay)) = self.pending.as_mut() {
                    *delay = delay.saturating_add(STEP_DELAY_CS);
                }
            }
            Some((x0, y0, x1, y1)) => {
                self.flush_pending()?;
                let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
                for y in y0..=y1 {
                    buffer.extend_from_slice(&indexed[y * w + x0..=y * w + x1]);
                }
                let frame = Frame {
                    left: x0 as u16,
                    top: y0 as u16,
                    width: (x1 - x0 + 1) as u16,
                    height: (y1 - y0 + 1) as u16,
                    dispose: DisposalMethod::Keep,
                    buffer: Cow::Owned(buffer),
                    ..Frame::default()
                };
                self.pending = Some((frame, STEP_DELAY_CS));
                self.previous = indexed;
            }
        }
        self.frames += 1;
        Ok(())
    }

    fn flush_pending(&mut self) -> anyhow::Result<()> {
        if let (Some((mut frame, delay)), Some(enc)) = (self.pending.take(), self.encoder.as_mut())
        {
            frame.delay = delay;
            enc.write_frame(&frame)?;
        }
        Ok(())
    }

    /// Ends the recording: with `keep_as`, the GIF is finished and renamed there; without,
    /// the temporary file is removed. Errors met while recording are reported here.
    pub fn finish(mut self, keep_as: Option<&Path>) -> anyhow::Result<()> {
        let result = (|| {
            if let Some(e) = self.error.take() {
                anyhow::bail!(e);
            }
            let Some(target) = keep_as else { return Ok(()) };
            self.flush_pending()?;
            if let Some(enc) = self.encoder.take() {
                let mut w = enc.into_inner()?;
                std::io::Write::flush(&mut w)?;
            }
            std::fs::rename(&self.tmp_path, target).with_context(|| {
                format!("moving {} to {}", self.tmp_path.display(), target.display())
            })
        })();
        self.encoder = None;
        if keep_as.is_none() || result.is_err() {
            let _ = std::fs::remove_file(&self.tmp_path);
        }
        result.with_context(|| format!("video of {}", self.label))
    }
}

#[cfg(test)]
impl GifRecorder {
    /// Frames recorded so far (one per observed state).
    fn frames(&self) -> usize {
        self.frames
    }
}

impl StepHook for GifRecorder {
    fn observe(&mut self, env: &mut World, _moment: &Moment<'_>) {
        self.push(env);
    }
}

/// Draws `lines` in the top-left corner on a white box.
fn overlay(img: &mut Rgb8Image, lines: &[String]) {
    let scale = (img.width / 240).max(1);
    let pad = 2 * scale;
    let line_h = (GLYPH_H_PX + 2) * scale;
    let w = lines
        .iter()
        .map(|l| text_width_px(l, scale))
        .max()
        .unwrap_or(0)
        + 2 * pad;
    let h = lines.len() * line_h + 2 * pad;
    fill_rect(img, 0, 0, w, h, [255, 255, 255]);
    for (i, line) in lines.iter().enumerate() {
        draw_text(img, pad, pad + i * line_h, line, scale, [0, 0, 0]);
    }
}

/// The inclusive bounding box `(x0, y0, x1, y1)` of the pixels that differ, if any.
fn changed_box(a: &[u8], b: &[u8], w: usize) -> Option<(usize, usize, usize, usize)> {
    let mut bbox: Option<(usize, usize, usize, usize)> = None;
    for (y, (ra, rb)) in a.chunks_exact(w).zip(b.chunks_exact(w)).enumerate() {
        if ra == rb {
            continue;
        }
        let first = ra.iter().zip(rb).position(|(p, q)| p != q).unwrap_or(0);
        let last = w
            - 1
            - ra.iter()
                .rev()
                .zip(rb.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0);
        bbox = Some(match bbox {
            None => (first, y, last, y),
            Some((x0, y0, x1, _)) => (x0.min(first), y0, x1.max(last), y),
        });
    }
    bbox
}

#[cfg(test)]
mod tests {
    use super::*;
    use pushbench_harness::Embodiment;
    use pushbench_sim::env::{EnvConfig, Task};

    #[test]
    fn key_colours_quantise_exactly_and_others_nearby() {
        let (colours, _) = palette();
        assert!(colours.len() <= 256);
        for (i, k) in KEY_COLOURS.iter().enumerate() {
            assert_eq!(usize::from(index_of(k)), i);
        }
        let c = colours[usize::from(index_of(&[100, 100, 100]))];
        assert!(c.iter().all(|&v| (i32::from(v) - 100).abs() <= 20), "{c:?}");
    }

    #[test]
    fn changed_box_finds_the_difference() {
        let a = vec![0u8; 16];
        let mut b = a.clone();
        assert_eq!(changed_box(&a, &b, 4), None);
        b[4 + 1] = 1;
        b[2 * 4 + 3] = 1;
        assert_eq!(changed_box(&a, &b, 4), Some((1, 1, 3, 2)));
    }

    #[test]
    fn records_a_decodable_gif() {
        let dir = std::env::temp_dir().join(format!("pushbench-video-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (tmp, out) = (dir.join("a.tmp"), dir.join("a.gif"));
        let mut env = World::new(Embodiment::Planar, EnvConfig::benchmark(Task::PushT)).unwrap();
        env.reset(0).unwrap();
        let mut rec = GifRecorder::create(&tmp, 64, "T seed 0").unwrap();
        rec.push(&mut env);
        for _ in 0..3 {
            env.step([200.0, 200.0]).unwrap();
            rec.push(&mut env);
        }
        assert_eq!(rec.frames(), 4);
        rec.finish(Some(&out)).unwrap();
        assert!(!tmp.exists());
        let mut decoder = ::gif::DecodeOptions::new()
            .read_info(File::open(&out).unwrap())
            .unwrap();
        let mut n = 0;
        while decoder.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        assert!((1..=4).contains(&n), "{n} frames");
        let rec = GifRecorder::create(&tmp, 64, "x").unwrap();
        rec.finish(None).unwrap();
        assert!(!tmp.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
