use super::*;
use crate::policy::sd::inside::TourFollower;
use proptest::prelude::*;

/// `max_c (age(c) + t_c)` of flying `lap` from `pos`, as the module doc
/// defines it (each cell at its first visit), walked cell by cell.
fn worst(grid: &Grid, lap: &[CellId], pos: Point, step: f64, per_unit: f64, ages: &[f64]) -> f64 {
    let fly = grid.centre(lap[0]).dist(pos) * per_unit;
    let mut seen = vec![];
    let mut worst = f64::NEG_INFINITY;
    for (j, &c) in lap.iter().enumerate() {
        if !seen.contains(&c) {
            seen.push(c);
            worst = worst.max(ages[c as usize] + fly + j as f64 * step);
        }
    }
    worst
}

proptest! {
    /// The chosen lap is a rotation of the tour in one direction, and no
    /// entry in either direction leaves a smaller worst age (every one
    /// tried by walking it).
    #[test]
    fn the_first_pass_starts_where_no_other_entry_leaves_less(
        nx in 1u32..9, ny in 1u32..9,
        x0 in 0u32..3, y0 in 0u32..3,
        ages in proptest::collection::vec(0.0f64..300.0, 144),
        at in (-0.2f64..1.2, -0.2f64..1.2),
        step in 0.5f64..3.0,
    ) {
        let grid = Grid::new(12, 12, 1.0);
        let rect = Rect { x0, y0, w: nx, h: ny };
        let tour = TourFollower::new(&grid, rect);
        let cells = tour.cells();
        let pos = Point::new(at.0 * 12.0, at.1 * 12.0);
        let per_unit = step; // a step is one cell, the cell is one unit
        let lap = order(&grid, cells, pos, step, per_unit, |c| ages[c as usize]);
        let n = cells.len();
        prop_assert_eq!(lap.len(), n);
        let rotations = |cs: &[CellId]| -> Vec<Vec<CellId>> {
            (0..n).map(|e| (0..n).map(|j| cs[(e + j) % n]).collect()).collect()
        };
        let mut reversed = cells.to_vec();
        reversed.reverse();
        let all: Vec<Vec<CellId>> = rotations(cells).into_iter().chain(rotations(&reversed)).collect();
        prop_assert!(all.contains(&lap), "not a lap of the tour: {:?}", lap);
        let got = worst(&grid, &lap, pos, step, per_unit, &ages);
        let best = all.iter().map(|l| worst(&grid, l, pos, step, per_unit, &ages)).fold(f64::INFINITY, f64::min);
        prop_assert!(got <= best + 1e-9, "chose {} where {} was possible", got, best);
    }
}

#[test]
fn the_first_pass_begins_at_the_oldest_end_and_flies_one_lap() {
    // A row of 8 cells whose ages fall from left to right, the UAV right of
    // the middle: the pass starts at the old left end, then walks right,
    // though the young right end is nearer.
    let grid = Grid::new(8, 1, 1.0);
    let rect = Rect {
        x0: 0,
        y0: 0,
        w: 8,
        h: 1,
    };
    let tour = TourFollower::new(&grid, rect);
    let ages = |c: CellId| 100.0 - 10.0 * c as f64;
    let lap = order(&grid, tour.cells(), Point::new(5.5, 0.5), 1.0, 1.0, ages);
    assert_eq!(&lap[..8], &[0, 1, 2, 3, 4, 5, 6, 7]);
    let mut s = Sweep::new(lap.clone());
    let mut pos = Point::new(5.5, 0.5);
    let mut seen = vec![];
    while let Some(p) = s.waypoint(&grid, pos) {
        seen.push(grid.cell_at(p));
        pos = p;
    }
    assert_eq!(seen, &lap[..8], "each cell once, in order, then done");
}

#[test]
fn a_rectangle_is_newly_taken_only_in_a_re_plan_to_one_not_settled() {
    let r = |x0| Rect {
        x0,
        y0: 0,
        w: 4,
        h: 4,
    };
    let tour = 4 * crate::policy::sd::restart::WAIT_PARTS; // a wait of 4 ticks
    let mut t = Taken::default();
    assert!(!t.fly(r(0), tour, 0, false), "the first plan");
    assert!(!t.fly(r(0), tour, 50, false));
    assert!(!t.fly(r(4), tour, 100, false), "a re-plan's new rectangle...");
    assert!(!t.fly(r(4), tour, 103, false), "...not past the wait yet");
    assert!(!t.fly(r(0), tour, 104, false), "back to the settled one: no pass");
    assert!(!t.fly(r(0), tour, 150, false));
    assert!(!t.fly(r(4), tour, 200, false));
    assert!(t.fly(r(4), tour, 204, false), "held for the wait: its pass");
    assert!(!t.fly(r(4), tour, 205, false), "once");
    assert!(!t.fly(r(0), tour, 300, false));
    assert!(t.fly(r(0), tour, 304, false), "the old one is new again");
    assert!(!t.fly(r(8), tour, 400, true), "a hand-over keeps the cycle");
    assert!(!t.fly(r(8), tour, 404, false));
    let small = Rect { w: 1, h: 1, ..r(8) };
    assert!(t.fly(small, 1, 500, false), "a wait of 0 ticks: at once");
}
