//! Tests of the dwell rule.

use super::*;
use crate::age_map::Tick;
use crate::geometry::Pose;
use crate::motion::Motion;
use crate::motion::kinematic::Kinematic;
use proptest::prelude::*;

/// Flies a kinematic UAV of speed `v` from `start` toward `targets[t]` in
/// tick `t`; returns its credits as `(cell, credited tick)` in order.
fn credits(grid: &Grid, v: f64, start: Point, targets: &[Point]) -> Vec<(CellId, Tick)> {
    let mut m = Kinematic::new(
        Pose {
            pos: start,
            heading: 0.0,
        },
        v,
    );
    let mut sensor = DwellSensor::new(grid, v, start);
    let (mut path, mut sweep, mut out) = (vec![], Credits::default(), vec![]);
    for (t, &target) in targets.iter().enumerate() {
        path.clear();
        m.advance(target, &mut path);
        sensor.sense(grid, &path, &mut sweep);
        out.extend(sweep.passed.iter().map(|&c| (c, t as Tick)));
        out.extend(sweep.end.iter().map(|&c| (c, t as Tick + 1)));
    }
    out
}

/// Centre to centre along a row at one cell per tick: cell `k` is
/// reached at tick `k` and left at `k + ½`, so it is credited at tick `k`,
/// which is what the old disc rule gave it (under the UAV at the end of
/// tick `k − 1 → k`, passed during `k → k + 1`). The cell side 0.04 is
/// the Fig. 8 setting, where the crossing instants are not exact in
/// binary: the pass dwells `c/V` only up to rounding.
#[test]
fn centre_to_centre_row_sweep_credits_as_the_old_rule() {
    for c in [1.0, 0.04, 0.05] {
        let g = Grid::new(12, 3, c);
        let targets: Vec<Point> = (1..12).map(|k| g.centre_of(k, 1)).collect();
        let got = credits(&g, c, g.centre_of(0, 1), &targets);
        let want: Vec<(CellId, Tick)> = (1..11).map(|k| (g.id(k, 1), k as Tick)).collect();
        assert_eq!(got, want, "cell side {c}");
    }
}

/// A chord across a cell's corner (0.28 long in a cell of 1) credits
/// nothing there, though the old disc rule saw every cell whose centre
/// lay within ½ of it; the same UAV flying through the centre does.
#[test]
fn corner_cutting_chord_shorter_than_a_cell_credits_nothing() {
    let g = Grid::new(3, 3, 1.0);
    let corner = g.id(1, 1);
    let chord = credits(
        &g,
        1.0,
        Point::new(0.7, 1.5),
        &[Point::new(1.5, 0.7), Point::new(1.5, 0.7)],
    );
    assert!(chord.iter().all(|&(c, _)| c != corner), "{chord:?}");
    assert!(!chord.is_empty(), "hovering at the end credits its cell");
    let through = credits(
        &g,
        1.0,
        Point::new(0.5, 1.5),
        &[Point::new(1.5, 1.5), Point::new(2.5, 1.5)],
    );
    assert_eq!(through, vec![(corner, 1)]);
}

/// Hovering at `V = 0.4` cells per tick: a credit every `c/V = 2.5`
/// ticks, at instants 2.5, 5, 7.5, 10; those on a tick's end count for
/// the next tick.
#[test]
fn hovering_credits_every_dwell_time() {
    let g = Grid::new(3, 3, 1.0);
    let here = g.centre_of(1, 1);
    let got = credits(&g, 0.4, here, &[here; 10]);
    let c = g.id(1, 1);
    assert_eq!(got, vec![(c, 2), (c, 5), (c, 7), (c, 10)]);
}

/// Shuttles across `x = 1` between `x = 0.9` and `x = 1.1` for five
/// ticks, a leg every `step` ticks, at `V = 2` (a credit needs ½ tick):
/// each visit lasts `step` (half of one leg and half of the next).
fn shuttle(step: f64) -> Vec<(CellId, Tick)> {
    let g = Grid::new(2, 1, 1.0);
    let x = |right: bool| Point::new(if right { 1.1 } else { 0.9 }, 0.5);
    let mut s = DwellSensor::new(&g, 2.0, x(false));
    let (mut sweep, mut out) = (Credits::default(), vec![]);
    let (mut turn, mut right) = (step, false);
    for t in 0..5 {
        let start = t as f64;
        // Where the UAV is at `start`, between the last turn and the next.
        let k = 1.0 - (turn - start) / step;
        let here = lerp(x(right), x(!right), k);
        let mut path = vec![TimedPoint::new(0.0, here)];
        while turn <= start + 1.0 {
            right = !right;
            path.push(TimedPoint::new(turn - start, x(right)));
            turn += step;
        }
        let k = 1.0 - (turn - start - 1.0) / step;
        path.push(TimedPoint::new(1.0, lerp(x(right), x(!right), k)));
        s.sense(&g, &path, &mut sweep);
        out.extend(sweep.passed.iter().map(|&c| (c, t)));
        out.extend(sweep.end.iter().map(|&c| (c, t + 1)));
    }
    out
}

