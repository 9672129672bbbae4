//! The age map: for every cell, the tick at which it was last seen.
//!
//! Storing the last-seen tick rather than the age makes ageing free (age is
//! `now - last_seen`) and merging two maps an element-wise max, which is
//! commutative, associative and idempotent: the order in which an agent
//! hears of sightings can never change its map.
//!
//! **Representation: 4 bytes a cell, plus an index.** A cell holds
//! `last_seen - base` as a `u32`, where `base` is the oldest tick the map
//! was created with (`-max initial age`, or 0): every tick the map can hold
//! is then `≥ base`, and a sighting older than `base` changes nothing (no
//! cell is older than it). The stored value overflows only past
//! `base + u32::MAX`: a run of `ticks` ticks from initial ages of at most
//! `max` needs `max + ticks ≤ u32::MAX` (4.29·10⁹), which the scenario
//! check enforces (runs are capped at 10⁸ ticks and `ages.max` at
//! `u32::MAX − ticks`); a sighting beyond the range panics instead of
//! wrapping. Above the cells sits a [`Pyramid`] of block minima (≈ 0.08
//! bytes a cell) kept up to date on every sighting, and the sum of the
//! stored values: the max age is a read of the pyramid's root and the mean
//! age one division, instead of a pass over every cell each tick.

use crate::grid::{CellId, Grid};
use crate::pyramid::Pyramid;
use serde::{Deserialize, Serialize};

/// A tick count. Signed so that a cell can start with a positive age
/// (`last_seen = -initial_age` at tick 0).
pub type Tick = i64;

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(from = "Stored", into = "Stored")]
pub struct AgeMap {
    nx: u32,
    ny: u32,
    /// The tick stored as 0; no cell is ever older.
    base: Tick,
    /// `last_seen - base` per cell, row-major.
    seen: Vec<u32>,
    /// Block minima of `seen`.
    pyramid: Pyramid,
    /// Sum of `seen`, for the mean age.
    sum: u64,
    /// Every raise of a cell, `(cell, new last-seen tick)`, while kept
    /// ([`AgeMap::keep_journal`]): how a trace follows an agent's belief.
    journal: Option<Vec<(CellId, Tick)>>,
}

/// What a map serialises to: the pyramid and the sum are derived.
#[derive(Clone, Serialize, Deserialize)]
struct Stored {
    nx: u32,
    ny: u32,
    base: Tick,
    seen: Vec<u32>,
}

impl From<Stored> for AgeMap {
    fn from(s: Stored) -> Self {
        Self::from_parts(s.nx, s.ny, s.base, s.seen)
    }
}

impl From<AgeMap> for Stored {
    fn from(m: AgeMap) -> Self {
        Stored {
            nx: m.nx,
            ny: m.ny,
            base: m.base,
            seen: m.seen,
        }
    }
}

/// Maps are equal when every cell was last seen at the same tick, whatever
/// their bases.
impl PartialEq for AgeMap {
    fn eq(&self, other: &Self) -> bool {
        (self.nx, self.ny) == (other.nx, other.ny)
            && self
                .seen
                .iter()
                .zip(&other.seen)
                .all(|(&a, &b)| self.base + a as Tick == other.base + b as Tick)
    }
}

impl Eq for AgeMap {}

impl AgeMap {
    fn from_parts(nx: u32, ny: u32, base: Tick, seen: Vec<u32>) -> Self {
        let pyramid = Pyramid::build(nx, ny, &seen);
        let sum = seen.iter().map(|&s| s as u64).sum();
        Self {
            nx,
            ny,
            base,
            seen,
            pyramid,
            sum,
            journal: None,
        }
    }

    /// Every cell of `grid` last seen at tick `seen`.
    pub fn uniform_on(grid: &Grid, seen: Tick) -> Self {
        Self::from_parts(grid.nx, grid.ny, seen, vec![0; grid.len()])
    }

    /// From explicit last-seen ticks of the cells of `grid`, row-major.
    ///
    /// # Panics
    /// If the ticks span more than `u32::MAX`, or do not fit the grid.
    pub fn on_grid(grid: &Grid, last_seen: Vec<Tick>) -> Self {
        assert_eq!(last_seen.len(), grid.len(), "map does not fit the grid");
        Self::shaped(grid.nx, grid.ny, last_seen)
    }

    fn shaped(nx: u32, ny: u32, last_seen: Vec<Tick>) -> Self {
        let base = last_seen.iter().copied().min().unwrap_or(0);
        let seen = last_seen
            .iter()
            .map(|&s| {
                u32::try_from(s - base).unwrap_or_else(|_| {
                    panic!("last-seen ticks {base} and {s} are more than u32::MAX apart")
                })
            })
            .collect();
        Self::from_parts(nx, ny, base, seen)
    }

    /// Every cell last seen at tick `seen` (0 gives all ages zero at tick
    /// 0), laid out as one row: for tests and policies that do not search
    /// by area; the world and agents use grid-shaped maps.
    pub fn uniform(cells: usize, seen: Tick) -> Self {
        Self::from_parts(cells as u32, 1, seen, vec![0; cells])
    }

    /// From explicit last-seen ticks, laid out as one row (see
    /// [`AgeMap::uniform`]; [`AgeMap::on_grid`] gives the grid's shape).
    pub fn from_last_seen(last_seen: Vec<Tick>) -> Self {
        let n = last_seen.len() as u32;
        Self::shaped(n, 1, last_seen)
    }

