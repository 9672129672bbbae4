//! `surveil`: the command line. Parsing and exit codes only; the work is in
//! the `surveil_coordinator` library.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use surveil_coordinator::experiment::{RunOptions, run_scenario};
use surveil_coordinator::reproduce::{ReproduceOptions, reproduce_one, select};
use surveil_coordinator::run::{RunMode, processes};
use surveil_coordinator::scenario::Scenario;
use surveil_coordinator::tune::{TuneOptions, tune_scenario};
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
    /// Time the standard works, pruned search against the plain scan.
    Bench(BenchArgs),
    /// One world or agent process of a processes-mode run (internal).
    #[command(hide = true)]
    Child(processes::ChildArgs),
}

#[derive(clap::Args)]
struct RunArgs {
    /// Scenario TOML file; without one, the embedded default runs.
    scenario: Option<PathBuf>,
    /// Override the scenario's seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Override the scenario's number of trials.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    trials: Option<u32>,
    /// Write summary.json, max_age.csv and plots into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// How world and agents run; the results do not depend on it.
    #[arg(long, value_enum, default_value = "inline")]
    mode: RunMode,
    #[command(flatten)]
    common: Common,
}

#[derive(clap::Args)]
struct ReproduceArgs {
    /// Experiment name (see `surveil list`), a group such as `table1`, or `all`.
    #[arg(default_value = "all")]
    name: String,
    /// Folder for the results (one sub-folder per experiment).
    #[arg(long, default_value = "experiments/results")]
    out: PathBuf,
    /// Override the number of trials (for a quick look; the committed
    /// results use the scenario's own count).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    trials: Option<u32>,
    /// Tune the weights files the experiments use again (with the settings
    /// each file records), writing them under `experiments/`, before running.
    #[arg(long)]
    retune: bool,
    #[command(flatten)]
    common: Common,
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
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..))]
    trials: u64,
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..10_000))]
    generations: u64,
    /// Candidates per generation.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..10_000))]
    population: u64,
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
struct BenchArgs {
    /// Fewer ticks per work: a smoke test, not a measurement.
    #[arg(long)]
    quick: bool,
    /// Also run the numpy implementation of the same model (python3 with numpy).
    #[arg(long)]
    numpy: bool,
    /// The numpy script.
    #[arg(long, default_value = surveil_coordinator::bench::numpy::DEFAULT_SCRIPT)]
    numpy_script: PathBuf,
    /// Skip works with more UAVs than this.
    #[arg(long)]
    max_uavs: Option<u32>,
}

#[derive(clap::Args)]
struct Common {
    /// Worker threads for parallel trials (default: one per core). The
    /// results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..4096))]
    threads: Option<u64>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Run even if the memory estimate exceeds the memory available.
    #[arg(long)]
    force: bool,
}

impl Common {
    fn apply(&self) -> anyhow::Result<()> {
        if let Some(n) = self.threads {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n as usize)
                .build_global()?;
        }
        Ok(())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Command::Child(args) = &cli.command {
        return child(args);
    }
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("surveil: error: {}", one_line(&e));
            ExitCode::from(if surveil_coordinator::is_input_error(&e) {
                2
            } else {
                1
            })
        }
    }
}

/// An error and its causes on one line, each said once. `{:#}` would
/// repeat a cause its wrapper already shows: thiserror's
/// `#[error("transport: {0}")]` over a `#[from]` source printed
/// `transport: X: X`.
fn one_line(e: &anyhow::Error) -> String {
    let mut line = e.to_string();
    for cause in e.chain().skip(1) {
        let text = cause.to_string();
        if !line.contains(&text) {
            line = format!("{line}: {text}");
        }
    }
    line
}

/// A processes-mode child: its failure goes to the coordinator, which
/// reports it once, naming the child; printed here only if no
/// coordinator is left to do so.
fn child(args: &processes::ChildArgs) -> ExitCode {
    match processes::child_main(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let line = one_line(&e);
            if !processes::hand_to_coordinator(args, &line) {
                eprintln!("surveil: error: {line}");
            }
            ExitCode::FAILURE
        }
    }
}

fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => run(args),
        Command::Reproduce(args) => reproduce(args),
        // Handled by `child` before dispatch; kept total for the match.
        Command::Child(args) => processes::child_main(&args),
        Command::Tune(args) => tune(args),
        Command::List => {
            print!("{}", catalog::listing()?);
            Ok(())
        }
        Command::Bench(args) => bench(args),
    }
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let (sc, name) = match &args.scenario {
        Some(path) => Scenario::load_named(path)?,
        None => catalog::default_scenario()?,
    };
    let opts = RunOptions {
        seed: args.seed,
        trials: args.trials,
        progress: !args.common.quiet && !args.json,
        record_paths: args.out.is_some(),
        mode: args.mode,
        force: args.common.force,
        origin: args.scenario.as_ref().map(|p| p.display().to_string()),
    };
    let results = run_scenario(&sc, &name, &opts)?;
    if let Some(dir) = &args.out {
        output::write_all(&results, dir)?;
    }
    if args.json {
        print!("{}", output::summary_json(&results));
    } else {
        print!("{}", output::table(&results));
    }
    Ok(())
}

fn reproduce(args: ReproduceArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let opts = ReproduceOptions {
        out: args.out,
        trials: args.trials,
        retune: args.retune,
        progress: !args.common.quiet,
        force: args.common.force,
    };
    for name in select(&args.name)? {
        let (results, secs) = reproduce_one(name, &opts)?;
        eprintln!(
            "{name}: {secs:.1} s, results in {}",
            opts.out.join(name).display()
        );
        print!("{}", output::table(&results));
    }
    Ok(())
}

fn bench(args: BenchArgs) -> anyhow::Result<()> {
    use surveil_coordinator::bench;
    let opts = bench::BenchOptions {
        quick: args.quick,
        numpy: args.numpy,
        numpy_script: Some(args.numpy_script),
        max_uavs: args.max_uavs,
    };
    let rows = bench::run(&opts, &mut std::io::stdout())?;
    let differ: Vec<String> = rows
        .iter()
        .filter(|r| r.identical() == Some(false))
        .map(|r| r.work.label())
        .collect();
    anyhow::ensure!(
        differ.is_empty(),
        "pruned and plain decisions differ: {}",
        differ.join("; ")
    );
    Ok(())
}

fn tune(args: TuneArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let (sc, name) = catalog::scenario_or_file(&args.scenario)?;
    let opts = TuneOptions {
        variant: args.variant,
        trials: args.trials,
        generations: args.generations as usize,
        population: args.population as usize,
        per_uav: args.per_uav,
        seed: args.seed,
        progress: !args.common.quiet,
    };
    let file = tune_scenario(&sc, &name, &opts)?;
    let command = std::env::args().skip(1).collect::<Vec<_>>().join(" ");
    if let Some(t) = &file.tuning {
        eprintln!(
            "{name}/{}: tuned {:.1}, analytic {:.1} (mean worst age over the scenario's {} trials)",
            t.variant, t.tuned_worst_age, t.analytic_worst_age, t.check_trials
        );
    }
    let text = surveil_coordinator::weights::file_text(&file, &command)?;
    match &args.out {
        Some(out) => output::write_atomic(out, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(())
}
