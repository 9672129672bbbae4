//! What a run measures.
//!
//! **Max age at tick t** is the largest age any cell has just before the
//! instant `t`, counting every sighting strictly before it, in whole ticks
//! rounded up: a sighting at instant `τ` counts for tick `⌊τ⌋`
//! ([`crate::sensor`]), so the world takes it after the credits of tick
//! `t − 1` and before those falling exactly on `t`. A cell seen again
//! after exactly `N` ticks counts as age `N`, and a UAV that senses one new
//! cell per tick over a cycle of `N` cells peaks at exactly `N`, the
//! lower bound of [`crate::bound`]. The mean age is taken at the same
//! instant.

use crate::age_map::Tick;
use serde::{Deserialize, Serialize};

/// Per-tick series of one run; index `i` holds tick `i + 1`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub max_age: Vec<Tick>,
    pub mean_age: Vec<f64>,
    /// The max weighted age per tick ([`crate::priority`]), taken at the
    /// same instant as `max_age`; empty without priorities.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub max_weighted_age: Vec<f64>,
}

/// The figures of one run over its measurement window (ticks after the
/// warm-up).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// The largest max age over the window: the paper's "maximum age
    /// observed over a long time".
    pub worst_age: Tick,
    /// Mean over the window of the per-tick max age.
    pub mean_max_age: f64,
    /// Mean over the window of the per-tick mean age.
    pub mean_age: f64,
    /// The largest max weighted age over the window, with priorities.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worst_weighted_age: Option<f64>,
}

impl Series {
    pub fn push(&mut self, max_age: Tick, mean_age: f64) {
        self.max_age.push(max_age);
        self.mean_age.push(mean_age);
    }

    /// Figures over ticks `warmup + 1 ..= last`.
    pub fn summarise(&self, warmup: Tick) -> RunMetrics {
        let skip = (warmup.max(0) as usize).min(self.max_age.len().saturating_sub(1));
        let max = &self.max_age[skip..];
        let mean = &self.mean_age[skip..];
        let n = max.len().max(1) as f64;
        RunMetrics {
            worst_age: max.iter().copied().max().unwrap_or(0),
            mean_max_age: max.iter().map(|&a| a as f64).sum::<f64>() / n,
            mean_age: mean.iter().sum::<f64>() / n,
            worst_weighted_age: self
                .max_weighted_age
                .get(skip..)
                .filter(|w| !w.is_empty())
                .map(|w| w.iter().copied().fold(0.0, f64::max)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_skips_warmup() {
        let mut s = Series::default();
        for (m, a) in [(100, 1.0), (5, 2.0), (7, 4.0)] {
            s.push(m, a);
        }
        let r = s.summarise(1);
        assert_eq!(r.worst_age, 7);
        assert_eq!(r.mean_max_age, 6.0);
        assert_eq!(r.mean_age, 3.0);
    }
}
