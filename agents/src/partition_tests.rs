use super::*;
use proptest::prelude::*;

/// How many rectangles cover each cell.
fn cover_counts(grid: &Grid, rects: &[Rect]) -> Vec<u32> {
    let mut n = vec![0u32; grid.len()];
    for r in rects {
        for c in r.cells(grid) {
            n[c as usize] += 1;
        }
    }
    n
}

proptest! {
    #[test]
    fn decoding_is_an_exact_cover_with_m_parts(
        nx in 1u32..12, ny in 1u32..12, m in 1usize..12,
        seed in proptest::collection::vec(-0.5f64..2.5, 11),
    ) {
        let grid = Grid::new(nx, ny, 1.0);
        let rects = decode(&grid, &seed[..gene_count(m)], m);
        prop_assert_eq!(rects.len(), m);
        prop_assert!(cover_counts(&grid, &rects).iter().all(|&k| k == 1));
        for r in &rects {
            prop_assert!(r.x0 + r.w <= nx && r.y0 + r.h <= ny);
        }
        // With room to spare, no part is ever empty.
        if grid.len() >= 4 * m {
            prop_assert!(rects.iter().all(|r| !r.is_empty()));
        }
    }

    #[test]
    fn balanced_genes_give_near_equal_areas(m in 1usize..=12) {
        let grid = Grid::new(25, 25, 0.04);
        let rects = decode(&grid, &balanced_genes(&grid, m), m);
        let ideal = grid.len() as f64 / m as f64;
        for r in &rects {
            // One row or column of slack per cut level.
            prop_assert!((r.len() as f64 - ideal).abs() <= 25.0 * 4.0, "{r:?}");
        }
    }
}

#[test]
fn odd_count_gives_the_extra_uav_to_the_lower_left_part() {
    // 3 UAVs, first cut vertical at the middle: the left half holds two
    // parts (cut again), the right half one.
    let grid = Grid::new(10, 10, 1.0);
    let rects = decode(&grid, &[0.5, 1.5], 3);
    assert_eq!(
        rects[0],
        Rect {
            x0: 0,
            y0: 0,
            w: 5,
            h: 5
        }
    );
    assert_eq!(
        rects[1],
        Rect {
            x0: 0,
            y0: 5,
            w: 5,
            h: 5
        }
    );
    assert_eq!(
        rects[2],
        Rect {
            x0: 5,
            y0: 0,
            w: 5,
            h: 10
        }
    );
}

#[test]
fn cut_is_clamped_so_each_part_has_a_cell_per_uav() {
    // A line at the very edge would leave the right part empty.
    let grid = Grid::new(4, 1, 1.0);
    let rects = decode(&grid, &[0.99, 0.0, 0.0], 4);
    assert!(rects.iter().all(|r| r.len() == 1), "{rects:?}");
    // Orientation 1 is impossible in one row, so the cut turns vertical.
    let rects = decode(&grid, &[1.5], 2);
    assert_eq!(rects[0].w + rects[1].w, 4);
    assert!(rects.iter().all(|r| r.h == 1));
}

#[test]
fn too_many_uavs_yield_empty_parts_but_an_exact_cover() {
    let grid = Grid::new(1, 1, 1.0);
    let rects = decode(&grid, &[0.5, 0.5], 3);
    assert_eq!(rects.len(), 3);
    assert_eq!(rects.iter().filter(|r| !r.is_empty()).count(), 1);
    assert_eq!(cover_counts(&grid, &rects), vec![1]);
}

#[test]
fn nearest_centre_is_inside_and_closest() {
    let grid = Grid::new(10, 10, 1.0);
    let r = Rect {
        x0: 2,
        y0: 3,
        w: 3,
        h: 2,
    };
    assert_eq!(
        r.nearest_centre(&grid, Point::new(0.0, 0.0)),
        Some(grid.centre_of(2, 3))
    );
    assert_eq!(
        r.nearest_centre(&grid, Point::new(3.4, 4.2)),
        Some(grid.centre_of(3, 4))
    );
}

/// Whether halving cuts can give `k` UAVs a non-empty `w × h` part each,
/// by trying every cut: the oracle of [`Feasibility`].
fn brute_feasible(w: u32, h: u32, k: usize) -> bool {
    fn go(w: u32, h: u32, k: usize, memo: &mut HashMap<(u32, u32, usize), bool>) -> bool {
        if k == 1 {
            return w * h >= 1;
        }
        if let Some(&f) = memo.get(&(w, h, k)) {
            return f;
        }
        let (lo, hi) = halves(k);
        let f = (1..w).any(|c| go(c, h, lo, memo) && go(w - c, h, hi, memo))
            || (1..h).any(|c| go(w, c, lo, memo) && go(w, h - c, hi, memo));
        memo.insert((w, h, k), f);
        f
    }
    go(w, h, k, &mut HashMap::new())
}

proptest! {
    /// A part is empty only when the grid itself cannot be cut into `m`
    /// non-empty parts, whatever the genes: 3 × 39 cells with 15 UAVs
    /// gave empty parts before the cuts looked ahead.
    #[test]
    fn parts_are_empty_only_when_no_cuts_could_avoid_it(
        nx in 1u32..10, ny in 1u32..40, m in 1usize..16,
        genes in proptest::collection::vec(-0.5f64..2.5, 15),
    ) {
        let grid = Grid::new(nx, ny, 1.0);
        let rects = decode(&grid, &genes[..gene_count(m)], m);
        let empty = rects.iter().any(|r| r.is_empty());
        prop_assert_eq!(empty, !brute_feasible(nx, ny, m), "{:?}", rects);
        prop_assert_eq!(Feasibility::default().check(nx, ny, m), brute_feasible(nx, ny, m));
    }
}

/// The case found by random decodes: on 3 × 39 cells, 15 UAVs, a first
/// cut low in a tall grid left a 3 × 3 part for 8 UAVs (9 cells, but 8
/// need two halves of 4, i.e. two columns each). Every part is now
/// non-empty, for every first cut.
#[test]
fn a_narrow_tall_grid_gives_every_uav_a_part() {
    let grid = Grid::new(3, 39, 1.0);
    for i in 0..=200 {
        let mut genes = vec![1.5; gene_count(15)];
        genes[0] = 1.0 + i as f64 / 200.0;
        genes[1] = 1.0 + (i * 7 % 200) as f64 / 200.0;
        let rects = decode(&grid, &genes, 15);
        assert!(rects.iter().all(|r| !r.is_empty()), "{i}: {rects:?}");
    }
    assert!(!Feasibility::default().check(3, 3, 8));
    assert!(Feasibility::default().check(3, 39, 15));
}
