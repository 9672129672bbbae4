//! No path beats the honest bound under the dwell rule.
//!
//! Adversarial paths (random polylines, arbitrary commands, row-boundary
//! paths with and without wiggles, 45° paths between diagonal lattice
//! lines, and exact tours of the cell centres) are flown through the real
//! [`surveil_world::World`] with kinematic motion at 0.5, 0.6, 1 and 2 cells
//! per tick on 4×4 to 8×8 grids, and every run's worst age after the
//! warm-up must meet what `surveil_world::sensor` proves:
//! `W ≥ (N − 1/k)·c·(1 − 2·SLACK)/V` for the `k` windows of `W` ticks the
//! run holds ([`windowed_bound`]). In these runs that is the plain bound
//! rounded up to whole ticks whenever `W` is anywhere near it
//! ([`tight_tours_meet_the_bound_in_whole_ticks`] checks the margin).
//!
//! The counting argument holds for any set of cells, not only all of
//! them: `s` cells all kept at worst age `≤ W` need `W ≥ (s − 1/k)·c/V`.
//! Most random paths never see some cell, so the test checks every `s`,
//! taking the `s` cells with the lowest worst ages; that is what lets a
//! random loop come near the bound.

mod support;

use proptest::prelude::*;
use support::{Disc, Pilot, centre_tour, diagonals, fly, row_boundaries, wiggle_for_speed};
use surveil_world::bound::{lower_bound, windowed_bound, windows};
use surveil_world::sensor::SLACK;
use surveil_world::{Grid, Point, Tick};

/// Cells per tick.
const SPEEDS: [f64; 4] = [0.5, 0.6, 1.0, 2.0];
const TICKS: Tick = 3000;
/// Long enough for a UAV at half a cell per tick to fly any of these
/// paths (at most ~130 cells long) several times.
const WARMUP: Tick = 600;

fn grid() -> impl Strategy<Value = Grid> {
    (
        4u32..=8,
        2u32..=4,
        prop::sample::select(vec![1.0, 0.05, 0.04]),
    )
        .prop_map(|(nx, half_ny, c)| Grid::new(nx, 2 * half_ny, c))
}

/// Flies `pilot` and checks the proven bound; returns the worst age.
fn check(g: Grid, cells_per_tick: f64, pilot: Pilot) -> Result<Tick, TestCaseError> {
    let v = cells_per_tick * g.cell;
    let disc = Disc {
        r: g.cell / 2.0,
        strict: true,
    };
    let f = fly(g, v, pilot, disc, TICKS, WARMUP);
    let mut worst = f.cell_worst.clone();
    worst.sort_unstable();
    prop_assert_eq!(worst[worst.len() - 1], f.dwell);
    for (i, &w) in worst.iter().enumerate() {
        let s = i + 1;
        let k = windows(WARMUP + 1, TICKS, w);
        let proven = windowed_bound(s, g.cell, &[v], k);
        prop_assert!(
            w as f64 >= proven,
            "{s} cells at worst age {w} < {proven} ({k} windows; bound {})",
            lower_bound(s, g.cell, &[v])
        );
    }
    let r = worst
        .iter()
        .enumerate()
        .map(|(i, &w)| w as f64 / lower_bound(i + 1, g.cell, &[v]))
        .fold(f64::INFINITY, f64::min);
    eprintln!("RATIO {r} {cells_per_tick}");
    Ok(f.dwell)
}

