//! The **tick rule** (`rule = "tick"`), the paper's discrete model: at
//! each tick a UAV sees the cell that holds its position.
//!
//! **Rule.** After the flight of tick `t → t + 1` the UAV sees the square
//! its end position lies in ([`crate::grid::Grid::square_at`]: the floor
//! convention, none outside the area), credited at `t + 1`
//! ([`super::Credits::end`]); at tick 0 the square under its start. Nothing
//! between two ticks counts: a UAV that crosses a cell between two ticks
//! never sees it, one that stays in a cell for several ticks sees it at
//! each. With the paper's setting (one cell a tick, centre to centre,
//! note 14) the UAV is at a new centre at every tick and sees one new cell
//! a tick, which is what the paper counts (§3: "at best a UAV can sense
//! one cell at each time step").
//!
//! **Why no path beats `cells / m`.** Every UAV earns exactly one credit
//! at each whole tick, whatever it flies. Let the measured max age be at
//! most `W` at tick `n`, with `n − W ≥ 1`. Every cell then has a credit
//! at one of the ticks `n − W, …, n − 1` (the measurement at `n` is taken
//! before the credits of `n`, [`crate::metrics`]), and none of those ticks
//! is tick 0, whose credits include the initial map. Those `W` ticks hold
//! at most `m·W` credits, so `N ≤ m·W`: **`W ≥ N/m`**, exactly, from a
//! single window and with no rounding allowance (credits fall on whole
//! ticks). The same holds for any `s` of the cells with their own worst
//! age (`s/m`). Hence a run whose worst age `W` is measured at a tick
//! after `W` has `W ≥ ⌈N/m⌉`.
//!
//! **What the bound ignores.** The speed: below one cell a tick a UAV sees
//! fewer new cells than ticks (at half a cell, each cell at two ticks in
//! a row), so the bound is loose there, and above one cell a tick it is
//! still `N/m` though the UAV skips cells. Nothing says it can be reached.

use super::Credits;
use crate::geometry::{Point, TimedPoint};
use crate::grid::{CellId, Grid};

/// The square a vehicle was last seen to be in.
#[derive(Clone, Debug)]
pub struct TickSensor {
    cell: Option<CellId>,
}

impl TickSensor {
    /// A vehicle at `start` at instant 0.
    pub fn new(grid: &Grid, start: Point) -> Self {
        Self {
            cell: grid.square_at(start),
        }
    }

    /// The square the vehicle is in, `None` outside the area.
    pub fn cell(&self) -> Option<CellId> {
        self.cell
    }

    /// One tick's flight: the square of its end position, at `t + 1`. A
    /// flight that reports no point leaves the vehicle where it was.
    pub fn sense(&mut self, grid: &Grid, path: &[TimedPoint], out: &mut Credits) {
        out.clear();
        if let Some(p) = path.last() {
            self.cell = grid.square_at(p.pos);
        }
        out.end.extend(self.cell);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose;
    use crate::motion::Motion;
    use crate::motion::kinematic::Kinematic;

    /// Flies a kinematic UAV from `start` toward `targets[t]` in tick `t`
    /// and returns the cell credited at each tick `1..`.
    fn credits(g: &Grid, v: f64, start: Point, targets: &[Point]) -> Vec<Option<CellId>> {
        let mut m = Kinematic::new(
            Pose {
                pos: start,
                heading: 0.0,
            },
            v,
        );
        let mut s = TickSensor::new(g, start);
        let (mut path, mut sweep) = (vec![], Credits::default());
        targets
            .iter()
            .map(|&t| {
                path.clear();
                m.advance(t, &mut path);
                s.sense(g, &path, &mut sweep);
                assert!(sweep.passed.is_empty());
                assert!(sweep.end.len() <= 1);
                sweep.end.first().copied()
            })
            .collect()
    }

    /// Centre to centre along a row at one cell a tick: cell `k` at tick
    /// `k`; at two cells a tick every other cell is skipped; at half a
    /// cell each cell is seen at two ticks in a row (the end of the first
    /// tick lies on the cell's lower edge, which the floor convention
    /// gives to it).
    #[test]
    fn one_cell_a_tick_sees_each_cell_of_a_row_once() {
        let g = Grid::new(8, 1, 1.0);
        let far = g.centre_of(7, 0);
        let one = credits(&g, 1.0, g.centre_of(0, 0), &[far; 7]);
        assert_eq!(one, (1..8).map(Some).collect::<Vec<_>>());
        let two = credits(&g, 2.0, g.centre_of(0, 0), &[far; 3]);
        assert_eq!(two, vec![Some(2), Some(4), Some(6)]);
        let half = credits(&g, 0.5, g.centre_of(0, 0), &[far; 4]);
        assert_eq!(half, vec![Some(1), Some(1), Some(2), Some(2)]);
    }

    /// A diagonal step of one cell a tick lands in the diagonal
    /// neighbour ((0.5 + 0.71, 0.5 + 0.71) is in cell (1, 1)); a path
    /// outside the area sees nothing.
    #[test]
    fn a_diagonal_step_lands_in_the_diagonal_cell_and_outside_sees_nothing() {
        let g = Grid::new(3, 3, 1.0);
        let got = credits(&g, 1.0, g.centre_of(0, 0), &[g.centre_of(2, 2)]);
        assert_eq!(got, vec![Some(g.id(1, 1))]);
        let mut s = TickSensor::new(&g, Point::new(-1.0, 0.5));
        assert_eq!(s.cell(), None);
        let mut sweep = Credits::default();
        let out = [TimedPoint::new(1.0, Point::new(-0.5, 0.5))];
        s.sense(&g, &out, &mut sweep);
        assert!(sweep.end.is_empty() && sweep.passed.is_empty());
    }
}
