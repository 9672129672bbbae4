//! Figures of a run or an experiment, each written as `<stem>.png` and
//! `<stem>.svg`. There are five kinds, one file each:
//! - [`curves`]: lines against a continuous x (max age against tick,
//!   averaged over trials, one line per policy), with dashed horizontal
//!   reference lines such as a lower bound (the paper's Figs 8, 12-15);
//! - [`per_trial`]: one marker per trial, the worst age each policy saw
//!   (Figs 5, 6);
//! - [`paths`]: the UAV tracks over the grid, optionally with the
//!   rectangles of a space decomposition (Figs 7, 11);
//! - [`bars`]: grouped bars, one group per swarm size and one bar per
//!   policy (Tables 1, 2 and Figs 17-19);
//! - [`errorbars`]: a figure against a swept parameter, mean ± spread per
//!   series, with reference curves such as a lower bound that moves with
//!   it (`surveil sweep`).
//!
//! The functions take plain data, so they can plot anything an experiment
//! summarises. Text is drawn with DejaVu Sans, shipped in `assets/fonts`
//! with its licence and compiled into the binary, so rendering needs no
//! system font library and looks the same on every machine.

mod bars;
mod curves;
mod errorbars;
mod marks;
mod paths;
mod per_trial;

pub use bars::bars;
pub use curves::{curves, curves_marked};
pub use errorbars::{Bar, errorbars};
pub use paths::{PATHS_SIZE, Rect, paths, positions_drawn};
pub use per_trial::per_trial;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontDesc, FontFamily, FontStyle, register_font};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// How every figure, table and summary names a UAV: by the id the
/// scenario gives it (`[[failures]] uav = 2` is "UAV 2"), ids counting
/// from 0 as in the scenario file, so a picture and the file that made it
/// agree.
pub fn uav_label(id: surveil_world::messages::UavId) -> String {
    format!("UAV {id}")
}

/// Pixel size of the line, per-trial and bar charts. 960 × 600 (16:10)
/// leaves room for 50 trials along x and stays legible when a page or a
/// slide shows it at half size.
pub const CHART_SIZE: (u32, u32) = (960, 600);

/// A named series: its legend label and its values (points for
/// [`curves`], one value per trial for [`per_trial`], one per group for
/// [`bars`]).
pub type Series<T> = (String, Vec<T>);

/// A horizontal reference line: its legend label and its height.
pub type HLine = (String, f64);

/// A vertical event marker: its label and its x (the tick of a crash).
pub type VLine = (String, f64);

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The folder that should hold the figure could not be created.
    #[error("cannot create the folder {path}: {source}")]
    CreateDir {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Drawing or encoding one of the two files failed (I/O, encoder).
    #[error("cannot draw {path}: {message}")]
    Render { path: PathBuf, message: String },
    /// The data holds no finite value, so there is nothing to scale the
    /// axes by.
    #[error("nothing to plot in {path}: the data holds no finite value")]
    NoData { path: PathBuf },
    /// A bar series has a different number of values than there are groups.
    #[error("cannot draw {path}: series {series:?} has {found} values for {expected} groups")]
    ShapeMismatch {
        path: PathBuf,
        series: String,
        expected: usize,
        found: usize,
    },
    /// The embedded font was rejected by the text renderer.
    #[error("the embedded font {asset} could not be loaded")]
    Font { asset: &'static str },
}

/// Where the embedded font comes from, for error messages.
const FONT_ASSET: &str = "assets/fonts/DejaVuSans.ttf";
/// One face only (regular): every text in the figures uses it, and each
/// further face (bold, oblique) would add about 0.7 MB to the binary.
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Title size in pixels: the largest text, readable at half size.
const TITLE_PX: u32 = 26;
/// Axis descriptions ("tick", "maximum age").
const DESC_PX: u32 = 20;
/// Tick labels and the legend.
const LABEL_PX: u32 = 16;
/// Space around the whole figure, so nothing touches the edge.
const OUTER_MARGIN: i32 = 10;
/// Space between the chart and the body edges; the right side needs it
/// most, where the last x tick label would otherwise be clipped.
const CHART_MARGIN: u32 = 20;
/// Height of the area under the plot: tick labels plus the x description.
const X_LABEL_AREA: u32 = 60;
/// Width of the area left of the plot: six-digit tick labels plus the y
/// description.
const Y_LABEL_AREA: u32 = 90;
/// Padding inside the legend box.
const LEGEND_MARGIN: u32 = 10;
/// Width of the legend's sample (line, marker, bar) left of each label.
const LEGEND_SAMPLE: u32 = 36;

/// Ten distinct colours (the Tableau 10 set, matplotlib's default
/// cycle), all dark enough to read on white. Marker shapes and dash
/// patterns, not colour alone, tell series apart where it matters.
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Colour of series `i` of `n`: the palette while it lasts, otherwise hues
/// spread evenly round the colour wheel so that every series still differs.
fn series_colour(i: usize, n: usize) -> RGBAColor {
    if n <= PALETTE.len() {
        let (r, g, b) = PALETTE[i % PALETTE.len()];
        RGBColor(r, g, b).to_rgba()
    } else {
        HSLColor(i as f64 / n as f64, 0.75, 0.42).to_rgba()
    }
}

/// The colour of UAV `i` of `n` in the path pictures, as `#rrggbb`, so
/// that other views (the replay page) colour each UAV as the plots do.
pub fn uav_colour_hex(i: usize, n: usize) -> String {
    let c = series_colour(i, n);
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// The light grey of mesh and cell lines: visible, but behind the data.
const LIGHT_GREY: RGBColor = RGBColor(220, 220, 220);

/// Text of `size` pixels in the embedded face.
fn text(size: u32) -> TextStyle<'static> {
    FontDesc::new(FontFamily::SansSerif, f64::from(size), FontStyle::Normal).into()
}

/// Registers the embedded face as "sans-serif" once per process.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(
            FontFamily::SansSerif.as_str(),
            FontStyle::Normal,
            FONT_BYTES,
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font { asset: FONT_ASSET })
    }
}

