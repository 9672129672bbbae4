//! Line charts: one line per series against a continuous x, plus dashed
//! horizontal reference lines (the paper's max-age-against-tick figures
//! with their lower bound, Figs 8 and 12-15) and labelled vertical
//! markers at events (a UAV's crash, a partition's heal).

use super::marks::{DashSample, dash, hline_colour};
use super::{
    CHART_SIZE, DESC_PX, Figure, HLine, LABEL_PX, LEGEND_SAMPLE, LIGHT_GREY, PlotError, Series,
    VLine, chart_builder, draw_legend, extent, legend_height, plot_dims, render, series_colour,
    text, tick_label, y_axis,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Writes a line chart to `<path_stem>.png` and `<path_stem>.svg`
/// ([`CHART_SIZE`] pixels).
///
/// Each of `series` is `(legend label, points (x, y))`, drawn in the given
/// order; points with a non-finite coordinate are skipped (the line joins
/// its neighbours). Each of `hlines` is `(legend label, y)`, a dashed line
/// across the whole x range. The y axis starts at zero for non-negative
/// data and leaves a band at the top for the legend.
///
/// Fails with [`PlotError::NoData`] when no series holds a finite point.
pub fn curves(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<(f64, f64)>],
    hlines: &[HLine],
) -> Result<(), PlotError> {
    curves_marked(path_stem, title, x_label, y_label, series, hlines, &[])
}

/// As [`curves`], with a dotted vertical marker at each of `marks`
/// (`(label, x)`), its label written beside it near the bottom of the
/// plot, where max-age curves leave room once the first sweep is over.
/// Labels of neighbouring markers go on three staggered rows so that
/// close events stay readable; a mark outside the x range is not drawn.
pub fn curves_marked(
    path_stem: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<(f64, f64)>],
    hlines: &[HLine],
    marks: &[VLine],
) -> Result<(), PlotError> {
    let stem = path_stem.as_ref();
    let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let points = || {
        series
            .iter()
            .flat_map(|(_, p)| p.iter().copied())
            .filter(finite)
    };
    let no_data = || PlotError::NoData {
        path: stem.to_path_buf(),
    };
    let (x_lo, x_hi) = extent(points().map(|p| p.0)).ok_or_else(no_data)?;
    let (y_lo, y_hi) =
        extent(points().map(|p| p.1).chain(hlines.iter().map(|h| h.1))).ok_or_else(no_data)?;
    // A single x would give an empty axis: widen it by one unit each side.
    let x_range = if x_hi > x_lo {
        x_lo..x_hi
    } else {
        x_lo - 1.0..x_hi + 1.0
    };
    let fig = Curves {
        title,
        x_label,
        y_label,
        series,
        hlines,
        marks,
        x_range,
        y_data: (y_lo, y_hi),
    };
    render(stem, &fig)
}

struct Curves<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series<(f64, f64)>],
    hlines: &'a [HLine],
    marks: &'a [VLine],
    x_range: std::ops::Range<f64>,
    y_data: (f64, f64),
}