fn scaled(g: &Grid, pts: &[(f64, f64)]) -> Vec<Point> {
    pts.iter()
        .map(|&(x, y)| Point::new(x * g.width(), y * g.height()))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_polylines_never_beat_the_bound(
        g in grid(), v in prop::sample::select(SPEEDS.to_vec()), by_arc in any::<bool>(),
        pts in prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64), 2..10),
    ) {
        let pts = scaled(&g, &pts);
        let pilot = if by_arc { Pilot::arc(pts) } else { Pilot::vertices(pts) };
        // Same inputs, bit-identical outputs.
        let again = fly(g, v * g.cell, pilot.clone(), Disc { r: 0.0, strict: true }, 400, 0);
        let twice = fly(g, v * g.cell, pilot.clone(), Disc { r: 0.0, strict: true }, 400, 0);
        prop_assert_eq!(again.series, twice.series);
        check(g, v, pilot)?;
    }

    #[test]
    fn arbitrary_commands_never_beat_the_bound(
        g in grid(), v in prop::sample::select(SPEEDS.to_vec()),
        list in prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64, 1u32..6), 1..12),
    ) {
        let pts = scaled(&g, &list.iter().map(|&(x, y, _)| (x, y)).collect::<Vec<_>>());
        let holds = list.iter().map(|&(_, _, h)| h);
        check(g, v, Pilot::commands(pts.into_iter().zip(holds).collect()))?;
    }

    #[test]
    fn row_boundary_paths_never_beat_the_bound(
        g in grid(), v in prop::sample::select(SPEEDS.to_vec()), by_arc in any::<bool>(),
        wiggle in prop::option::of(0.0..0.3f64), exact in any::<bool>(),
    ) {
        let eps = match wiggle {
            Some(_) if exact => Some(wiggle_for_speed(g.cell, v * g.cell)),
            Some(e) => Some(e * g.cell),
            None => None,
        };
        let pts = row_boundaries(&g, eps);
        check(g, v, if by_arc { Pilot::arc(pts) } else { Pilot::vertices(pts) })?;
    }

    #[test]
    fn diagonal_paths_between_lattice_lines_never_beat_the_bound(
        g in grid(), v in prop::sample::select(SPEEDS.to_vec()), by_arc in any::<bool>(),
        offset in -0.2..0.2f64,
    ) {
        let pts = diagonals(&g, offset * g.cell);
        check(g, v, if by_arc { Pilot::arc(pts) } else { Pilot::vertices(pts) })?;
    }

    /// The family that comes closest: tours of every centre.
    #[test]
    fn centre_tours_never_beat_the_bound(
        g in grid(), v in prop::sample::select(SPEEDS.to_vec()), by_arc in any::<bool>(),
        shift in 0usize..64,
    ) {
        let mut pts = centre_tour(&g);
        let n = pts.len();
        pts.rotate_left(shift % n);
        check(g, v, if by_arc { Pilot::arc(pts) } else { Pilot::vertices(pts) })?;
    }
}

/// The bound is reached, and not undercut by rounding: centre tours at one
/// and at half a cell per tick measure exactly `N·c/V`, and hovering on
/// a single cell at 0.6 and 0.7 cells per tick (credits every 1.67 and
/// 1.43 ticks, the bound of a one-cell grid) measures the bound rounded
/// up. For each, the run is long enough that the proven statement is the
/// bound rounded up (`⌈windowed_bound⌉ = ⌈lower_bound⌉`).
#[test]
fn tight_tours_meet_the_bound_in_whole_ticks() {
    let tours = [(Grid::new(6, 4, 1.0), 1.0), (Grid::new(8, 8, 0.04), 0.5)];
    let hovers = [(Grid::new(1, 1, 1.0), 0.6), (Grid::new(1, 1, 0.05), 0.7)];
    for (g, v) in tours.into_iter().chain(hovers) {
        let pilot = if g.len() == 1 {
            Pilot::commands(vec![(g.centre(0), 1)])
        } else {
            Pilot::vertices(centre_tour(&g))
        };
        let speed = v * g.cell;
        let f = fly(
            g,
            speed,
            pilot,
            Disc {
                r: 0.0,
                strict: true,
            },
            TICKS,
            WARMUP,
        );
        let bound = lower_bound(g.len(), g.cell, &[speed]) * (1.0 - 2.0 * SLACK);
        let k = windows(WARMUP + 1, TICKS, f.dwell);
        let proven = windowed_bound(g.len(), g.cell, &[speed], k);
        assert_eq!(proven.ceil(), bound.ceil(), "{g:?} at {v}: {k} windows");
        assert_eq!(f.dwell as f64, bound.ceil(), "{g:?} at {v}");
    }
}
