//! The target area cut into square cells, one sensor footprint each.

use crate::geometry::Point;
use serde::{Deserialize, Serialize};

/// Index of a cell, row-major: `iy * nx + ix`.
pub type CellId = u32;

/// A rectangular grid of `nx × ny` square cells of side `cell`, with its
/// lower-left corner at the origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    pub nx: u32,
    pub ny: u32,
    pub cell: f64,
}

impl Grid {
    pub fn new(nx: u32, ny: u32, cell: f64) -> Self {
        assert!(nx > 0 && ny > 0, "a grid needs at least one cell");
        assert!(cell > 0.0 && cell.is_finite(), "cell side must be positive");
        Self { nx, ny, cell }
    }

    pub fn len(&self) -> usize {
        self.nx as usize * self.ny as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn width(&self) -> f64 {
        self.nx as f64 * self.cell
    }

    pub fn height(&self) -> f64 {
        self.ny as f64 * self.cell
    }

    pub fn id(&self, ix: u32, iy: u32) -> CellId {
        iy * self.nx + ix
    }

    pub fn coords(&self, id: CellId) -> (u32, u32) {
        (id % self.nx, id / self.nx)
    }

    pub fn centre(&self, id: CellId) -> Point {
        let (ix, iy) = self.coords(id);
        self.centre_of(ix, iy)
    }

    pub fn centre_of(&self, ix: u32, iy: u32) -> Point {
        Point::new((ix as f64 + 0.5) * self.cell, (iy as f64 + 0.5) * self.cell)
    }

    /// The cell holding `p`, clamped to the grid (a point on the far edge
    /// belongs to the last cell).
    pub fn cell_at(&self, p: Point) -> CellId {
        let ix = ((p.x / self.cell).floor().max(0.0) as u32).min(self.nx - 1);
        let iy = ((p.y / self.cell).floor().max(0.0) as u32).min(self.ny - 1);
        self.id(ix, iy)
    }

    /// The square holding `p`, or `None` outside the (closed) target area.
    /// Squares are half-open, `[ix·c, (ix+1)·c) × [iy·c, (iy+1)·c)`, as
    /// [`Grid::cell_at`]'s floor says, except that the far edges belong to
    /// the last column and row: so every point of the area lies in exactly
    /// one square, and a point on a shared edge or corner deterministically
    /// in the square above/right of it.
    pub fn square_at(&self, p: Point) -> Option<CellId> {
        let inside = (0.0..=self.width()).contains(&p.x) && (0.0..=self.height()).contains(&p.y);
        inside.then(|| self.cell_at(p))
    }

    /// Clamps a point into the target area.
    pub fn clamp(&self, p: Point) -> Point {
        Point::new(p.x.clamp(0.0, self.width()), p.y.clamp(0.0, self.height()))
    }

    /// Range of cell columns whose centres may lie within `[lo, hi]` in x.
    pub fn cols_between(&self, lo: f64, hi: f64) -> std::ops::RangeInclusive<u32> {
        axis_range(lo, hi, self.cell, self.nx)
    }

    /// Range of cell rows whose centres may lie within `[lo, hi]` in y.
    pub fn rows_between(&self, lo: f64, hi: f64) -> std::ops::RangeInclusive<u32> {
        axis_range(lo, hi, self.cell, self.ny)
    }
}

/// Indices `i` with centre `(i + 0.5)·cell` in `[lo, hi]`; empty (`1..=0`)
/// when there are none.
fn axis_range(lo: f64, hi: f64, cell: f64, n: u32) -> std::ops::RangeInclusive<u32> {
    let first = ((lo / cell) - 0.5).ceil().max(0.0);
    let last = ((hi / cell) - 0.5).floor().min(n as f64 - 1.0);
    if last < first || last < 0.0 {
        #[allow(clippy::reversed_empty_ranges)]
        return 1..=0;
    }
    first as u32..=last as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn id_and_coords_round_trip() {
        let g = Grid::new(7, 5, 0.1);
        for id in 0..g.len() as u32 {
            let (ix, iy) = g.coords(id);
            assert_eq!(g.id(ix, iy), id);
            assert_eq!(g.cell_at(g.centre(id)), id);
        }
    }

    #[test]
    fn shared_edges_belong_to_the_square_above_and_right() {
        let g = Grid::new(3, 2, 1.0);
        assert_eq!(g.square_at(Point::new(1.0, 1.0)), Some(g.id(1, 1)));
        assert_eq!(g.square_at(Point::new(0.5, 1.0)), Some(g.id(0, 1)));
        assert_eq!(g.square_at(Point::new(3.0, 2.0)), Some(g.id(2, 1)));
        assert_eq!(g.square_at(Point::new(0.0, 0.0)), Some(0));
        assert_eq!(g.square_at(Point::new(-1e-12, 0.5)), None);
        assert_eq!(g.square_at(Point::new(1.0, 2.0 + 1e-12)), None);
    }

    #[test]
    fn axis_range_selects_centres_inside() {
        let g = Grid::new(10, 10, 1.0);
        assert_eq!(g.cols_between(0.0, 1.6), 0..=1);
        assert!(g.cols_between(0.6, 1.4).is_empty());
        assert_eq!(g.cols_between(-5.0, 100.0), 0..=9);
    }
}
