//! The age map: for every cell, the tick at which it was last seen.
//!
//! Storing the last-seen tick rather than the age makes ageing free (age is
//! `now - last_seen`) and merging two maps an element-wise max, which is
//! commutative, associative and idempotent: the order in which an agent
//! hears of sightings can never change its map.

use crate::grid::{CellId, Grid};
use serde::{Deserialize, Serialize};

/// A tick count. Signed so that a cell can start with a positive age
/// (`last_seen = -initial_age` at tick 0).
pub type Tick = i64;

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct AgeMap {
    last_seen: Vec<Tick>,
}

impl AgeMap {
    /// Every cell last seen at tick `seen` (0 gives all ages zero at tick 0).
    pub fn uniform(cells: usize, seen: Tick) -> Self {
        Self {
            last_seen: vec![seen; cells],
        }
    }

    /// From explicit last-seen ticks.
    pub fn from_last_seen(last_seen: Vec<Tick>) -> Self {
        Self { last_seen }
    }

    pub fn for_grid(grid: &Grid) -> Self {
        Self::uniform(grid.len(), 0)
    }

    pub fn len(&self) -> usize {
        self.last_seen.len()
    }

    pub fn is_empty(&self) -> bool {
        self.last_seen.is_empty()
    }

    pub fn last_seen(&self, cell: CellId) -> Tick {
        self.last_seen[cell as usize]
    }

    pub fn as_slice(&self) -> &[Tick] {
        &self.last_seen
    }

    /// Age of `cell` at tick `now`.
    pub fn age(&self, cell: CellId, now: Tick) -> Tick {
        now - self.last_seen[cell as usize]
    }

    /// Records a sighting; an older sighting never overwrites a newer one.
    pub fn see(&mut self, cell: CellId, at: Tick) {
        let slot = &mut self.last_seen[cell as usize];
        if at > *slot {
            *slot = at;
        }
    }

    /// Element-wise max with another map of the same grid.
    pub fn merge(&mut self, other: &AgeMap) {
        assert_eq!(self.len(), other.len(), "merging maps of different grids");
        for (a, b) in self.last_seen.iter_mut().zip(&other.last_seen) {
            if *b > *a {
                *a = *b;
            }
        }
    }

    /// Largest age over all cells at `now`.
    pub fn max_age(&self, now: Tick) -> Tick {
        now - self.last_seen.iter().copied().min().unwrap_or(now)
    }

    /// Mean age over all cells at `now`.
    pub fn mean_age(&self, now: Tick) -> f64 {
        if self.last_seen.is_empty() {
            return 0.0;
        }
        let sum: i128 = self.last_seen.iter().map(|&s| (now - s) as i128).sum();
        sum as f64 / self.last_seen.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn map_strategy() -> impl Strategy<Value = AgeMap> {
        proptest::collection::vec(-50i64..50, 16).prop_map(AgeMap::from_last_seen)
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
                m.see(cell, now - 3); // maybe stale
                prop_assert!(m.last_seen(cell) >= newest);
                m.see(cell, now);
                prop_assert_eq!(m.age(cell, now), 0);
            }
        }
    }

    #[test]
    fn initial_ages_come_from_negative_last_seen() {
        let m = AgeMap::uniform(4, -10);
        assert_eq!(m.max_age(0), 10);
        assert_eq!(m.mean_age(5), 15.0);
    }
}
