//! The lower bound on the worst age, one per sensing rule
//! ([`crate::sensor`]); each rule's module gives the argument.
//!
//! - `tick`: every UAV earns one sighting a tick, so `N / m`
//!   ([`crate::sensor::tick`]), exact from a single window.
//! - `dwell`: every sighting costs its UAV `c/V` ticks inside one square,
//!   and squares are disjoint: a UAV of speed `V` earns at most `V/c`
//!   sightings a tick, so `N·c/ΣV_i` over a long run. What is proven
//!   (in [`crate::sensor::dwell`]): for one UAV, real gaps of `N·c/V`
//!   between two sightings of some cell, in every stretch of `N − 1`
//!   sightings; for any number `m` of UAVs the counting bound
//!   [`windowed_bound`], `(N − m/k)·c/ΣV_i` over `k` windows of the worst
//!   age, which tends to `N·c/ΣV_i` and is it in whole ticks once the
//!   shortfall is below the bound's distance to the tick below.
//! - `swept`: an area argument ([`crate::sensor::swept`]):
//!   `(N − m·K)·c/(s·ΣV_i)` with `s ≈ 2.31` cells per `c` flown, `K ≈ 4`.
//!
//! Nothing says any bound can be reached.

use crate::age_map::Tick;
use crate::sensor::swept::{CORE, core_area, reach};
use crate::sensor::{SLACK, SensingRule};

/// The bound under `rule` for `cells` cells of side `cell` watched by
/// UAVs of `speeds` (length per tick): no swarm keeps every cell's age
/// below it in a long run (`tick`, `swept`: from any single window).
pub fn lower_bound(rule: SensingRule, cells: usize, cell: f64, speeds: &[f64]) -> f64 {
    match rule {
        SensingRule::Tick => cells as f64 / speeds.len() as f64,
        SensingRule::Dwell => dwell_bound(cells, cell, speeds),
        SensingRule::Swept => swept_bound(cells, cell, speeds),
    }
}

/// `cells · cell / Σ speeds`, in ticks: the dwell rule's bound, the
/// paper's `cells / UAVs` at one cell per tick.
pub fn dwell_bound(cells: usize, cell: f64, speeds: &[f64]) -> f64 {
    cells as f64 * cell / speeds.iter().sum::<f64>()
}

/// The swept rule's `(N·A − m·πR²) / (2R·ΣV)` ([`crate::sensor::swept`]),
/// `A` the core's area and `R` the swept radius plus the core's, at
/// `r_sensor = c/2`; 0 when negative (too few cells for a claim).
pub fn swept_bound(cells: usize, cell: f64, speeds: &[f64]) -> f64 {
    let rho = CORE * cell;
    let big_r = reach(cell / 2.0) + rho;
    let a = core_area(cell, rho);
    let caps = speeds.len() as f64 * std::f64::consts::PI * big_r * big_r;
    ((cells as f64 * a - caps) / (2.0 * big_r * speeds.iter().sum::<f64>())).max(0.0)
}

/// The bound on the maximum **weighted** age `max_j w_j·age_j`
/// (`crate::priority`) under `rule`: `max(B, max_j w_j)`. The second
/// term holds under every rule: every measured age is at least 1 (the
/// latest sighting before a measurement is at the tick before), so the
/// heaviest cell scores at least its weight. `B` is the rule's counting
/// argument with a window per cell: a weighted age at most `W` everywhere
/// means cell `j` is seen in every stretch of `W/w_j` ticks.
///
/// - `dwell`: over a long run of `L` ticks cell `j` is seen at least
///   `L·w_j/W − 1` times and the swarm earns at most `L·ΣV_i/c`
///   sightings, so `B = c · Σ_j w_j / ΣV_i` in the limit;
/// - `tick`: the same count with `m` sightings a tick, `B = Σ_j w_j / m`;
/// - `swept`: its argument counts distinct cells in one window, so it is
///   applied to each set of the cells of weight at least `τ`, which must
///   all be seen in every `W/τ` ticks: `B = max_τ τ·swept(n_τ)`.
///
/// All weights 1 give [`lower_bound`] (or more, for tiny grids).
pub fn weighted_lower_bound(rule: SensingRule, weights: &[f64], cell: f64, speeds: &[f64]) -> f64 {
    let heaviest = weights.iter().copied().fold(0.0, f64::max);
    let counted = match rule {
        SensingRule::Tick => weights.iter().sum::<f64>() / speeds.len() as f64,
        SensingRule::Dwell => weights.iter().sum::<f64>() * cell / speeds.iter().sum::<f64>(),
        SensingRule::Swept => {
            let mut levels: Vec<f64> = weights.to_vec();
            levels.sort_unstable_by(|a, b| b.total_cmp(a));
            levels
                .iter()
                .enumerate()
                .map(|(i, &tau)| tau * swept_bound(i + 1, cell, speeds))
                .fold(0.0, f64::max)
        }
    };
    counted.max(heaviest)
}

