//! `pushbench figure letters`: the 26 letters at the goal pose as a contact sheet, in the
//! environment's colours, each tile captioned with its name, area and hole count.

use pushbench_sim::env::{DEFAULT_GOAL, Env, EnvConfig, Task};
use pushbench_sim::letters::{LETTERS, letter_stats};
use pushbench_sim::render::Rgb8Image;

use crate::output::outline_font::draw_text;
use crate::output::raster::{blit, fill_rect};

/// Tile edge, px.
const TILE_PX: usize = 200;
/// Caption band under each tile, px.
const CAPTION_PX: usize = 26;
/// Gap between tiles, px.
const GAP_PX: usize = 8;
/// Tiles per row.
const COLUMNS: usize = 7;

/// Renders the contact sheet.
pub fn letters_sheet() -> anyhow::Result<Rgb8Image> {
    let rows = LETTERS.len().div_ceil(COLUMNS);
    let width = COLUMNS * (TILE_PX + GAP_PX) + GAP_PX;
    let height = rows * (TILE_PX + CAPTION_PX + GAP_PX) + GAP_PX;
    let mut sheet = Rgb8Image::filled(width, height, [240, 240, 240]);
    for (i, &ch) in LETTERS.iter().enumerate() {
        let mut env = Env::new(EnvConfig::benchmark(Task::Alphabet(ch)))?;
        let [gx, gy, gt] = DEFAULT_GOAL;
        // The block exactly on the goal; the pusher parked in a corner so it hides nothing.
        env.reset_to_state([40.0, 472.0, gx, gy, gt], Some(0))?;
        let tile = env.render(TILE_PX, false);
        let (col, row) = (i % COLUMNS, i / COLUMNS);
        let x = GAP_PX + col * (TILE_PX + GAP_PX);
        let y = GAP_PX + row * (TILE_PX + CAPTION_PX + GAP_PX);
        blit(&mut sheet, &tile, x, y);
        fill_rect(
            &mut sheet,
            x,
            y + TILE_PX,
            TILE_PX,
            CAPTION_PX,
            [255, 255, 255],
        );
        let stats = letter_stats(ch)?;
        let holes = match stats.holes {
            0 => String::new(),
            1 => ", 1 hole".to_string(),
            n => format!(", {n} holes"),
        };
        let caption = format!("{ch}   {:.0} px²{holes}", stats.area_px2);
        draw_text(
            &mut sheet,
            &caption,
            x as f32 + 6.0,
            (y + TILE_PX + 19) as f32,
            14.0,
            [40, 40, 40],
        );
    }
    Ok(sheet)
}