/// A figure that can be drawn on any plotters backend, so that the PNG
/// and the SVG come from the same code.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn title(&self) -> &str;
    /// Draws everything below the title.
    fn draw<'a, DB: DrawingBackend + 'a>(
        &self,
        body: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

/// `stem` with `.ext` appended (not replacing anything after a dot, so
/// `fig.5` becomes `fig.5.png`).
fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Writes `fig` to `<stem>.png` and `<stem>.svg`, creating the folder;
/// each is drawn into a temporary file (the PNG) or a string (the SVG)
/// and moved into place whole, so an interrupted run never leaves half a
/// picture beside its results.
fn render(stem: &Path, fig: &impl Figure) -> Result<(), PlotError> {
    ensure_font()?;
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| PlotError::CreateDir {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    let png = with_ext(stem, "png");
    // The bitmap backend picks the encoder by the file's extension.
    let partial = with_ext(stem, "partial.png");
    let drawn = draw_on(
        BitMapBackend::new(&partial, fig.size()).into_drawing_area(),
        fig,
    )
    .map_err(|e| render_error(&png, e))
    .and_then(|()| {
        // On disk before it takes the name, as `write_atomic` does.
        std::fs::File::open(&partial)
            .and_then(|f| f.sync_all())
            .and_then(|()| std::fs::rename(&partial, &png))
            .map_err(|e| PlotError::Render {
                path: png.clone(),
                message: e.to_string(),
            })
    });
    if drawn.is_err() {
        std::fs::remove_file(&partial).ok();
    }
    drawn?;
    let svg = with_ext(stem, "svg");
    let mut text = String::new();
    draw_on(
        SVGBackend::with_string(&mut text, fig.size()).into_drawing_area(),
        fig,
    )
    .map_err(|e| render_error(&svg, e))?;
    crate::files::write_atomic(&svg, text.as_bytes()).map_err(|e| PlotError::Render {
        path: svg.clone(),
        message: format!("{e:#}"),
    })
}

fn render_error<E: std::error::Error + Send + Sync>(
    path: &Path,
    e: DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Render {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &impl Figure,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let framed = root.margin(OUTER_MARGIN, OUTER_MARGIN, OUTER_MARGIN, OUTER_MARGIN);
    let body = framed.titled(fig.title(), text(TITLE_PX))?;
    fig.draw(&body)?;
    root.present()
}

/// The chart frame shared by the line, per-trial and bar charts.
fn chart_builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(CHART_MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    builder
}

/// Pixel size of the plotting area `builder` will produce, found by
/// building a throw-away chart (building draws nothing).
fn plot_dims<DB: DrawingBackend>(
    builder: &mut ChartBuilder<'_, '_, DB>,
) -> Result<(u32, u32), DrawingAreaErrorKind<DB::ErrorType>> {
    let probe = builder.build_cartesian_2d(0f64..1f64, 0f64..1f64)?;
    Ok(probe.plotting_area().dim_in_pixel())
}

/// A number as short as it can be written to three decimals: "250"
/// rather than plotters' "250.0", "0.025", "1.5". Used for tick labels
/// and bar values.
fn short_number(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// [`short_number`] in the form the mesh's label formatters take.
fn tick_label(v: &f64) -> String {
    short_number(*v)
}

/// Smallest and largest finite value, `None` if there is none.
fn extent(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Pixel height of a legend with `rows` entries: plotters lays out one
/// line per `LABEL_PX × 1.25` at most, inside `LEGEND_MARGIN` padding,
/// 5 px from the plot's edge.
fn legend_height(rows: usize) -> f64 {
    rows as f64 * f64::from(LABEL_PX) * 1.25 + 2.0 * f64::from(LEGEND_MARGIN) + 5.0
}

/// The y axis for data spanning `lo..=hi` on a plot `plot_h` pixels high.
///
/// Ages are never negative, so the axis starts at zero unless the data
/// goes below it: bars and distances then read as proportions. Above the
/// data it keeps 5 % headroom plus a band of `reserve_px` pixels where
/// the legend sits, so the legend never hides a data point. The band is
/// capped at 60 % of the plot.
fn y_axis(lo: f64, hi: f64, plot_h: u32, reserve_px: f64) -> Range<f64> {
    let lo = lo.min(0.0);
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let data_top = hi + 0.05 * (hi - lo);
    let band = (reserve_px / f64::from(plot_h.max(1))).clamp(0.0, 0.6);
    lo..lo + (data_top - lo) / (1.0 - band)
}

/// Draws the legend of `chart` in the band `y_axis` kept free for it.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font(text(LABEL_PX))
        .margin(LEGEND_MARGIN)
        .legend_area_size(LEGEND_SAMPLE)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .draw()
}

#[cfg(test)]
pub(crate) mod test_support;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_axis_leaves_the_legend_band_free() {
        for (lo, hi, rows) in [
            (0.0, 10.0, 3),
            (5.0, 900.0, 1),
            (-3.0, 4.0, 6),
            (7.0, 7.0, 2),
        ] {
            let plot_h = 470;
            let reserve = legend_height(rows);
            let r = y_axis(lo, hi, plot_h, reserve);
            assert!(r.start <= lo.min(0.0) && r.start <= 0.0);
            let px_per_unit = f64::from(plot_h) / (r.end - r.start);
            let free_px = (r.end - hi) * px_per_unit;
            assert!(
                free_px >= reserve,
                "{lo}..{hi}: {free_px} px free < {reserve}"
            );
        }
    }

    #[test]
    fn colours_differ_beyond_the_palette() {
        for n in [3, 10, 25] {
            let c: Vec<_> = (0..n).map(|i| series_colour(i, n).rgb()).collect();
            for i in 0..n {
                for j in 0..i {
                    assert_ne!(c[i], c[j], "series {i} and {j} of {n} share a colour");
                }
            }
        }
    }

    #[test]
    fn numbers_lose_trailing_zeros_only() {
        let cases = [
            (250.0, "250"),
            (0.0, "0"),
            (-0.0, "0"),
            (0.025, "0.025"),
            (1.5, "1.5"),
        ];
        for (v, want) in cases {
            assert_eq!(short_number(v), want);
        }
        assert_eq!(short_number(0.1 + 0.2), "0.3");
        assert_eq!(short_number(-12.0), "-12");
    }

    #[test]
    fn extension_is_appended_not_replaced() {
        assert_eq!(
            with_ext(Path::new("a/fig.5"), "png"),
            Path::new("a/fig.5.png")
        );
    }

    #[test]
    fn no_finite_value_has_no_extent() {
        assert_eq!(extent([f64::NAN, f64::INFINITY]), None);
        assert_eq!(extent([2.0, f64::NAN, -1.0]), Some((-1.0, 2.0)));
    }
}
