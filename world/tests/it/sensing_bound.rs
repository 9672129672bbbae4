//! No path beats the bound proven for its sensing rule.
//!
//! Adversarial paths (random polylines, arbitrary commands, row-boundary
//! paths with and without wiggles, 45° paths between diagonal lattice
//! lines, and exact tours of the cell centres) are flown through the real
//! [`surveil_world::World`] under each rule of `surveil_world::sensor`,
//! by one UAV or by three (each on its own random path, or on the same
//! closed path a third of it apart), with kinematic motion at 0.5, 0.6, 1
//! and 2 cells per tick on 4×4 to 8×8 grids. Every run's worst age after
//! the warm-up must meet what the rule's module proves for the `k`
//! windows of `W` ticks the run holds ([`windowed_bound`]): under `dwell`
//! `(N − m/k)·c·(1 − 2·SLACK)/ΣV`, under `tick` `N/m`, under `swept` the
//! area argument's `(N·A − m·πR²)/(2R·ΣV)`.
//!
//! Every counting argument holds for any set of cells, not only all of
//! them: `s` cells all kept at worst age `≤ W` need the bound of `s`
//! cells. Most random paths never see some cell, so the test checks every
//! `s`, taking the `s` cells with the lowest worst ages; that is what lets
//! a random loop come near the bound.
//!
//! Checked against another rule's bound, the same flights fail: the
//! dwell rule's centre tours at two cells a tick go below the tick rule's
//! `N/m`, a tick-rule UAV holding still sees its cell every tick, below
//! the dwell rule's `c/V` for one cell at half a cell a tick, and the
//! swept rule's row-boundary paths go below both (`disc_exploits.rs`
//! flies each of these on purpose).

use crate::support::{Pilot, centre_tour, diagonals, fly, row_boundaries, wiggle_for_speed};
use proptest::prelude::*;
use surveil_world::bound::{lower_bound, windowed_bound, windows};
use surveil_world::sensor::{SLACK, SensingRule};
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

fn rule() -> impl Strategy<Value = SensingRule> {
    prop::sample::select(SensingRule::ALL.to_vec())
}

fn uavs() -> impl Strategy<Value = usize> {
    prop::sample::select(vec![1usize, 3])
}

/// The rule whose bound a flight under `rule` is held to: its own.
fn bound_rule(rule: SensingRule) -> SensingRule {
    rule
}

/// Flies `pilots` under `rule` and checks the proven bound for every
/// subset size; returns the worst age.
fn check(
    rule: SensingRule,
    g: Grid,
    cells_per_tick: f64,
    pilots: Vec<Pilot>,
) -> Result<Tick, TestCaseError> {
    let v = cells_per_tick * g.cell;
    let speeds = vec![v; pilots.len()];
    let f = fly(rule, g, v, pilots, None, TICKS, WARMUP);
    let mut worst = f.cell_worst.clone();
    worst.sort_unstable();
    prop_assert_eq!(worst[worst.len() - 1], f.worst);
    let against = bound_rule(rule);
    for (i, &w) in worst.iter().enumerate() {
        let s = i + 1;
        let k = windows(WARMUP + 1, TICKS, w);
        let proven = windowed_bound(against, s, g.cell, &speeds, k);
        prop_assert!(
            w as f64 >= proven,
            "{rule}: {s} cells at worst age {w} < {proven} ({k} windows; bound {})",
            lower_bound(against, s, g.cell, &speeds)
        );
    }
    Ok(f.worst)
}

fn scaled(g: &Grid, pts: &[(f64, f64)]) -> Vec<Point> {
    pts.iter()
        .map(|&(x, y)| Point::new(x * g.width(), y * g.height()))
        .collect()
}

/// `uavs` pilots on the same closed path, evenly spaced along its points.
fn spaced(pts: Vec<Point>, uavs: usize, by_arc: bool) -> Vec<Pilot> {
    (0..uavs)
        .map(|k| {
            let mut p = pts.clone();
            p.rotate_left(k * pts.len() / uavs);
            if by_arc {
                Pilot::arc(p)
            } else {
                Pilot::vertices(p)
            }
        })
        .collect()
}

type Polyline = Vec<(f64, f64)>;

