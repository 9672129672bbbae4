//! Running a scenario: every (variant, trial) pair as an independent trial,
//! in parallel, and the statistics over trials.
//!
//! Trial `k` of every variant uses the same seeded starts and initial ages,
//! so variants are compared on common random numbers. Results are gathered
//! in (variant, trial) order whatever the thread count, and every figure is
//! a function of the scenario and seed alone.

use crate::lab::scenario::Scenario;
use crate::runtime::{RunMode, TrialOutcome, TrialSetup};
use rayon::prelude::*;

pub mod summary;

use summary::{Bounds, RunResults, Summary, mean_curves, mean_weighted, summarise};

/// How to run a scenario.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Overrides the scenario's seed.
    pub seed: Option<u64>,
    /// Overrides the scenario's trial count.
    pub trials: Option<u32>,
    /// Show a progress bar (hidden anyway when stderr is not a terminal).
    pub progress: bool,
    /// Keep UAV paths (for pictures) of the first trial of each variant.
    pub record_paths: bool,
    /// How each trial runs; the results do not depend on it.
    pub mode: RunMode,
    /// Run even when the memory estimate exceeds what the machine has
    /// available ([`crate::lab::limits`]).
    pub force: bool,
    /// Where the scenario came from (its file), for error messages;
    /// default: its name.
    pub origin: Option<String>,
    /// Write a trace of every trial ([`crate::lab::trace`]); it changes no
    /// figure of the results.
    pub trace: Option<crate::lab::trace::TraceOptions>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            seed: None,
            trials: None,
            progress: true,
            record_paths: false,
            mode: RunMode::Inline,
            force: false,
            origin: None,
            trace: None,
        }
    }
}

/// Runs one trial; tests pass their own (processes mode with options).
pub type TrialRunner<'a> = dyn Fn(&TrialSetup) -> anyhow::Result<TrialOutcome> + Sync + 'a;

/// Runs every (variant, trial) of a scenario in `opts.mode`, in parallel,
/// after checking that the machine has the memory for it.
pub fn run_scenario(sc: &Scenario, name: &str, opts: &RunOptions) -> anyhow::Result<RunResults> {
    let mode = opts.mode;
    run_scenario_with(sc, name, opts, &|s| Ok(crate::runtime::run_trial(mode, s)?))
}

/// As [`run_scenario`], with a caller-chosen way to run each trial.
pub fn run_scenario_with(
    sc: &Scenario,
    name: &str,
    opts: &RunOptions,
    runner: &TrialRunner,
) -> anyhow::Result<RunResults> {
    let seed = opts.seed.unwrap_or(sc.seed);
    let trials = opts.trials.unwrap_or(sc.trials);
    let origin = opts.origin.as_deref().unwrap_or(name);
    if !opts.force {
        let available = crate::lab::limits::available_memory();
        let parallel = rayon::current_num_threads();
        crate::lab::limits::check_memory(sc, origin, trials, parallel, opts.mode, available)?;
    }
    if let Some(t) = &opts.trace {
        if !crate::lab::trace::BUILT {
            return Err(crate::lab::trace::TraceError::NotBuilt.into());
        }
        if !opts.force {
            crate::lab::trace::check_size(sc, origin, trials, opts.mode, &t.beliefs, &t.out)?;
        }
        crate::lab::trace::clear(&t.out)?;
    }
    let variants = sc.variants();
    let jobs: Vec<(usize, u64)> = (0..variants.len())
        .flat_map(|v| (0..trials as u64).map(move |t| (v, t)))
        .collect();
    let bar = crate::progress::bar(opts.progress, jobs.len() as u64, name, "trials");
    let outcomes: Vec<anyhow::Result<TrialOutcome>> = jobs
        .par_iter()
        .map(|&(v, t)| {
            let mut setup = sc.trial(&variants[v], seed, t);
            setup.record_paths = (opts.record_paths && t == 0)
                .then(|| crate::lab::plot::positions_drawn(setup.uavs()));
            setup.trace = opts.trace.as_ref().map(|o| o.request(sc.uav.count));
            let mut out = runner(&setup);
            if let (Some(o), Ok(outcome)) = (&opts.trace, &mut out) {
                // Written as the trial ends, then dropped: a run holds at
                // most one trace per trial running.
                if let Some(trace) = outcome.trace.take() {
                    let g = &setup.world.grid;
                    let written = crate::lab::trace::write_trial(
                        &o.out,
                        &variants[v].name,
                        t,
                        g,
                        trace,
                        &outcome.series,
                    );
                    if let Err(e) = written {
                        out = Err(e.into());
                    }
                }
            }
            bar.inc(1);
            out
        })
        .collect();
    bar.finish_and_clear();
    let outcomes = outcomes.into_iter().collect::<anyhow::Result<Vec<_>>>()?;
    if let Some(t) = &opts.trace {
        crate::lab::trace::write_manifest(
            &t.out,
            &trace_manifest(sc, name, seed, trials, opts.mode, t),
        )?;
    }
    Ok(assemble(sc, name, seed, trials, outcomes))
}

