//! The **dwell rule** (`rule = "dwell"`): a cell is seen after `c/V`
//! ticks inside its square.
//!
//! **Rule.** The footprint is the cell ("the sensor footprint equals the
//! cell dimensions", paper §2, note 3). A cell is seen once the UAV has
//! been inside that cell's square for `T = c/V` ticks in one continuous
//! visit, `c` being the cell side and `V` the speed per tick: the time it
//! takes to fly across one cell. Only the UAV's position counts, not a
//! disc around it. After a credit the count restarts within the same visit
//! (a UAV hovering over a cell sees it again every `T`); leaving the square
//! ends the visit, and a visit that ends short credits nothing. The world's
//! sensing does not use `r_sensor`: that field only sets the default cell
//! side `c = 2·r_sensor` of a scenario.
//!
//! **Why not a disc.** A rule "seen when the path touches a region `R_j`
//! around centre `j`", with regions that touch or overlap, is beaten by
//! paths that touch two regions at once. The swept rule ([`super::swept`],
//! centre within `r_sensor = c/2` of the path) lets a path along a row
//! boundary see both rows (956 against an honest 1200 in one run at
//! `V = c/2`). Making the disc strict is not enough: a 45° path midway
//! between two diagonal lines of centres keeps both lines inside its open
//! strip of width `c` (√2 cells per `c` flown), and a path along a row
//! boundary that wiggles across it at every column sees both rows (2 per
//! `c`). `world/tests/it/disc_exploits.rs` flies both and shows them beat
//! this rule's bound under a disc and not under this rule.
//!
//! **Why no path beats the bound.** The squares tile the area and are
//! disjoint, so a UAV is in one square at a time, and a credit at instant
//! `τ` certifies that it spent `(τ − T, τ]` in that square; two credits of
//! one UAV never share time (the count restarts after a credit and starts
//! from zero in a new visit). Hence a UAV earns at most `W/T + 1` credits
//! with instants in any window `[a, a + W)`: their intervals are disjoint
//! and lie in `(a − T, a + W)`. Two consequences, with `N` cells:
//!
//! 1. *One UAV, real time.* Let its credits be `τ_1 < τ_2 < …`, so
//!    `τ_{p'} − τ_p ≥ (p' − p)·T`. Take any credit `i` after every cell
//!    has been credited once. The `N − 1` credits `i+1 … i+N−1` cannot
//!    cover `N` cells, so some cell, last credited at `p ≤ i`, is next
//!    credited at `p' ≥ i + N`: a gap of at least `N·T = N·c/V`, and
//!    one opens in every stretch of `N − 1` credits.
//! 2. *Any `m` UAVs, measured whole ticks.* If the measured max age is at
//!    most `W` at ticks `n, n − W, …, n − (k−1)·W` (with `n − k·W > 0`, so
//!    that no window holds the initial map's sightings at or before 0),
//!    then every cell has a credit in each of the `k` disjoint windows
//!    `[n − i·W, n − (i−1)·W)` (see *When*: a measured age `≤ W` at tick
//!    `n` means a credit in `[n − W, n)`). That is at least `k·N`
//!    credits in `[n − k·W, n)`, where the UAVs can earn at most
//!    `k·W·ΣV_u/c + m`. So `W ≥ (N − m/k)·c/ΣV_u`. The same holds for
//!    any `s` of the cells in place of all `N`, with `W` their worst age
//!    (`world/tests/it/sensing_bound.rs` checks every `s`).
//!
//! What is proven: for one UAV, real-time gaps of `N·c/V` (1.), and a
//! measured worst age of at least `⌈N·c/V⌉ − 1` ticks from such a gap
//! alone (rounding both ends down can shorten it by under a tick); for
//! any number of UAVs, the counting bound 2., which with one window
//! (`k = 1`) is only `(N − m)·c/ΣV`, and which tends to `N·c/ΣV` as the
//! run grows: over `L` measured ticks `k` grows like `L/W`, so a long run
//! cannot measure a worst age below `⌈N·c/ΣV⌉` once `c/(ΣV·k)` is less
//! than the bound's distance to the integer below it. Not proven: that
//! the bound can be reached (a closed tour of every cell for `m` UAVs may
//! be longer). [`crate::bound`] computes both forms. `T` in these
//! statements is `(1 − 2·SLACK)·c/V`: a credit accepts a dwell short of
//! `T` by [`SLACK`] (relative), so that floating-point rounding of
//! crossing times cannot cost a centre-to-centre pass its credit, plus
//! as much again for the rounding of the instants themselves.
//!
//! **What the policies do.** Any path through a cell's centre stays in its
//! square for at least `c/V`: each half, from the centre to the edge, is at
//! least `c/2` long. So centre-to-centre flight credits every cell it
//! flies through, at the instant it leaves it; the paper's row sweep at
//! `V` = one cell per tick credits cell `k` at `t + ½`, i.e. at tick `t`,
//! exactly the old credit. A chord that cuts a cell's corner is shorter
//! than `c` and credits nothing. The rule counts time, not distance: a
//! vehicle faster than its nominal `V` would cross a centre in less than
//! `T` (the point-mass tracker was measured at or below `V`).
//!
//! **What the agents are told.** A cell is credited when the UAV leaves
//! it, so a UAV that has just reached a centre would hear of that cell a
//! tick late and, ranking cells by age, pick the cell it is in. The world
//! therefore adds to `Tick(t)`'s `seen` the square whose credit is already
//! certain ([`DwellSensor::committed`]: dwell so far plus the shortest way
//! out at `V` reaches `T`), which after a pass through the centre is
//! always so. The true map takes the credit only when it is earned.
//!
//! **Where.** A point belongs to one square, by [`Grid::square_at`]: the
//! floor convention of [`Grid::cell_at`], so a path along a shared edge is
//! in the square above or to the right of it; outside the area it is in
//! none. A segment of the flown polyline is cut at every grid line it
//! crosses (sorted crossing parameters; each piece's square is that of its
//! midpoint), so the traversal is exact up to rounding and deterministic.
//!
//! **When.** Motion models report timed points ([`TimedPoint`]), so dwell
//! time is the real time within the tick, including hovering on a target
//! reached mid-tick. A credit at instant `τ = t + f` counts for tick
//! `⌊τ⌋` (ages rounded up): [`Credits::passed`] when `f < 1` (seen at `t`),
//! [`Credits::end`] when it falls exactly on the tick's end (seen at
//! `t + 1`). The metrics take the max age of tick `t + 1` after the
//! `passed` credits and before the `end` ones ([`crate::metrics`]): the age,
//! rounded up, just before instant `t + 1` of everything seen strictly
//! before it. A perfect cycle of `N` cells at one cell per tick therefore
//! peaks at exactly `N`.
//!
//! **Start.** The cell under each start position is seen at tick 0 (the
//! initial condition, as before), and the dwell of that first visit starts
//! from zero at instant 0, as after a credit.