/// The worst age of the cyclic strategy on a closed tour of `steps`
/// unit steps (cell side `cell`, see [`crate::tour`]): `m` UAVs evenly
/// spaced along it, each a lap of `steps · c / V` ticks, leave `1/m` of a
/// lap between two passes over a cell, so `steps · c / Σ V_i` ticks. The
/// tour is flown with one waypoint a tick, so a UAV faster than one cell
/// per tick counts as one cell per tick. Not a lower bound: what the
/// evenly spaced tour reaches, beside [`lower_bound`], which nothing
/// reaches below.
///
/// **Fleets.** UAVs of different speeds keep their spacing only at one
/// common pace, the slowest member's (`agents::policy::cyclic::plan`):
/// `steps · c / (m · min_i min(V_i, c))`. `steps · c / Σ V_i` would need
/// every UAV at its own speed on the one tour, and the faster would close
/// on the slower ones; it is not claimed.
pub fn cyclic_bound(steps: usize, cell: f64, speeds: &[f64]) -> f64 {
    let pace = speeds.iter().map(|v| v.min(cell)).fold(cell, f64::min);
    steps as f64 * cell / speeds.iter().map(|_| pace).sum::<f64>()
}

/// The bound that `windows` windows of the measured worst age prove
/// under `rule` (see [`windows`]); 0 (no claim) without a window.
/// Dwell: `(N − m/k)·c·(1 − 2·SLACK)/ΣV`, with `m = speeds.len()` and
/// `k = windows`, the factor `1 − 2·SLACK` its rounding allowance. Tick
/// and swept need one window for their whole bound.
pub fn windowed_bound(
    rule: SensingRule,
    cells: usize,
    cell: f64,
    speeds: &[f64],
    windows: u64,
) -> f64 {
    if windows == 0 {
        return 0.0;
    }
    match rule {
        SensingRule::Tick | SensingRule::Swept => lower_bound(rule, cells, cell, speeds),
        SensingRule::Dwell => {
            let m = speeds.len() as f64;
            let n = cells as f64 - m / windows as f64;
            (n * dwell_bound(1, cell, speeds) * (1.0 - 2.0 * SLACK)).max(0.0)
        }
    }
}

