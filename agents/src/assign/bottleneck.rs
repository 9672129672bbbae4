//! The bottleneck (minimax) assignment: minimise the largest cost of any
//! pair, which is what the space decomposition needs (the worst age of the
//! swarm is the worst age of its worst partition).
//!
//! Garfinkel's threshold algorithm: with a threshold `t`, ask "is there a
//! perfect matching that uses only pairs of cost `≤ t`?". Here that
//! question is an auction with benefit 1 for allowed pairs and 0 for the
//! others: a perfect matching exists iff the best total benefit is `n`.
//! As the paper describes, `t` starts at the smallest cost of the matrix
//! and is raised through the distinct costs one by one until the answer is
//! yes ([`threshold`]); [`binary_search`] finds the same value with
//! `O(log k)` feasibility steps instead of `O(k)`, since feasibility is
//! monotone in `t`.
//!
//! **Ties.** Many assignments usually reach the bottleneck value. The one
//! returned is the least *total* cost among them, found by a last auction
//! in which the pairs above the threshold are priced out, so the answer
//! is deterministic and wastes no flight time below the bottleneck.

use super::{Assignment, auction};

/// A bottleneck-optimal assignment and its value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bottleneck {
    /// The largest cost of any assigned pair.
    pub value: i64,
    /// `person → object`, least total cost among the bottleneck-optimal ones.
    pub assignment: Assignment,
    /// Feasibility auctions run to find `value`.
    pub steps: usize,
}

/// Whether a perfect matching exists using only pairs of cost `≤ t`.
pub fn feasible(n: usize, cost: &[i64], t: i64) -> bool {
    let allowed: Vec<i64> = cost.iter().map(|&c| i64::from(c <= t)).collect();
    let a = auction::max_benefit(n, &allowed);
    a.iter().enumerate().all(|(i, &j)| allowed[i * n + j] == 1)
}

/// The sorted distinct costs of the matrix.
fn distinct(cost: &[i64]) -> Vec<i64> {
    let mut v = cost.to_vec();
    v.sort_unstable();
    v.dedup();
    v
}

/// Garfinkel's threshold algorithm, raising the threshold through the
/// distinct costs from the smallest (the paper's variant).
pub fn threshold(n: usize, cost: &[i64]) -> Bottleneck {
    assert_eq!(cost.len(), n * n, "cost matrix must be n × n");
    if n == 0 {
        return empty();
    }
    let mut steps = 0;
    let levels = distinct(cost);
    let mut value = *levels.last().expect("non-empty matrix");
    for &t in &levels {
        steps += 1;
        if feasible(n, cost, t) {
            value = t;
            break;
        }
    }
    finish(n, cost, value, steps)
}

/// Binary search over the sorted distinct costs for the least feasible
/// threshold; gives the same value as [`threshold`].
pub fn binary_search(n: usize, cost: &[i64]) -> Bottleneck {
    assert_eq!(cost.len(), n * n, "cost matrix must be n × n");
    if n == 0 {
        return empty();
    }
    let levels = distinct(cost);
    // Invariant: levels[hi] is feasible (the largest always is), and every
    // level below lo is not.
    let (mut lo, mut hi, mut steps) = (0, levels.len() - 1, 0);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        steps += 1;
        if feasible(n, cost, levels[mid]) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    finish(n, cost, levels[hi], steps)
}

fn empty() -> Bottleneck {
    Bottleneck {
        value: 0,
        assignment: vec![],
        steps: 0,
    }
}

/// The least-total-cost assignment among those using only pairs `≤ value`:
/// allowed pairs cost `c - min`, the others a price no all-allowed
/// assignment can reach.
fn finish(n: usize, cost: &[i64], value: i64, steps: usize) -> Bottleneck {
    let min = cost.iter().copied().min().unwrap_or(0);
    let spread = value - min;
    let priced_out = spread.saturating_mul(n as i64).saturating_add(1);
    let shifted: Vec<i64> = cost
        .iter()
        .map(|&c| if c <= value { c - min } else { priced_out })
        .collect();
    let assignment = auction::min_cost(n, &shifted);
    debug_assert!(super::max_cost(n, cost, &assignment) <= value);
    Bottleneck {
        value,
        assignment,
        steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assign::{brute, is_permutation, max_cost, total_cost};
    use proptest::prelude::*;

    fn matrix(max_value: i64) -> impl Strategy<Value = (usize, Vec<i64>)> {
        (1usize..=6)
            .prop_flat_map(move |n| (Just(n), proptest::collection::vec(0..=max_value, n * n)))
    }

    proptest! {
        #[test]
        fn threshold_matches_brute_force_minimax((n, cost) in matrix(5)) {
            let b = threshold(n, &cost);
            prop_assert!(is_permutation(n, &b.assignment));
            prop_assert_eq!(b.value, brute::min_max(n, &cost));
            prop_assert_eq!(max_cost(n, &cost, &b.assignment), b.value);
        }

        #[test]
        fn ties_go_to_the_least_total_cost((n, cost) in matrix(4)) {
            let b = threshold(n, &cost);
            prop_assert_eq!(
                total_cost(n, &cost, &b.assignment),
                brute::min_sum_at_bottleneck(n, &cost, b.value)
            );
        }

        #[test]
        fn threshold_equals_binary_search((n, cost) in matrix(1000)) {
            let t = threshold(n, &cost);
            let s = binary_search(n, &cost);
            prop_assert_eq!(t.value, s.value);
            prop_assert_eq!(t.assignment, s.assignment);
        }
    }

    /// A matrix whose min-sum assignment is not bottleneck-optimal: the
    /// sum solver would take the diagonal (1 + 10 = 11) and pay 10 on one
    /// pair; the bottleneck takes the other diagonal (6 + 6 = 12, max 6).
    #[test]
    fn bottleneck_is_not_the_sum_optimum() {
        let cost = [1, 6, 6, 10];
        assert_eq!(auction::min_cost(2, &cost), vec![0, 1]);
        let b = threshold(2, &cost);
        assert_eq!(b.value, 6);
        assert_eq!(b.assignment, vec![1, 0]);
    }

    #[test]
    fn feasibility_is_monotone_in_the_threshold() {
        let cost = [3, 1, 4, 1, 5, 9, 2, 6, 5];
        let flags: Vec<bool> = (0..10).map(|t| feasible(3, &cost, t)).collect();
        let first = flags.iter().position(|&f| f).unwrap();
        assert!(flags[..first].iter().all(|&f| !f));
        assert!(flags[first..].iter().all(|&f| f));
        assert_eq!(first as i64, threshold(3, &cost).value);
    }
}
