//! A seeded real-coded genetic algorithm that minimises an objective over
//! a box, in the role the paper gives PCGA (the space decomposition's
//! search over cut positions and orientations).
//!
//! One generation:
//! - **elitism**: the `elite` best individuals pass unchanged (and are not
//!   re-evaluated), so the best value never gets worse;
//! - **selection**: binary tournament (`tournament` = 2 by default), the
//!   gentlest pressure, because the partition objective is a max of
//!   integers with wide plateaus and stronger pressure collapses the
//!   population onto one plateau;
//! - **crossover**: BLX-α with α = 0.5 per gene (the child gene is uniform
//!   in the parents' interval widened by α of its length on each side),
//!   applied with probability 0.9; otherwise the first parent is copied;
//! - **mutation**: each gene with probability `1/n` (one gene per child on
//!   average) gets a normal step of 0.1 of its range;
//! - children are clamped into the bounds.
//!
//! All draws come from the caller's `ChaCha8Rng`, through the
//! `surveil_world::rng` helpers, and ties in fitness go to the lower index,
//! so a seed fixes the whole run. Non-finite objective values rank last.

use rand_chacha::ChaCha8Rng;
use surveil_world::rng::{below, normal, uniform, unit};

/// Parameters of the GA; the defaults suit ~10 genes and a cheap objective.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaConfig {
    /// Individuals per generation. 24: enough diversity for `m − 1 ≤ 10`
    /// genes while keeping a run to a few hundred evaluations.
    pub population: usize,
    /// Generations after the initial one.
    pub generations: usize,
    /// Best individuals copied unchanged into the next generation.
    pub elite: usize,
    /// Tournament size for parent selection.
    pub tournament: usize,
    /// Probability that a child is a BLX-α blend rather than a copy.
    pub crossover_rate: f64,
    /// BLX-α widening.
    pub blx_alpha: f64,
    /// Per-gene mutation probability; `None` means `1/n`.
    pub mutation_rate: Option<f64>,
    /// Mutation step, as a fraction of each gene's range.
    pub mutation_sigma: f64,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 24,
            generations: 30,
            elite: 2,
            tournament: 2,
            crossover_rate: 0.9,
            blx_alpha: 0.5,
            mutation_rate: None,
            mutation_sigma: 0.1,
        }
    }
}

impl GaConfig {
    /// Checks every setting: a population of at least 2, fewer elites than
    /// individuals, a tournament no larger than the population, rates in
    /// `[0, 1]`, widths and steps finite.
    pub fn check(&self) -> surveil_world::check::Checked {
        use surveil_world::check::{FieldError, in_range, int_in};
        int_in("population", self.population, 2, 100_000)?;
        int_in("generations", self.generations, 0, 100_000)?;
        if self.elite >= self.population {
            return Err(FieldError::new(
                "elite",
                self.elite,
                format!("must be smaller than the population ({})", self.population),
            ));
        }
        int_in("tournament", self.tournament, 1, self.population)?;
        in_range("crossover_rate", self.crossover_rate, 0.0, 1.0, "")?;
        in_range("blx_alpha", self.blx_alpha, 0.0, 10.0, "")?;
        if let Some(m) = self.mutation_rate {
            in_range("mutation_rate", m, 0.0, 1.0, "")?;
        }
        in_range("mutation_sigma", self.mutation_sigma, 0.0, 10.0, "")
    }
}

/// What a run found.
#[derive(Clone, Debug, PartialEq)]
pub struct GaResult {
    pub best: Vec<f64>,
    pub value: f64,
    /// Objective evaluations made.
    pub evaluations: usize,
}

