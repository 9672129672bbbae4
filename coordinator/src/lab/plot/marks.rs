//! Two small drawing elements the charts share: a scatter [`Marker`] of
//! one of four shapes, and [`DashSample`], the legend sample of a dashed
//! line. They are plain types rather than boxed plotters elements, which
//! would demand a `'static` backend (the PNG backend borrows its path).

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

/// Marker radius in pixels: 50 trials side by side on a chart of 960 px
/// are about 15 px apart, so markers 10 px across stay separate.
pub const MARKER_PX: i32 = 5;

/// A marker of shape `shape % 4` (hollow circle, filled triangle, cross,
/// hollow square) centred on `at`. Four shapes tell series apart in grey
/// print, where colour alone fails.
pub struct Marker<C> {
    pub at: C,
    pub shape: usize,
    pub colour: RGBAColor,
}

impl<'b, C> PointCollection<'b, C> for &'b Marker<C> {
    type Point = &'b C;
    type IntoIter = std::iter::Once<&'b C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend, C> Drawable<DB> for Marker<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        let r = MARKER_PX;
        let line = self.colour.stroke_width(2);
        match self.shape % 4 {
            0 => backend.draw_circle((x, y), r as u32, &line, false),
            1 => {
                let t = r + 1;
                let corners = [(x, y - t), (x - t, y + t * 2 / 3), (x + t, y + t * 2 / 3)];
                backend.fill_polygon(corners, &self.colour.filled())
            }
            2 => {
                backend.draw_line((x - r, y - r), (x + r, y + r), &line)?;
                backend.draw_line((x - r, y + r), (x + r, y - r), &line)
            }
            _ => backend.draw_rect((x - r, y - r), (x + r, y + r), &line, false),
        }
    }
}

/// Dash pattern (dash, gap) in pixels of reference line `i`: different
/// patterns tell several bounds apart without colour.
pub fn dash(i: usize) -> (u32, u32) {
    [(12, 6), (4, 4), (16, 4), (8, 3)][i % 4]
}

/// Colour of reference line `i`: black, then two greys.
pub fn hline_colour(i: usize) -> RGBAColor {
    [BLACK, RGBColor(90, 90, 90), RGBColor(150, 150, 150)][i % 3].to_rgba()
}

/// Legend sample of reference line `i`: its dash pattern, shortened to
/// fit, over `width` pixels right of `at`.
pub struct DashSample {
    pub at: BackendCoord,
    pub line: usize,
    pub width: i32,
}

impl<'b> PointCollection<'b, BackendCoord> for &'b DashSample {
    type Point = &'b BackendCoord;
    type IntoIter = std::iter::Once<&'b BackendCoord>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for DashSample {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x0, y)) = pos.next() else {
            return Ok(());
        };
        let style = hline_colour(self.line).stroke_width(2);
        let (on, off) = dash(self.line);
        let (on, off) = ((on as i32).min(8), (off as i32).min(4));
        let mut x = x0;
        while x < x0 + self.width {
            backend.draw_line((x, y), ((x + on).min(x0 + self.width), y), &style)?;
            x += on + off;
        }
        Ok(())
    }
}
