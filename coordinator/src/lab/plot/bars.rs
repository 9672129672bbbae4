//! Grouped bars: one group per setting (swarm size), one bar per series
//! (policy) in each group, value printed on top (the paper's Tables 1, 2
//! and Figs 17-19). Drawn with rectangles: the chosen plotters features
//! carry no histogram helper.

use super::{
    CHART_SIZE, DESC_PX, Figure, LABEL_PX, LIGHT_GREY, PlotError, Series, chart_builder,
    draw_legend, extent, legend_height, plot_dims, render, series_colour, short_number, text,
    tick_label, y_axis,
};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Share of a group's slot the bars fill; the rest separates groups.
const GROUP_FILL: f64 = 0.8;
/// Below this bar width in pixels a value label would spill onto its
/// neighbours, so none is printed.
const MIN_LABELLED_BAR_PX: f64 = 30.0;
/// Size of the value labels on top of the bars.
const VALUE_PX: u32 = 13;

/// Writes a grouped bar chart to `<path_stem>.png` and `<path_stem>.svg`
/// ([`CHART_SIZE`] pixels).
///
/// `groups` name the groups along x (e.g. "3 UAVs"); each of `series` is
/// `(legend label, one value per group)`. A non-finite value leaves its
/// bar out. `y_label` describes the values: the same chart shows average
/// maximum ages or ages normalised by the lower bound.
///
/// Fails with [`PlotError::ShapeMismatch`] when a series does not have one
/// value per group, and [`PlotError::NoData`] when no value is finite.
pub fn bars(
    path_stem: impl AsRef<Path>,
    title: &str,
    y_label: &str,
    groups: &[String],
    series: &[Series<f64>],
) -> Result<(), PlotError> {
    let stem = path_stem.as_ref();
    if let Some((name, values)) = series.iter().find(|(_, v)| v.len() != groups.len()) {
        return Err(PlotError::ShapeMismatch {
            path: stem.to_path_buf(),
            series: name.clone(),
            expected: groups.len(),
            found: values.len(),
        });
    }
    let y_data = extent(series.iter().flat_map(|(_, v)| v.iter().copied())).ok_or_else(|| {
        PlotError::NoData {
            path: stem.to_path_buf(),
        }
    })?;
    let fig = Bars {
        title,
        y_label,
        groups,
        series,
        y_data,
    };
    render(stem, &fig)
}

struct Bars<'a> {
    title: &'a str,
    y_label: &'a str,
    groups: &'a [String],
    series: &'a [Series<f64>],
    y_data: (f64, f64),
}

/// A value label short enough to sit over a bar: three significant
/// figures for the usual magnitudes of ages and of normalised ratios,
/// without trailing zeros.
fn short(v: f64) -> String {
    let decimals = match v.abs() {
        a if a >= 100.0 => 0,
        a if a >= 10.0 => 1,
        _ => 2,
    };
    let scale = 10f64.powi(decimals);
    short_number((v * scale).round() / scale)
}

/// The x extent of bar `s` of `m` in group `g`: groups sit at integers,
/// their bars side by side, centred on the group.
fn bar_span(g: usize, s: usize, m: usize) -> (f64, f64) {
    let width = GROUP_FILL / m as f64;
    let left = g as f64 - GROUP_FILL / 2.0 + s as f64 * width;
    (left, left + width)
}

/// The x axis of a bar chart: group `g` is centred on `g`, with a tick
/// (and its name) there and nowhere else.
struct GroupAxis {
    groups: usize,
}

impl Ranged for GroupAxis {
    type ValueType = f64;
    /// Tick texts come from the group names through `x_label_formatter`.
    type FormatOption = DefaultFormatting;

    fn range(&self) -> std::ops::Range<f64> {
        -0.5..self.groups.max(1) as f64 - 0.5
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        RangedCoordf64::from(self.range()).map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            (0..self.groups).map(|g| g as f64).collect()
        }
    }
}