    /// All ages zero at tick 0, in the grid's shape.
    pub fn for_grid(grid: &Grid) -> Self {
        Self::uniform_on(grid, 0)
    }

    /// Bytes a map of a `nx × ny` grid takes: its cells and its index.
    pub fn bytes_for(nx: u32, ny: u32) -> u64 {
        nx as u64 * ny as u64 * 4 + Pyramid::bytes_for(nx, ny)
    }

    pub fn len(&self) -> usize {
        self.seen.len()
    }

    pub fn is_empty(&self) -> bool {
        self.seen.is_empty()
    }

    /// Columns and rows the pyramid was built for.
    pub fn shape(&self) -> (u32, u32) {
        (self.nx, self.ny)
    }

    /// Whether the map is laid out as `grid`'s cells (so that its pyramid's
    /// blocks are squares of the grid).
    pub fn fits(&self, grid: &Grid) -> bool {
        self.shape() == (grid.nx, grid.ny)
    }

    /// The tick a stored 0 stands for.
    pub fn base(&self) -> Tick {
        self.base
    }

    /// Stored values `last_seen - base`, row-major.
    pub fn stored(&self) -> &[u32] {
        &self.seen
    }

    pub fn pyramid(&self) -> &Pyramid {
        &self.pyramid
    }

    pub fn last_seen(&self, cell: CellId) -> Tick {
        self.base + self.seen[cell as usize] as Tick
    }

    /// Every cell's last-seen tick, in id order.
    pub fn last_seen_iter(&self) -> impl ExactSizeIterator<Item = Tick> + '_ {
        let base = self.base;
        self.seen.iter().map(move |&s| base + s as Tick)
    }

    /// Every cell's last-seen tick, copied out (for callers written
    /// against the old `i64` storage; [`AgeMap::last_seen_iter`] does not
    /// allocate).
    pub fn as_slice(&self) -> Vec<Tick> {
        self.last_seen_iter().collect()
    }

    /// Age of `cell` at tick `now`.
    pub fn age(&self, cell: CellId, now: Tick) -> Tick {
        now - self.last_seen(cell)
    }

    /// Records a sighting; an older sighting never overwrites a newer one.
    ///
    /// # Panics
    /// If `at` is more than `u32::MAX` ticks after the map's base (see the
    /// module docs: the scenario check keeps runs inside the range).
    pub fn see(&mut self, cell: CellId, at: Tick) {
        let slot = &mut self.seen[cell as usize];
        let rel = at - self.base;
        if rel <= *slot as Tick {
            return;
        }
        let rel = u32::try_from(rel).unwrap_or_else(|_| {
            panic!(
                "tick {at} is beyond the age map's range (base {} + u32::MAX)",
                self.base
            )
        });
        let old = std::mem::replace(slot, rel);
        self.sum += (rel - old) as u64;
        let (ix, iy) = (cell % self.nx, cell / self.nx);
        self.pyramid.raised(self.nx, &self.seen, ix, iy, old);
        if let Some(j) = &mut self.journal {
            j.push((cell, at));
        }
    }

    /// From now on, keeps every raise of a cell until it is taken
    /// ([`AgeMap::take_journal`]). Costs nothing until asked.
    pub fn keep_journal(&mut self) {
        self.journal.get_or_insert_with(Vec::new);
    }

    /// Moves the raises kept since the last call into `out`, in the order
    /// they happened (nothing when no journal is kept).
    pub fn take_journal(&mut self, out: &mut Vec<(CellId, Tick)>) {
        if let Some(j) = &mut self.journal {
            out.append(j);
        }
    }

    /// Element-wise max with another map of the same grid.
    pub fn merge(&mut self, other: &AgeMap) {
        assert_eq!(self.len(), other.len(), "merging maps of different grids");
        for (c, &b) in other.seen.iter().enumerate() {
            let at = other.base + b as Tick;
            let slot = &mut self.seen[c];
            let rel = at - self.base;
            if rel > *slot as Tick {
                *slot = u32::try_from(rel).expect("merged tick beyond the age map's range");
                if let Some(j) = &mut self.journal {
                    j.push((c as CellId, at));
                }
            }
        }
        self.sum = self.seen.iter().map(|&s| s as u64).sum();
        self.pyramid.rebuild(self.nx, &self.seen);
    }

    /// Last-seen tick of the oldest cell (`None` for an empty map).
    pub fn oldest(&self) -> Option<Tick> {
        (!self.is_empty()).then(|| self.base + self.pyramid.root() as Tick)
    }

    /// Largest age over all cells at `now`: one read of the pyramid's root.
    pub fn max_age(&self, now: Tick) -> Tick {
        now - self.oldest().unwrap_or(now)
    }

    /// Mean age over all cells at `now`, from the running sum: exactly the
    /// integer sum of every cell's age, divided once.
    pub fn mean_age(&self, now: Tick) -> f64 {
        if self.seen.is_empty() {
            return 0.0;
        }
        let n = self.seen.len() as i128;
        let sum = n * (now - self.base) as i128 - self.sum as i128;
        sum as f64 / self.seen.len() as f64
    }
}

#[cfg(test)]
mod tests;