use super::Credits;
use crate::geometry::{Point, TimedPoint};
use crate::grid::{CellId, Grid};

/// Relative shortfall of the dwell time that a credit still accepts:
/// crossing times carry rounding errors of about 1e-16 of a tick, and a
/// pass straight through a centre dwells exactly `T` in real arithmetic.
pub const SLACK: f64 = 1e-9;

/// The sensing state of one vehicle, which spans ticks (a visit at one
/// cell per tick runs from `t − ½` to `t + ½`).
#[derive(Clone, Debug)]
pub struct DwellSensor {
    /// Dwell a credit needs, ticks: `c/V`.
    need: f64,
    /// The square the vehicle is in (at the end of the last sensed tick).
    cell: Option<CellId>,
    /// Instant from which the current visit's dwell counts (its start or
    /// its last credit), in ticks relative to the start of the next tick
    /// to sense (so `≤ 0` between ticks).
    since: f64,
    /// Scratch: crossing parameters of one segment.
    breaks: Vec<f64>,
}

impl DwellSensor {
    /// A vehicle at `start` at instant 0, flying `speed` length units per
    /// tick over `grid`. Its first visit's dwell starts now.
    pub fn new(grid: &Grid, speed: f64, start: Point) -> Self {
        assert!(
            speed > 0.0 && speed.is_finite(),
            "speed must be positive, got {speed}"
        );
        Self {
            need: grid.cell / speed,
            cell: grid.square_at(start),
            since: 0.0,
            breaks: Vec::with_capacity(8),
        }
    }

    /// The square the vehicle is in, `None` outside the area.
    pub fn cell(&self) -> Option<CellId> {
        self.cell
    }

    /// The square whose credit is already certain with the vehicle at
    /// `pos` (its position at the end of the last sensed tick): the dwell
    /// so far plus the shortest time to leave the square, at speed `V`,
    /// reaches `c/V`. True after any pass through the centre, so a UAV
    /// that has just reached a centre knows its cell is as good as seen,
    /// as the old footprint told it; it is never true of a clipped corner.
    /// Exact for vehicles that fly at most `V` (kinematic, side-force, and
    /// the point mass as measured); one above it could leave sooner.
    pub fn committed(&self, grid: &Grid, pos: Point) -> Option<CellId> {
        let c = self.cell?;
        if grid.square_at(pos) != Some(c) {
            return None;
        }
        let (ix, iy) = grid.coords(c);
        let (x0, y0) = (ix as f64 * grid.cell, iy as f64 * grid.cell);
        let edge = (pos.x - x0)
            .min(x0 + grid.cell - pos.x)
            .min(pos.y - y0)
            .min(y0 + grid.cell - pos.y)
            .max(0.0);
        let dwelt = -self.since;
        let leaving = edge / grid.cell * self.need;
        (dwelt + leaving >= self.need * (1.0 - SLACK)).then_some(c)
    }

