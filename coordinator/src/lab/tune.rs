//! Tuning policy weights with ISIS (paper §2: `w0`; §3: the MRP weights).
//! The objective is the system objective itself: the mean, over `K`
//! seeded trials, of each trial's worst age after the warm-up. Trials run
//! in parallel with rayon; each result lands in its trial's slot and the
//! worst ages are integers summed in trial order, so the objective, and
//! with it the whole tuning run, is the same for any thread count.
//!
//! Common random numbers: generation `g` of ISIS evaluates every candidate
//! on the trials `g·K .. g·K + K`, so candidates are compared on the same
//! start positions, and each generation sees fresh ones.
//!
//! **Early stop.** ISIS keeps a generation's best candidate only if it
//! beats the incumbent, which it evaluates first. So a candidate is
//! evaluated in chunks of [`CHUNK`] trials (each chunk in parallel), and
//! stops as soon as what it has already cost is at least the best value
//! of its generation so far: worst ages are never negative, so the mean
//! over the `K` trials can only grow (for a family, the worst ratio too),
//! and the candidate could not be chosen. The incumbents, and so the
//! whole result, are those of a full evaluation; a stopped candidate's
//! recorded value is the lower bound it stopped at. The chunk is fixed,
//! so the trials run do not depend on the thread count either.
//!
//! The tuner knows nothing of the policy it tunes: the policy hands out its
//! weights as a parameter vector with a search box
//! (`surveil_agents::Tunable`) and takes new ones back.

use crate::lab::scenario::{ResolvedVariant, Scenario};
use crate::lab::weights::{Tuning, WeightsFile};
use crate::runtime::TrialSetup;
use crate::runtime::inline::run_trial;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use surveil_agents::optimize::isis::{IsisConfig, IsisResult, minimise};
use surveil_agents::{PolicySpec, TuneEnv};

/// Trials an evaluation runs between two looks at the early stop.
pub const CHUNK: u64 = 4;

/// Mean worst age of the trials `trials`, each built by `build(params, t)`.
pub fn mean_worst_age<F>(build: &F, params: &[f64], trials: std::ops::Range<u64>) -> f64
where
    F: Fn(&[f64], u64) -> TrialSetup + Sync,
{
    let n = trials.end.saturating_sub(trials.start);
    assert!(n > 0, "no trials to average");
    let worst: Vec<i64> = trials
        .into_par_iter()
        .map(|t| run_trial(&build(params, t)).metrics.worst_age)
        .collect();
    worst.iter().sum::<i64>() as f64 / n as f64
}

/// Builds trial `t` of a scenario with parameters `x`.
pub type Builder<'a> = Box<dyn Fn(&[f64], u64) -> TrialSetup + Sync + 'a>;

/// One scenario of an objective: its trials, and what its mean worst age
/// is divided by (1 for a single scenario: the objective is in ticks; the
/// scenario's bound in a family: a ratio).
pub struct Part<'a> {
    pub build: Builder<'a>,
    pub scale: f64,
}

/// The worst over `parts` of each part's mean worst age over `trials`
/// over its scale, evaluated in chunks of [`CHUNK`] and stopped, with the
/// lower bound reached, once that bound is at least `stop_at`; adds the
/// trials run to `ran`.
pub fn worst_part(
    parts: &[Part],
    x: &[f64],
    trials: std::ops::Range<u64>,
    stop_at: f64,
    ran: &AtomicU64,
) -> f64 {
    let n = trials.end.saturating_sub(trials.start);
    assert!(n > 0, "no trials to average");
    let mut worst = 0.0f64;
    for p in parts {
        let mut sum = 0i64;
        let mut from = trials.start;
        while from < trials.end {
            let to = (from + CHUNK).min(trials.end);
            let ages: Vec<i64> = (from..to)
                .into_par_iter()
                .map(|t| run_trial(&(p.build)(x, t)).metrics.worst_age)
                .collect();
            ran.fetch_add(to - from, Relaxed);
            sum += ages.iter().sum::<i64>();
            from = to;
            let so_far = worst.max(sum as f64 / n as f64 / p.scale);
            if from < trials.end && so_far >= stop_at {
                return so_far;
            }
        }
        worst = worst.max(sum as f64 / n as f64 / p.scale);
        if worst >= stop_at {
            return worst;
        }
    }
    worst
}

