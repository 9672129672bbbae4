//! Error-bar charts: a figure against a swept parameter, one line of
//! markers with ± error bars per series, and dashed reference curves such
//! as the lower bound, which may move with the parameter (`surveil
//! sweep`'s `worst_age` picture).

use super::marks::{DashSample, Marker, dash, hline_colour};
use super::{
    CHART_SIZE, DESC_PX, Figure, LABEL_PX, LEGEND_SAMPLE, LIGHT_GREY, PlotError, Series,
    chart_builder, draw_legend, extent, legend_height, plot_dims, render, series_colour, text,
    tick_label, y_axis,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// One point with its error bar: `(x, value, spread)`, drawn from
/// `value - spread` to `value + spread`.
pub type Bar = (f64, f64, f64);

/// Share of the x span over which series at the same x are spread, so
/// their bars do not hide each other: 2 %, small enough not to misplace
/// a point on a numeric axis. Categories are spread over 0.3 of a slot.
const DODGE_NUMERIC: f64 = 0.02;
const DODGE_CATEGORY: f64 = 0.3;
/// Half-width of an error bar's caps, in pixels.
const CAP_PX: i32 = 8;

/// Writes an error-bar chart to `<path_stem>.png` and `<path_stem>.svg`
/// ([`CHART_SIZE`] pixels).
///
/// Each of `series` is `(legend label, bars)`, its points joined by a thin
/// line in x order, drawn with a marker of its own shape and colour.
/// With `categories`, x is an index into them (a swept value that is not a
/// number) and the axis is labelled with their names. Each of `lines` is a
/// dashed reference curve `(label, points)`. Non-finite points are left
/// out.
///
/// Fails with [`PlotError::NoData`] when no series holds a finite point.
pub fn errorbars(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    categories: Option<&[String]>,
    y_label: &str,
    series: &[Series<Bar>],
    lines: &[Series<(f64, f64)>],
) -> Result<(), PlotError> {
    let stem = path_stem.as_ref();
    let finite = |b: &&Bar| b.0.is_finite() && b.1.is_finite() && b.2.is_finite();
    let bars = || series.iter().flat_map(|(_, b)| b.iter().filter(finite));
    let no_data = || PlotError::NoData {
        path: stem.to_path_buf(),
    };
    let (x_lo, x_hi) = extent(bars().map(|b| b.0)).ok_or_else(no_data)?;
    let refs = || lines.iter().flat_map(|(_, p)| p.iter().copied());
    let (y_lo, y_hi) = extent(
        bars()
            .flat_map(|b| [b.1 - b.2, b.1 + b.2])
            .chain(refs().map(|p| p.1)),
    )
    .ok_or_else(no_data)?;
    let x_range = match categories {
        Some(c) => -0.5..c.len().max(1) as f64 - 0.5,
        None if x_hi > x_lo => {
            let pad = 0.05 * (x_hi - x_lo);
            x_lo - pad..x_hi + pad
        }
        None => x_lo - 1.0..x_hi + 1.0,
    };
    let fig = ErrorBars {
        title,
        x_label,
        y_label,
        categories,
        series,
        lines,
        x_range,
        y_data: (y_lo, y_hi),
    };
    render(stem, &fig)
}

struct ErrorBars<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    categories: Option<&'a [String]>,
    series: &'a [Series<Bar>],
    lines: &'a [Series<(f64, f64)>],
    x_range: Range<f64>,
    y_data: (f64, f64),
}

impl ErrorBars<'_> {
    /// The x offset of series `i`, spreading the series at one x.
    fn dodge(&self, i: usize) -> f64 {
        let n = self.series.len();
        if n < 2 {
            return 0.0;
        }
        let width = match self.categories {
            Some(_) => DODGE_CATEGORY,
            None => DODGE_NUMERIC * (self.x_range.end - self.x_range.start) / 1.1,
        };
        width * (i as f64 / (n - 1) as f64 - 0.5)
    }
}