/// How many windows of `worst` ticks a run measured over ticks
/// `first..=last` holds for [`windowed_bound`]: the largest `k` with the
/// ticks `last, last − W, …, last − (k−1)·W` all measured and
/// `last − k·W ≥ 1` (no window reaches back to the initial map at tick 0).
pub fn windows(first: Tick, last: Tick, worst: Tick) -> u64 {
    if worst <= 0 || last < first || last < 1 {
        return 0;
    }
    let measured = (last - first) / worst + 1;
    let after_start = (last - 1) / worst;
    measured.min(after_start).max(0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use SensingRule::{Dwell, Swept, Tick};

    /// The shipped settings: Fig. 5/6 (400 cells of 0.05 at 0.03), Fig. 8
    /// (625 of 0.04 at 0.04), Table 1 with five UAVs. Under the tick rule
    /// the speed does not enter.
    #[test]
    fn bound_is_cells_times_side_over_total_speed() {
        assert!((lower_bound(Dwell, 400, 0.05, &[0.03]) - 2000.0 / 3.0).abs() < 1e-9);
        assert!((lower_bound(Dwell, 625, 0.04, &[0.04]) - 625.0).abs() < 1e-9);
        assert!((lower_bound(Dwell, 625, 0.04, &[0.04; 5]) - 125.0).abs() < 1e-9);
        assert!((lower_bound(Dwell, 10, 1.0, &[1.0, 0.5, 0.5]) - 5.0).abs() < 1e-12);
        assert_eq!(lower_bound(Tick, 400, 0.05, &[0.03]), 400.0);
        assert_eq!(lower_bound(Tick, 625, 0.04, &[0.02; 5]), 125.0);
        assert_eq!(lower_bound(Tick, 10, 1.0, &[1.0, 0.5, 0.5]), 10.0 / 3.0);
    }

    /// The swept bound: `(N·A − m·πR²)/(2R·ΣV)`, about 0.43 of the dwell
    /// bound on a large grid, less on a small one, never negative.
    #[test]
    fn the_swept_bound_is_the_area_arguments() {
        let (c, v) = (0.04, [0.04; 5]);
        let b = lower_bound(Swept, 625, c, &v);
        let (r, a) = (0.02 + 0.6 * c, core_area(c, 0.6 * c));
        let want = (625.0 * a - 5.0 * std::f64::consts::PI * r * r) / (2.0 * r * 0.2);
        assert!((b - want).abs() < 1e-6 * want, "{b} {want}");
        assert!((52.0..53.0).contains(&b), "{b}");
        let ratio = lower_bound(Swept, 1_000_000, 1.0, &[1.0]) / 1e6;
        assert!((0.4321..0.4323).contains(&ratio), "{ratio}");
        assert_eq!(lower_bound(Swept, 3, 1.0, &[1.0]), 0.0);
    }

    /// Table 1's tour of 626 steps: 626/m at one cell per tick; faster
    /// UAVs fly the tour at one cell per tick.
    #[test]
    fn cyclic_bound_is_a_lap_over_the_swarm() {
        assert!((cyclic_bound(626, 0.04, &[0.04; 5]) - 125.2).abs() < 1e-9);
        assert!((cyclic_bound(626, 0.04, &[0.02; 2]) - 626.0).abs() < 1e-9);
        assert!((cyclic_bound(10, 1.0, &[3.0]) - 10.0).abs() < 1e-12);
        // A fleet keeps the slowest pace: 2 fast and 3 at half a cell.
        assert!((cyclic_bound(626, 1.0, &[1.0, 1.0, 0.5, 0.5, 0.5]) - 250.4).abs() < 1e-9);
    }

    /// One window gives `(N − m)·c/ΣV` under the dwell rule; more windows
    /// approach the bound from below and never pass it. Tick and swept
    /// claim their whole bound from one window, nothing from none.
    #[test]
    fn windowed_bound_grows_toward_the_bound() {
        let (n, c, v) = (16, 1.0, [0.6, 0.6]);
        let full = lower_bound(Dwell, n, c, &v);
        let one = windowed_bound(Dwell, n, c, &v, 1);
        assert!((one - 14.0 / 1.2).abs() < 1e-6, "{one}");
        let mut last = 0.0;
        for k in [1, 2, 10, 1000, 1_000_000] {
            let b = windowed_bound(Dwell, n, c, &v, k);
            assert!(b > last && b < full, "k {k}: {b}");
            last = b;
        }
        assert!(full - last < 1e-5);
        for rule in SensingRule::ALL {
            assert_eq!(windowed_bound(rule, n, c, &v, 0), 0.0);
        }
        assert_eq!(windowed_bound(Tick, n, c, &v, 1), 8.0);
        assert_eq!(
            windowed_bound(Swept, 400, c, &v, 1),
            lower_bound(Swept, 400, c, &v)
        );
    }

    #[test]
    fn windows_fit_the_measured_ticks_and_skip_tick_zero() {
        // Ticks 201..=2000, worst 27: 2000, 1973, … down to ≥ 201.
        assert_eq!(windows(201, 2000, 27), (2000 - 201) / 27 + 1);
        // Measured from tick 1: the last window must end at tick ≥ 1.
        assert_eq!(windows(1, 100, 10), 9);
        assert_eq!(windows(1, 100, 0), 0);
        assert_eq!(windows(50, 40, 5), 0);
    }

    /// Weights count cell by cell, and the heaviest cell's weight is a
    /// floor: one cell of weight 1000 among 624 of weight 1 cannot score
    /// below 1000 whatever the swarm.
    #[test]
    fn the_weighted_bound_counts_each_cell_by_its_weight() {
        let speeds = [0.04; 5];
        let plain = vec![1.0; 625];
        for rule in [Tick, Dwell] {
            assert_eq!(
                weighted_lower_bound(rule, &plain, 0.04, &speeds),
                lower_bound(rule, 625, 0.04, &speeds)
            );
        }
        // Table 1's area with a road of 25 cells at weight 4: 700 / 5.
        let mut road = plain.clone();
        road[300..325].fill(4.0);
        assert!((weighted_lower_bound(Dwell, &road, 0.04, &speeds) - 140.0).abs() < 1e-9);
        assert!((weighted_lower_bound(Tick, &road, 0.04, &speeds) - 140.0).abs() < 1e-9);
        let mut spike = plain.clone();
        spike[0] = 1000.0;
        for rule in SensingRule::ALL {
            assert_eq!(weighted_lower_bound(rule, &spike, 0.04, &speeds), 1000.0);
        }
        // Swept: the heavy road alone (4 · its 25 cells' bound) or all.
        let swept = weighted_lower_bound(Swept, &road, 0.04, &speeds);
        let alone = 4.0 * swept_bound(25, 0.04, &speeds);
        let all = swept_bound(625, 0.04, &speeds);
        assert_eq!(swept, alone.max(all));
    }
}
