//! Bertsekas' forward auction for the assignment problem (maximise the
//! total benefit `Σ a[i][σ(i)]` over permutations σ), Gauss–Seidel form
//! with ε-scaling.
//!
//! **Exactness.** Every bid keeps ε-complementary slackness, so the final
//! assignment is within `n·ε` of the optimum. Benefits are integers and
//! are multiplied by `n + 1` internally; the last phase runs with `ε = 1`,
//! i.e. `ε = 1/(n+1) < 1/n` in the caller's units, so the result is
//! *exactly* optimal. Real-valued costs must be brought to integers first
//! (the space decomposition's costs already are: ticks).
//!
//! **Scaling.** ε starts at a quarter of the spread of the scaled benefits
//! and is divided by 4 per phase (Bertsekas' usual factor, between 4 and
//! 10); prices carry over from phase to phase, assignments do not.
//!
//! **Determinism.** Unassigned persons bid in FIFO order starting from
//! person 0, and a person's best object is the lowest index among equal
//! net values, so the same matrix always yields the same assignment.

use super::Assignment;
use std::collections::VecDeque;

/// The assignment maximising `Σ benefit[i * n + σ(i)]`.
///
/// Benefits must satisfy `|b|·(n+1)` well inside `i64` (keep them below
/// about 2^50 / n).
pub fn max_benefit(n: usize, benefit: &[i64]) -> Assignment {
    assert_eq!(benefit.len(), n * n, "benefit matrix must be n × n");
    if n == 0 {
        return vec![];
    }
    let scale = n as i64 + 1;
    let b: Vec<i64> = benefit.iter().map(|&v| v * scale).collect();
    let lo = b.iter().copied().min().unwrap_or(0);
    let hi = b.iter().copied().max().unwrap_or(0);
    let mut eps = ((hi - lo) / 4).max(1);
    let mut price = vec![0i64; n];
    loop {
        let object_of = phase(n, &b, &mut price, eps);
        if eps == 1 {
            return object_of;
        }
        eps = (eps / 4).max(1);
    }
}

/// The assignment minimising `Σ cost[i * n + σ(i)]`.
pub fn min_cost(n: usize, cost: &[i64]) -> Assignment {
    let benefit: Vec<i64> = cost.iter().map(|&c| -c).collect();
    max_benefit(n, &benefit)
}

/// One auction phase at a fixed ε: starts with nobody assigned and ends
/// when everybody is, returning `person → object`.
fn phase(n: usize, b: &[i64], price: &mut [i64], eps: i64) -> Assignment {
    const FREE: usize = usize::MAX;
    let mut owner = vec![FREE; n];
    let mut object_of = vec![FREE; n];
    let mut queue: VecDeque<usize> = (0..n).collect();
    while let Some(i) = queue.pop_front() {
        let row = &b[i * n..(i + 1) * n];
        let (mut best, mut v1, mut v2) = (0, i64::MIN, i64::MIN);
        for (j, (&bij, &pj)) in row.iter().zip(price.iter()).enumerate() {
            let v = bij - pj;
            if v > v1 {
                v2 = v1;
                v1 = v;
                best = j;
            } else if v > v2 {
                v2 = v;
            }
        }
        // With one object there is no second best: raise by ε alone.
        let raise = if n == 1 { eps } else { v1 - v2 + eps };
        price[best] += raise;
        let previous = owner[best];
        if previous != FREE {
            object_of[previous] = FREE;
            queue.push_back(previous);
        }
        owner[best] = i;
        object_of[i] = best;
    }
    object_of
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assign::{brute, is_permutation, total_cost};
    use proptest::prelude::*;

    /// Square matrices up to 6 × 6 over a small range of values, so that
    /// ties and repeated costs are common.
    fn matrix(max_value: i64) -> impl Strategy<Value = (usize, Vec<i64>)> {
        (1usize..=6).prop_flat_map(move |n| {
            (
                Just(n),
                proptest::collection::vec(-max_value..=max_value, n * n),
            )
        })
    }

    proptest! {
        #[test]
        fn auction_matches_brute_force_with_many_ties((n, cost) in matrix(3)) {
            let a = min_cost(n, &cost);
            prop_assert!(is_permutation(n, &a));
            prop_assert_eq!(total_cost(n, &cost, &a), brute::min_sum(n, &cost));
        }

        #[test]
        fn auction_matches_brute_force_on_wide_ranges((n, cost) in matrix(1_000_000)) {
            let a = min_cost(n, &cost);
            prop_assert!(is_permutation(n, &a));
            prop_assert_eq!(total_cost(n, &cost, &a), brute::min_sum(n, &cost));
        }
    }

    #[test]
    fn all_equal_costs_give_a_permutation() {
        let a = min_cost(5, &[7; 25]);
        assert!(is_permutation(5, &a));
    }

    #[test]
    fn same_matrix_same_assignment() {
        let cost: Vec<i64> = (0..36).map(|k| (k * 7919 % 13) as i64).collect();
        assert_eq!(min_cost(6, &cost), min_cost(6, &cost));
    }

    #[test]
    fn prefers_the_diagonal_when_it_is_cheapest() {
        let cost = [0, 9, 9, 9, 0, 9, 9, 9, 0];
        assert_eq!(min_cost(3, &cost), vec![0, 1, 2]);
    }

    #[test]
    fn empty_and_single() {
        assert!(min_cost(0, &[]).is_empty());
        assert_eq!(min_cost(1, &[42]), vec![0]);
    }
}
