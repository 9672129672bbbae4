//! A scenario's own units, for weights that must mean the same on any
//! area, speed and swarm size (MRP's `units = "scaled"`).
//!
//! **The scaling.** A policy that weighs distance against age,
//! `V_j = T_j + w0·d_ij + w1·d_kj`, mixes ticks of age with lengths. In a
//! steady state the ages a swarm of `m` keeps are of the order of its
//! lower bound `B` (ticks; `cells / m` under the tick rule, see
//! `surveil_world::bound`), and the lengths that matter are of the order
//! of the spacing the swarm would have on the area, `s = √(A/m)`: how far
//! apart evenly spread UAVs sit, how far the nearest peer is from a cell
//! no one holds. Written in those units, `V_j / B = T_j/B + w0′·d_ij/s +
//! w1′·d_kj/s`, so a weight in ticks per unit distance is
//! `w = w′ · B/s`. A pair `w′` then says the same thing ("a spacing of
//! flight is worth 0.4 bounds of age") on a 25 × 25 grid for 5 UAVs and
//! on 60 × 10 cells for 12.
//!
//! **Why not ticks per cell.** `w0` in ticks per cell flown (`w·c`) is
//! the paper's unit at one cell a tick and suits one UAV, but says
//! nothing of the swarm: the same pair would ask 3 UAVs and 12 on one
//! area to trade the same ticks of age for a cell of flight, while the
//! ages they keep differ by 4×. The shipped per-size tunings (Table 1's,
//! 3, 5 and 10 UAVs on one area, noisy: a 4× spread between UAVs) do not
//! decide it alone: their mean `w0` is −8.4, −8.2, −4.5 ticks per cell and
//! −0.58, −0.73, −0.57 in `B/s`; their mean `w1` 7.1, 7.7, 7.3 per cell
//! and 0.49, 0.69, 0.92 in `B/s`. The argument above picks `B/s` for
//! both; the family tune (`experiments/README.md`, *MRP's default*) is
//! the test of it.

use surveil_world::Grid;
use surveil_world::sensor::SensingRule;

/// The lower bound and the spacing of a scenario's swarm: the units of
/// a scaled weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwarmScale {
    /// The scenario's lower bound on the worst age, ticks (full fleet).
    pub bound: f64,
    /// `√(A/m)`: the side of each UAV's share of the area.
    pub spacing: f64,
}

impl SwarmScale {
    /// The scale of `speeds.len()` UAVs of those speeds over `grid`
    /// sensed by `rule`.
    pub fn of(grid: &Grid, rule: SensingRule, speeds: &[f64]) -> Self {
        let m = speeds.len().max(1) as f64;
        Self {
            bound: surveil_world::bound::lower_bound(rule, grid.len(), grid.cell, speeds),
            spacing: (grid.width() * grid.height() / m).sqrt(),
        }
    }

    /// Ticks per unit distance of one scaled unit, `B/s`.
    pub fn per_distance(&self) -> f64 {
        self.bound / self.spacing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 1's 5-UAV case: 625 cells of 0.04 at one cell a tick, tick
    /// rule: `B = 125`, `s = √(1/5)`.
    #[test]
    fn table1_five_uavs_scale() {
        let grid = Grid::new(25, 25, 0.04);
        let s = SwarmScale::of(&grid, SensingRule::Tick, &[0.04; 5]);
        assert!((s.bound - 125.0).abs() < 1e-9);
        assert!((s.spacing - 0.2f64.sqrt()).abs() < 1e-12);
        assert!((s.per_distance() - 125.0 / 0.2f64.sqrt()).abs() < 1e-9);
    }
}
