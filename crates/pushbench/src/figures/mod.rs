//! Figures: the tile sheet of final states, the per-letter chart, the curriculum plot, the
//! letters contact sheet and the perturbation sweep; plus the plotters set-up they share.
//!
//! Charts are drawn with plotters into an RGB buffer (DejaVu Sans, embedded, for text);
//! tiles come from the environment's renderer via `pushbench_harness::frames`. Every PNG is
//! written atomically ([`crate::output::png`]).

pub mod history_chart;
pub mod letters;
pub mod letters_chart;
pub mod sweep_chart;
pub mod tiles;

use std::fmt::Display;
use std::sync::OnceLock;

use plotters::style::FontStyle;

/// The font family every figure uses (registered from the embedded DejaVu Sans).
pub const FONT: &str = "sans-serif";

/// Registers DejaVu Sans with plotters once per process.
pub fn ensure_fonts() -> anyhow::Result<()> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .and_then(|()| {
                plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold())
            })
            .map_err(|_| "the embedded DejaVu Sans font could not be loaded".to_string())
    })
    .clone()
    .map_err(anyhow::Error::msg)
}

/// A plotters result as an anyhow one (plotters' errors are not always `Send + Sync`).
pub fn drawn<T, E: Display>(r: Result<T, E>) -> anyhow::Result<T> {
    r.map_err(|e| anyhow::anyhow!("drawing failed: {e}"))
}
