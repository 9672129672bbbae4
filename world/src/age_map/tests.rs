use super::*;
use proptest::prelude::*;

fn map_strategy() -> impl Strategy<Value = AgeMap> {
    proptest::collection::vec(-50i64..50, 16).prop_map(AgeMap::from_last_seen)
}

/// The max and mean age by a pass over every cell, as they were computed
/// before the running index existed.
fn brute_max_mean(m: &AgeMap, now: Tick) -> (Tick, f64) {
    let max = now - m.last_seen_iter().min().unwrap_or(now);
    let sum: i128 = m.last_seen_iter().map(|s| (now - s) as i128).sum();
    (max, sum as f64 / m.len().max(1) as f64)
}

proptest! {
    #[test]
    fn merge_is_commutative(a in map_strategy(), b in map_strategy()) {
        let mut ab = a.clone();
        ab.merge(&b);
        let mut ba = b.clone();
        ba.merge(&a);
        prop_assert_eq!(ab, ba);
    }

    #[test]
    fn merge_is_idempotent(a in map_strategy(), b in map_strategy()) {
        let mut once = a.clone();
        once.merge(&b);
        let mut twice = once.clone();
        twice.merge(&b);
        prop_assert_eq!(&once, &twice);
        let mut self_merge = once.clone();
        self_merge.merge(&once);
        prop_assert_eq!(once, self_merge);
    }

    /// Between sightings a cell's age grows by exactly one per tick, and
    /// a late-arriving older sighting never makes a cell younger than
    /// its newest sighting says.
    #[test]
    fn ages_never_decrease_between_sightings(
        events in proptest::collection::vec((0u32..16, 0i64..5), 1..60)
    ) {
        let mut m = AgeMap::uniform(16, 0);
        let mut now = 0;
        for (cell, dt) in events {
            let before: Vec<Tick> = (0..16).map(|c| m.age(c, now)).collect();
            now += dt;
            for c in 0..16 {
                prop_assert_eq!(m.age(c, now), before[c as usize] + dt);
            }
            let newest = m.last_seen(cell);
            m.see(cell, now - 3); // maybe stale, maybe before the base
            prop_assert!(m.last_seen(cell) >= newest);
            m.see(cell, now);
            prop_assert_eq!(m.age(cell, now), 0);
        }
    }

    /// The running max (pyramid root) and mean (running sum) equal a full
    /// pass after any mix of sightings and merges, on 2-D grids whose
    /// blocks are cut by the edges.
    #[test]
    fn running_max_and_mean_equal_a_full_pass(
        nx in 1u32..40, ny in 1u32..40,
        initial in proptest::collection::vec(-1000i64..0, 1600),
        events in proptest::collection::vec((0u32..1600, 0i64..30, any::<bool>()), 1..120),
    ) {
        let grid = Grid::new(nx, ny, 1.0);
        let n = grid.len();
        let mut m = AgeMap::on_grid(&grid, initial[..n].to_vec());
        let mut other = AgeMap::for_grid(&grid);
        let mut now = 0;
        for (cell, dt, merge) in events {
            now += dt;
            let c = cell % n as u32;
            if merge {
                other.see(c, now);
                m.merge(&other);
            } else {
                m.see(c, now);
            }
            let (max, mean) = brute_max_mean(&m, now);
            prop_assert_eq!(m.max_age(now), max);
            prop_assert_eq!(m.mean_age(now), mean);
            let fresh = AgeMap::on_grid(&grid, m.last_seen_iter().collect());
            for (l, f) in m.pyramid().levels().iter().zip(fresh.pyramid().levels()) {
                let lift = |v: u32| m.base() + v as Tick;
                let lift_f = |v: u32| fresh.base() + v as Tick;
                prop_assert!(l.min.iter().zip(&f.min).all(|(&a, &b)| lift(a) == lift_f(b)));
            }
        }
    }
}

#[test]
fn initial_ages_come_from_negative_last_seen() {
    let m = AgeMap::uniform(4, -10);
    assert_eq!(m.max_age(0), 10);
    assert_eq!(m.mean_age(5), 15.0);
}

/// The largest initial age a `u32` allows, then a sighting at the last tick
/// the range holds: every age stays exact. One tick further is refused
/// rather than wrapped.
#[test]
fn the_range_is_exact_to_its_end_and_refuses_beyond() {
    let grid = Grid::new(3, 1, 1.0);
    let max = u32::MAX as Tick;
    let mut m = AgeMap::uniform_on(&grid, -max);
    assert_eq!(m.max_age(0), max);
    m.see(1, 0);
    assert_eq!(m.age(1, 0), 0);
    assert_eq!(m.age(0, 0), max);
    assert_eq!(m.mean_age(0), (2.0 * max as f64) / 3.0);
    let last = std::panic::catch_unwind(move || {
        m.see(2, 1);
    });
    assert!(last.is_err(), "a tick past base + u32::MAX must not wrap");
}

#[test]
fn sightings_before_the_base_change_nothing() {
    let grid = Grid::new(2, 2, 1.0);
    let mut m = AgeMap::for_grid(&grid);
    m.see(3, -5);
    assert_eq!(m, AgeMap::for_grid(&grid));
}

#[test]
fn serialises_without_its_index_and_rebuilds_it() {
    let grid = Grid::new(9, 5, 1.0);
    let mut m = AgeMap::on_grid(&grid, (0..45).map(|k| -(k % 7)).collect());
    m.see(12, 40);
    let json = serde_json::to_string(&m).unwrap();
    assert!(!json.contains("pyramid"), "{json}");
    let back: AgeMap = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.max_age(50), m.max_age(50));
    assert_eq!(back.mean_age(50), m.mean_age(50));
}

/// 4 bytes a cell and a small index: what the memory estimate counts.
#[test]
fn a_cell_costs_four_bytes_and_a_fraction() {
    let grid = Grid::new(1000, 1000, 1.0);
    let m = AgeMap::for_grid(&grid);
    let per_cell = (m.stored().len() as u64 * 4 + m.pyramid().bytes()) as f64 / 1e6;
    assert!(per_cell < 4.1, "{per_cell} bytes a cell");
}
