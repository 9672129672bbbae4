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
//! The tuner knows nothing of the policy it tunes: the policy hands out its
//! weights as a parameter vector in units of `1/V` with a search box
//! (`surveil_agents::Weights`) and takes new ones back.

use crate::lab::scenario::{ResolvedVariant, Scenario};
use crate::lab::weights::{Tuning, WeightsFile};
use crate::runtime::TrialSetup;
use crate::runtime::inline::run_trial;
use rayon::prelude::*;
use surveil_agents::optimize::isis::{IsisConfig, IsisResult, minimise};
use surveil_agents::{PolicySpec, TuneEnv};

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

/// Tunes `params` in the box `bounds` by ISIS, minimising the mean worst
/// age over `k` trials per evaluation (see the module doc for which).
/// `seed` drives the ISIS sampling only; trial randomness comes from the
/// setups `build` returns. `on_generation` is told each generation index
/// as it starts (for a progress bar).
pub fn tune<F>(
    build: F,
    k: u64,
    bounds: &[(f64, f64)],
    x0: Option<&[f64]>,
    cfg: &IsisConfig,
    seed: u64,
    on_generation: &(dyn Fn(u64) + Sync),
) -> IsisResult
where
    F: Fn(&[f64], u64) -> TrialSetup + Sync,
{
    assert!(k > 0, "k must be at least 1");
    let last = std::sync::atomic::AtomicU64::new(u64::MAX);
    minimise(
        |x, g| {
            if last.swap(g, std::sync::atomic::Ordering::Relaxed) != g {
                on_generation(g);
            }
            mean_worst_age(&build, x, g * k..(g + 1) * k)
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
    /// Trials per evaluation.
    pub trials: u64,
    pub generations: usize,
    pub population: usize,
    /// One set of weights per UAV instead of one shared set (MRP).
    pub per_uav: bool,
    /// Seed of the ISIS sampling.
    pub seed: u64,
    pub progress: bool,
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

/// Tunes a variant's weights with ISIS on the real objective (mean worst
/// age over `trials` seeded trials per evaluation, common to every
/// candidate of a generation), starting from the variant's current
/// weights, then checks the result against the analytic weights on the
/// scenario's own trials.
pub fn tune_scenario(sc: &Scenario, name: &str, opts: &TuneOptions) -> anyhow::Result<WeightsFile> {
    let variants = sc.variants();
    let names = variants
        .iter()
        .map(|v| v.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    let variant = match &opts.variant {
        Some(n) => variants
            .iter()
            .find(|v| &v.name == n)
            .ok_or_else(|| TuneError::NoSuchVariant(n.clone(), names))?,
        None => &variants[0],
    };
    let env = TuneEnv::new(sc.uav.speed, sc.uav.count as usize, opts.per_uav);
    let tunable = variant
        .policy
        .tunable(&env)
        .ok_or_else(|| TuneError::NotTunable(variant.name.clone(), variant.policy.label()))?;
    let with = |policy: PolicySpec| ResolvedVariant {
        policy,
        ..variant.clone()
    };
    let seed = sc.seed;
    let build = |x: &[f64], trial: u64| {
        sc.trial(
            &with(variant.policy.tuned(x, &env)),
            seed,
            TUNING_TRIAL_OFFSET + trial,
        )
    };
    let cfg = IsisConfig {
        generations: opts.generations,
        population: opts.population,
        ..IsisConfig::default()
    };
    let bar = crate::progress::bar(
        opts.progress,
        opts.generations as u64,
        &format!("tune {name}/{}", variant.name),
        "generations",
    );
    let result = tune(
        build,
        opts.trials,
        &tunable.bounds,
        Some(&tunable.start),
        &cfg,
        opts.seed,
        &|g| bar.set_position(g),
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
        .reference()
        .unwrap_or_else(|| variant.policy.clone());
    let tuning = Tuning {
        scenario: name.to_owned(),
        variant: variant.name.clone(),
        trials_per_evaluation: opts.trials,
        generations: opts.generations,
        population: opts.population,
        isis_seed: opts.seed,
        per_uav: opts.per_uav,
        evaluations: result.evaluations,
        check_trials: sc.trials,
        tuned_worst_age: check(&tuned),
        analytic_worst_age: check(&reference),
    };
    Ok(WeightsFile::of(&tuned, Some(tuning)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn tiny() -> Scenario {
        let text = "seed = 3\ntrials = 2\nticks = 300\nwarmup = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 1\nspeed = 0.12\nstart = \"random-point\"\n[policy]\npolicy = \"target\"\n";
        Scenario::parse(text, Path::new("tiny.toml")).unwrap()
    }

    fn build(x: &[f64], t: u64) -> TrialSetup {
        let sc = tiny();
        let policy = surveil_agents::PolicySpec::new(surveil_agents::policy::TargetSpec {
            w0: Some(x[0]),
            distance: Default::default(),
            search: Default::default(),
        });
        sc.trial(&sc.variant_with("t", &policy), sc.seed, t)
    }

    #[test]
    fn tuning_does_not_depend_on_the_thread_count() {
        let cfg = IsisConfig {
            population: 3,
            generations: 4,
            ..IsisConfig::default()
        };
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| tune(build, 3, &[(-30.0, 0.0)], None, &cfg, 9, &|_| {}))
        };
        let one = run(1);
        assert_eq!(one, run(3));
        assert_eq!(one.evaluations, 4 * 4);
    }

    #[test]
    fn generation_g_uses_trials_g_k_to_g_k_plus_k() {
        let x = [-8.0];
        let cfg = IsisConfig {
            population: 1,
            generations: 3,
            ..IsisConfig::default()
        };
        let r = tune(build, 2, &[(-8.0, -8.0)], Some(&x), &cfg, 0, &|_| {});
        for h in &r.history {
            let g = h.index;
            assert_eq!(
                h.incumbent_value,
                mean_worst_age(&build, &x, 2 * g..2 * g + 2)
            );
        }
    }

    #[test]
    fn a_policy_without_weights_is_not_tunable() {
        let text = "ticks = 30\n[area]\nr_sensor = 0.1\n[uav]\ncount = 1\nspeed = 0.1\n[policy]\npolicy = \"random\"\n";
        let sc = Scenario::parse(text, Path::new("r.toml")).unwrap();
        let opts = TuneOptions {
            variant: None,
            trials: 1,
            generations: 1,
            population: 1,
            per_uav: false,
            seed: 1,
            progress: false,
        };
        let e = tune_scenario(&sc, "r", &opts).unwrap_err();
        assert!(e.to_string().contains("no tunable parameters"), "{e}");
    }
}
