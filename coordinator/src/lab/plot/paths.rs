//! UAV paths over the grid: cell lines in light grey, one colour per UAV,
//! its start marked, and optionally the rectangles of a space
//! decomposition (the paper's Figs 7 and 11). Metres are equally long on
//! both axes, so a square area looks square.

use super::{
    DESC_PX, Figure, LABEL_PX, LIGHT_GREY, PlotError, render, series_colour, text, tick_label,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;
use surveil_world::{Grid, Point};

/// Pixel size of the path pictures: a square plot of about 620 px plus a
/// legend strip on the right, so the legend never covers a path.
pub const PATHS_SIZE: (u32, u32) = (900, 760);

/// Width of the legend strip right of the plot.
const LEGEND_STRIP: u32 = 150;
/// Height of one legend row.
const ROW_PX: i32 = 24;
/// Cell lines closer than this many pixels would paint the area solid
/// grey, so finer grids are drawn with their border only.
const MIN_CELL_PX: f64 = 4.0;
/// Empty border round the grid, as a share of its longer side, so the
/// outer cell lines and paths along the edge stay clear of the axes.
const PAD: f64 = 0.03;
/// Radius of the start marker.
const START_PX: i32 = 6;

/// A rectangle `(x_min, y_min, x_max, y_max)` in metres, the form the
/// space decomposition reports its partitions in.
pub type Rect = (f64, f64, f64, f64);

/// Ticks of path drawn in a picture, shared among its UAVs: enough for a
/// full sweep of the paper's grids, short enough to stay readable.
const PATH_TICKS: usize = 2000;

/// End-of-tick positions of each UAV a path picture of `uavs` UAVs draws:
/// the last stretch of the run, shorter the more UAVs share the picture
/// (at least 100 ticks), and its start. The world keeps no more than this
/// of a run it records for pictures.
pub fn positions_drawn(uavs: usize) -> usize {
    (PATH_TICKS / uavs.max(1)).max(100) + 1
}

/// Writes a picture of `paths` over `grid` to `<path_stem>.png` and
/// `<path_stem>.svg` ([`PATHS_SIZE`] pixels).
///
/// `paths[k]` is the positions of the UAV with id `k`, in order (the
/// legend names it by that id, [`super::uav_label`]); its first point is marked
/// with a filled circle and its last with a cross. Each of `partitions`
/// is outlined in dark grey; corners given in the wrong order are
/// swapped. The legend lists UAVs while they fit in the strip, then "+n
/// more". An empty list of paths draws just the grid.
pub fn paths(
    path_stem: impl AsRef<Path>,
    title: &str,
    grid: &Grid,
    paths: &[Vec<Point>],
    partitions: Option<&[Rect]>,
) -> Result<(), PlotError> {
    let fig = Paths {
        title,
        grid,
        paths,
        partitions: partitions.unwrap_or(&[]),
    };
    render(path_stem.as_ref(), &fig)
}

struct Paths<'a> {
    title: &'a str,
    grid: &'a Grid,
    paths: &'a [Vec<Point>],
    partitions: &'a [Rect],
}

/// Axis ranges that show a `w × h` area (lower-left at the origin) with
/// equal metres per pixel on a plot of `plot_px` pixels: the area is
/// padded by [`PAD`], centred, and the range along the plot's roomier
/// direction extended.
fn equal_scale_ranges(plot_px: (u32, u32), w: f64, h: f64) -> (Range<f64>, Range<f64>) {
    let pad = PAD * w.max(h);
    let (px_w, px_h) = (f64::from(plot_px.0.max(1)), f64::from(plot_px.1.max(1)));
    let px_per_m = (px_w / (w + 2.0 * pad)).min(px_h / (h + 2.0 * pad));
    let (span_x, span_y) = (px_w / px_per_m, px_h / px_per_m);
    let (cx, cy) = (w / 2.0, h / 2.0);
    (
        cx - span_x / 2.0..cx + span_x / 2.0,
        cy - span_y / 2.0..cy + span_y / 2.0,
    )
}

/// Orders the corners of a partition as (min, min)-(max, max).
fn normalised(&(x0, y0, x1, y1): &Rect) -> [(f64, f64); 2] {
    [(x0.min(x1), y0.min(y1)), (x0.max(x1), y0.max(y1))]
}

