//! The sweep figure (`pushbench sweep`): one row of three panels per axis (success, mean
//! steps and mean pushes against the axis's value), one coloured line per controller.

use std::path::Path;

use plotters::prelude::*;

use super::{FONT, drawn, ensure_fonts};
use crate::output::png::write_png;

/// One panel's width, px.
const PANEL_W_PX: u32 = 420;
/// One row's height, px.
const ROW_H_PX: u32 = 280;
/// The title band, px.
const TITLE_H_PX: u32 = 44;

/// One controller's points on an axis: `(value, [success %, mean steps, mean pushes])`
/// (None where no episode succeeded: no steps or pushes to average).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The controller's name (the legend).
    pub controller: String,
    /// Its points, in value order.
    pub points: Vec<(f64, [Option<f64>; 3])>,
}

/// One axis's row.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The axis's `--perturb` name.
    pub axis: String,
    /// One line per controller.
    pub series: Vec<Series>,
}

/// The three metrics' axis labels.
const METRICS: [&str; 3] = [
    "success (%)",
    "mean steps (successes)",
    "mean pushes (successes)",
];

/// The line colours, controller by controller (Okabe–Ito, readable by colour-blind eyes).
const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
];

/// The x label of an axis: its name and what its unit is.
pub fn axis_label(axis: &str) -> String {
    let unit = if axis.ends_with("_px") {
        "px"
    } else if axis.ends_with("_rad") {
        "rad"
    } else if axis.ends_with("_deg") {
        "degrees"
    } else if axis.ends_with("_s") {
        "s"
    } else if axis.ends_with("_steps") {
        "control steps of 0.1 s"
    } else if axis.ends_with("_levels") {
        "8-bit levels"
    } else if axis.ends_with("_frac") {
        "fraction of the bounding box"
    } else if axis.contains("factor") || axis.contains("gain") || axis.ends_with("scale") {
        "× nominal"
    } else {
        "μ"
    };
    format!("{axis} ({unit})")
}

/// Draws `panels` (one row each) under `title` to `path`.
pub fn draw(path: &Path, title: &str, panels: &[Panel]) -> anyhow::Result<()> {
    ensure_fonts()?;
    let rows = panels.len().max(1) as u32;
    let (w, h) = (3 * PANEL_W_PX, TITLE_H_PX + rows * ROW_H_PX);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        drawn(root.fill(&WHITE))?;
        let (top, body) = root.split_vertically(TITLE_H_PX);
        drawn(top.draw(&Text::new(
            title.to_string(),
            (16, 12),
            (FONT, 19).into_font().style(FontStyle::Bold),
        )))?;
        // One legend for every panel, in the title band: a line per controller.
        let names: Vec<&str> = panels
            .first()
            .map(|p| p.series.iter().map(|s| s.controller.as_str()).collect())
            .unwrap_or_default();
        for (i, name) in names.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let x = w as i32 - 150 * (names.len() - i) as i32;
            drawn(top.draw(&PathElement::new(
                vec![(x, 22), (x + 30, 22)],
                colour.stroke_width(4),
            )))?;
            drawn(top.draw(&Circle::new((x + 15, 22), 4, colour.filled())))?;
            drawn(top.draw(&Text::new(name.to_string(), (x + 38, 13), (FONT, 16))))?;
        }
        let areas = body.split_evenly((rows as usize, 3));
        for (r, panel) in panels.iter().enumerate() {
            for (m, label) in METRICS.iter().enumerate() {
                draw_panel(&areas[r * 3 + m], panel, m, label)?;
            }
        }
        drawn(root.present())?;
    }
    write_png(path, w, h, &buf)
}

/// One metric of one axis.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    metric: usize,
    label: &str,
) -> anyhow::Result<()> {
    let xs: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .collect();
    let ys: Vec<f64> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter_map(|p| p.1[metric]))
        .collect();
    let (x0, x1) = padded(&xs, 0.05);
    let (y0, y1) = if metric == 0 {
        (0.0, 105.0)
    } else {
        let (_, hi) = padded(&ys, 0.0);
        (0.0, if hi > 0.0 { hi * 1.12 } else { 1.0 })
    };
    let mut chart = drawn(
        ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(38)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1),
    )?;
    drawn(
        chart
            .configure_mesh()
            .x_desc(axis_label(&panel.axis))
            .y_desc(label)
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|v| trim(*v))
            .y_label_formatter(&|v| trim(*v))
            .light_line_style(WHITE)
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .draw(),
    )?;
    for (i, s) in panel.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter_map(|p| p.1[metric].map(|y| (p.0, y)))
            .collect();
        drawn(chart.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2))))?;
        drawn(chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled()))))?;
    }
    Ok(())
}

/// The range of `v` widened by `frac` of its span on each side (a lone value: ±0.5, or ±10 %
/// of it).
fn padded(v: &[f64], frac: f64) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        let d = if lo.abs() > 1e-12 {
            0.1 * lo.abs()
        } else {
            0.5
        };
        return (lo - d, hi + d);
    }
    let d = frac * (hi - lo);
    (lo - d, hi + d)
}

/// A tick label without trailing zeros.
fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_labels_say_their_unit() {
        assert_eq!(axis_label("camera_shift_x_px"), "camera_shift_x_px (px)");
        assert_eq!(axis_label("kp_factor"), "kp_factor (× nominal)");
        assert_eq!(axis_label("pusher_friction"), "pusher_friction (μ)");
        assert_eq!(
            axis_label("latency_steps"),
            "latency_steps (control steps of 0.1 s)"
        );
        assert_eq!(trim(0.150), "0.15");
        assert_eq!(trim(2.0), "2");
    }
}
