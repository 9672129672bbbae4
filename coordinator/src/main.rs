//! `surveil`: the command line. Parsing and exit codes only; the work is in
//! the `surveil_coordinator` library.

use anyhow::Context;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use surveil_coordinator::experiment::{RunOptions, run_scenario};
use surveil_coordinator::scenario::{Scenario, ScenarioLoadError};
use surveil_coordinator::{catalog, output};

#[derive(Parser)]
#[command(
    name = "surveil",
    version,
    about = "Persistent surveillance by swarms of UAVs (after Nigam & Kroo, 2008)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario file (or the embedded default, the paper's Fig. 8 setting).
    Run(RunArgs),
    /// Regenerate the paper's experiments shipped in `experiments/`.
    Reproduce(ReproduceArgs),
    /// Tune a variant's weights (target w0, MRP w0/w1) with ISIS and write a weights file.
    Tune(TuneArgs),
    /// List the shipped experiments.
    List,
    /// One world or agent process of a processes-mode run (internal).
    #[command(hide = true)]
    Child(surveil_coordinator::run::processes::ChildArgs),
}

#[derive(clap::Args)]
struct TuneArgs {
    /// Scenario TOML file, or the name of a shipped experiment.
    scenario: String,
    /// The variant to tune (default: the first).
    #[arg(long)]
    variant: Option<String>,
    /// Trials per evaluation (the objective is noisy; candidates of one
    /// generation share the same trials).
    #[arg(long, default_value_t = 8)]
    trials: u64,
    #[arg(long, default_value_t = 20)]
    generations: usize,
    /// Candidates per generation.
    #[arg(long, default_value_t = 8)]
    population: usize,
    /// One (w0, w1) pair per UAV instead of one shared pair.
    #[arg(long)]
    per_uav: bool,
    /// Seed of the ISIS sampling.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write the weights file here (default: print it).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args)]
struct RunArgs {
    /// Scenario TOML file; without one, the embedded default runs.
    scenario: Option<PathBuf>,
    /// Override the scenario's seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Override the scenario's number of trials.
    #[arg(long)]
    trials: Option<u32>,
    /// Write summary.json, max_age.csv and plots into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// How world and agents run; the results do not depend on it.
    #[arg(long, value_enum, default_value = "inline")]
    mode: surveil_coordinator::run::RunMode,
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args)]
struct ReproduceArgs {
    /// Experiment name (see `surveil list`), or `all`.
    #[arg(default_value = "all")]
    name: String,
    /// Folder for the results (one sub-folder per experiment).
    #[arg(long, default_value = "experiments/results")]
    out: PathBuf,
    /// Override the number of trials (for a quick look; the committed
    /// results use the scenario's own count).
    #[arg(long)]
    trials: Option<u32>,
    /// Tune the weights files the experiments use again (with the settings
    /// each file records), writing them under `experiments/`, before running.
    #[arg(long)]
    retune: bool,
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args)]
struct Common {
    /// Worker threads for parallel trials (default: one per core). The
    /// results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl Common {
    fn apply(&self) -> anyhow::Result<()> {
        if let Some(n) = self.threads {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build_global()
                .context("cannot size the thread pool")?;
        }
        Ok(())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let input = e.downcast_ref::<ScenarioLoadError>().is_some()
                || e.downcast_ref::<BadInput>().is_some();
            eprintln!("surveil: error: {e:#}");
            ExitCode::from(if input { 2 } else { 1 })
        }
    }
}

/// A command-line value that names nothing we have.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct BadInput(String);

fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => run(args),
        Command::Reproduce(args) => reproduce(args),
        Command::Child(args) => surveil_coordinator::run::processes::child_main(&args),
        Command::Tune(args) => tune(args),
        Command::List => {
            for (name, _) in catalog::EXPERIMENTS {
                let sc = catalog::scenario(name)?;
                let first = sc
                    .description
                    .as_deref()
                    .unwrap_or("")
                    .lines()
                    .next()
                    .unwrap_or("");
                println!("{name:10} {first}");
            }
            Ok(())
        }
    }
}

/// A scenario file and the name its results carry: its `name`, else the
/// file's stem.
fn load_named(path: &Path) -> anyhow::Result<(Scenario, String)> {
    let sc = Scenario::load(path)?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("scenario")
        .to_owned();
    let name = sc.name.clone().unwrap_or(stem);
    Ok((sc, name))
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let (sc, name) = match &args.scenario {
        Some(path) => load_named(path)?,
        None => {
            let (name, text) = catalog::DEFAULT;
            (
                Scenario::parse(text, Path::new("<embedded default>"))?,
                name.to_owned(),
            )
        }
    };
    let opts = RunOptions {
        seed: args.seed,
        trials: args.trials,
        progress: !args.common.quiet && !args.json,
        record_paths: args.out.is_some(),
    };
    if opts.trials == Some(0) {
        return Err(BadInput("--trials must be at least 1".into()).into());
    }
    let mode = args.mode;
    let runner = move |s: &surveil_coordinator::run::TrialSetup| {
        Ok(surveil_coordinator::run::run_trial(mode, s)?)
    };
    let results = surveil_coordinator::experiment::run_scenario_with(&sc, &name, &opts, &runner)?;
    if let Some(dir) = &args.out {
        output::write_all(&results, dir)?;
    }
    if args.json {
        print!("{}", output::summary_json(&results));
    } else {
        print_table(&results);
    }
    Ok(())
}

