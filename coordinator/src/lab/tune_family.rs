//! `surveil tune A.toml B.toml … --held-out C.toml …`: one shared set of
//! a policy's parameters for a family of scenarios (areas, shapes, swarm
//! sizes, sensing rules), so that it works where it was not tuned.
//!
//! **The objective** is the worst, over the training scenarios, of each
//! one's mean worst age over its lower bound (`Scenario::lower_bound`):
//! a ratio, so that a scenario of long ages does not outweigh one of
//! short ages, and the worst, so that the pair is robust rather than good
//! on average. Each scenario's variant is built from the same parameter
//! vector through its own [`TuneEnv`] (MRP's scaled units,
//! `surveil_agents::scale`, make one vector mean the same in each).
//! Trials, common random numbers and the early stop are those of
//! [`crate::lab::tune`].
//!
//! **The check** runs every training and held-out scenario on its own
//! trials (`0..trials`, which no tuning evaluation uses) with the tuned
//! parameters and with each of the scenario's other variants (the target
//! policy, say), and records the ratios, so that a held-out scenario the
//! pair does badly on is in the file, not hidden.

use crate::lab::scenario::{ResolvedVariant, Scenario};
use crate::lab::tune::{
    Part, TUNING_TRIAL_OFFSET, TuneError, TuneOptions, generation_bar, isis_config, mean_worst_age,
    on_bar, pick_variant, tune_parts,
};
use crate::lab::weights::WeightsFile;
pub use crate::lab::weights::{FamilyCheck, FamilyTuning};
use std::sync::atomic::AtomicU64;
use surveil_agents::TuneEnv;

/// A scenario of the family, by the name it was given.
pub struct Member {
    pub name: String,
    pub scenario: Scenario,
}

/// Tunes one shared parameter vector of variant `opts.variant` (default:
/// each scenario's first) over `train`, then checks it on `train` and
/// `held_out`. The vector starts from the first scenario's variant.
pub fn tune_family(
    train: &[Member],
    held_out: &[Member],
    opts: &TuneOptions,
) -> anyhow::Result<WeightsFile> {
    anyhow::ensure!(!train.is_empty(), "no scenario to tune on");
    anyhow::ensure!(
        !opts.per_uav,
        "a family shares one set: --per-uav does not apply"
    );
    let setup = |m: &Member| -> anyhow::Result<(ResolvedVariant, TuneEnv)> {
        let v = pick_variant(&m.scenario, opts.variant.as_deref())?;
        let sc = &m.scenario;
        let env = TuneEnv::new(sc.uav.speed, sc.uav.count as usize, false, sc.swarm_scale());
        Ok((v, env))
    };
    let members: Vec<_> = train.iter().map(setup).collect::<anyhow::Result<_>>()?;
    let (first, first_env) = &members[0];
    let tunable = first
        .policy
        .tunable(first_env)
        .ok_or_else(|| TuneError::NotTunable(first.name.clone(), first.policy.label()))?;
    for (m, (v, env)) in train.iter().zip(&members) {
        let t = v.policy.tunable(env).map(|t| t.names);
        anyhow::ensure!(
            v.policy.name() == first.policy.name() && t.as_ref() == Some(&tunable.names),
            "{}: variant {:?} does not tune the parameters of {}'s ({})",
            m.name,
            v.name,
            train[0].name,
            tunable.names.join(", ")
        );
    }
    let budget = opts.budget(tunable.start.len());
    for w in TuneOptions::budget_warnings(&budget, tunable.start.len()) {
        eprintln!("surveil: warning: tune family: {w}");
    }
    let parts: Vec<Part> = train
        .iter()
        .zip(&members)
        .map(|(m, (v, env))| {
            let sc = &m.scenario;
            Part {
                build: Box::new(move |x: &[f64], t: u64| {
                    let variant = ResolvedVariant {
                        policy: v.policy.tuned(x, env),
                        ..v.clone()
                    };
                    sc.trial(&variant, sc.seed, TUNING_TRIAL_OFFSET + t)
                }),
                scale: sc.lower_bound(),
            }
        })
        .collect();
    let bar = generation_bar(opts.progress, &budget, "tune family (worst ratio)");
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
    let mut checks = vec![];
    for (m, held) in train
        .iter()
        .map(|m| (m, false))
        .chain(held_out.iter().map(|m| (m, true)))
    {
        let (v, env) = setup(m)?;
        checks.push(check(m, &v, &v.policy.tuned(&result.best, &env), held));
    }
    let tuned = first.policy.tuned(&result.best, first_env);
    let mut file = WeightsFile::of(&tuned, None);
    file.family = Some(FamilyTuning {
        train: train.iter().map(|m| m.name.clone()).collect(),
        held_out: held_out.iter().map(|m| m.name.clone()).collect(),
        variant: first.name.clone(),
        trials_per_evaluation: budget.trials,
        generations: budget.generations,
        population: budget.population,
        isis_seed: opts.seed,
        evaluations: result.evaluations,
        trials_run: ran.into_inner(),
        objective: result.best_value,
        checks,
    });
    Ok(file)
}

/// `m` on its own trials with `tuned` in place of `variant`'s policy, and
/// with each of its other variants.
fn check(
    m: &Member,
    variant: &ResolvedVariant,
    tuned: &surveil_agents::PolicySpec,
    held_out: bool,
) -> FamilyCheck {
    let sc = &m.scenario;
    let bound = sc.lower_bound();
    let ratio = |v: &ResolvedVariant| {
        mean_worst_age(
            &|_: &[f64], t| sc.trial(v, sc.seed, t),
            &[],
            0..sc.trials as u64,
        ) / bound
    };
    let mine = ResolvedVariant {
        policy: tuned.clone(),
        ..variant.clone()
    };
    FamilyCheck {
        scenario: m.name.clone(),
        held_out,
        lower_bound: bound,
        trials: sc.trials,
        tuned_ratio: ratio(&mine),
        others: sc
            .variants()
            .iter()
            .filter(|o| o.name != variant.name)
            .map(|o| (o.name.clone(), ratio(o)))
            .collect(),
    }
}

/// The checks as a table for stderr.
pub fn table(f: &FamilyTuning) -> String {
    let mut out = format!(
        "family tuned on {} scenarios ({} held out): worst training ratio {:.3} in the last generation; {} evaluations, {} trials\n",
        f.train.len(),
        f.held_out.len(),
        f.objective,
        f.evaluations,
        f.trials_run
    );
    for c in &f.checks {
        let others: Vec<String> = c
            .others
            .iter()
            .map(|(n, r)| format!("{n} {r:.3}"))
            .collect();
        out.push_str(&format!(
            "  {:28} {:9} bound {:8.1}  tuned {:.3}  {}\n",
            c.scenario,
            if c.held_out { "held out" } else { "train" },
            c.lower_bound,
            c.tuned_ratio,
            others.join("  ")
        ));
    }
    out
}
