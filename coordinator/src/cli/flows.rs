//! What each command does with its arguments, over the library.

use super::args::*;
use crate::lab::experiment::{RunOptions, run_scenario};
use crate::lab::reproduce::{
    ReproduceOptions, Reproducible, reproduce_one, reproduce_study, select,
};
use crate::lab::scenario::Scenario;
use crate::lab::scenario::shipped;
use crate::lab::sweep::study::{self, Study};
use crate::lab::sweep::{self, Source, SweepError, SweepOptions};
use crate::lab::tune::{TuneOptions, tune_scenario};
use crate::lab::{catalog, output};
use crate::runtime::RunMode;

pub(super) fn run(args: RunArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    if let Some(dir) = &args.out {
        output::check_out_dir(dir)?;
    }
    let (mut sc, name) = match &args.scenario {
        Some(path) => Scenario::load_named(path)?,
        None => shipped::default_scenario()?,
    };
    if let Some(rule) = args.sensing {
        sc.sensing.rule = rule;
    }
    warn(args.scenario.as_deref(), &sc);
    let trace = trace_options(&args, &sc)?;
    let opts = RunOptions {
        seed: args.seed,
        trials: args.trials,
        progress: !args.common.quiet && !args.json,
        record_paths: args.out.is_some(),
        mode: args.mode,
        force: args.common.force,
        origin: args.scenario.as_ref().map(|p| p.display().to_string()),
        trace,
    };
    let results = run_scenario(&sc, &name, &opts)?;
    if let Some(dir) = &args.out {
        output::write_all(&results, dir)?;
        // The scenario as run, for `surveil report`.
        let text = match &args.scenario {
            Some(path) => std::fs::read_to_string(path)?,
            None => catalog::DEFAULT.1.to_owned(),
        };
        crate::files::write_atomic(&dir.join(output::SCENARIO_COPY), text.as_bytes())?;
    }
    if args.json {
        print!("{}", output::summary_json(&results));
    } else {
        print!("{}", output::table(&results));
    }
    Ok(())
}

/// A scenario's doubtful settings, on stderr (`file: ` first).
fn warn(file: Option<&std::path::Path>, sc: &Scenario) {
    for w in sc.warnings() {
        match file {
            Some(f) => eprintln!("surveil: warning: {}: {w}", f.display()),
            None => eprintln!("surveil: warning: {w}"),
        }
    }
}

/// What `--trace`, `--trace-beliefs` and the scenario's `[trace]` ask
/// for; `None` without a trace or without `--out`.
fn trace_options(
    args: &RunArgs,
    sc: &Scenario,
) -> anyhow::Result<Option<crate::lab::trace::TraceOptions>> {
    use crate::lab::scenario::trace_spec::{BeliefMaps, BeliefWord};
    use crate::lab::trace::{TraceOptions, TraceRefused};
    let Some(out) = &args.out else {
        return Ok(None);
    };
    if !args.trace && sc.trace.is_none() {
        return Ok(None);
    }
    let beliefs = match &args.trace_beliefs {
        Some(text) => {
            let b = BeliefMaps::parse(text)
                .map_err(|e| TraceRefused(format!("--trace-beliefs {e}")))?;
            b.check(sc.uav.count)
                .map_err(|e| TraceRefused(format!("--trace-beliefs {}: {}", text, e.allowed)))?;
            if args.mode != RunMode::Inline && b != BeliefMaps::Named(BeliefWord::None) {
                return Err(TraceRefused(format!(
                    "--trace-beliefs {text}: belief maps need --mode inline (in {:?} mode the agents run apart from the loop that writes the trace)",
                    args.mode
                ))
                .into());
            }
            b
        }
        None => sc.trace.clone().unwrap_or_default().beliefs,
    };
    Ok(Some(TraceOptions {
        out: out.clone(),
        beliefs,
    }))
}

pub(super) fn reproduce(args: ReproduceArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    output::check_out_dir(&args.out)?;
    let opts = ReproduceOptions {
        out: args.out,
        trials: args.trials,
        retune: args.retune,
        progress: !args.common.quiet,
        force: args.common.force,
    };
    for item in select(&args.name)? {
        match item {
            Reproducible::Experiment(name) => {
                let (results, secs) = reproduce_one(name, &opts)?;
                let dir = opts.out.join(name);
                eprintln!("{name}: {secs:.1} s, results in {}", dir.display());
                print!("{}", output::table(&results));
            }
            Reproducible::Study(name) => {
                let (results, secs) = reproduce_study(name, &opts)?;
                let dir = opts.out.join("studies").join(name);
                eprintln!("{name}: {secs:.1} s, results in {}", dir.display());
                print!("{}", sweep::results::table(&results));
            }
        }
    }
    Ok(())
}

