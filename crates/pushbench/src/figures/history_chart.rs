//! The curriculum plot (the paper's self-generated curriculum figure): success rate over
//! runs; practice runs as blue dots labelled with their letters, exams as green diamonds.

use std::path::Path;

use plotters::prelude::*;

use super::letters_chart::centred;
use super::{FONT, drawn, ensure_fonts};
use crate::output::png::write_png;

const WIDTH_PX: u32 = 1000;
const HEIGHT_PX: u32 = 520;

/// One run of the history.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// An exam (all letters) rather than a practice run.
    pub exam: bool,
    /// Success rate, [0, 1].
    pub success_rate: f64,
    /// The letters practised (printed at practice dots).
    pub letters: Vec<String>,
}

/// Draws the plot of `points` (in run order) to `path`.
pub fn draw(path: &Path, title: &str, points: &[Point]) -> anyhow::Result<()> {
    ensure_fonts()?;
    let (w, h) = (WIDTH_PX, HEIGHT_PX);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        drawn(root.fill(&WHITE))?;
        let n = points.len().max(1) as f64;
        let mut chart = drawn(
            ChartBuilder::on(&root)
                .margin(16)
                .caption(title, (FONT, 22).into_font().style(FontStyle::Bold))
                .x_label_area_size(40)
                .y_label_area_size(56)
                .build_cartesian_2d(0.5f64..n + 0.5, 0f64..112f64),
        )?;
        drawn(
            chart
                .configure_mesh()
                .x_desc("run")
                .y_desc("success rate (%)")
                .y_label_formatter(&|v| format!("{v:.0}"))
                .light_line_style(WHITE)
                .x_labels(points.len().clamp(2, 20))
                .x_label_formatter(&|v| {
                    if v.fract().abs() < 1e-9 {
                        format!("{v:.0}")
                    } else {
                        String::new()
                    }
                })
                .label_style((FONT, 13))
                .draw(),
        )?;
        let blue = RGBColor(65, 105, 225);
        let green = RGBColor(34, 139, 34);
        let xy = |i: usize, p: &Point| ((i + 1) as f64, 100.0 * p.success_rate);
        drawn(chart.draw_series(LineSeries::new(
            points.iter().enumerate().map(|(i, p)| xy(i, p)),
            RGBColor(150, 150, 150).stroke_width(2),
        )))?;
        drawn(
            chart.draw_series(
                points
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| !p.exam)
                    .map(|(i, p)| {
                        EmptyElement::at(xy(i, p))
                            + Circle::new((0, 0), 6, blue.filled())
                            + Text::new(
                                p.letters.join(" "),
                                (0, -10),
                                centred((FONT, 12).into_font()),
                            )
                    }),
            ),
        )?
        .label("practice (letters printed)")
        .legend(move |(x, y)| Circle::new((x, y), 5, blue.filled()));
        drawn(
            chart.draw_series(
                points
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.exam)
                    .map(|(i, p)| {
                        EmptyElement::at(xy(i, p))
                            + Polygon::new(vec![(0, -9), (9, 0), (0, 9), (-9, 0)], green.filled())
                            + Text::new(
                                format!("{:.1}%", 100.0 * p.success_rate),
                                (0, -12),
                                centred((FONT, 12).into_font()),
                            )
                    }),
            ),
        )?
        .label("exam (all letters)")
        .legend(move |(x, y)| {
            Polygon::new(
                vec![(x, y - 6), (x + 6, y), (x, y + 6), (x - 6, y)],
                green.filled(),
            )
        });
        drawn(
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .label_font((FONT, 13))
                .draw(),
        )?;
        drawn(root.present())?;
    }
    write_png(path, w, h, &buf)
}
