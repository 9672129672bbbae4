//! The bottleneck (minimax) assignment: minimise the largest cost of any
//! pair, which is what the space decomposition needs (the worst age of the
//! swarm is the worst age of its worst partition).
//!
//! Garfinkel's threshold algorithm: with a threshold `t`, ask "is there a
//! perfect matching that uses only pairs of cost `≤ t`?" (a bipartite
//! matching, Hopcroft–Karp). As the paper describes, `t` is raised through
//! the distinct costs from the smallest until the answer is yes. Since
//! feasibility is monotone in `t`, [`threshold`] finds that same first
//! feasible level with fewer questions: it skips the levels below the
//! largest row or column minimum (some UAV or partition would have no
//! allowed pair), then gallops (1, 2, 4, … levels up) and bisects the last
//! stride, `O(log k)` questions for an answer `k` levels up where raising
//! one by one takes `k` (at 200 UAVs 1.5–11 s against milliseconds).
//! [`binary_search`] bisects all levels; both give the paper's value.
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

/// Whether a perfect matching exists using only pairs of cost `≤ t`
/// (Hopcroft–Karp over the allowed pairs of the dense matrix).
// Matching code reads best with explicit vertex indices.
#[allow(clippy::needless_range_loop)]
pub fn feasible(n: usize, cost: &[i64], t: i64) -> bool {
    assert_eq!(cost.len(), n * n, "cost matrix must be n × n");
    const FREE: usize = usize::MAX;
    let ok = |i: usize, j: usize| cost[i * n + j] <= t;
    let (mut left, mut right) = (vec![FREE; n], vec![FREE; n]);
    for i in 0..n {
        if let Some(j) = (0..n).find(|&j| ok(i, j) && right[j] == FREE) {
            left[i] = j;
            right[j] = i;
        }
    }
    let mut matched = left.iter().filter(|&&j| j != FREE).count();
    let mut dist = vec![usize::MAX; n];
    let mut queue = Vec::with_capacity(n);
    let mut next = vec![0usize; n];
    let mut stack: Vec<usize> = Vec::with_capacity(n);
    while matched < n {
        // Layers of left vertices from the free ones along alternating paths.
        queue.clear();
        for i in 0..n {
            dist[i] = if left[i] == FREE { 0 } else { usize::MAX };
            if left[i] == FREE {
                queue.push(i);
            }
        }
        let mut found = false;
        let mut head = 0;
        while head < queue.len() {
            let u = queue[head];
            head += 1;
            for j in 0..n {
                if !ok(u, j) {
                    continue;
                }
                match right[j] {
                    FREE => found = true,
                    w if dist[w] == usize::MAX => {
                        dist[w] = dist[u] + 1;
                        queue.push(w);
                    }
                    _ => {}
                }
            }
        }
        if !found {
            return false;
        }
        // Vertex-disjoint shortest augmenting paths, by iterative DFS.
        next.iter_mut().for_each(|x| *x = 0);
        for root in 0..n {
            if left[root] != FREE {
                continue;
            }
            stack.clear();
            stack.push(root);
            while let Some(&u) = stack.last() {
                let mut advanced = false;
                while next[u] < n {
                    let j = next[u];
                    next[u] += 1;
                    if !ok(u, j) {
                        continue;
                    }
                    let w = right[j];
                    if w == FREE {
                        // Augment along the stack.
                        let mut j = j;
                        while let Some(v) = stack.pop() {
                            let prev = left[v];
                            left[v] = j;
                            right[j] = v;
                            j = prev;
                        }
                        matched += 1;
                        advanced = true;
                        break;
                    }
                    if dist[w] == dist[u] + 1 {
                        stack.push(w);
                        advanced = true;
                        break;
                    }
                }
                if !advanced {
                    dist[u] = usize::MAX;
                    stack.pop();
                }
            }
        }
    }
    true
}

/// The sorted distinct costs of the matrix.
fn distinct(cost: &[i64]) -> Vec<i64> {
    let mut v = cost.to_vec();
    v.sort_unstable();
    v.dedup();
    v
}

/// No threshold below the largest row minimum or column minimum can be
/// feasible: that row or column would have no allowed pair.
fn floor_level(n: usize, cost: &[i64]) -> i64 {
    let rows = (0..n).map(|i| cost[i * n..(i + 1) * n].iter().copied().min().unwrap_or(0));
    let cols = (0..n).map(|j| (0..n).map(|i| cost[i * n + j]).min().unwrap_or(0));
    rows.chain(cols).max().unwrap_or(0)
}

/// Garfinkel's threshold algorithm: the least feasible of the distinct
/// costs, the value the paper's one-by-one raise reaches, found by
/// skipping the levels below [`floor_level`], galloping and bisecting.
pub fn threshold(n: usize, cost: &[i64]) -> Bottleneck {
    assert_eq!(cost.len(), n * n, "cost matrix must be n × n");
    if n == 0 {
        return empty();
    }
    let levels = distinct(cost);
    let floor = floor_level(n, cost);
    let mut lo = levels.partition_point(|&c| c < floor);
    // Invariant: every level below `lo` is infeasible; the last level is
    // always feasible (every pair allowed).
    let (mut hi, mut stride, mut steps) = (lo, 1, 0);
    loop {
        let at = hi.min(levels.len() - 1);
        steps += 1;
        if feasible(n, cost, levels[at]) {
            hi = at;
            break;
        }
        lo = at + 1;
        hi = at + stride;
        stride *= 2;
    }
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

/// The paper's form: raise the threshold through the distinct costs one
/// by one from the smallest (the reference the tests compare with).
pub fn one_by_one(n: usize, cost: &[i64]) -> Bottleneck {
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

        /// The galloping search lands on the level the paper's one-by-one
        /// raise lands on, with the same assignment.
        #[test]
        fn threshold_equals_raising_one_by_one((n, cost) in matrix(30)) {
            let t = threshold(n, &cost);
            let o = one_by_one(n, &cost);
            prop_assert_eq!(t.value, o.value);
            prop_assert_eq!(t.assignment, o.assignment);
        }

        /// The matching answers the feasibility question as the auction
        /// with 0/1 benefits (the form the threshold steps used before).
        #[test]
        fn matching_feasibility_equals_the_auction((n, cost) in matrix(6), t in 0i64..6) {
            let allowed: Vec<i64> = cost.iter().map(|&c| i64::from(c <= t)).collect();
            let a = auction::max_benefit(n, &allowed);
            let by_auction = a.iter().enumerate().all(|(i, &j)| allowed[i * n + j] == 1);
            prop_assert_eq!(feasible(n, &cost, t), by_auction);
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
