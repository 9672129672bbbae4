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
    /// List the shipped experiments.
    List,
    /// One world or agent process of a processes-mode run (internal).
    #[command(hide = true)]
    Child(surveil_coordinator::run::processes::ChildArgs),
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
        Command::List => {
            for (name, text) in catalog::EXPERIMENTS {
                let sc = Scenario::parse(text, Path::new(name))?;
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

fn run(args: RunArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let (sc, name) = match &args.scenario {
        Some(path) => {
            let sc = Scenario::load(path)?;
            let stem = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("scenario")
                .to_owned();
            let name = sc.name.clone().unwrap_or(stem);
            (sc, name)
        }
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
    let names: Vec<&str> = if args.name == "all" {
        catalog::EXPERIMENTS.iter().map(|(n, _)| *n).collect()
    } else if catalog::find(&args.name).is_some() {
        vec![args.name.as_str()]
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
        let text = catalog::find(name).expect("listed");
        let sc = Scenario::parse(text, Path::new(&format!("experiments/{name}.toml")))?;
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