impl Figure for Bars<'_> {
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
        let (plot_w, plot_h) = plot_dims(&mut builder)?;
        let y_range = y_axis(
            self.y_data.0,
            self.y_data.1,
            plot_h,
            legend_height(self.series.len()),
        );
        let n_groups = self.groups.len().max(1);
        let x_axis = GroupAxis {
            groups: self.groups.len(),
        };
        let mut chart = builder.build_cartesian_2d(x_axis, y_range)?;
        let name_of = |x: &f64| {
            let g = x.round();
            if g >= 0.0 && (g as usize) < self.groups.len() {
                self.groups[g as usize].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(LIGHT_GREY)
            .light_line_style(TRANSPARENT)
            .x_label_formatter(&name_of)
            .y_desc(self.y_label)
            .y_label_formatter(&tick_label)
            .label_style(text(LABEL_PX))
            .axis_desc_style(text(DESC_PX))
            .draw()?;

        let m = self.series.len().max(1);
        let bar_px = f64::from(plot_w) / n_groups as f64 * GROUP_FILL / m as f64;
        let label_style = text(VALUE_PX).pos(Pos::new(HPos::Center, VPos::Bottom));
        for (s, (label, values)) in self.series.iter().enumerate() {
            let colour = series_colour(s, self.series.len());
            let spans = || {
                values
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite())
                    .map(move |(g, &v)| (bar_span(g, s, m), v))
            };
            chart
                .draw_series(
                    spans()
                        .map(|((x0, x1), v)| Rectangle::new([(x0, 0.0), (x1, v)], colour.filled())),
                )?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 24, y + 6)], colour.filled())
                });
            chart.draw_series(
                spans().map(|((x0, x1), v)| Rectangle::new([(x0, 0.0), (x1, v)], BLACK.mix(0.6))),
            )?;
            if bar_px >= MIN_LABELLED_BAR_PX {
                chart.draw_series(spans().map(|((x0, x1), v)| {
                    EmptyElement::at(((x0 + x1) / 2.0, v))
                        + Text::new(short(v), (0, -3), label_style.clone())
                }))?;
            }
        }
        draw_legend(&mut chart)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::plot::test_support::{Scratch, check_outputs, keep_for_eyes};

    #[test]
    fn writes_png_and_svg_with_group_names_and_values() {
        let dir = Scratch::new("bars");
        let stem = dir.stem("table1");
        let groups: Vec<String> = ["3 UAVs", "5 UAVs", "10 UAVs"].map(String::from).into();
        let series = vec![
            ("MRP".to_string(), vec![317.0, 201.4, 117.25]),
            ("SD".to_string(), vec![262.0, 168.0, 94.0]),
            ("lower bound".to_string(), vec![209.0, 125.0, 63.0]),
        ];
        let title = "Average maximum age by swarm size";
        bars(&stem, title, "average maximum age", &groups, &series).unwrap();
        check_outputs(
            &stem,
            CHART_SIZE,
            &[title, "10 UAVs", "MRP", "lower bound", "317", "201"],
        );
        if let Some(eyes) = keep_for_eyes("bars") {
            bars(eyes, title, "average maximum age", &groups, &series).unwrap();
        }
    }

    #[test]
    fn values_keep_three_significant_figures() {
        assert_eq!(short(317.4), "317");
        assert_eq!(short(94.0), "94");
        assert_eq!(short(12.345), "12.3");
        assert_eq!(short(1.2049), "1.2");
        assert_eq!(short(1.237), "1.24");
    }

    #[test]
    fn a_series_of_the_wrong_length_is_refused() {
        let dir = Scratch::new("bars-shape");
        let groups = vec!["a".to_string(), "b".to_string()];
        let series = vec![("short".to_string(), vec![1.0])];
        let err = bars(dir.stem("x"), "t", "y", &groups, &series).unwrap_err();
        assert!(
            matches!(&err, PlotError::ShapeMismatch { series, expected: 2, found: 1, .. } if series == "short"),
            "{err}"
        );
    }

    #[test]
    fn bars_of_a_group_tile_its_slot_without_overlap() {
        for m in 1..6 {
            let spans: Vec<_> = (0..m).map(|s| bar_span(2, s, m)).collect();
            assert!((spans[0].0 - (2.0 - GROUP_FILL / 2.0)).abs() < 1e-12);
            assert!((spans[m - 1].1 - (2.0 + GROUP_FILL / 2.0)).abs() < 1e-12);
            for w in spans.windows(2) {
                assert!((w[0].1 - w[1].0).abs() < 1e-12);
            }
        }
    }
}