/// Minimises `objective` over the box `bounds` (`lo ≤ x_i ≤ hi`). `seeds`
/// are placed in the initial population first (clamped); the rest of it is
/// uniform in the box.
pub fn minimize(
    bounds: &[(f64, f64)],
    seeds: &[Vec<f64>],
    cfg: &GaConfig,
    rng: &mut ChaCha8Rng,
    mut objective: impl FnMut(&[f64]) -> f64,
) -> GaResult {
    let n = bounds.len();
    let size = cfg.population.max(2);
    let clamp = |x: &mut Vec<f64>| {
        for (v, &(lo, hi)) in x.iter_mut().zip(bounds) {
            *v = v.clamp(lo, hi);
        }
    };
    let mut pop: Vec<Vec<f64>> = seeds.iter().take(size).cloned().collect();
    for x in &mut pop {
        x.resize(n, 0.0);
        clamp(x);
    }
    while pop.len() < size {
        pop.push(
            bounds
                .iter()
                .map(|&(lo, hi)| uniform(rng, lo, hi))
                .collect(),
        );
    }
    let score = |v: f64| if v.is_finite() { v } else { f64::INFINITY };
    let mut fit: Vec<f64> = pop.iter().map(|x| score(objective(x))).collect();
    let mut evaluations = size;
    let rate = cfg.mutation_rate.unwrap_or(1.0 / n.max(1) as f64);
    for _ in 0..cfg.generations {
        let order = ranking(&fit);
        let elite = cfg.elite.min(size);
        let mut next: Vec<Vec<f64>> = order[..elite].iter().map(|&i| pop[i].clone()).collect();
        let mut next_fit: Vec<f64> = order[..elite].iter().map(|&i| fit[i]).collect();
        while next.len() < size {
            let a = tournament(&fit, cfg.tournament, rng);
            let b = tournament(&fit, cfg.tournament, rng);
            let mut child = if unit(rng) < cfg.crossover_rate {
                blend(&pop[a], &pop[b], cfg.blx_alpha, rng)
            } else {
                pop[a].clone()
            };
            for (v, &(lo, hi)) in child.iter_mut().zip(bounds) {
                if unit(rng) < rate {
                    *v += normal(rng) * cfg.mutation_sigma * (hi - lo);
                }
            }
            clamp(&mut child);
            next_fit.push(score(objective(&child)));
            evaluations += 1;
            next.push(child);
        }
        pop = next;
        fit = next_fit;
    }
    let best = ranking(&fit)[0];
    GaResult {
        best: pop[best].clone(),
        value: fit[best],
        evaluations,
    }
}

/// Indices from best to worst; equal values keep index order.
fn ranking(fit: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..fit.len()).collect();
    order.sort_by(|&a, &b| fit[a].total_cmp(&fit[b]).then(a.cmp(&b)));
    order
}

/// The best of `k` uniformly drawn individuals (lower index on ties).
fn tournament(fit: &[f64], k: usize, rng: &mut ChaCha8Rng) -> usize {
    let mut best = below(rng, fit.len() as u64) as usize;
    for _ in 1..k.max(1) {
        let c = below(rng, fit.len() as u64) as usize;
        if fit[c] < fit[best] || (fit[c] == fit[best] && c < best) {
            best = c;
        }
    }
    best
}

/// BLX-α: each gene uniform in the parents' interval widened by `α·d`.
fn blend(a: &[f64], b: &[f64], alpha: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| {
            let (lo, hi) = (x.min(y), x.max(y));
            let d = hi - lo;
            uniform(rng, lo - alpha * d, hi + alpha * d)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::rng::{Purpose, stream};

    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| (v - 0.3) * (v - 0.3)).sum()
    }

    fn run(seed: u64) -> GaResult {
        let mut rng = stream(seed, 0, 0, Purpose::Optimizer);
        minimize(
            &[(-1.0, 1.0); 5],
            &[],
            &GaConfig::default(),
            &mut rng,
            sphere,
        )
    }

    #[test]
    fn same_seed_same_run() {
        assert_eq!(run(11), run(11));
        assert_ne!(run(11).best, run(12).best);
    }

    #[test]
    fn improves_on_the_initial_population_and_approaches_the_minimum() {
        let mut rng = stream(3, 0, 0, Purpose::Optimizer);
        let cfg = GaConfig {
            generations: 0,
            ..GaConfig::default()
        };
        let initial = minimize(&[(-1.0, 1.0); 5], &[], &cfg, &mut rng, sphere).value;
        let r = run(3);
        assert!(r.value < initial / 10.0, "{} vs {initial}", r.value);
        assert!(r.value < 0.01, "{}", r.value);
        assert!(r.best.iter().all(|v| (-1.0..=1.0).contains(v)));
    }

    #[test]
    fn elitism_keeps_a_good_seed() {
        let mut rng = stream(5, 0, 0, Purpose::Optimizer);
        let seed = vec![0.3; 5];
        let cfg = GaConfig {
            generations: 3,
            ..GaConfig::default()
        };
        let r = minimize(
            &[(-1.0, 1.0); 5],
            std::slice::from_ref(&seed),
            &cfg,
            &mut rng,
            sphere,
        );
        assert_eq!(r.value, 0.0);
        assert_eq!(r.best, seed);
        assert_eq!(r.evaluations, 24 + 3 * 22);
    }

    #[test]
    fn non_finite_values_rank_last() {
        let mut rng = stream(9, 0, 0, Purpose::Optimizer);
        let r = minimize(&[(0.0, 1.0)], &[], &GaConfig::default(), &mut rng, |x| {
            if x[0] < 0.5 { f64::NAN } else { x[0] }
        });
        assert!(r.value.is_finite() && r.value >= 0.5);
    }
}
