//! ISIS, iterative sampling (paper §2 and §3, after Kroo): "a population of
//! sample points, re-sampled randomly from a region around the best point,
//! while expanding or reducing the size of the sample space based on
//! performance". It needs no gradients, which suits objectives such as
//! "mean worst age over a few seeded trials": noisy, piecewise constant.
//!
//! One generation `g`, with incumbent `x` and relative half-width `w`:
//! 1. **Re-evaluate the incumbent** `f(x, g)`. The objective is noisy; an
//!    old lucky value would otherwise be defended forever.
//! 2. **Sample** [`IsisConfig::population`] candidates, each coordinate
//!    uniform in `[x_i - w·(hi_i - lo_i), x_i + w·(hi_i - lo_i)]` intersected
//!    with the box, and evaluate each as `f(c, g)`.
//! 3. **Common random numbers.** Every evaluation of generation `g` gets
//!    the same second argument `g`, which the objective turns into its
//!    random draws (the tuning helper makes it the trial ids), so the
//!    candidates and the incumbent are compared on the same luck.
//! 4. **Select.** If the best candidate (the first of equals) is strictly
//!    lower than the incumbent's value, it becomes the incumbent and `w`
//!    grows by [`IsisConfig::grow`] (success: the region was informative,
//!    look further); otherwise `w` shrinks by [`IsisConfig::shrink`]
//!    (failure: the best is probably near, look closer). `w` stays in
//!    `[min_width, max_width]`.
//!
//! Sampling draws from `rng::stream(seed, 0, ISIS_OWNER, Purpose::Optimizer)`,
//! so a seed fixes the whole trajectory; the objective is called in a fixed
//! order, and may itself run its trials in parallel.

use surveil_world::rng::{ChaCha8Rng, Purpose, stream, uniform};

/// Owner key of the ISIS sampling stream (distinct from other optimizers
/// sharing a scenario seed).
pub const ISIS_OWNER: u64 = 0x1515;

/// ISIS settings. The defaults suit 1–10 parameters and objectives that
/// cost a few trials each.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IsisConfig {
    /// Candidates per generation: 8 gives a fair chance of one improving
    /// sample in up to ~10 dimensions at a cost of 9 evaluations.
    pub population: usize,
    /// Generations to run: 30 lets the width shrink from 0.25 to ~1e-3 of
    /// the box and still leaves room for a dozen successes.
    pub generations: usize,
    /// Starting half-width as a fraction of each box side: 0.25 covers
    /// half the box around the start.
    pub initial_width: f64,
    /// Width factor on success: 1.5, so that a run of successes doubles
    /// the step in two generations (faster travel toward a far optimum).
    pub grow: f64,
    /// Width factor on failure: 0.6, so one success and one failure are
    /// nearly neutral (1.5·0.6 = 0.9) and failures win the tie.
    pub shrink: f64,
    /// Smallest half-width: 1e-4 of the box, below which the objective's
    /// noise drowns any difference.
    pub min_width: f64,
    /// Largest half-width: 0.5, which already reaches the whole box from
    /// its centre.
    pub max_width: f64,
}

impl Default for IsisConfig {
    fn default() -> Self {
        Self {
            population: 8,
            generations: 30,
            initial_width: 0.25,
            grow: 1.5,
            shrink: 0.6,
            min_width: 1e-4,
            max_width: 0.5,
        }
    }
}

/// What happened in one generation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Generation {
    /// The generation index, also the objective's second argument.
    pub index: u64,
    /// Incumbent at the start of the generation and its value on `index`.
    pub incumbent: Vec<f64>,
    pub incumbent_value: f64,
    /// Best candidate of the generation and its value.
    pub candidate: Vec<f64>,
    pub candidate_value: f64,
    /// Whether the candidate replaced the incumbent.
    pub improved: bool,
    /// Relative half-width used for sampling in this generation.
    pub width: f64,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IsisResult {
    /// The final incumbent.
    pub best: Vec<f64>,
    /// Its value in the generation that accepted it (a noisy sample).
    pub best_value: f64,
    /// Mean of all evaluations of `best`: its acceptance and every later
    /// re-evaluation as incumbent. A less noisy estimate than `best_value`.
    pub best_mean: f64,
    /// One entry per generation.
    pub history: Vec<Generation>,
    /// Objective calls made.
    pub evaluations: usize,
}