fn reproduce(args: ReproduceArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let group: Vec<&str> = catalog::EXPERIMENTS
        .iter()
        .map(|(n, _)| *n)
        .filter(|n| n.starts_with(&format!("{}-", args.name)))
        .collect();
    let names: Vec<&str> = if args.name == "all" {
        catalog::EXPERIMENTS.iter().map(|(n, _)| *n).collect()
    } else if catalog::find(&args.name).is_some() {
        vec![args.name.as_str()]
    } else if !group.is_empty() {
        group
    } else {
        let known: Vec<&str> = catalog::EXPERIMENTS.iter().map(|(n, _)| *n).collect();
        return Err(BadInput(format!(
            "no experiment named {:?}; known: {}, all",
            args.name,
            known.join(", ")
        ))
        .into());
    };
    for name in names {
        let sc = if args.retune {
            retune(name, args.common.quiet)?
        } else {
            catalog::scenario(name)?
        };
        let opts = RunOptions {
            seed: None,
            trials: args.trials,
            progress: !args.common.quiet,
            record_paths: true,
        };
        let started = std::time::Instant::now();
        let results = run_scenario(&sc, name, &opts)?;
        let dir = args.out.join(name);
        output::write_all(&results, &dir)?;
        eprintln!(
            "{name}: {:.1} s, results in {}",
            started.elapsed().as_secs_f64(),
            dir.display()
        );
        print_table(&results);
    }
    Ok(())
}

/// Tunes again every weights file experiment `name` references, with the
/// settings recorded in it, writes them under `experiments/`, and returns
/// the scenario with the new weights.
fn retune(name: &str, quiet: bool) -> anyhow::Result<Scenario> {
    let text = catalog::find(name).expect("listed");
    let path = PathBuf::from(format!("experiments/{name}.toml"));
    let sc = Scenario::parse_without_weights(text, &path)?;
    for v in &sc.variants {
        let Some(file) = &v.weights else { continue };
        let old: surveil_coordinator::weights::WeightsFile =
            toml::from_str(&catalog::weights(file).map_err(anyhow::Error::msg)?)?;
        let t = old
            .tuning
            .context("weights file without a [tuning] record")?;
        let opts = surveil_coordinator::tune::TuneOptions {
            variant: Some(t.variant.clone()),
            trials: t.trials_per_evaluation,
            generations: t.generations,
            population: t.population,
            per_uav: t.per_uav,
            seed: t.isis_seed,
            progress: !quiet,
        };
        // Per-UAV weights are found in two stages, as the shipped files
        // were: one shared pair from the analytic start, then one pair per
        // UAV from that pair.
        let mut start = sc.clone();
        if opts.per_uav {
            let shared = surveil_coordinator::tune::TuneOptions {
                per_uav: false,
                ..opts.clone()
            };
            let w = surveil_coordinator::tune::tune_scenario(&sc, name, &shared)?;
            for sv in start
                .variants
                .iter_mut()
                .filter(|sv| sv.name.as_deref() == Some(t.variant.as_str()))
            {
                sv.policy = w.apply(&sv.policy).map_err(anyhow::Error::msg)?;
            }
        }
        let new = surveil_coordinator::tune::tune_scenario(&start, name, &opts)?;
        let out = Path::new("experiments").join(file);
        let body = format!(
            "# Written by `surveil reproduce {name} --retune`.\n{}",
            toml::to_string(&new)?
        );
        output::write_atomic(&out, body.as_bytes())?;
        eprintln!("{name}: retuned {} into {}", t.variant, out.display());
    }
    Ok(Scenario::load(&path)?)
}

fn tune(args: TuneArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let path = Path::new(&args.scenario);
    let (sc, name) = if path.exists() || catalog::find(&args.scenario).is_none() {
        load_named(path)?
    } else {
        (catalog::scenario(&args.scenario)?, args.scenario.clone())
    };
    let opts = surveil_coordinator::tune::TuneOptions {
        variant: args.variant,
        trials: args.trials.max(1),
        generations: args.generations.max(1),
        population: args.population.max(1),
        per_uav: args.per_uav,
        seed: args.seed,
        progress: !args.common.quiet,
    };
    let file = surveil_coordinator::tune::tune_scenario(&sc, &name, &opts)?;
    let mut text = format!(
        "# Written by `surveil tune {}`; weights in ticks per unit distance.\n",
        std::env::args().skip(2).collect::<Vec<_>>().join(" ")
    );
    text.push_str(&toml::to_string(&file).context("weights serialise")?);
    if let Some(t) = &file.tuning {
        eprintln!(
            "{name}/{}: tuned {:.1}, analytic {:.1} (mean worst age over the scenario's {} trials)",
            t.variant, t.tuned_worst_age, t.analytic_worst_age, t.check_trials
        );
    }
    match &args.out {
        Some(out) => output::write_atomic(out, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(())
}

fn print_table(results: &surveil_coordinator::experiment::RunResults) {
    let s = &results.summary;
    println!(
        "{}: {} cells, {} UAV(s), {} trial(s) of {} ticks (warm-up {}), lower bound {:.1}",
        s.scenario, s.cells, s.uavs, s.trials, s.ticks, s.warmup, s.lower_bound
    );
    println!(
        "  {:24} {:>10} {:>8} {:>7} {:>7} {:>7}",
        "variant", "worst age", "std", "min", "max", "ratio"
    );
    for v in &s.variants {
        println!(
            "  {:24} {:>10.1} {:>8.1} {:>7} {:>7} {:>7.3}",
            v.name, v.worst_age_mean, v.worst_age_std, v.worst_age_min, v.worst_age_max, v.ratio
        );
    }
}
