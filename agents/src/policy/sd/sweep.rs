//! The first pass over a rectangle taken in a re-plan, ordered by the ages
//! the UAV holds ([`super::SdSpec::first_sweep`]).
//!
//! When a re-plan gives a UAV a new rectangle, every cell there has some
//! age `a_c` already (the old plan's cycle, or the crashed owner's), and
//! the first visit to `c`, `t_c` ticks later, leaves it at `a_c + t_c`.
//! The reactive policy, once [`super::restart`] has flattened those ages,
//! sweeps outward from where the UAV happens to be: blind to `a_c`, so the
//! cells it reaches last are of any age and the worst is near
//! `tour + max_c a_c`. On `experiments/failures/mass-crash.toml` (two of
//! three UAVs crash at once, the survivor takes the whole area) that
//! transient alone made SD's worst age 1.36× the survivor's bound.
//!
//! So the first pass is the rectangle's closed boustrophedon tour
//! ([`super::inside`]), entered at the tour cell and in the direction that
//! minimise `max_c (a_c + t_c)`: `t_c` is the flight to the entry plus the
//! tour steps to `c` at one cell per step. Once every cell has
//! been seen, in the tour's order, the in-rectangle policy goes on from
//! there (its ages are then a tour's gradient, the oldest cells next to
//! the UAV). With `inside = "tour"` the laps simply go on from that entry.
//!
//! Not on the first plan, so that SD from a trial's start stays the
//! paper's (a pass there too would help: tried on Table 1's 3 UAVs, SD's
//! worst age went from 238.3 to 221.0, since the reactive policy then
//! follows the tour's gradient), not in a hand-over (the previous owner's cycle is kept, see
//! [`super::restart::Restart::inherit`]), not when the UAV gets back the
//! rectangle its ages were last settled for (a false suspicion taken back:
//! its own cycle is still there), and only once the new rectangle has been
//! flown for the wait of [`super::restart`] (a sixteenth of its tour): a
//! detector that flaps makes rectangles of a few ticks, and a pass begun
//! in each, from an entry across the rectangle, would be flown for none.
//!
//! `t_c` counts the first visit: a single row's tour passes its inner
//! cells twice, a tour with both sides odd one cell. Each entry is walked
//! (`O(L)` for a tour of `L` steps); tours longer than [`ENTRIES`] steps
//! try that many entries, evenly spread, in each direction, which keeps a
//! re-plan's cost near `2·ENTRIES·L` on large rectangles.

use crate::partition::Rect;
use surveil_world::{CellId, Grid, Point, Tick};

/// When a rectangle is newly taken (see the module doc).
#[derive(Clone, Debug, Default)]
pub struct Taken {
    /// The rectangle flown now and since when; `None` before the first plan.
    flown: Option<(Rect, Tick)>,
    /// The rectangle whose ages are the UAV's own cycle: the first one,
    /// one handed over, or one flown for `tour / WAIT_PARTS` ticks.
    settled: Option<Rect>,
}

impl Taken {
    /// The UAV flies `rect` (tour `tour` ticks) at `now`, `handed` over to
    /// it if so: whether its first pass is due now (once a rectangle not
    /// settled has been flown for `tour / WAIT_PARTS` ticks, the wait of
    /// [`super::restart`]).
    pub fn fly(&mut self, rect: Rect, tour: Tick, now: Tick, handed: bool) -> bool {
        let Some((flown, since)) = self.flown else {
            self.flown = Some((rect, now));
            self.settled = Some(rect);
            return false;
        };
        let since = if flown == rect { since } else { now };
        self.flown = Some((rect, since));
        if handed && since == now {
            self.settled = Some(rect);
        }
        if self.settled == Some(rect) || now - since < tour / super::restart::WAIT_PARTS {
            return false;
        }
        self.settled = Some(rect);
        true
    }
}

/// Entries tried in each direction at most: 256.
pub const ENTRIES: usize = 256;

/// The tour `cells` (a closed lap) reordered to start at the entry, and in
/// the direction, minimising `max_c (age(c) + t_c)` for a UAV at `pos`
/// flying `step` ticks per tour step and `per_unit` ticks per unit of
/// distance. Ties keep the forward direction and then the lowest entry.
pub fn order(
    grid: &Grid,
    cells: &[CellId],
    pos: Point,
    step: f64,
    per_unit: f64,
    age: impl Fn(CellId) -> f64,
) -> Vec<CellId> {
    let n = cells.len();
    let mut distinct = cells.to_vec();
    distinct.sort_unstable();
    distinct.dedup();
    let id: Vec<usize> = cells
        .iter()
        .map(|c| distinct.binary_search(c).expect("a tour cell"))
        .collect();
    let ages: Vec<f64> = cells.iter().map(|&c| age(c)).collect();
    let mut seen = vec![usize::MAX; distinct.len()];
    let mut tries = 0;
    // The worst age a lap from entry `e` walking `dir` leaves.
    let mut cost = |e: usize, back: bool| {
        tries += 1;
        let fly = grid.centre(cells[e]).dist(pos) * per_unit;
        let mut worst = f64::NEG_INFINITY;
        for j in 0..n {
            let k = if back { (e + n - j) % n } else { (e + j) % n };
            if seen[id[k]] != tries {
                seen[id[k]] = tries;
                worst = worst.max(ages[k] + j as f64 * step);
            }
        }
        fly + worst
    };
    let stride = n.div_ceil(ENTRIES).max(1);
    let mut best = (f64::INFINITY, 0, false);
    for back in [false, true] {
        for e in (0..n).step_by(stride) {
            let c = cost(e, back);
            if c < best.0 {
                best = (c, e, back);
            }
        }
    }
    let (_, e, back) = best;
    (0..n)
        .map(|j| cells[if back { (e + n - j) % n } else { (e + j) % n }])
        .collect()
}

/// A UAV flying a lap of `cells` in order until it has seen each once.
#[derive(Clone, Debug)]
pub struct Sweep {
    cells: Vec<CellId>,
    next: usize,
}

impl Sweep {
    /// The pass along `cells`, cut after the last cell seen first there.
    pub fn new(mut cells: Vec<CellId>) -> Self {
        let mut seen = cells.clone();
        seen.sort_unstable();
        seen.dedup();
        let mut left = seen.len();
        let mut met = vec![false; seen.len()];
        let end = cells
            .iter()
            .position(|c| {
                let i = seen.binary_search(c).expect("its own cell");
                left -= usize::from(!std::mem::replace(&mut met[i], true));
                left == 0
            })
            .map_or(0, |k| k + 1);
        cells.truncate(end);
        Self { cells, next: 0 }
    }

    /// The point to fly to from `pos` (the current cell's centre until the
    /// UAV is on it, within a millionth of a cell), or `None` once the lap
    /// is flown.
    pub fn waypoint(&mut self, grid: &Grid, pos: Point) -> Option<Point> {
        while let Some(&c) = self.cells.get(self.next) {
            let at = grid.centre(c);
            if at.dist(pos) > 1e-6 * grid.cell {
                return Some(at);
            }
            self.next += 1;
        }
        None
    }
}

#[cfg(test)]
#[path = "sweep_tests.rs"]
mod tests;