impl Figure for Paths<'_> {
    fn size(&self) -> (u32, u32) {
        PATHS_SIZE
    }

    fn title(&self) -> &str {
        self.title
    }

    fn draw<'a, DB: DrawingBackend + 'a>(
        &self,
        body: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (body_w, _) = body.dim_in_pixel();
        let (plot_area, legend_area) = body.split_horizontally(body_w.saturating_sub(LEGEND_STRIP));
        let mut builder = ChartBuilder::on(&plot_area);
        builder
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(70);
        let probe = builder.build_cartesian_2d(0f64..1f64, 0f64..1f64)?;
        let plot_px = probe.plotting_area().dim_in_pixel();
        let (w, h) = (self.grid.width(), self.grid.height());
        let (xr, yr) = equal_scale_ranges(plot_px, w, h);
        let px_per_m = f64::from(plot_px.0) / (xr.end - xr.start);
        let mut chart = builder.build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x")
            .y_desc("y")
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .label_style(text(LABEL_PX))
            .axis_desc_style(text(DESC_PX))
            .draw()?;

        let cell = self.grid.cell;
        if cell * px_per_m >= MIN_CELL_PX {
            let verticals = (1..self.grid.nx)
                .map(|i| vec![(f64::from(i) * cell, 0.0), (f64::from(i) * cell, h)]);
            let horizontals = (1..self.grid.ny)
                .map(|j| vec![(0.0, f64::from(j) * cell), (w, f64::from(j) * cell)]);
            chart.draw_series(
                verticals
                    .chain(horizontals)
                    .map(|line| PathElement::new(line, LIGHT_GREY)),
            )?;
        }
        chart.draw_series([Rectangle::new(
            [(0.0, 0.0), (w, h)],
            RGBColor(120, 120, 120),
        )])?;

        let partition_style = RGBColor(40, 40, 40).stroke_width(3);
        chart.draw_series(
            self.partitions
                .iter()
                .map(|r| Rectangle::new(normalised(r), partition_style)),
        )?;

        let n = self.paths.len();
        for (k, path) in self.paths.iter().enumerate() {
            let colour = series_colour(k, n);
            // One element per straight run: plotters' bitmap backend
            // mangles a wide polyline with many collinear points into stray
            // spikes, and merging the runs keeps the SVG small.
            let style = colour.stroke_width(2);
            let corners = straight_runs(path);
            chart.draw_series(
                corners
                    .windows(2)
                    .map(|w| PathElement::new(vec![(w[0].x, w[0].y), (w[1].x, w[1].y)], style)),
            )?;
        }
        // Markers last, so no later path hides a start or an end.
        for (k, path) in self.paths.iter().enumerate() {
            let colour = series_colour(k, n);
            if let (Some(first), Some(last)) = (path.first(), path.last()) {
                if path.len() > 1 {
                    chart.draw_series([Cross::new((last.x, last.y), 5, BLACK.stroke_width(2))])?;
                }
                chart.draw_series([
                    Circle::new((first.x, first.y), START_PX, colour.filled()),
                    Circle::new((first.x, first.y), START_PX, BLACK.stroke_width(1)),
                ])?;
            }
        }
        draw_key(&legend_area, n, !self.partitions.is_empty())
    }
}