/// Tunes `params` in the box `bounds` by ISIS, minimising the mean worst
/// age over `k` trials per evaluation (see the module doc for which).
/// `seed` drives the ISIS sampling only; trial randomness comes from the
/// setups `build` returns. `on_generation` is told each generation index
/// as it starts and the best value of the generation before (infinite
/// at first), for a progress bar.
pub fn tune<F>(
    build: F,
    k: u64,
    bounds: &[(f64, f64)],
    x0: Option<&[f64]>,
    cfg: &IsisConfig,
    seed: u64,
    on_generation: &(dyn Fn(u64, f64) + Sync),
) -> IsisResult
where
    F: Fn(&[f64], u64) -> TrialSetup + Sync,
{
    let parts = [Part {
        build: Box::new(build),
        scale: 1.0,
    }];
    tune_parts(
        &parts,
        k,
        bounds,
        x0,
        cfg,
        seed,
        on_generation,
        &AtomicU64::new(0),
    )
}

/// [`tune`] over several scenarios at once ([`worst_part`]), with the
/// early stop of the module doc; `ran` counts the trials run.
#[allow(clippy::too_many_arguments)]
pub fn tune_parts(
    parts: &[Part],
    k: u64,
    bounds: &[(f64, f64)],
    x0: Option<&[f64]>,
    cfg: &IsisConfig,
    seed: u64,
    on_generation: &(dyn Fn(u64, f64) + Sync),
    ran: &AtomicU64,
) -> IsisResult {
    assert!(k > 0, "k must be at least 1");
    // The generation being evaluated and its best value so far (at its
    // end, the value of the incumbent the next generation starts from).
    let mut current = (u64::MAX, f64::INFINITY);
    minimise(
        |x, g| {
            if current.0 != g {
                on_generation(g, current.1);
                current = (g, f64::INFINITY);
            }
            let v = worst_part(parts, x, g * k..(g + 1) * k, current.1, ran);
            current.1 = current.1.min(v);
            v
        },
        bounds,
        x0,
        cfg,
        seed,
    )
}

/// What `surveil tune` tunes and how hard.
#[derive(Clone, Debug)]
pub struct TuneOptions {
    /// The variant whose weights are tuned (default: the first).
    pub variant: Option<String>,
    /// Trials per evaluation, generations, candidates per generation;
    /// `None`: [`TuneOptions::budget`]'s.
    pub trials: Option<u64>,
    pub generations: Option<usize>,
    pub population: Option<usize>,
    /// One set of weights per UAV instead of one shared set (MRP).
    pub per_uav: bool,
    /// Seed of the ISIS sampling.
    pub seed: u64,
    pub progress: bool,
}

/// How hard a tuning run works.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    pub trials: u64,
    pub generations: usize,
    pub population: usize,
}

impl TuneOptions {
    /// The budget for `params` parameters, what the options leave out
    /// filled by the rule: **population at least twice the parameters**
    /// (and 4), so that a generation samples every direction of the box
    /// about twice; **50 generations**, enough for ISIS's width to shrink
    /// from 0.25 to 1e-3 of the box with a dozen successes between
    /// (`IsisConfig`); **16 trials an evaluation**, the start positions
    /// every candidate of a generation shares (a worst age's spread over
    /// starts is 3–6 % of its mean in Table 1, so 16 resolve about 1–1.5 %).
    pub fn budget(&self, params: usize) -> Budget {
        Budget {
            trials: self.trials.unwrap_or(16),
            generations: self.generations.unwrap_or(50),
            population: self.population.unwrap_or((2 * params).max(4)),
        }
    }

    /// A line for each way the budget falls short of the rule.
    pub fn budget_warnings(b: &Budget, params: usize) -> Vec<String> {
        let mut out = vec![];
        if b.population < 2 * params {
            out.push(format!(
                "population {} is less than twice the {params} parameters",
                b.population
            ));
        }
        if b.generations < 50 {
            out.push(format!("{} generations are fewer than 50", b.generations));
        }
        if !(16..=32).contains(&b.trials) {
            out.push(format!("{} trials an evaluation, outside 16-32", b.trials));
        }
        out
    }
}

/// Tuning trials are numbered from here, so that no tuning evaluation
/// sees the start positions of the scenario's own trials `0..trials`,
/// on which the result is checked.
pub const TUNING_TRIAL_OFFSET: u64 = 1_000_000;

