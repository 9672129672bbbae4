//! The **swept rule** (`rule = "swept"`): a cell is seen when its centre
//! comes within `r_sensor` of the path flown during the tick (the rule
//! this project had before the dwell rule, kept for comparison).
//!
//! **Rule.** The path is the polyline through the motion model's timed
//! points. A centre within [`reach`]`(r)` `= r·(1 + 10⁻⁹) + 10⁻¹²` of it
//! counts (the rim included, so that a UAV flying along a row of centres
//! sees exactly that row). Cells within reach of the end position are
//! credited at `t + 1` ([`super::Credits::end`]), the others at `t`
//! ([`super::Credits::passed`]).
//!
//! **A path sees more than its swath.** With `r = c/2` the discs of two
//! neighbouring centres touch: a path along a row boundary is within
//! reach of both rows, two cells per `c` flown where a path through the
//! centres sees one (`world/tests/it/disc_exploits.rs`). So `cells · c / ΣV`
//! is no bound here.
//!
//! **What is proven (an area argument).** Take `ρ = ` [`CORE`]` · c`,
//! `r' = reach(c/2)` and `R = r' + ρ`. To each centre `p` attach its core
//! `Z_p = Q_p ∩ D(p, ρ)`, `Q_p` being its cell's square: cores are
//! disjoint (the squares are) and each has area `A`, the square of side
//! `c` clipped by the disc of radius `ρ` ([`core_area`], `0.9507·c²`).
//! If the path comes within `r'` of `p` at a point `q`, then
//! `Z_p ⊂ D(q, R)`. So the cores of the cells a path of length `ℓ` covers
//! lie, disjoint, in the path's `R`-neighbourhood, whose area is at most
//! `πR² + 2Rℓ` (a disc swept along a polyline adds at most `2R` of area
//! per unit length): it covers at most `(πR² + 2Rℓ)/A` distinct cells.
//!
//! *A window.* Let the measured max age be at most `W` at tick `n`, with
//! `n − W ≥ 1`. Every cell then has a credit at a tick in `[n − W, n)`,
//! so it was covered by the path flown over the instants `[n − W, n]`
//! (credits at `n − W` include the end position of the tick before, the
//! point at instant `n − W`; those at `n` are measured after). UAV `i`
//! flies at most `W·V_i` in that time (every motion model flies at most
//! its speed), so `N ≤ Σ_i (πR² + 2R·W·V_i)/A`:
//!
//! **`W ≥ (N·A − m·πR²) / (2R·ΣV)`** `= (N − m·K)·c / (s·ΣV)`, with
//! `s = 2R·c/A ≈ 2.31` cells per `c` flown and `K = πR²/A ≈ 4.0` cells a
//! UAV ([`crate::bound::lower_bound`]). One window suffices; the same
//! holds for any subset of the cells.
//!
//! **The gap.** The best path known sees 2 cells per `c` (a row
//! boundary); the argument allows 2.31. For `ρ` from `c/2` to `c/√2`
//! (beyond which cores would overlap or stop growing) `2R/A` is least
//! near `0.61·c` (2.3125; `0.6·c` gives 2.3136), and no core inside the
//! square and the disc does better, since the core must lie within `ρ` of
//! `p` to fit in every `D(q, R)`. So the proven bound is about `0.43 ×
//! cells · c / ΣV`, not the `0.5 ×` the boundary path reaches.

use super::Credits;
use crate::geometry::{Point, TimedPoint, dist_point_segment};
use crate::grid::{CellId, Grid};

/// The core radius of the bound's argument, in cells.
pub const CORE: f64 = 0.6;

/// The distance within which a centre counts as covered at radius `r`:
/// a relative `10⁻⁹` and an absolute `10⁻¹²` of tolerance, so that a
/// centre exactly on the rim counts despite rounding.
pub fn reach(r: f64) -> f64 {
    r + r * 1e-9 + 1e-12
}

/// The area of a square of side `c` centred at `p` clipped by the disc
/// `D(p, rho)`, for `c/2 ≤ rho ≤ c/√2`: the disc less four circular
/// segments beyond the sides.
pub fn core_area(c: f64, rho: f64) -> f64 {
    let h = c / 2.0;
    let segment = rho * rho * (h / rho).acos() - h * (rho * rho - h * h).max(0.0).sqrt();
    std::f64::consts::PI * rho * rho - 4.0 * segment
}

