//! How a trial's cells start: the recipe a scenario's `[ages]` table
//! gives, turned into an [`AgeMap`] only where a map is needed (the world
//! and each agent build their own from it), so a trial's setup carries a
//! few bytes instead of one map per UAV.

use crate::age_map::AgeMap;
use crate::grid::Grid;
use crate::rng::{Purpose, below, stream};
use serde::{Deserialize, Serialize};

/// The initial ages of a trial's cells.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialAges {
    /// Every cell age 0 at tick 0 (the paper's setting).
    #[default]
    Zero,
    /// Every cell a uniformly random whole age in `0..=max`, drawn from the
    /// trial's `InitialAges` stream.
    Random { max: u32 },
}

impl InitialAges {
    /// The map of trial `trial` of a scenario seeded `seed`.
    pub fn map(&self, grid: &Grid, seed: u64, trial: u64) -> AgeMap {
        match *self {
            InitialAges::Zero => AgeMap::for_grid(grid),
            InitialAges::Random { max } => {
                let mut rng = stream(seed, trial, 0, Purpose::InitialAges);
                let n = max as u64 + 1;
                AgeMap::on_grid(
                    grid,
                    (0..grid.len())
                        .map(|_| -(below(&mut rng, n) as i64))
                        .collect(),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_ages_are_reproducible_and_bounded() {
        let g = Grid::new(6, 4, 1.0);
        let r = InitialAges::Random { max: 9 };
        let a = r.map(&g, 3, 1);
        assert_eq!(a, r.map(&g, 3, 1));
        assert_ne!(a, r.map(&g, 3, 2));
        assert!((0..24).all(|c| (0..=9).contains(&a.age(c, 0))));
        assert_eq!(InitialAges::Zero.map(&g, 3, 1).max_age(0), 0);
    }
}
