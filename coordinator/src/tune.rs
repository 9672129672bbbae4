//! Tuning policy parameters with ISIS (paper §2: `w0`; §3: the MRP
//! weights). The objective is the system objective itself: the mean, over
//! `K` seeded trials, of each trial's worst age after the warm-up. Trials
//! run in parallel with rayon; each result lands in its trial's slot and
//! the worst ages are integers summed in trial order, so the objective,
//! and with it the whole tuning run, is the same for any thread count.
//!
//! Common random numbers: generation `g` of ISIS evaluates every candidate
//! on the trials `g·K .. g·K + K`, so candidates are compared on the same
//! start positions, and each generation sees fresh ones.
//!
//! [`SquareSetting`] builds the paper's single-area trials (unit-free
//! square, random starts) for the tuning examples and policy tests.

use crate::run::TrialSetup;
use crate::run::inline::run_trial;
use rayon::prelude::*;
use surveil_agents::optimize::isis::{IsisConfig, IsisResult, minimise};
use surveil_agents::{AgentConfig, PolicySpec};
use surveil_world::rng::{Purpose, stream, uniform};
use surveil_world::{AgeMap, Grid, Point, Pose, WorldConfig};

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
/// setups `build` returns. The result holds the best parameters, their
/// values and the per-generation history.
pub fn tune<F>(
    build: F,
    k: u64,
    bounds: &[(f64, f64)],
    x0: Option<&[f64]>,
    cfg: &IsisConfig,
    seed: u64,
) -> IsisResult
where
    F: Fn(&[f64], u64) -> TrialSetup + Sync,
{
    assert!(k > 0, "k must be at least 1");
    minimise(
        |x, g| mean_worst_age(&build, x, g * k..(g + 1) * k),
        bounds,
        x0,
        cfg,
        seed,
    )
}

/// A square target area of `n × n` cells of side `cell`, `uavs` UAVs of
/// speed `speed` starting at uniformly random positions and headings (all
/// cell ages zero at tick 0), with the paper's footprint radius
/// `cell / 2`.
#[derive(Clone, Debug, PartialEq)]
pub struct SquareSetting {
    pub n: u32,
    pub cell: f64,
    /// Length units per tick.
    pub speed: f64,
    pub uavs: u32,
    pub ticks: i64,
    /// Ticks excluded from the worst age.
    pub warmup: i64,
    /// Scenario seed of the start positions and agent streams.
    pub seed: u64,
}

impl SquareSetting {
    /// The paper's Fig. 5/6 setting: unit square, `r_sensor = 0.025`
    /// (20×20 cells of 0.05), `V = 0.03`; 6000 ticks with 2000 of warm-up,
    /// several cycles of the 400-tick lower bound.
    pub fn fig5() -> Self {
        Self {
            n: 20,
            cell: 0.05,
            speed: 0.03,
            uavs: 1,
            ticks: 6000,
            warmup: 2000,
            seed: 1,
        }
    }

    /// The paper's Fig. 8 setting: unit square, `r_sensor = 0.02` (25×25
    /// cells of 0.04), `V = 0.04`: one cell per tick, lower bound 625.
    pub fn fig8() -> Self {
        Self {
            n: 25,
            cell: 0.04,
            speed: 0.04,
            uavs: 1,
            ticks: 5000,
            warmup: 2000,
            seed: 1,
        }
    }

    pub fn grid(&self) -> Grid {
        Grid::new(self.n, self.n, self.cell)
    }

