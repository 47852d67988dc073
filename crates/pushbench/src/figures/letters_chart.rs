//! The per-letter chart: success rate (top) and mean steps of successful episodes (bottom)
//! for each letter (a single `T` bar for Push-T).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{FONT, drawn, ensure_fonts};
use crate::eval::metrics::Metrics;
use crate::output::png::write_png;

const WIDTH_PX: u32 = 1100;
const HEIGHT_PX: u32 = 640;

/// Horizontal gap on each side of a bar, px.
const BAR_GAP_PX: u32 = 3;

/// A bar over segment `i` from 0 to `v`, with a small gap to its neighbours.
fn bar(i: u32, v: f64, style: ShapeStyle) -> Rectangle<(SegmentValue<u32>, f64)> {
    let mut r = Rectangle::new(
        [
            (SegmentValue::Exact(i), 0.0),
            (SegmentValue::Exact(i + 1), v),
        ],
        style,
    );
    r.set_margin(0, 0, BAR_GAP_PX, BAR_GAP_PX);
    r
}

/// A text style anchored at its bottom centre (labels sit on top of their point).
pub fn centred(font: FontDesc<'_>) -> TextStyle<'_> {
    TextStyle::from(font).pos(Pos::new(HPos::Center, VPos::Bottom))
}

/// Draws the chart of `groups` (label, metrics) to `path`; `max_steps` scales the steps axis.
pub fn draw(
    path: &Path,
    title: &str,
    groups: &[(String, Metrics)],
    max_steps: u32,
) -> anyhow::Result<()> {
    ensure_fonts()?;
    let (w, h) = (WIDTH_PX, HEIGHT_PX);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        drawn(root.fill(&WHITE))?;
        let root = drawn(root.titled(title, (FONT, 22).into_font().style(FontStyle::Bold)))?;
        let panels = root.split_evenly((2, 1));
        let n = groups.len().max(1) as u32;
        // plotters' discrete ranges include their end: 0..n-1 is n segments.
        let segments = || (0u32..n - 1).into_segmented();
        let label = |v: &SegmentValue<u32>| match v {
            SegmentValue::CenterOf(i) => groups
                .get(*i as usize)
                .map(|g| g.0.clone())
                .unwrap_or_default(),
            _ => String::new(),
        };
        let blue = RGBColor(65, 105, 225);
        let grey = RGBColor(119, 136, 153);

        let mut top = drawn(
            ChartBuilder::on(&panels[0])
                .margin(10)
                .x_label_area_size(28)
                .y_label_area_size(56)
                .caption("success rate (%)", (FONT, 16))
                .build_cartesian_2d(segments(), 0f64..105f64),
        )?;
        drawn(
            top.configure_mesh()
                .disable_x_mesh()
                .x_labels(n as usize)
                .x_label_formatter(&label)
                .y_desc("%")
                .y_label_formatter(&|v| format!("{v:.0}"))
                .light_line_style(WHITE)
                .label_style((FONT, 13))
                .draw(),
        )?;
        drawn(
            top.draw_series(groups.iter().enumerate().filter_map(|(i, (_, m))| {
                let v = 100.0 * m.success_rate?;
                let i = i as u32;
                Some(bar(i, v, blue.filled()))
            })),
        )?;
        drawn(
            top.draw_series(groups.iter().enumerate().filter_map(|(i, (_, m))| {
                let v = 100.0 * m.success_rate?;
                Some(Text::new(
                    format!("{v:.0}"),
                    (SegmentValue::CenterOf(i as u32), v + 1.0),
                    centred((FONT, 11).into_font()),
                ))
            })),
        )?;

        let steps_max = f64::from(max_steps.max(1)) * 1.05;
        let mut bottom = drawn(
            ChartBuilder::on(&panels[1])
                .margin(10)
                .x_label_area_size(28)
                .y_label_area_size(56)
                .caption(
                    "mean steps: successful episodes (bars), all episodes (dots)",
                    (FONT, 16),
                )
                .build_cartesian_2d(segments(), 0f64..steps_max),
        )?;
        drawn(
            bottom
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n as usize)
                .x_label_formatter(&label)
                .y_desc("control steps")
                .y_label_formatter(&|v| format!("{v:.0}"))
                .light_line_style(WHITE)
                .label_style((FONT, 13))
                .draw(),
        )?;
        drawn(
            bottom.draw_series(groups.iter().enumerate().filter_map(|(i, (_, m))| {
                let v = m.mean_steps?;
                let i = i as u32;
                Some(bar(i, v, blue.mix(0.8).filled()))
            })),
        )?;
        drawn(
            bottom.draw_series(groups.iter().enumerate().filter_map(|(i, (_, m))| {
                Some(Circle::new(
                    (SegmentValue::CenterOf(i as u32), m.mean_steps_all?),
                    4,
                    grey.filled(),
                ))
            })),
        )?;
        drawn(root.present())?;
    }
    write_png(path, w, h, &buf)
}