/// The sensing state of one vehicle: the radius (the rule needs no
/// memory across ticks) and the start.
#[derive(Clone, Debug)]
pub struct SweptSensor {
    radius: f64,
    start: Point,
}

impl SweptSensor {
    pub fn new(radius: f64, start: Point) -> Self {
        Self { radius, start }
    }

    /// The cells within reach of the start position (seen at tick 0).
    pub fn start_cells(&self, grid: &Grid) -> Vec<CellId> {
        let mut out = vec![];
        covered(grid, &[self.start], self.radius, &mut out);
        out
    }

    /// One tick's flight: the cells within reach of its end position at
    /// `t + 1`, every other cell within reach of the path at `t`.
    pub fn sense(&mut self, grid: &Grid, path: &[TimedPoint], out: &mut Credits) {
        out.clear();
        let pts: Vec<Point> = path.iter().map(|p| p.pos).collect();
        let Some(&last) = pts.last() else { return };
        covered(grid, &[last], self.radius, &mut out.end);
        covered(grid, &pts, self.radius, &mut out.passed);
        let end = &out.end;
        out.passed.retain(|c| end.binary_search(c).is_err());
        out.finish();
    }
}

/// Appends to `out` (sorted, without duplicates) every cell whose centre
/// lies within [`reach`]`(radius)` of the polyline `path` (of a single
/// point: of it).
pub fn covered(grid: &Grid, path: &[Point], radius: f64, out: &mut Vec<CellId>) {
    let start = out.len();
    let r = reach(radius);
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
    fn hovering_on_a_centre_sees_one_cell_and_on_an_edge_two() {
        let g = Grid::new(25, 25, 0.04);
        let mut out = vec![];
        covered(&g, &[g.centre(30)], 0.02, &mut out);
        assert_eq!(out, vec![30]);
        let edge = Point::new(g.centre(30).x, 0.04 * 2.0);
        let mut out = vec![];
        covered(&g, &[edge], 0.02, &mut out);
        assert_eq!(out, vec![g.id(5, 1), g.id(5, 2)]);
    }

    #[test]
    fn flying_along_a_row_sees_that_row_only() {
        let g = Grid::new(10, 10, 1.0);
        let mut out = vec![];
        covered(&g, &[g.centre_of(1, 3), g.centre_of(4, 3)], 0.5, &mut out);
        let want: Vec<CellId> = (1..=4).map(|ix| g.id(ix, 3)).collect();
        assert_eq!(out, want);
    }

    #[test]
    fn departure_cell_is_passed_and_arrival_cell_is_seen_at_the_end() {
        let g = Grid::new(10, 10, 1.0);
        let mut s = SweptSensor::new(0.5, g.centre_of(1, 1));
        let mut sweep = Credits::default();
        let path = [
            TimedPoint::new(0.0, g.centre_of(1, 1)),
            TimedPoint::new(1.0, g.centre_of(2, 1)),
        ];
        s.sense(&g, &path, &mut sweep);
        assert_eq!(sweep.end, vec![g.id(2, 1)]);
        assert_eq!(sweep.passed, vec![g.id(1, 1)]);
    }

    #[test]
    fn diagonal_step_does_not_see_the_corner_neighbours() {
        let g = Grid::new(10, 10, 1.0);
        let mut out = vec![];
        covered(&g, &[g.centre_of(2, 2), g.centre_of(3, 3)], 0.5, &mut out);
        assert_eq!(out, vec![g.id(2, 2), g.id(3, 3)]);
    }

    /// The core's area against a Monte-Carlo-free check: at `c/2` it is
    /// the inscribed disc, at `c/√2` the whole square, and the argument's
    /// rate `2R/A` at the chosen core is within 0.05 % of its least over
    /// the allowed radii.
    #[test]
    fn the_core_area_and_its_rate() {
        let pi = std::f64::consts::PI;
        assert!((core_area(1.0, 0.5) - pi / 4.0).abs() < 1e-12);
        assert!((core_area(1.0, 0.5f64.sqrt()) - 1.0).abs() < 1e-9);
        let rate = |rho: f64| 2.0 * (0.5 + rho) / core_area(1.0, rho);
        let least = (0..=1000)
            .map(|i| 0.5 + (0.5f64.sqrt() - 0.5) * i as f64 / 1000.0)
            .map(rate)
            .fold(f64::INFINITY, f64::min);
        assert!((2.31..2.32).contains(&least), "{least}");
        assert!(
            rate(CORE) < least * 1.0005,
            "{} against {least}",
            rate(CORE)
        );
    }
}