/// The legend strip: one row per UAV while they fit, then the meaning of
/// the markers and of the outlines.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    uavs: usize,
    partitions: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (_, area_h) = area.dim_in_pixel();
    let label = text(LABEL_PX).pos(Pos::new(HPos::Left, VPos::Center));
    let fixed_rows = 3 + usize::from(partitions); // gap, start, end, partition
    let capacity = ((area_h as i32 - 2 * ROW_PX) / ROW_PX).max(0) as usize;
    let room = capacity.saturating_sub(fixed_rows);
    let shown = if uavs <= room {
        uavs
    } else {
        room.saturating_sub(1)
    };
    let (sample_x, text_x) = (10, 44);
    let mut y = 2 * ROW_PX;
    for k in 0..shown {
        let colour = series_colour(k, uavs);
        area.draw(&PathElement::new(
            vec![(sample_x, y), (sample_x + 26, y)],
            colour.stroke_width(3),
        ))?;
        area.draw(&Text::new(
            super::uav_label(k as surveil_world::messages::UavId),
            (text_x, y),
            label.clone(),
        ))?;
        y += ROW_PX;
    }
    if shown < uavs {
        area.draw(&Text::new(
            format!("+{} more", uavs - shown),
            (text_x, y),
            label.clone(),
        ))?;
        y += ROW_PX;
    }
    y += ROW_PX;
    area.draw(&Circle::new((sample_x + 13, y), START_PX, BLACK.filled()))?;
    area.draw(&Text::new("start", (text_x, y), label.clone()))?;
    y += ROW_PX;
    area.draw(&Cross::new((sample_x + 13, y), 5, BLACK.stroke_width(2)))?;
    area.draw(&Text::new("end", (text_x, y), label.clone()))?;
    if partitions {
        y += ROW_PX;
        area.draw(&Rectangle::new(
            [(sample_x, y - 8), (sample_x + 26, y + 8)],
            RGBColor(40, 40, 40).stroke_width(3),
        ))?;
        area.draw(&Text::new("partition", (text_x, y), label))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lab::plot::test_support::{Scratch, check_outputs, keep_for_eyes};

    /// Two UAVs sweeping lawnmower strips in the two halves of the area.
    fn two_sweeps(grid: &Grid) -> Vec<Vec<Point>> {
        let (w, h, c) = (grid.width(), grid.height(), grid.cell);
        let sweep = |x0: f64, x1: f64| {
            let mut p = Vec::new();
            let mut y = c / 2.0;
            let mut right = true;
            while y < h {
                let (a, b) = if right { (x0, x1) } else { (x1, x0) };
                p.push(Point::new(a, y));
                p.push(Point::new(b, y));
                y += c;
                right = !right;
            }
            p
        };
        vec![
            sweep(c / 2.0, w / 2.0 - c / 2.0),
            sweep(w / 2.0 + c / 2.0, w - c / 2.0),
        ]
    }

    #[test]
    fn writes_png_and_svg_with_title_and_key() {
        let dir = Scratch::new("paths");
        let stem = dir.stem("sweeps");
        let grid = Grid::new(25, 25, 0.04);
        let halves = [(0.0, 0.0, 0.5, 1.0), (1.0, 1.0, 0.5, 0.0)];
        let title = "Paths of 2 UAVs with space decomposition";
        let tracks = two_sweeps(&grid);
        paths(&stem, title, &grid, &tracks, Some(&halves)).unwrap();
        check_outputs(
            &stem,
            PATHS_SIZE,
            &[title, "UAV 0", "UAV 1", "start", "partition"],
        );
        // UAVs are named by their scenario ids, which start at 0: two UAVs
        // are 0 and 1, and no "UAV 2" (a failure of `uav = 2` would then
        // be drawn as someone else).
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(!svg.contains("UAV 2"), "a third UAV in the legend");
        if let Some(eyes) = keep_for_eyes("paths") {
            paths(eyes, title, &grid, &tracks, Some(&halves)).unwrap();
        }
    }

    #[test]
    fn many_uavs_and_an_oblong_grid_still_fit() {
        let dir = Scratch::new("paths-many");
        let stem = dir.stem("many");
        let grid = Grid::new(40, 10, 1.0);
        let tracks: Vec<Vec<Point>> = (0..60)
            .map(|k| vec![Point::new(f64::from(k % 40), 1.0), Point::new(20.0, 9.0)])
            .collect();
        paths(&stem, "sixty", &grid, &tracks, None).unwrap();
        check_outputs(&stem, PATHS_SIZE, &["sixty", "more", "UAV 0", "UAV 1"]);
        if let Some(eyes) = keep_for_eyes("paths_many") {
            paths(eyes, "sixty", &grid, &tracks, None).unwrap();
        }
    }

    #[test]
    fn metres_are_equally_long_on_both_axes() {
        for (plot, w, h) in [
            ((620, 600), 1.0, 1.0),
            ((620, 600), 40.0, 10.0),
            ((300, 700), 2.0, 5.0),
        ] {
            let (xr, yr) = equal_scale_ranges(plot, w, h);
            let sx = f64::from(plot.0) / (xr.end - xr.start);
            let sy = f64::from(plot.1) / (yr.end - yr.start);
            assert!((sx - sy).abs() < 1e-9 * sx, "{sx} px/m on x, {sy} on y");
            assert!(xr.start < 0.0 && xr.end > w && yr.start < 0.0 && yr.end > h);
        }
    }
}

/// The points of `path` where it changes direction (plus both ends): the
/// same picture with one segment per straight run.
fn straight_runs(path: &[Point]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(path.len().min(1024));
    for &p in path {
        if out.last() == Some(&p) {
            continue;
        }
        if out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            let cross = (b.x - a.x) * (p.y - b.y) - (b.y - a.y) * (p.x - b.x);
            let dot = (b.x - a.x) * (p.x - b.x) + (b.y - a.y) * (p.y - b.y);
            let scale = a.dist(b) * b.dist(p);
            if dot > 0.0 && cross.abs() <= 1e-9 * scale.max(f64::MIN_POSITIVE) {
                *out.last_mut().expect("two points") = p;
                continue;
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod straight_run_tests {
    use super::*;

    #[test]
    fn collinear_points_merge_and_corners_stay() {
        let p = |x: f64, y: f64| Point::new(x, y);
        let path = [
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(2.0, 3.0),
            p(1.0, 3.0),
        ];
        assert_eq!(
            straight_runs(&path),
            vec![p(0.0, 0.0), p(2.0, 0.0), p(2.0, 3.0), p(1.0, 3.0)]
        );
        // A reversal is a corner, not a straight run.
        let back = [p(0.0, 0.0), p(1.0, 0.0), p(0.0, 0.0)];
        assert_eq!(straight_runs(&back).len(), 3);
    }
}