impl Figure for ErrorBars<'_> {
    fn size(&self) -> (u32, u32) {
        CHART_SIZE
    }

    fn title(&self) -> &str {
        self.title
    }

    fn draw<'a, DB: DrawingBackend + 'a>(
        &self,
        body: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let mut builder = chart_builder(body);
        let (_, plot_h) = plot_dims(&mut builder)?;
        let rows = self.series.len() + self.lines.len();
        let y_range = y_axis(self.y_data.0, self.y_data.1, plot_h, legend_height(rows));
        let mut chart = builder.build_cartesian_2d(self.x_range.clone(), y_range)?;
        let categories = self.categories;
        let x_label = move |x: &f64| match categories {
            Some(c) => {
                let k = x.round();
                let hit = (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < c.len();
                if hit {
                    c[k as usize].clone()
                } else {
                    String::new()
                }
            }
            None => tick_label(x),
        };
        let mut mesh = chart.configure_mesh();
        mesh.bold_line_style(LIGHT_GREY)
            .light_line_style(TRANSPARENT)
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .x_label_formatter(&x_label)
            .y_label_formatter(&tick_label)
            .label_style(text(LABEL_PX))
            .axis_desc_style(text(DESC_PX));
        if let Some(c) = categories {
            mesh.x_labels(c.len().max(1) + 1);
        }
        mesh.draw()?;

        for (i, (_, points)) in self.lines.iter().enumerate() {
            let mut pts: Vec<(f64, f64)> = points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (on, off) = dash(i);
            chart.draw_series(DashedLineSeries::new(
                pts,
                on,
                off,
                hline_colour(i).stroke_width(2),
            ))?;
        }

        let n = self.series.len();
        for (i, (label, bars)) in self.series.iter().enumerate() {
            let colour = series_colour(i, n);
            let dx = self.dodge(i);
            let mut pts: Vec<Bar> = bars
                .iter()
                .copied()
                .filter(|b| b.0.is_finite() && b.1.is_finite() && b.2.is_finite())
                .map(|(x, y, e)| (x + dx, y, e))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart.draw_series(LineSeries::new(
                pts.iter().map(|&(x, y, _)| (x, y)),
                colour.stroke_width(1),
            ))?;
            let style = colour.stroke_width(2);
            chart.draw_series(
                pts.iter()
                    .map(|&(x, y, e)| PathElement::new(vec![(x, y - e), (x, y + e)], style)),
            )?;
            // Caps a fixed number of pixels wide, whatever the x scale.
            let cap = |at: (f64, f64)| {
                EmptyElement::at(at) + PathElement::new(vec![(-CAP_PX, 0), (CAP_PX, 0)], style)
            };
            chart.draw_series(pts.iter().map(|&(x, y, e)| cap((x, y - e))))?;
            chart.draw_series(pts.iter().map(|&(x, y, e)| cap((x, y + e))))?;
            chart
                .draw_series(pts.iter().map(|&(x, y, _)| Marker {
                    at: (x, y),
                    shape: i,
                    colour,
                }))?
                .label(label.as_str())
                .legend(move |(x, y)| Marker {
                    at: (x + 12, y),
                    shape: i,
                    colour,
                });
        }

        for (i, (label, _)) in self.lines.iter().enumerate() {
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(label.as_str())
                .legend(move |at| DashSample {
                    at,
                    line: i,
                    width: LEGEND_SAMPLE as i32 - 8,
                });
        }
        draw_legend(&mut chart)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::plot::test_support::{Scratch, check_outputs, keep_for_eyes};

    type Curves = Vec<Series<(f64, f64)>>;

    fn sweep_like() -> (Vec<Series<Bar>>, Curves) {
        let xs = [2000.0, 3000.0, 4500.0, 6000.0];
        let s = |base: f64| xs.iter().map(|&x| (x, base + x / 200.0, 6.0)).collect();
        let bound = xs.iter().map(|&x| (x, 125.0)).collect();
        (
            vec![("mrp".into(), s(220.0)), ("sd".into(), s(140.0))],
            vec![("lower bound".into(), bound)],
        )
    }

    #[test]
    fn writes_png_and_svg_with_legend_and_axis_names() {
        let dir = Scratch::new("errorbars");
        let stem = dir.stem("worst_age");
        let (series, lines) = sweep_like();
        let title = "Worst age against run length";
        errorbars(&stem, title, "ticks", None, "worst age", &series, &lines).unwrap();
        check_outputs(
            &stem,
            CHART_SIZE,
            &[title, "mrp", "sd", "lower bound", "ticks", "worst age"],
        );
        if let Some(eyes) = keep_for_eyes("errorbars") {
            errorbars(eyes, title, "ticks", None, "worst age", &series, &lines).unwrap();
        }
    }

    #[test]
    fn categories_name_the_x_axis_ticks() {
        let dir = Scratch::new("errorbars-cat");
        let stem = dir.stem("starts");
        let cats = vec!["random".to_string(), "corner".to_string()];
        let series = vec![(
            "target".to_string(),
            vec![(0.0, 600.0, 10.0), (1.0, 650.0, 0.0)],
        )];
        errorbars(
            &stem,
            "starts",
            "uav.start",
            Some(&cats),
            "worst age",
            &series,
            &[],
        )
        .unwrap();
        check_outputs(&stem, CHART_SIZE, &["random", "corner", "uav.start"]);
        if let Some(eyes) = keep_for_eyes("errorbars_categories") {
            errorbars(
                eyes,
                "starts",
                "uav.start",
                Some(&cats),
                "worst age",
                &series,
                &[],
            )
            .unwrap();
        }
    }

    #[test]
    fn no_finite_point_is_no_data() {
        let dir = Scratch::new("errorbars-none");
        let series = vec![("a".to_string(), vec![(1.0, f64::NAN, 1.0)])];
        let err = errorbars(dir.stem("none"), "t", "x", None, "y", &series, &[]).unwrap_err();
        assert!(matches!(err, PlotError::NoData { .. }), "{err}");
    }
}
