//! A process-wide memo of the replicated planners' pure functions (SD's GA
//! plan, the cyclic spacing).
//!
//! Every agent of a connected group plans the same view from the same
//! inputs, so where the agents of a trial share one process (the inline and
//! threads runtimes) the group computes one plan as many times as it has
//! members: twelve GA runs for one view on a 60 × 10 strip with twelve
//! UAVs, and on a range-limited channel, where groups merge and split as
//! the UAVs fly, 183 GA runs for 51 distinct views a trial. The memo keeps
//! each result by its *whole* input, written out exactly (Rust's `{:?}`
//! prints an `f64` as the shortest text that reads back to the same bits,
//! and every derived field enters it), so a hit returns exactly what the
//! computation would: the results are the same with and without it, in
//! every mode. In the processes runtime each agent is its own process and
//! computes its own plans, as a UAV does; an agent's decisions never see
//! whether a plan came from here ([`crate::policy::sd::SdPolicy::ga_runs`]
//! still counts the plans the agent itself had to make).

use std::collections::VecDeque;
use std::sync::Mutex;

/// A bounded memo: the `capacity` latest results, by exact input.
pub struct Memo<V> {
    capacity: usize,
    entries: Mutex<VecDeque<(u64, String, V)>>,
}

impl<V: Clone> Memo<V> {
    /// An empty memo of `capacity` results.
    pub const fn new(capacity: usize) -> Self {
        Self {
            capacity,
            entries: Mutex::new(VecDeque::new()),
        }
    }

    /// The value for `input` (any `Debug` form of everything the value is
    /// a function of): the one kept, or `compute()`, kept. The lock is not
    /// held while computing (two threads may compute the same value; both
    /// get the same).
    pub fn get_or(&self, input: &impl std::fmt::Debug, compute: impl FnOnce() -> V) -> V {
        let key = format!("{input:?}");
        let hash = fnv(key.as_bytes());
        if let Some(v) = self.find(hash, &key) {
            return v;
        }
        let v = compute();
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if !entries.iter().any(|(h, k, _)| *h == hash && *k == key) {
            if entries.len() >= self.capacity {
                entries.pop_front();
            }
            entries.push_back((hash, key, v.clone()));
        }
        v
    }

    fn find(&self, hash: u64, key: &str) -> Option<V> {
        let entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        entries
            .iter()
            .rev()
            .find(|(h, k, _)| *h == hash && k == key)
            .map(|(_, _, v)| v.clone())
    }
}

/// FNV-1a over the key's bytes: a quick first comparison (the key itself
/// decides).
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn an_input_seen_is_not_computed_again_and_another_is() {
        let memo: Memo<Vec<f64>> = Memo::new(2);
        let calls = Cell::new(0);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            vec![x * 2.0]
        };
        assert_eq!(memo.get_or(&(1u32, 0.1f64), || f(0.1)), vec![0.2]);
        assert_eq!(memo.get_or(&(1u32, 0.1f64), || f(9.0)), vec![0.2]);
        assert_eq!(calls.get(), 1, "the second call is a hit");
        // The next float after 0.1: another input, computed.
        let next = f64::from_bits(0.1f64.to_bits() + 1);
        assert_eq!(memo.get_or(&(1u32, next), || f(next)), vec![next * 2.0]);
        assert_eq!(calls.get(), 2);
        // Capacity 2: a third input pushes the oldest out.
        memo.get_or(&(2u32, 0.0f64), || f(0.0));
        memo.get_or(&(1u32, 0.1f64), || f(0.1));
        assert_eq!(calls.get(), 4, "the oldest was dropped and computed again");
    }
}
