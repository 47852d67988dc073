//! The tile sheet of final states (the paper's Push A–Z figure): each tile is the renderer's
//! frame of an episode's final state (goal green, block grey, pusher blue) under a header
//! with the letter, seed and final coverage; failures get a red frame. With an arm
//! (`--embodiment franka|ur5e`) a tile is the arm world's calibrated camera at that state.

use std::path::Path;

use pushbench_sim::env::{EnvConfig, Task};
use pushbench_sim::render::Rgb8Image;

use pushbench_harness::{Embodiment, World};

use super::{FONT, drawn, ensure_fonts};
use crate::output::png::write_png;
use crate::output::raster::{blit, fill_rect};

/// Default tile side, px.
pub const TILE_PX: usize = 160;
/// Most tiles a sheet shows (beyond that, the selection rule of [`select`] applies).
pub const MAX_TILES: usize = 100;
const HEADER_PX: usize = 22;
const GAP_PX: usize = 10;
const FRAME_PX: usize = 4;
const TITLE_PX: usize = 52;
/// Narrowest sheet, px (room for the title).
const MIN_WIDTH_PX: usize = 640;
const FAILURE_RGB: [u8; 3] = [220, 20, 20];

/// One tile: an episode's final state and outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Tile {
    /// The letter (None for Push-T).
    pub letter: Option<char>,
    /// Reset seed.
    pub seed: u64,
    /// Reached the success criterion.
    pub success: bool,
    /// Final coverage, [0, 1].
    pub coverage: f64,
    /// Final state `[ax, ay, bx, by, θ]`, px and rad.
    pub state: [f64; 5],
}

/// The tiles a sheet shows: for the alphabet, each letter's worst episode (lowest final
/// coverage, then lowest seed) — the paper's one-tile-per-letter figure; for Push-T, every
/// episode up to [`MAX_TILES`], failures first.
pub fn select(tiles: &[Tile]) -> Vec<Tile> {
    let alphabet = tiles.iter().any(|t| t.letter.is_some());
    let mut chosen: Vec<Tile> = if alphabet {
        let mut worst: std::collections::BTreeMap<char, &Tile> = std::collections::BTreeMap::new();
        for t in tiles {
            let Some(l) = t.letter else { continue };
            let replace = worst.get(&l).is_none_or(|w| {
                t.coverage < w.coverage || (t.coverage == w.coverage && t.seed < w.seed)
            });
            if replace {
                worst.insert(l, t);
            }
        }
        worst.into_values().cloned().collect()
    } else {
        let mut all = tiles.to_vec();
        all.sort_by_key(|t| (t.success, t.seed));
        all
    };
    chosen.truncate(MAX_TILES);
    chosen
}

/// Draws the sheet of `tiles` (already selected) to `path`.
pub fn draw(
    path: &Path,
    title: &str,
    subtitle: &str,
    tiles: &[Tile],
    random_goal: bool,
    tile_px: usize,
    embodiment: Embodiment,
) -> anyhow::Result<()> {
    ensure_fonts()?;
    let n = tiles.len().max(1);
    let cols = ((n as f64).sqrt() * 1.3).ceil().clamp(1.0, n as f64) as usize;
    let rows = n.div_ceil(cols);
    let cell_w = tile_px + 2 * FRAME_PX + GAP_PX;
    let cell_h = HEADER_PX + tile_px + 2 * FRAME_PX + GAP_PX;
    let (w, h) = (
        (cols * cell_w + GAP_PX).max(MIN_WIDTH_PX),
        TITLE_PX + rows * cell_h + GAP_PX,
    );
    let mut sheet = Rgb8Image {
        width: w,
        height: h,
        data: vec![255; w * h * 3],
    };
    let mut headers = Vec::with_capacity(tiles.len());
    for (i, t) in tiles.iter().enumerate() {
        let (x, y) = (GAP_PX + (i % cols) * cell_w, TITLE_PX + (i / cols) * cell_h);
        let task = t.letter.map_or(Task::PushT, Task::Alphabet);
        let mut env = World::new(
            embodiment,
            EnvConfig {
                task,
                random_goal,
                max_steps: None,
            },
        )?;
        // A state the world refuses (e.g. a block flung far outside) gets a grey tile
        // rather than no figure at all.
        let frame = match env.place(t.state, t.seed) {
            Ok(()) => env.tile_frame(tile_px),
            Err(_) => Rgb8Image {
                width: tile_px,
                height: tile_px,
                data: vec![160; tile_px * tile_px * 3],
            },
        };
        let (fx, fy) = (x, y + HEADER_PX);
        let border = if t.success {
            [200, 200, 200]
        } else {
            FAILURE_RGB
        };
        let bw = if t.success { 1 } else { FRAME_PX };
        fill_rect(
            &mut sheet,
            fx + FRAME_PX - bw,
            fy + FRAME_PX - bw,
            tile_px + 2 * bw,
            tile_px + 2 * bw,
            border,
        );
        blit(&mut sheet, &frame, fx + FRAME_PX, fy + FRAME_PX);
        let name = t.letter.map_or("T".to_string(), String::from);
        headers.push((
            (x + FRAME_PX) as i32,
            (y + 3) as i32,
            format!("{name}  seed {}  cov {:.2}", t.seed, t.coverage),
            t.success,
        ));
    }
    {
        use plotters::prelude::*;
        let root =
            BitMapBackend::with_buffer(&mut sheet.data, (w as u32, h as u32)).into_drawing_area();
        let title_style = (FONT, 18).into_font().style(FontStyle::Bold).color(&BLACK);
        drawn(root.draw(&Text::new(
            title.to_string(),
            (GAP_PX as i32, 6),
            title_style,
        )))?;
        let sub_style = (FONT, 13).into_font().color(&RGBColor(80, 80, 80));
        drawn(root.draw(&Text::new(
            subtitle.to_string(),
            (GAP_PX as i32, 30),
            sub_style,
        )))?;
        for (x, y, text, ok) in headers {
            let colour = if ok {
                RGBColor(30, 30, 30)
            } else {
                RGBColor(FAILURE_RGB[0], FAILURE_RGB[1], FAILURE_RGB[2])
            };
            let style = (FONT, 14).into_font().color(&colour);
            drawn(root.draw(&Text::new(text, (x, y), style)))?;
        }
        drawn(root.present())?;
    }
    write_png(path, w as u32, h as u32, &sheet.data)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tile(letter: Option<char>, seed: u64, success: bool, coverage: f64) -> Tile {
        Tile {
            letter,
            seed,
            success,
            coverage,
            state: [0.0; 5],
        }
    }

    #[test]
    fn selection_rules() {
        let a = select(&[
            tile(Some('B'), 0, true, 0.95),
            tile(Some('B'), 1, false, 0.2),
            tile(Some('A'), 0, true, 0.9),
        ]);
        assert_eq!(
            a.iter().map(|t| (t.letter, t.seed)).collect::<Vec<_>>(),
            vec![(Some('A'), 0), (Some('B'), 1)]
        );
        let t = select(&[
            tile(None, 0, true, 1.0),
            tile(None, 1, false, 0.1),
            tile(None, 2, true, 1.0),
        ]);
        assert_eq!(t.iter().map(|t| t.seed).collect::<Vec<_>>(), vec![1, 0, 2]);
    }
}
