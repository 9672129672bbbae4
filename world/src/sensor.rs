//! What a UAV sees during one tick.
//!
//! **Rule.** The footprint is a disc of radius `r_sensor` centred on the
//! UAV. A cell is seen during a tick when its *centre* lies within
//! `r_sensor` (plus a 1e-9 relative tolerance, so a centre exactly on the
//! rim counts) of the path flown in that tick, the path being the polyline
//! through the positions the motion model reports (start, sub-steps, end).
//! With the paper's choice `cell side = 2·r_sensor`, a UAV flying along a
//! row of centres sees exactly that row, and a UAV hovering over a centre
//! sees exactly that cell.
//!
//! **When.** Ages are whole ticks, rounded up: a cell is credited with the
//! last whole tick at or before the last instant the footprint covered its
//! centre. For the tick `t → t+1` that is `t + 1` for the cells under the
//! end position ([`Sweep::end`]) and `t` for the cells the path passed over
//! but left behind ([`Sweep::passed`]). Crediting everything at `t + 1`
//! would count the cell a UAV departs from as seen one tick after it left,
//! and a perfect one-cell-per-tick cycle over `N` cells would then appear
//! to beat the lower bound `N`.

use crate::geometry::{Point, dist_point_segment};
use crate::grid::{CellId, Grid};

/// The cells one tick's path covered, split by when they are credited.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// Under the end position: seen at the end of the tick.
    pub end: Vec<CellId>,
    /// Covered during the tick but not at its end: seen at its start.
    pub passed: Vec<CellId>,
}

impl Sweep {
    /// Sweeps `path` (positions from the tick's start to its end).
    pub fn of_path(grid: &Grid, path: &[Point], radius: f64) -> Self {
        let mut s = Sweep::default();
        s.fill(grid, path, radius);
        s
    }

    /// As [`Sweep::of_path`], reusing this sweep's buffers.
    pub fn fill(&mut self, grid: &Grid, path: &[Point], radius: f64) {
        self.end.clear();
        self.passed.clear();
        let Some(&last) = path.last() else { return };
        swept_cells(grid, &[last], radius, &mut self.end);
        swept_cells(grid, path, radius, &mut self.passed);
        let end = &self.end;
        self.passed.retain(|c| end.binary_search(c).is_err());
    }
}

/// Appends to `out` (sorted, without duplicates) every cell whose centre
/// lies within `radius` of the polyline `path`.
pub fn swept_cells(grid: &Grid, path: &[Point], radius: f64, out: &mut Vec<CellId>) {
    let start = out.len();
    let tol = radius * 1e-9 + 1e-12;
    let r = radius + tol;
    let segs: Vec<(Point, Point)> = match path.len() {
        0 => return,
        1 => vec![(path[0], path[0])],
        _ => path.windows(2).map(|w| (w[0], w[1])).collect(),
    };
    for (a, b) in segs {
        let (x0, x1) = (a.x.min(b.x) - r, a.x.max(b.x) + r);
        let (y0, y1) = (a.y.min(b.y) - r, a.y.max(b.y) + r);
        for iy in grid.rows_between(y0, y1) {
            for ix in grid.cols_between(x0, x1) {
                if dist_point_segment(grid.centre_of(ix, iy), a, b) <= r {
                    out.push(grid.id(ix, iy));
                }
            }
        }
    }
    out[start..].sort_unstable();
    let mut tail = out.split_off(start);
    tail.dedup();
    out.extend(tail);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hovering_on_a_centre_sees_one_cell() {
        let g = Grid::new(25, 25, 0.04);
        let mut out = vec![];
        swept_cells(&g, &[g.centre(30)], 0.02, &mut out);
        assert_eq!(out, vec![30]);
    }

    #[test]
    fn flying_along_a_row_sees_that_row_only() {
        let g = Grid::new(10, 10, 1.0);
        let mut out = vec![];
        swept_cells(&g, &[g.centre_of(1, 3), g.centre_of(4, 3)], 0.5, &mut out);
        let want: Vec<CellId> = (1..=4).map(|ix| g.id(ix, 3)).collect();
        assert_eq!(out, want);
    }

    #[test]
    fn departure_cell_is_passed_and_arrival_cell_is_seen_at_the_end() {
        let g = Grid::new(10, 10, 1.0);
        let s = Sweep::of_path(&g, &[g.centre_of(1, 1), g.centre_of(2, 1)], 0.5);
        assert_eq!(s.end, vec![g.id(2, 1)]);
        assert_eq!(s.passed, vec![g.id(1, 1)]);
    }

    #[test]
    fn diagonal_step_does_not_see_the_corner_neighbours() {
        let g = Grid::new(10, 10, 1.0);
        let mut out = vec![];
        swept_cells(&g, &[g.centre_of(2, 2), g.centre_of(3, 3)], 0.5, &mut out);
        assert_eq!(out, vec![g.id(2, 2), g.id(3, 3)]);
    }
}