/// Minimises `f` over the box `bounds` (`(lo, hi)` per parameter), from
/// `x0` (clamped into the box) or the box centre.
///
/// # Panics
/// If `bounds` is empty, a bound has `lo > hi` or is not finite, or `x0`
/// has the wrong length.
pub fn minimise<F>(
    mut f: F,
    bounds: &[(f64, f64)],
    x0: Option<&[f64]>,
    cfg: &IsisConfig,
    seed: u64,
) -> IsisResult
where
    F: FnMut(&[f64], u64) -> f64,
{
    assert!(!bounds.is_empty(), "ISIS needs at least one parameter");
    for &(lo, hi) in bounds {
        assert!(
            lo.is_finite() && hi.is_finite() && lo <= hi,
            "bad bound ({lo}, {hi})"
        );
    }
    let mut x: Vec<f64> = match x0 {
        Some(x0) => {
            assert_eq!(x0.len(), bounds.len(), "x0 does not match the bounds");
            x0.iter()
                .zip(bounds)
                .map(|(&v, &(lo, hi))| v.clamp(lo, hi))
                .collect()
        }
        None => bounds.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect(),
    };
    let mut rng = stream(seed, 0, ISIS_OWNER, Purpose::Optimizer);
    let mut width = cfg.initial_width.clamp(cfg.min_width, cfg.max_width);
    let mut history = Vec::with_capacity(cfg.generations);
    let mut evaluations = 0;
    let (mut best_value, mut sum, mut count) = (f64::INFINITY, 0.0, 0usize);
    for g in 0..cfg.generations as u64 {
        let fx = f(&x, g);
        evaluations += 1;
        if g > 0 {
            sum += fx;
            count += 1;
        } else {
            (best_value, sum, count) = (fx, fx, 1);
        }
        let mut cand = (Vec::new(), f64::INFINITY);
        for _ in 0..cfg.population {
            let c = sample(&mut rng, &x, bounds, width);
            let fc = f(&c, g);
            evaluations += 1;
            if fc < cand.1 || cand.0.is_empty() {
                cand = (c, fc);
            }
        }
        let improved = cand.1 < fx;
        history.push(Generation {
            index: g,
            incumbent: x.clone(),
            incumbent_value: fx,
            candidate: cand.0.clone(),
            candidate_value: cand.1,
            improved,
            width,
        });
        if improved {
            x = cand.0;
            (best_value, sum, count) = (cand.1, cand.1, 1);
            width *= cfg.grow;
        } else {
            width *= cfg.shrink;
        }
        width = width.clamp(cfg.min_width, cfg.max_width);
    }
    IsisResult {
        best: x,
        best_value,
        best_mean: if count > 0 {
            sum / count as f64
        } else {
            f64::NAN
        },
        history,
        evaluations,
    }
}

/// One candidate around `x`, uniform in the region ∩ box.
fn sample(rng: &mut ChaCha8Rng, x: &[f64], bounds: &[(f64, f64)], width: f64) -> Vec<f64> {
    x.iter()
        .zip(bounds)
        .map(|(&xi, &(lo, hi))| {
            let h = width * (hi - lo);
            uniform(rng, (xi - h).max(lo), (xi + h).min(hi))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use surveil_world::rng::{hash_key, normal};

    const OPT: [f64; 2] = [1.3, -2.1];

    /// A quadratic with two kinds of noise: a large offset common to a
    /// generation (what common random numbers cancel) and a small one
    /// that differs per point (what they cannot).
    fn noisy(x: &[f64], g: u64) -> f64 {
        let mut r = stream(77, g, 0, Purpose::Optimizer);
        let common = 50.0 * normal(&mut r);
        let bits = hash_key(g, &[x[0].to_bits(), x[1].to_bits()]);
        let mut r = stream(bits, 0, 0, Purpose::Optimizer);
        let own = 0.01 * normal(&mut r);
        x.iter()
            .zip(OPT)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            + common
            + own
    }

    #[test]
    fn converges_on_a_noisy_quadratic() {
        let bounds = [(-5.0, 5.0); 2];
        let cfg = IsisConfig {
            generations: 80,
            ..IsisConfig::default()
        };
        for seed in 0..3 {
            let r = minimise(noisy, &bounds, Some(&[-4.5, 4.5]), &cfg, seed);
            let d = r
                .best
                .iter()
                .zip(OPT)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            // Start is ~8.4 away; the point noise (σ 0.01) limits the
            // resolution to about √0.01 = 0.1 in distance.
            assert!(d < 0.3, "seed {seed}: {:?} is {d} from the optimum", r.best);
            assert_eq!(r.evaluations, 80 * 9);
            assert!(r.history.iter().any(|h| h.improved));
        }
    }

    #[test]
    fn same_seed_gives_the_same_trajectory() {
        let bounds = [(-5.0, 5.0); 2];
        let cfg = IsisConfig::default();
        let a = minimise(noisy, &bounds, None, &cfg, 11);
        let b = minimise(noisy, &bounds, None, &cfg, 11);
        let c = minimise(noisy, &bounds, None, &cfg, 12);
        assert_eq!(a, b);
        assert_ne!(a.history, c.history);
    }

    #[test]
    fn samples_stay_in_the_box_and_the_width_follows_success() {
        let bounds = [(0.0, 1.0), (10.0, 20.0)];
        let mut seen = vec![];
        let cfg = IsisConfig::default();
        let r = minimise(
            |x, _| {
                seen.push(x.to_vec());
                (x[0] - 1.0).abs() + (x[1] - 10.0).abs()
            },
            &bounds,
            Some(&[0.0, 20.0]),
            &cfg,
            5,
        );
        for x in &seen {
            assert!((0.0..=1.0).contains(&x[0]) && (10.0..=20.0).contains(&x[1]));
        }
        for w in r.history.windows(2) {
            let want = if w[0].improved { cfg.grow } else { cfg.shrink };
            let want = (w[0].width * want).clamp(cfg.min_width, cfg.max_width);
            assert!((w[1].width - want).abs() < 1e-15);
        }
    }
}