    /// Senses one tick's flight `path` (timed points from `at = 0` to
    /// `at = 1`, see [`crate::motion::Motion::advance`]) into `out`.
    pub fn sense(&mut self, grid: &Grid, path: &[TimedPoint], out: &mut Credits) {
        out.clear();
        match path {
            [] => {}
            [p] => self.segment(
                grid,
                TimedPoint::new(0.0, p.pos),
                TimedPoint::new(1.0, p.pos),
                out,
            ),
            _ => {
                for w in path.windows(2) {
                    self.segment(grid, w[0], w[1], out);
                }
            }
        }
        self.since -= 1.0;
        out.finish();
    }

    /// One straight piece of flight at uniform speed.
    fn segment(&mut self, grid: &Grid, a: TimedPoint, b: TimedPoint, out: &mut Credits) {
        let mut breaks = std::mem::take(&mut self.breaks);
        pieces(grid, a, b, &mut breaks, |cell, t0, t1| {
            self.dwell(cell, t0, t1, out)
        });
        self.breaks = breaks;
    }

    /// The vehicle is in `cell` from `t0` to `t1` (tick fractions).
    fn dwell(&mut self, cell: Option<CellId>, t0: f64, t1: f64, out: &mut Credits) {
        if cell != self.cell {
            self.cell = cell;
            self.since = t0;
        }
        let Some(c) = cell else { return };
        let due = self.need * (1.0 - SLACK);
        while t1 - self.since >= due {
            let at = (self.since + self.need).min(t1);
            if at >= 1.0 {
                out.end.push(c);
            } else {
                out.passed.push(c);
            }
            self.since = at;
        }
    }
}

/// Cuts the segment `a → b` (flown at uniform speed) at every grid line it
/// crosses and calls `f(square, from, to)` for each piece of positive
/// duration, in order; a piece's square is that of its midpoint, so a
/// piece along a grid line gets the square above or right of it.
/// `breaks` is scratch.
fn pieces(
    grid: &Grid,
    a: TimedPoint,
    b: TimedPoint,
    breaks: &mut Vec<f64>,
    mut f: impl FnMut(Option<CellId>, f64, f64),
) {
    if b.at <= a.at {
        return; // no time passes on it
    }
    breaks.clear();
    breaks.push(0.0);
    crossings(a.pos.x, b.pos.x, grid.cell, grid.nx, breaks);
    crossings(a.pos.y, b.pos.y, grid.cell, grid.ny, breaks);
    breaks.push(1.0);
    breaks.sort_unstable_by(f64::total_cmp);
    // The ends are exact; inner instants interpolate.
    let time = |s: f64| {
        if s == 0.0 {
            a.at
        } else if s == 1.0 {
            b.at
        } else {
            a.at + s * (b.at - a.at)
        }
    };
    for w in breaks.windows(2) {
        let (s0, s1) = (w[0], w[1]);
        if s1 > s0 {
            let mid = lerp(a.pos, b.pos, 0.5 * (s0 + s1));
            f(grid.square_at(mid), time(s0), time(s1));
        }
    }
}

/// Appends the parameters `s ∈ (0, 1)` at which `x0 + s·(x1 − x0)` meets
/// a grid line `i·cell`, `0 ≤ i ≤ n` (lines outside the area do not
/// matter: there is no square on either side).
fn crossings(x0: f64, x1: f64, cell: f64, n: u32, out: &mut Vec<f64>) {
    if x0 == x1 || !(x0.is_finite() && x1.is_finite()) {
        return;
    }
    let (lo, hi) = (x0.min(x1), x0.max(x1));
    let first = (lo / cell).ceil().max(0.0);
    let last = (hi / cell).floor().min(n as f64);
    let mut i = first;
    while i <= last {
        let s = (i * cell - x0) / (x1 - x0);
        if s > 0.0 && s < 1.0 {
            out.push(s);
        }
        i += 1.0;
    }
}

fn lerp(a: Point, b: Point, s: f64) -> Point {
    Point::new(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y))
}

#[cfg(test)]
#[path = "dwell_tests.rs"]
mod tests;