pub(super) fn bench(args: BenchArgs) -> anyhow::Result<()> {
    use crate::lab::bench;
    let opts = bench::BenchOptions {
        quick: args.quick,
        numpy: args.numpy,
        numpy_script: Some(args.numpy_script),
        max_uavs: args.max_uavs,
        no_modes: args.no_modes,
    };
    let report = bench::run(&opts, &mut std::io::stdout())?;
    let mut differ: Vec<String> = report
        .rows
        .iter()
        .filter(|r| r.identical() == Some(false))
        .map(|r| r.work.label())
        .collect();
    differ.extend(
        report
            .modes
            .iter()
            .filter(|m| !m.identical)
            .map(|m| format!("{:?} mode, {} UAVs", m.mode, m.uavs)),
    );
    anyhow::ensure!(
        differ.is_empty(),
        "decisions differ (pruned against plain, or a mode against inline): {}",
        differ.join("; ")
    );
    Ok(())
}

pub(super) fn sweep(args: SweepArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let (Some(scenario), Some(out)) = (&args.scenario, &args.out) else {
        let Some(SweepMerge::Merge { out, shards }) = args.merge else {
            unreachable!("clap requires a scenario and --out without merge")
        };
        return super::shards::merge(&out, &shards);
    };
    let prepared = if study::is_study_file(scenario) {
        if !args.set.is_empty() {
            return Err(SweepError::Study {
                path: scenario.into(),
                reason: "a study file carries its own parameters; give no --set".into(),
            }
            .into());
        }
        Study::load(std::path::Path::new(scenario))?.prepare(args.trials)?
    } else {
        let source = Source::file_or_shipped(scenario)?;
        sweep::prepare(&source, &args.set, args.trials)?
    };
    output::check_out_dir(out)?;
    if args.slurm.is_some() {
        return super::shards::slurm(&args, &prepared);
    }
    let opts = SweepOptions {
        out: out.clone(),
        resume: args.resume,
        mode: args.mode,
        progress: !args.common.quiet,
        force: args.common.force,
    };
    if let Some(shard) = args.shard {
        return super::shards::shard(&prepared, shard, &opts);
    }
    let started = std::time::Instant::now();
    let results = sweep::run_sweep(&prepared, &opts)?;
    eprintln!(
        "{}: {} point(s) ({} resumed) in {:.1} s, results in {}",
        results.scenario,
        results.points.len(),
        results.resumed,
        started.elapsed().as_secs_f64(),
        opts.out.display()
    );
    print!("{}", sweep::results::table(&results));
    Ok(())
}

pub(super) fn tune(args: TuneArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let load = |names: &[String]| -> anyhow::Result<Vec<crate::lab::tune_family::Member>> {
        names
            .iter()
            .map(|n| {
                let (scenario, name) = shipped::scenario_or_file(n)?;
                Ok(crate::lab::tune_family::Member { name, scenario })
            })
            .collect()
    };
    let train = load(&args.scenarios)?;
    let held_out = load(&args.held_out)?;
    if let Some(out) = &args.out {
        output::check_out_file(out)?;
    }
    let opts = TuneOptions {
        variant: args.variant,
        trials: args.trials,
        generations: args.generations.map(|g| g as usize),
        population: args.population.map(|p| p as usize),
        per_uav: args.per_uav,
        seed: args.seed,
        progress: !args.common.quiet,
    };
    let file = if train.len() == 1 && held_out.is_empty() {
        let m = &train[0];
        tune_scenario(&m.scenario, &m.name, &opts)?
    } else {
        crate::lab::tune_family::tune_family(&train, &held_out, &opts)?
    };
    let command = std::env::args().skip(1).collect::<Vec<_>>().join(" ");
    if let Some(t) = &file.tuning {
        eprintln!(
            "{}/{}: tuned {:.1}, analytic {:.1} (mean worst age over the scenario's {} trials)",
            t.scenario, t.variant, t.tuned_worst_age, t.analytic_worst_age, t.check_trials
        );
    }
    if let Some(f) = &file.family {
        eprint!("{}", crate::lab::tune_family::table(f));
    }
    let text = crate::lab::weights::file_text(&file, &command)?;
    match &args.out {
        Some(out) => crate::files::write_atomic(out, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(())
}
