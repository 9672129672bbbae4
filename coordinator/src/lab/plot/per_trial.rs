//! Per-trial scatter: for each policy, the worst age each trial saw, one
//! marker per trial (the paper's Figs 5 and 6).

use super::marks::{DashSample, Marker, dash, hline_colour};
use super::{
    CHART_SIZE, DESC_PX, Figure, HLine, LABEL_PX, LEGEND_SAMPLE, LIGHT_GREY, PlotError, Series,
    chart_builder, draw_legend, extent, legend_height, plot_dims, render, series_colour, text,
    tick_label, y_axis,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Writes a per-trial chart to `<path_stem>.png` and `<path_stem>.svg`
/// ([`CHART_SIZE`] pixels).
///
/// Each of `series` is `(legend label, worst age of trial 0, 1, ...)`.
/// Trial `i` is drawn at x = `i + 1`, the paper's numbering from 1.
/// Series get distinct colours *and* marker shapes (circle, triangle,
/// cross, square), so they stay apart in grey print. Non-finite values
/// (a trial that did not finish) are left out. `hlines` are dashed
/// reference lines as in [`super::curves`]. The axes read "trial" and
/// "maximum age", the quantities of the paper's figures.
///
/// Fails with [`PlotError::NoData`] when no series holds a finite value.
pub fn per_trial(
    path_stem: impl AsRef<Path>,
    title: &str,
    series: &[Series<f64>],
    hlines: &[HLine],
) -> Result<(), PlotError> {
    let stem = path_stem.as_ref();
    let values = series.iter().flat_map(|(_, v)| v.iter().copied());
    if extent(values.clone()).is_none() {
        return Err(PlotError::NoData {
            path: stem.to_path_buf(),
        });
    }
    let y_data = extent(values.chain(hlines.iter().map(|h| h.1))).expect("checked above");
    let trials = series.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
    let fig = PerTrial {
        title,
        series,
        hlines,
        trials,
        y_data,
    };
    render(stem, &fig)
}

struct PerTrial<'a> {
    title: &'a str,
    series: &'a [Series<f64>],
    hlines: &'a [HLine],
    trials: usize,
    y_data: (f64, f64),
}

impl Figure for PerTrial<'_> {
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
        // One blank slot either side, so the first and last markers do
        // not sit on the frame.
        let x_max = self.trials as i32 + 1;
        let mut chart = builder.build_cartesian_2d(0..x_max, y_range)?;
        chart
            .configure_mesh()
            .bold_line_style(LIGHT_GREY)
            .light_line_style(TRANSPARENT)
            .x_desc("trial")
            .y_desc("maximum age")
            .y_label_formatter(&tick_label)
            .label_style(text(LABEL_PX))
            .axis_desc_style(text(DESC_PX))
            .draw()?;

        // Reference lines first, under the markers; their legend entries
        // come after the series', as in the line charts.
        let finite_hlines = || {
            self.hlines
                .iter()
                .enumerate()
                .filter(|(_, h)| h.1.is_finite())
        };
        for (i, (_, y)) in finite_hlines() {
            let (on, off) = dash(i);
            let ends = [(0, *y), (x_max, *y)];
            chart.draw_series(DashedLineSeries::new(
                ends,
                on,
                off,
                hline_colour(i).stroke_width(2),
            ))?;
        }

        let n = self.series.len();
        for (s, (label, worst)) in self.series.iter().enumerate() {
            let colour = series_colour(s, n);
            let points =
                worst
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(|(trial, v)| Marker {
                        at: (trial as i32 + 1, *v),
                        shape: s,
                        colour,
                    });
            chart
                .draw_series(points)?
                .label(label.as_str())
                .legend(move |(x, y)| Marker {
                    at: (x + 12, y),
                    shape: s,
                    colour,
                });
        }

        for (i, (label, _)) in finite_hlines() {
            chart
                .draw_series(std::iter::empty::<PathElement<(i32, f64)>>())?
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

    /// Fig 5 of the paper in shape: 50 trials, one policy clearly better.
    fn fig5_like() -> Vec<(String, Vec<f64>)> {
        let wobble = |base: f64, k: f64| {
            (0..50)
                .map(|t| base + k * (f64::from(t) * 1.7).sin())
                .collect()
        };
        vec![
            ("target based".to_string(), wobble(120.0, 15.0)),
            ("sum of value".to_string(), wobble(420.0, 60.0)),
        ]
    }

    #[test]
    fn writes_png_and_svg_with_title_legend_and_axis_names() {
        let dir = Scratch::new("per-trial");
        let stem = dir.stem("fig5");
        let series = fig5_like();
        let hlines = [("lower bound".to_string(), 100.0)];
        let title = "Target based vs sum of value, 50 trials";
        per_trial(&stem, title, &series, &hlines).unwrap();
        check_outputs(
            &stem,
            CHART_SIZE,
            &[
                title,
                "target based",
                "sum of value",
                "trial",
                "maximum age",
            ],
        );
        if let Some(eyes) = keep_for_eyes("per_trial") {
            per_trial(eyes, title, &series, &hlines).unwrap();
        }
    }

    #[test]
    fn unfinished_trials_are_skipped_but_all_nan_is_no_data() {
        let dir = Scratch::new("per-trial-nan");
        let stem = dir.stem("gaps");
        let gaps = vec![("a".to_string(), vec![3.0, f64::NAN, 5.0])];
        per_trial(&stem, "gaps", &gaps, &[]).unwrap();
        check_outputs(&stem, CHART_SIZE, &["gaps"]);

        let none = vec![("a".to_string(), vec![f64::NAN])];
        let err = per_trial(dir.stem("none"), "none", &none, &[]).unwrap_err();
        assert!(matches!(err, PlotError::NoData { .. }), "{err}");
    }
}