/// Visits of 0.2 tick never add up to a credit, though each cell holds
/// the UAV for half of five ticks; visits of 0.6 tick each earn one.
#[test]
fn leaving_the_square_resets_the_dwell() {
    assert_eq!(shuttle(0.2), vec![]);
    let long = shuttle(0.6);
    assert!(long.len() >= 6, "{long:?}");
}

/// A path exactly on the boundary between rows 0 and 1 is in row 1 (the
/// floor convention), so it sees row 1 only. It crosses one cell per tick
/// from edge to edge, so each credit falls on a tick's end.
#[test]
fn a_path_along_a_shared_edge_is_in_the_square_above() {
    let g = Grid::new(4, 2, 1.0);
    let targets: Vec<Point> = (1..=4).map(|k| Point::new(k as f64, 1.0)).collect();
    let got = credits(&g, 1.0, Point::new(0.0, 1.0), &targets);
    let want: Vec<(CellId, Tick)> = (0..4).map(|k| (g.id(k, 1), k as Tick + 1)).collect();
    assert_eq!(got, want);
}

proptest! {
    /// The pieces of any segment follow each other in time from its
    /// start to its end, and each lies in one square: the one under the
    /// points a quarter and three quarters along it.
    #[test]
    fn pieces_partition_a_segment_into_squares(
        x0 in -1.0..5.0f64, y0 in -1.0..4.0f64, x1 in -1.0..5.0f64, y1 in -1.0..4.0f64,
        t0 in 0.0..0.5f64, dt in 0.0..0.5f64,
    ) {
        let g = Grid::new(4, 3, 1.0);
        let (a, b) = (TimedPoint::new(t0, Point::new(x0, y0)), TimedPoint::new(t0 + dt, Point::new(x1, y1)));
        let mut got = vec![];
        pieces(&g, a, b, &mut vec![], |c, s, e| got.push((c, s, e)));
        if dt == 0.0 {
            prop_assert!(got.is_empty());
            return Ok(());
        }
        prop_assert_eq!(got[0].1, a.at);
        prop_assert_eq!(got[got.len() - 1].2, b.at);
        for w in got.windows(2) {
            prop_assert_eq!(w[0].2, w[1].1);
        }
        for &(c, s, e) in &got {
            prop_assert!(e > s);
            let f = |q: f64| lerp(a.pos, b.pos, (s + q * (e - s) - a.at) / (b.at - a.at));
            if (e - s) / dt > 1e-9 {
                prop_assert_eq!(g.square_at(f(0.25)), c);
                prop_assert_eq!(g.square_at(f(0.75)), c);
            }
        }
    }
}

/// Reaching a centre makes the cell's credit certain (and so the agent
/// is told at once, as the old footprint did); the clipped corner of the
/// chord test never is.
#[test]
fn a_reached_centre_is_committed_and_a_clipped_corner_is_not() {
    let g = Grid::new(3, 3, 1.0);
    let mut s = DwellSensor::new(&g, 1.0, g.centre_of(0, 1));
    let mut sweep = Credits::default();
    let path = [
        TimedPoint::new(0.0, g.centre_of(0, 1)),
        TimedPoint::new(1.0, g.centre_of(1, 1)),
    ];
    s.sense(&g, &path, &mut sweep);
    assert_eq!(s.committed(&g, g.centre_of(1, 1)), Some(g.id(1, 1)));
    let (a, b) = (Point::new(0.7, 1.5), Point::new(1.5, 0.7));
    let mut s = DwellSensor::new(&g, 1.0, a);
    for k in 1..=8 {
        let p = lerp(a, b, k as f64 / 8.0);
        let q = lerp(a, b, (k - 1) as f64 / 8.0);
        s.sense(
            &g,
            &[TimedPoint::new(0.0, q), TimedPoint::new(1.0, p)],
            &mut sweep,
        );
        assert_ne!(s.committed(&g, p), Some(g.id(1, 1)), "at {p:?}");
    }
}

proptest! {
    /// A committed cell is credited before the UAV leaves it, whatever
    /// it is commanded to do next (kinematic, so never faster than `V`).
    #[test]
    fn a_committed_cell_is_always_credited(
        v in prop::sample::select(vec![0.3, 0.5, 0.6, 1.0, 2.0]),
        start in (0.0..4.0f64, 0.0..4.0f64),
        targets in prop::collection::vec((0.0..4.0f64, 0.0..4.0f64), 1..60),
    ) {
        let g = Grid::new(4, 4, 1.0);
        let start = Point::new(start.0, start.1);
        let mut m = Kinematic::new(Pose { pos: start, heading: 0.0 }, v);
        let mut s = DwellSensor::new(&g, v, start);
        let (mut path, mut sweep) = (vec![], Credits::default());
        let mut promised: Option<CellId> = None;
        for &(x, y) in &targets {
            path.clear();
            m.advance(Point::new(x, y), &mut path);
            s.sense(&g, &path, &mut sweep);
            if let Some(c) = promised {
                if sweep.passed.contains(&c) || sweep.end.contains(&c) {
                    promised = None;
                } else {
                    prop_assert_eq!(s.cell(), Some(c), "left a committed cell uncredited");
                }
            }
            promised = promised.or(s.committed(&g, m.pose().pos));
        }
    }
}