/// The results of scenario `sc` (seed `seed`, `trials` trials) from its
/// trials' outcomes in (variant, trial) order: what a run computes once
/// its trials are done, and what a sharded sweep's merge computes from
/// the outcomes its shards saved, so both give the same bytes.
pub fn assemble(
    sc: &Scenario,
    name: &str,
    seed: u64,
    trials: u32,
    outcomes: Vec<TrialOutcome>,
) -> RunResults {
    let variants = sc.variants();
    let lower_bound = sc.lower_bound();
    let alive_lower_bound = sc.alive_lower_bound();
    let cyclic_bound = sc.cyclic_bound();
    let weighted_bound = sc.weighted_lower_bound();
    let events = crate::lab::recovery::events(sc);
    let mut summaries = vec![];
    let mut curves = vec![];
    let mut weighted = vec![];
    let mut paths = vec![];
    for (v, variant) in variants.iter().enumerate() {
        let runs = &outcomes[v * trials as usize..(v + 1) * trials as usize];
        summaries.push(summarise(
            variant,
            runs,
            Bounds {
                lower: lower_bound,
                alive: alive_lower_bound,
                cyclic: cyclic_bound,
                weighted: weighted_bound,
            },
            &events,
        ));
        curves.push(mean_curves(runs));
        weighted.push(mean_weighted(runs));
        paths.push(runs[0].paths.clone());
    }
    let summary = Summary {
        scenario: name.to_owned(),
        seed,
        trials,
        ticks: sc.ticks,
        warmup: sc.warmup,
        cells: sc.grid().len(),
        uavs: sc.uav.count,
        sensing: sc.sensing(),
        lower_bound,
        alive_lower_bound,
        alive_uavs: alive_lower_bound.map(|_| sc.alive_uavs().len() as u32),
        cyclic_bound,
        recharge_bound: sc.recharge_bound(),
        ratio_not_a_result: sc.shorter_than_bound(),
        variants: summaries,
    };
    let timing = (0..variants.len())
        .map(|v| {
            let runs = &outcomes[v * trials as usize..(v + 1) * trials as usize];
            runs.iter().map(|o| o.timing.clone()).collect()
        })
        .collect();
    RunResults {
        summary,
        curves,
        weighted,
        paths,
        grid: sc.grid(),
        timing,
        events,
    }
}

/// The manifest of the trace `opts` wrote for this run.
fn trace_manifest(
    sc: &Scenario,
    name: &str,
    seed: u64,
    trials: u32,
    mode: RunMode,
    opts: &crate::lab::trace::TraceOptions,
) -> crate::lab::trace::Manifest {
    let inline = mode == RunMode::Inline;
    crate::lab::trace::Manifest {
        format: "surveil-trace".into(),
        version: crate::lab::trace::TRACE_VERSION,
        scenario: name.to_owned(),
        seed,
        ticks: sc.ticks,
        warmup: sc.warmup,
        uavs: sc.uav.count,
        lower_bound: sc.lower_bound(),
        grid: crate::lab::trace::layout::GridInfo::of(&sc.grid()),
        mode,
        beliefs: inline,
        belief_maps: match inline {
            true => opts.request(sc.uav.count).belief_maps,
            false => vec![],
        },
        variants: sc.variants().iter().map(|v| v.name.clone()).collect(),
        trials,
        tables: crate::lab::trace::Manifest::table_list(),
    }
}