/// Why a scenario cannot be tuned.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// No variant of that name.
    #[error("no variant named {0:?} (variants: {1})")]
    NoSuchVariant(String, String),
    /// The variant's policy has no weights to tune.
    #[error("variant {0:?} uses policy {1:?}, which has no tunable parameters")]
    NotTunable(String, String),
}

/// The variant `name` of `sc` (default: its first).
pub fn pick_variant(sc: &Scenario, name: Option<&str>) -> Result<ResolvedVariant, TuneError> {
    let variants = sc.variants();
    let names = variants
        .iter()
        .map(|v| v.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    match name {
        Some(n) => variants
            .iter()
            .find(|v| v.name == n)
            .cloned()
            .ok_or_else(|| TuneError::NoSuchVariant(n.to_owned(), names)),
        None => Ok(variants[0].clone()),
    }
}

/// The ISIS settings of a budget.
pub fn isis_config(b: &Budget) -> IsisConfig {
    IsisConfig {
        generations: b.generations,
        population: b.population,
        ..IsisConfig::default()
    }
}

/// A generations bar whose message is the best value so far.
pub fn generation_bar(show: bool, b: &Budget, prefix: &str) -> indicatif::ProgressBar {
    crate::progress::bar(show, b.generations as u64, prefix, "generations")
}

/// What [`tune_parts`] reports to a bar.
pub fn on_bar(bar: &indicatif::ProgressBar) -> impl Fn(u64, f64) + Sync + '_ {
    move |g, best| {
        bar.set_position(g);
        if best.is_finite() {
            bar.set_message(format!("best so far {best:.3}"));
        }
    }
}

/// Tunes a variant's weights with ISIS on the real objective (mean worst
/// age over `trials` seeded trials per evaluation, common to every
/// candidate of a generation), starting from the variant's current
/// weights, then checks the result against the analytic weights on the
/// scenario's own trials.
pub fn tune_scenario(sc: &Scenario, name: &str, opts: &TuneOptions) -> anyhow::Result<WeightsFile> {
    let variant = pick_variant(sc, opts.variant.as_deref())?;
    let env = TuneEnv::new(
        sc.uav.speed,
        sc.uav.count as usize,
        opts.per_uav,
        sc.swarm_scale(),
    );
    let tunable = variant
        .policy
        .tunable(&env)
        .ok_or_else(|| TuneError::NotTunable(variant.name.clone(), variant.policy.label()))?;
    let budget = opts.budget(tunable.start.len());
    for w in TuneOptions::budget_warnings(&budget, tunable.start.len()) {
        eprintln!("surveil: warning: tune {name}: {w}");
    }
    let with = |policy: PolicySpec| ResolvedVariant {
        policy,
        ..variant.clone()
    };
    let seed = sc.seed;
    let parts = [Part {
        build: Box::new(|x: &[f64], trial: u64| {
            sc.trial(
                &with(variant.policy.tuned(x, &env)),
                seed,
                TUNING_TRIAL_OFFSET + trial,
            )
        }),
        scale: 1.0,
    }];
    let bar = generation_bar(
        opts.progress,
        &budget,
        &format!("tune {name}/{}", variant.name),
    );
    let ran = AtomicU64::new(0);
    let result = tune_parts(
        &parts,
        budget.trials,
        &tunable.bounds,
        Some(&tunable.start),
        &isis_config(&budget),
        opts.seed,
        &on_bar(&bar),
        &ran,
    );
    bar.finish_and_clear();
    let tuned = variant.policy.tuned(&result.best, &env);
    let check = |policy: &PolicySpec| {
        let v = with(policy.clone());
        mean_worst_age(
            &|_: &[f64], t| sc.trial(&v, seed, t),
            &[],
            0..sc.trials as u64,
        )
    };
    let reference = variant
        .policy
        .reference(&env)
        .unwrap_or_else(|| variant.policy.clone());
    let tuning = Tuning {
        scenario: name.to_owned(),
        variant: variant.name.clone(),
        trials_per_evaluation: budget.trials,
        generations: budget.generations,
        population: budget.population,
        isis_seed: opts.seed,
        per_uav: opts.per_uav,
        evaluations: result.evaluations,
        trials_run: Some(ran.into_inner()),
        check_trials: sc.trials,
        tuned_worst_age: check(&tuned),
        analytic_worst_age: check(&reference),
    };
    Ok(WeightsFile::of(&tuned, Some(tuning)))
}

#[cfg(test)]
#[path = "tune_tests.rs"]
mod tests;