impl Figure for Curves<'_> {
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
        let rows = self.series.len() + self.hlines.len();
        let y_range = y_axis(self.y_data.0, self.y_data.1, plot_h, legend_height(rows));
        let mut chart = builder.build_cartesian_2d(self.x_range.clone(), y_range)?;
        chart
            .configure_mesh()
            .bold_line_style(LIGHT_GREY)
            .light_line_style(TRANSPARENT)
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .label_style(text(LABEL_PX))
            .axis_desc_style(text(DESC_PX))
            .draw()?;

        let n = self.series.len();
        for (i, (label, points)) in self.series.iter().enumerate() {
            let colour = series_colour(i, n);
            let line = points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            chart
                .draw_series(LineSeries::new(line, colour.stroke_width(2)))?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(
                        vec![(x, y), (x + LEGEND_SAMPLE as i32 - 8, y)],
                        colour.stroke_width(2),
                    )
                });
        }

        draw_marks(&mut chart, self.marks)?;
        let (x0, x1) = (self.x_range.start, self.x_range.end);
        for (i, (label, y)) in self.hlines.iter().enumerate() {
            if !y.is_finite() {
                continue;
            }
            let (on, off) = dash(i);
            chart
                .draw_series(DashedLineSeries::new(
                    [(x0, *y), (x1, *y)],
                    on,
                    off,
                    hline_colour(i).stroke_width(2),
                ))?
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

/// Grey of the event markers: visible across the curves, not a series.
const MARK_GREY: RGBColor = RGBColor(110, 110, 110);

/// Draws the vertical markers and their labels (see [`curves_marked`]).
fn draw_marks<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    marks: &[VLine],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let span = yr.end - yr.start;
    let label = text(LABEL_PX).color(&MARK_GREY);
    let inside = marks
        .iter()
        .filter(|(_, x)| x.is_finite() && xr.contains(x));
    for (row, (name, x)) in inside.enumerate() {
        let x = *x;
        chart.draw_series(DashedLineSeries::new(
            [(x, yr.start), (x, yr.end)],
            3,
            3,
            MARK_GREY.stroke_width(1),
        ))?;
        let y = yr.start + span * (0.04 + 0.06 * (row % 3) as f64);
        let at = EmptyElement::at((x, y)) + Text::new(name.clone(), (4, -8), label.clone());
        chart.draw_series([at])?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::plot::test_support::{Scratch, check_outputs, keep_for_eyes};

    /// Max age against tick as the paper's Fig 12 draws it: a ramp that
    /// levels off, a second policy a little worse, and the lower bound.
    fn fig12_like() -> (Vec<Series<(f64, f64)>>, Vec<HLine>) {
        let ramp = |cap: f64| {
            (0..=1500)
                .step_by(10)
                .map(|t| {
                    let t = f64::from(t);
                    (t, t.min(cap + 20.0 * (t / 97.0).sin()))
                })
                .collect::<Vec<_>>()
        };
        (
            vec![
                ("MRP".to_string(), ramp(310.0)),
                ("SD".to_string(), ramp(260.0)),
            ],
            vec![("lower bound".to_string(), 209.0)],
        )
    }

    #[test]
    fn writes_png_and_svg_of_the_chart_size_with_title_and_legend() {
        let dir = Scratch::new("curves");
        let stem = dir.stem("max_age");
        let (series, hlines) = fig12_like();
        let title = "Maximum age vs time, 3 UAVs";
        curves(&stem, title, "tick", "maximum age", &series, &hlines).unwrap();
        check_outputs(
            &stem,
            CHART_SIZE,
            &[title, "MRP", "SD", "lower bound", "tick"],
        );
        if let Some(eyes) = keep_for_eyes("curves") {
            curves(eyes, title, "tick", "maximum age", &series, &hlines).unwrap();
        }
    }

    #[test]
    fn no_finite_point_is_an_error_naming_the_path() {
        let dir = Scratch::new("curves-empty");
        let stem = dir.stem("empty");
        let series = vec![("a".to_string(), vec![(f64::NAN, 1.0)])];
        let err = curves(&stem, "t", "x", "y", &series, &[]).unwrap_err();
        assert!(
            matches!(&err, PlotError::NoData { path } if path == &stem),
            "{err}"
        );
        assert!(!stem.with_extension("png").exists());
    }

    #[test]
    fn event_markers_are_drawn_with_their_labels() {
        let dir = Scratch::new("curves-marks");
        let stem = dir.stem("marked");
        let (series, hlines) = fig12_like();
        let marks = vec![
            ("UAV 2 crash".to_string(), 500.0),
            ("partition heals".to_string(), 900.0),
            ("after the end".to_string(), 5000.0),
        ];
        let title = "Marked";
        curves_marked(&stem, title, "tick", "max age", &series, &hlines, &marks).unwrap();
        check_outputs(
            &stem,
            CHART_SIZE,
            &[title, "UAV 2 crash", "partition heals"],
        );
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(!svg.contains("after the end"), "a mark beyond the x range");
        if let Some(eyes) = keep_for_eyes("curves_marked") {
            curves_marked(eyes, title, "tick", "max age", &series, &hlines, &marks).unwrap();
        }
    }

    #[test]
    fn a_single_point_still_draws() {
        let dir = Scratch::new("curves-one");
        let stem = dir.stem("one");
        let series = vec![("a".to_string(), vec![(3.0, 3.0)])];
        curves(&stem, "one point", "x", "y", &series, &[]).unwrap();
        check_outputs(&stem, CHART_SIZE, &["one point"]);
    }
}