    /// Trial `trial` flown with `policy` by every UAV.
    pub fn setup(&self, policy: &PolicySpec, trial: u64) -> TrialSetup {
        let grid = self.grid();
        let r_sensor = self.cell / 2.0;
        let starts: Vec<Pose> = (0..self.uavs)
            .map(|u| {
                let mut r = stream(self.seed, trial, u as u64, Purpose::Starts);
                let pos = Point::new(
                    uniform(&mut r, 0.0, grid.width()),
                    uniform(&mut r, 0.0, grid.height()),
                );
                let heading = uniform(&mut r, -std::f64::consts::PI, std::f64::consts::PI);
                Pose { pos, heading }
            })
            .collect();
        let initial = AgeMap::for_grid(&grid);
        let agents = (0..self.uavs)
            .map(|u| AgentConfig {
                uav: u,
                grid,
                r_sensor,
                speed: self.speed,
                policy: policy.clone(),
                initial: initial.clone(),
                seed: self.seed,
                trial,
            })
            .collect();
        TrialSetup {
            trial,
            world: WorldConfig {
                grid,
                r_sensor,
                speed: self.speed,
                motion: Default::default(),
                ticks: self.ticks,
            },
            starts,
            initial,
            agents,
            warmup: self.warmup,
            record_paths: false,
            failures: vec![],
            deadline_ms: crate::run::DEFAULT_DEADLINE_MS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> SquareSetting {
        SquareSetting {
            n: 5,
            cell: 0.2,
            speed: 0.12,
            uavs: 1,
            ticks: 300,
            warmup: 100,
            seed: 3,
        }
    }

    fn build(x: &[f64], t: u64) -> TrialSetup {
        tiny().setup(
            &PolicySpec::Target {
                w0: Some(x[0]),
                distance: Default::default(),
            },
            t,
        )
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
                .install(|| tune(build, 3, &[(-30.0, 0.0)], None, &cfg, 9))
        };
        let one = run(1);
        assert_eq!(one, run(3));
        assert_eq!(one.evaluations, 4 * 4);
    }

    #[test]
    fn generation_g_uses_trials_g_k_to_g_k_plus_k() {
        let x = [-8.0];
        let r = tune(
            build,
            2,
            &[(-8.0, -8.0)],
            Some(&x),
            &IsisConfig {
                population: 1,
                generations: 3,
                ..IsisConfig::default()
            },
            0,
        );
        for h in &r.history {
            let g = h.index;
            assert_eq!(
                h.incumbent_value,
                mean_worst_age(&build, &x, 2 * g..2 * g + 2)
            );
        }
    }

    #[test]
    fn starts_lie_inside_and_differ_per_trial() {
        let s = SquareSetting { uavs: 3, ..tiny() };
        let spec = PolicySpec::Random {};
        let (a, b) = (s.setup(&spec, 0), s.setup(&spec, 1));
        assert_ne!(a.starts, b.starts);
        assert_eq!(a.starts, s.setup(&spec, 0).starts);
        for p in a.starts.iter().chain(&b.starts) {
            assert!((0.0..=1.0).contains(&p.pos.x) && (0.0..=1.0).contains(&p.pos.y));
        }
    }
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
    /// One `(w0, w1)` pair per UAV instead of one shared pair (MRP).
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
    #[error("variant {0:?} uses policy {1:?}, which has no tunable weights (target and mrp do)")]
    NotTunable(String, String),
}

/// Tunes a variant's weights with ISIS on the real objective (mean worst
/// age over `trials` seeded trials per evaluation, common to every
/// candidate of a generation), then checks the result against the
/// analytic weights on the scenario's own trials.
pub fn tune_scenario(
    sc: &crate::scenario::Scenario,
    name: &str,
    opts: &TuneOptions,
) -> anyhow::Result<crate::weights::WeightsFile> {
    use crate::weights::{Tuning, WeightsFile};
    use surveil_agents::policy::mrp::MrpWeights;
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
    let policy = match &variant.policy {
        PolicySpec::Target { .. } => "target",
        PolicySpec::Mrp { .. } => "mrp",
        other => return Err(TuneError::NotTunable(variant.name.clone(), other.name()).into()),
    };
    let speed = sc.uav.speed;
    let uavs = sc.uav.count as usize;
    // Search box in units of 1/V: w0 in [-10, 0] (never reward distance),
    // w1 in [-10, 20] (the analytic +1 well inside; crowding-averse
    // weights up to 20 cells' worth of peer distance).
    let pairs = if policy == "target" {
        0
    } else if opts.per_uav {
        uavs
    } else {
        1
    };
    let (bounds, x0): (Vec<(f64, f64)>, Vec<f64>) = if policy == "target" {
        (vec![(-10.0, 0.0)], vec![-1.0])
    } else {
        // Start from the variant's current weights (its weights file, if
        // any, else the analytic ones), clamped into the box by ISIS.
        let current: Vec<MrpWeights> = (0..pairs as u32)
            .map(|u| variant.policy.mrp_weights(u, speed))
            .collect();
        (
            (0..pairs)
                .flat_map(|_| [(-10.0, 0.0), (-10.0, 20.0)])
                .collect(),
            WeightsFile::to_params(policy, &current, speed),
        )
    };
    let with = |x: &[f64]| {
        let w = WeightsFile::from_params(policy, x, speed, uavs);
        let mut v = variant.clone();
        v.policy = w
            .apply(&variant.policy)
            .expect("weights fit the policy they were made for");
        v
    };
    let seed = sc.seed;
    let build = |x: &[f64], trial: u64| sc.trial_setup(&with(x), seed, TUNING_TRIAL_OFFSET + trial);
    let cfg = IsisConfig {
        generations: opts.generations,
        population: opts.population,
        ..IsisConfig::default()
    };
    let bar = if opts.progress {
        let b = indicatif::ProgressBar::new(opts.generations as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix} [{bar:30}] generation {pos}/{len} ({eta} left) {msg}",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        b.set_prefix(format!("tune {name}/{}", variant.name));
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let k = opts.trials;
    let last_gen = std::sync::atomic::AtomicU64::new(u64::MAX);
    let result = minimise(
        |x, g| {
            if last_gen.swap(g, std::sync::atomic::Ordering::Relaxed) != g {
                bar.set_position(g);
            }
            mean_worst_age(&build, x, g * k..(g + 1) * k)
        },
        &bounds,
        Some(&x0),
        &cfg,
        opts.seed,
    );
    bar.finish_and_clear();
    let check = 0..sc.trials as u64;
    let own = |v: &crate::scenario::ResolvedVariant, t: u64| sc.trial_setup(v, seed, t);
    let tuned_v = with(&result.best);
    let analytic_x = if policy == "target" {
        vec![-1.0]
    } else {
        WeightsFile::to_params(policy, &vec![MrpWeights::analytic(speed); pairs], speed)
    };
    let analytic_v = with(&analytic_x);
    let tuned = mean_worst_age(&|_: &[f64], t| own(&tuned_v, t), &[], check.clone());
    let analytic = mean_worst_age(&|_: &[f64], t| own(&analytic_v, t), &[], check);
    let mut file = WeightsFile::from_params(policy, &result.best, speed, uavs);
    file.tuning = Some(Tuning {
        scenario: name.to_owned(),
        variant: variant.name.clone(),
        trials_per_evaluation: k,
        generations: opts.generations,
        population: opts.population,
        isis_seed: opts.seed,
        per_uav: opts.per_uav,
        evaluations: result.evaluations,
        check_trials: sc.trials,
        tuned_worst_age: tuned,
        analytic_worst_age: analytic,
    });
    Ok(file)
}
