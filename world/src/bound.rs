//! The honest lower bound on the worst age.
//!
//! Under the dwell rule ([`crate::sensor`]) every sighting costs its UAV
//! `c/V` ticks of time inside one square, and squares are disjoint: a UAV
//! of speed `V` earns at most `V/c` sightings per tick, whatever path it
//! flies. Every one of `N` cells needs a sighting in every stretch of `W`
//! ticks if the worst age is `W`, so `N/W ≤ ΣV_i/c` over a long run:
//! [`lower_bound`] `= N·c/ΣV_i`, the paper's `cells / UAVs` at one cell
//! per tick.
//!
//! What is proven (argued in full in [`crate::sensor`]): for one UAV, real
//! gaps of `N·c/V` between two sightings of some cell, in every stretch of
//! `N − 1` sightings; for any number `m` of UAVs only the counting bound
//! [`windowed_bound`], `(N − m/k)·c/ΣV_i` when the measured max age
//! stays at most `W` over `k` windows of `W` ticks. One window (`k = 1`)
//! gives just `(N − m)·c/ΣV_i`; a long run, many windows, gives
//! [`lower_bound`] in the limit, and rounded up to whole ticks as soon as
//! the shortfall `m·c/(k·ΣV_i)` is smaller than the bound's distance to
//! the whole tick below it. Nothing says the bound can be reached.

use crate::age_map::Tick;
use crate::sensor::SLACK;

/// `cells · cell / Σ speeds`, in ticks: no swarm with these speeds
/// (length per tick) keeps every cell's age below it in a long run.
pub fn lower_bound(cells: usize, cell: f64, speeds: &[f64]) -> f64 {
    cells as f64 * cell / speeds.iter().sum::<f64>()
}

/// The lower bound on the maximum **weighted** age `max_j w_j·age_j`
/// (`crate::priority`): `c · Σ_j w_j / Σ_i V_i` ticks. The counting
/// argument of [`lower_bound`] with a window per cell: a weighted age at
/// most `W` everywhere means cell `j` is seen in every stretch of `W/w_j`
/// ticks, so over a long run of `L` ticks at least `L·w_j/W − 1` times,
/// and the swarm earns at most `L·ΣV_i/c` sightings; `Σ_j w_j/W ≤ ΣV_i/c`
/// in the limit. All weights 1 give [`lower_bound`]. Like it, nothing
/// says it can be reached.
pub fn weighted_lower_bound(weights: &[f64], cell: f64, speeds: &[f64]) -> f64 {
    weights.iter().sum::<f64>() * cell / speeds.iter().sum::<f64>()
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

/// The bound that `windows` windows of the measured worst age prove:
/// `(N − m/k)·c·(1 − 2·SLACK)/ΣV`, with `m = speeds.len()` and
/// `k = windows` (see [`windows`]); 0 (no claim) without a window. The
/// factor `1 − 2·SLACK` is the rounding allowance of the dwell rule.
pub fn windowed_bound(cells: usize, cell: f64, speeds: &[f64], windows: u64) -> f64 {
    if windows == 0 {
        return 0.0;
    }
    let m = speeds.len() as f64;
    let n = cells as f64 - m / windows as f64;
    (n * lower_bound(1, cell, speeds) * (1.0 - 2.0 * SLACK)).max(0.0)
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

    /// The shipped settings: Fig. 5/6 (400 cells of 0.05 at 0.03), Fig. 8
    /// (625 of 0.04 at 0.04), Table 1 with five UAVs.
    #[test]
    fn bound_is_cells_times_side_over_total_speed() {
        assert!((lower_bound(400, 0.05, &[0.03]) - 2000.0 / 3.0).abs() < 1e-9);
        assert!((lower_bound(625, 0.04, &[0.04]) - 625.0).abs() < 1e-9);
        assert!((lower_bound(625, 0.04, &[0.04; 5]) - 125.0).abs() < 1e-9);
        assert!((lower_bound(10, 1.0, &[1.0, 0.5, 0.5]) - 5.0).abs() < 1e-12);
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

    /// One window gives `(N − m)·c/ΣV`; more windows approach the bound
    /// from below and never pass it.
    #[test]
    fn windowed_bound_grows_toward_the_bound() {
        let (n, c, v) = (16, 1.0, [0.6, 0.6]);
        let full = lower_bound(n, c, &v);
        let one = windowed_bound(n, c, &v, 1);
        assert!((one - 14.0 / 1.2).abs() < 1e-6, "{one}");
        let mut last = 0.0;
        for k in [1, 2, 10, 1000, 1_000_000] {
            let b = windowed_bound(n, c, &v, k);
            assert!(b > last && b < full, "k {k}: {b}");
            last = b;
        }
        assert!(full - last < 1e-5);
        assert_eq!(windowed_bound(n, c, &v, 0), 0.0);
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

    #[test]
    fn the_weighted_bound_counts_each_cell_by_its_weight() {
        let speeds = [0.04; 5];
        let plain = vec![1.0; 625];
        assert_eq!(
            weighted_lower_bound(&plain, 0.04, &speeds),
            lower_bound(625, 0.04, &speeds)
        );
        // Table 1's area with a road of 25 cells at weight 4: 700 / 5.
        let mut road = plain.clone();
        road[300..325].fill(4.0);
        assert!((weighted_lower_bound(&road, 0.04, &speeds) - 140.0).abs() < 1e-9);
    }
}