fn polylines() -> impl Strategy<Value = Vec<Polyline>> {
    prop::collection::vec(
        prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64), 2..10),
        3,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn random_polylines_never_beat_the_bound(
        rule in rule(), g in grid(), v in prop::sample::select(SPEEDS.to_vec()),
        by_arc in any::<bool>(), uavs in uavs(), paths in polylines(),
    ) {
        let pilots: Vec<Pilot> = paths[..uavs]
            .iter()
            .map(|pts| {
                let pts = scaled(&g, pts);
                if by_arc { Pilot::arc(pts) } else { Pilot::vertices(pts) }
            })
            .collect();
        // Same inputs, bit-identical outputs.
        let again = fly(rule, g, v * g.cell, pilots.clone(), None, 400, 0);
        let twice = fly(rule, g, v * g.cell, pilots.clone(), None, 400, 0);
        prop_assert_eq!(again.series, twice.series);
        check(rule, g, v, pilots)?;
    }

    #[test]
    fn arbitrary_commands_never_beat_the_bound(
        rule in rule(), g in grid(), v in prop::sample::select(SPEEDS.to_vec()), uavs in uavs(),
        list in prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64, 1u32..6), 1..12),
    ) {
        let pts = scaled(&g, &list.iter().map(|&(x, y, _)| (x, y)).collect::<Vec<_>>());
        let cmds: Vec<(Point, u32)> = pts.into_iter().zip(list.iter().map(|&(_, _, h)| h)).collect();
        let pilots = (0..uavs)
            .map(|k| {
                let mut c = cmds.clone();
                c.rotate_left(k * cmds.len() / uavs);
                Pilot::commands(c)
            })
            .collect();
        check(rule, g, v, pilots)?;
    }

    #[test]
    fn row_boundary_paths_never_beat_the_bound(
        rule in rule(), g in grid(), v in prop::sample::select(SPEEDS.to_vec()),
        by_arc in any::<bool>(), uavs in uavs(),
        wiggle in prop::option::of(0.0..0.3f64), exact in any::<bool>(),
    ) {
        let eps = match wiggle {
            Some(_) if exact => Some(wiggle_for_speed(g.cell, v * g.cell)),
            Some(e) => Some(e * g.cell),
            None => None,
        };
        check(rule, g, v, spaced(row_boundaries(&g, eps), uavs, by_arc))?;
    }

    #[test]
    fn diagonal_paths_between_lattice_lines_never_beat_the_bound(
        rule in rule(), g in grid(), v in prop::sample::select(SPEEDS.to_vec()),
        by_arc in any::<bool>(), uavs in uavs(), offset in -0.2..0.2f64,
    ) {
        check(rule, g, v, spaced(diagonals(&g, offset * g.cell), uavs, by_arc))?;
    }

    /// The family that comes closest: tours of every centre.
    #[test]
    fn centre_tours_never_beat_the_bound(
        rule in rule(), g in grid(), v in prop::sample::select(SPEEDS.to_vec()),
        by_arc in any::<bool>(), uavs in uavs(), shift in 0usize..64,
    ) {
        let mut pts = centre_tour(&g);
        let n = pts.len();
        pts.rotate_left(shift % n);
        check(rule, g, v, spaced(pts, uavs, by_arc))?;
    }
}

/// The bounds are reached, and not undercut by rounding. Under the dwell
/// rule: centre tours at one and at half a cell per tick measure exactly
/// `N·c/V`, and hovering on a single cell at 0.6 and 0.7 cells per tick
/// (credits every 1.67 and 1.43 ticks, the bound of a one-cell grid)
/// measures the bound rounded up; the run is long enough that the proven
/// statement is the bound rounded up (`⌈windowed_bound⌉ =
/// ⌈lower_bound⌉`). Under the tick rule, a centre tour at one cell a tick
/// measures exactly `N`, and three UAVs a third of a tour apart `N/3`.
#[test]
fn tight_tours_meet_the_bound_in_whole_ticks() {
    let tours = [(Grid::new(6, 4, 1.0), 1.0), (Grid::new(8, 8, 0.04), 0.5)];
    let hovers = [(Grid::new(1, 1, 1.0), 0.6), (Grid::new(1, 1, 0.05), 0.7)];
    let dwell = SensingRule::Dwell;
    for (g, v) in tours.into_iter().chain(hovers) {
        let pilot = if g.len() == 1 {
            Pilot::commands(vec![(g.centre(0), 1)])
        } else {
            Pilot::vertices(centre_tour(&g))
        };
        let speed = v * g.cell;
        let f = fly(dwell, g, speed, vec![pilot], None, TICKS, WARMUP);
        let bound = lower_bound(dwell, g.len(), g.cell, &[speed]) * (1.0 - 2.0 * SLACK);
        let k = windows(WARMUP + 1, TICKS, f.worst);
        let proven = windowed_bound(dwell, g.len(), g.cell, &[speed], k);
        assert_eq!(proven.ceil(), bound.ceil(), "{g:?} at {v}: {k} windows");
        assert_eq!(f.worst as f64, bound.ceil(), "{g:?} at {v}");
    }
    let g = Grid::new(6, 4, 0.04);
    for uavs in [1, 3] {
        let pilots = spaced(centre_tour(&g), uavs, false);
        let f = fly(SensingRule::Tick, g, g.cell, pilots, None, TICKS, WARMUP);
        let speeds = vec![g.cell; uavs];
        let bound = lower_bound(SensingRule::Tick, g.len(), g.cell, &speeds);
        assert_eq!(f.worst as f64, bound, "{uavs} UAVs");
    }
}
