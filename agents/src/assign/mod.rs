//! Assignment of UAVs to partitions. There are three solvers:
//! - [`auction`]: Bertsekas' forward auction with ε-scaling, for the
//!   classic (sum) assignment problem;
//! - [`bottleneck`]: Garfinkel's threshold algorithm for the minimax
//!   (bottleneck) assignment, each feasibility step a bipartite matching;
//! - [`greedy`]: the space decomposition's nearest-first heuristic, used
//!   inside its GA.
//!
//! Matrices are square, `n × n`, row-major: `cost[i * n + j]` is the cost of
//! giving object (partition) `j` to person (UAV) `i`. Costs are integers
//! (the space decomposition measures them in ticks), which is what makes
//! the auction exact; see [`auction`].

pub mod auction;
pub mod bottleneck;
pub mod greedy;

/// `person → object`: entry `i` is the object given to person `i`; every
/// object appears exactly once.
pub type Assignment = Vec<usize>;

/// Sum of `cost[i][a[i]]` over all persons.
pub fn total_cost(n: usize, cost: &[i64], a: &[usize]) -> i64 {
    a.iter().enumerate().map(|(i, &j)| cost[i * n + j]).sum()
}

/// Largest `cost[i][a[i]]` over all persons (the bottleneck value).
pub fn max_cost(n: usize, cost: &[i64], a: &[usize]) -> i64 {
    a.iter()
        .enumerate()
        .map(|(i, &j)| cost[i * n + j])
        .max()
        .unwrap_or(0)
}

/// Whether `a` is a permutation of `0..n`.
pub fn is_permutation(n: usize, a: &[usize]) -> bool {
    let mut seen = vec![false; n];
    a.len() == n
        && a.iter().all(|&j| {
            let fresh = j < n && !seen[j];
            if fresh {
                seen[j] = true;
            }
            fresh
        })
}

#[cfg(test)]
pub(crate) mod brute {
    //! Exhaustive oracles for the tests: every permutation of `0..n`.

    /// Calls `f` with every permutation of `0..n` (Heap's algorithm).
    pub fn for_each_permutation(n: usize, mut f: impl FnMut(&[usize])) {
        let mut p: Vec<usize> = (0..n).collect();
        let mut c = vec![0usize; n];
        f(&p);
        let mut i = 0;
        while i < n {
            if c[i] < i {
                if i % 2 == 0 {
                    p.swap(0, i);
                } else {
                    p.swap(c[i], i);
                }
                f(&p);
                c[i] += 1;
                i = 0;
            } else {
                c[i] = 0;
                i += 1;
            }
        }
    }

    /// The least total cost over all assignments.
    pub fn min_sum(n: usize, cost: &[i64]) -> i64 {
        let mut best = i64::MAX;
        for_each_permutation(n, |p| best = best.min(super::total_cost(n, cost, p)));
        best
    }

    /// The least bottleneck value over all assignments.
    pub fn min_max(n: usize, cost: &[i64]) -> i64 {
        let mut best = i64::MAX;
        for_each_permutation(n, |p| best = best.min(super::max_cost(n, cost, p)));
        best
    }

    /// The least total cost among the assignments whose bottleneck is `b`.
    pub fn min_sum_at_bottleneck(n: usize, cost: &[i64], b: i64) -> i64 {
        let mut best = i64::MAX;
        for_each_permutation(n, |p| {
            if super::max_cost(n, cost, p) <= b {
                best = best.min(super::total_cost(n, cost, p));
            }
        });
        best
    }

    #[test]
    fn heap_visits_every_permutation_once() {
        let mut all = vec![];
        for_each_permutation(4, |p| all.push(p.to_vec()));
        assert_eq!(all.len(), 24);
        all.sort();
        all.dedup();
        assert_eq!(all.len(), 24);
    }
}
