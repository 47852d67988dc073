//! Every file format pushbench writes, and the text it draws into pictures.
//!
//! [`atomic`] (whole-file writes that never leave half a file), [`png`] (frames and
//! figures), [`gif`] (episode videos), [`raster`] (rectangles and
//! copies on RGB frames, one convention: top-left corner plus width and height, clipped),
//! [`bitmap_font`] (a 5×7 pixel font, for the per-frame video overlay) and [`outline_font`]
//! (DejaVu Sans outlines, anti-aliased, for figure captions).

pub mod atomic;
pub mod bitmap_font;
pub mod gif;
pub mod outline_font;
pub mod png;
pub mod raster;
