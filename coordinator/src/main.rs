//! `surveil`: the command line. Parsing and exit codes only; the work is in
//! the `surveil_coordinator` library.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use surveil_coordinator::experiment::{RunOptions, run_scenario};
use surveil_coordinator::reproduce::{
    ReproduceOptions, Reproducible, reproduce_one, reproduce_study, select,
};
use surveil_coordinator::run::{RunMode, processes};
use surveil_coordinator::scenario::Scenario;
use surveil_coordinator::sweep::study::{self, Study};
use surveil_coordinator::sweep::{self, Source, SweepError, SweepOptions};
use surveil_coordinator::tune::{TuneOptions, tune_scenario};
use surveil_coordinator::{catalog, output};

#[cfg(feature = "zenoh")]
mod zenoh_cli;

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
    /// Regenerate the paper's experiments and the studies shipped in `experiments/`.
    Reproduce(ReproduceArgs),
    /// Run a scenario over the grid of values given by --set (or a study file).
    Sweep(SweepArgs),
    /// Tune a variant's weights (target w0, MRP w0/w1) with ISIS and write a weights file.
    Tune(TuneArgs),
    /// List the shipped experiments and studies.
    List,
    /// Time the standard works, pruned search against the plain scan.
    Bench(BenchArgs),
    /// Write DIR/replay.html: one trial of a traced run (`run --trace`) played back in the browser.
    Replay(ReplayArgs),
    /// Write DIR/report.html: a run's or a sweep's results on one page.
    Report(ReportArgs),
    /// One world or agent process of a processes-mode run (internal).
    #[command(hide = true)]
    Child(processes::ChildArgs),
    /// Host a scenario's world for agents on other machines (zenoh).
    #[cfg(feature = "zenoh")]
    World(zenoh_cli::WorldArgs),
    /// Fly one UAV of a world started with `surveil world` (zenoh).
    #[cfg(feature = "zenoh")]
    Agent(zenoh_cli::AgentArgs),
    /// The world process of a zenoh-mode trial (internal).
    #[cfg(feature = "zenoh")]
    #[command(hide = true)]
    ZenohWorld(surveil_coordinator::run::zenoh::WorldChildArgs),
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
    /// Sense by this rule instead of the scenario's `[sensing] rule`
    /// (tick, swept, dwell); the summary names the rule and its bound.
    #[arg(long, value_parser = parse_rule)]
    sensing: Option<surveil_world::sensor::SensingRule>,
    /// Also write a trace of every trial under OUT/trace (Parquet tables;
    /// see the README's "Traces"). It changes no result.
    #[arg(long, requires = "out")]
    trace: bool,
    /// Whose belief maps the trace follows (the replay shows them beside
    /// the truth): none (default), all, or UAV ids such as 0,2 (inline
    /// mode only).
    #[arg(long, value_name = "all|none|IDS", requires = "trace")]
    trace_beliefs: Option<String>,
    #[command(flatten)]
    common: Common,
}

fn parse_rule(s: &str) -> Result<surveil_world::sensor::SensingRule, String> {
    surveil_world::sensor::SensingRule::parse(s)
        .ok_or_else(|| format!("{s:?} is not a sensing rule (tick, swept, dwell)"))
}

#[derive(clap::Args)]
struct ReplayArgs {
    /// The --out folder of `surveil run --trace`.
    dir: PathBuf,
    /// The trial to play back.
    #[arg(long, default_value_t = 0)]
    trial: u64,
    /// The variant to play back (default: the first).
    #[arg(long)]
    variant: Option<String>,
    /// Where to write the page (default: DIR/replay.html).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
struct ReportArgs {
    /// The --out folder of `surveil run` or `surveil sweep`.
    dir: PathBuf,
    /// Where to write the page (default: DIR/report.html).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
struct ReproduceArgs {
    /// Experiment or study name (see `surveil list`), a group such as
    /// `table1`, `paper` (the paper's figures and tables), `beyond` (the
    /// shipped experiments beyond the paper), `studies`, or `all` (every
    /// experiment, then the studies).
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
struct SweepArgs {
    /// Scenario TOML file, a shipped experiment's name, or a study file
    /// (`NAME.sweep.toml`, which carries its own --set).
    scenario: String,
    /// A parameter and its values, PATH=V1,V2,...: PATH is a dotted path
    /// into the scenario file, array entries by index (`uav.count`,
    /// `failures.0.tick`, `comms.loss.rate`); values are TOML values
    /// (numbers, "strings" or bare words, booleans, inline tables such as
    /// {model="iid",rate=0.1}). Repeat for a grid; the first is the x axis.
    #[arg(long = "set", value_name = "PATH=V1,V2,...")]
    set: Vec<String>,
    /// Override every point's number of trials.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    trials: Option<u32>,
    /// How world and agents run; the results do not depend on it.
    #[arg(long, value_enum, default_value = "inline")]
    mode: RunMode,
    /// Folder for the points, sweep.json, sweep.csv and the plot.
    #[arg(long)]
    out: PathBuf,
    /// Continue the interrupted sweep in --out: run only the points it
    /// has not saved (refused if it was another sweep).
    #[arg(long)]
    resume: bool,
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
    /// Leave out the table of run modes (threads, processes, zenoh).
    #[arg(long)]
    no_modes: bool,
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
    #[cfg(feature = "zenoh")]
    if let Command::ZenohWorld(args) = cli.command {
        return zenoh_cli::world_child(args, one_line);
    }
    match surveil_coordinator::env::check()
        .map_err(anyhow::Error::from)
        .and_then(|()| dispatch(cli))
    {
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
        Command::Sweep(args) => run_sweep(args),
        // Handled by `child` before dispatch; kept total for the match.
        Command::Child(args) => processes::child_main(&args),
        Command::Tune(args) => tune(args),
        Command::List => {
            print!("{}", catalog::listing()?);
            print!("{}", study::listing()?);
            Ok(())
        }
        Command::Bench(args) => bench(args),
        Command::Replay(args) => {
            let out = args.out.unwrap_or_else(|| args.dir.join("replay.html"));
            let opts = surveil_coordinator::replay::ReplayOptions {
                trial: args.trial,
                variant: args.variant,
            };
            surveil_coordinator::replay::write(&args.dir, &opts, &out)?;
            eprintln!(
                "replay of {} written to {}",
                args.dir.display(),
                out.display()
            );
            Ok(())
        }
        Command::Report(args) => {
            let out = args.out.unwrap_or_else(|| args.dir.join("report.html"));
            surveil_coordinator::report::write(&args.dir, &out)?;
            eprintln!(
                "report of {} written to {}",
                args.dir.display(),
                out.display()
            );
            Ok(())
        }
        #[cfg(feature = "zenoh")]
        Command::World(args) => zenoh_cli::world(args),
        #[cfg(feature = "zenoh")]
        Command::Agent(args) => zenoh_cli::agent(args, one_line),
        // Handled before dispatch; kept total for the match.
        #[cfg(feature = "zenoh")]
        Command::ZenohWorld(args) => surveil_coordinator::run::zenoh::world_child_main(&args),
    }
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    if let Some(dir) = &args.out {
        output::check_out_dir(dir)?;
    }
    let (mut sc, name) = match &args.scenario {
        Some(path) => Scenario::load_named(path)?,
        None => catalog::default_scenario()?,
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
        output::write_atomic(&dir.join(output::SCENARIO_COPY), text.as_bytes())?;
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
) -> anyhow::Result<Option<surveil_coordinator::trace::TraceOptions>> {
    use surveil_coordinator::trace::{BeliefMaps, BeliefWord, TraceOptions, TraceRefused};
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

fn reproduce(args: ReproduceArgs) -> anyhow::Result<()> {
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
                print!("{}", sweep::output::table(&results));
            }
        }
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

fn run_sweep(args: SweepArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let prepared = if study::is_study_file(&args.scenario) {
        if !args.set.is_empty() {
            return Err(SweepError::Study {
                path: args.scenario.into(),
                reason: "a study file carries its own parameters; give no --set".into(),
            }
            .into());
        }
        Study::load(std::path::Path::new(&args.scenario))?.prepare(args.trials)?
    } else {
        let source = Source::file_or_shipped(&args.scenario)?;
        sweep::prepare(&source, &args.set, args.trials)?
    };
    output::check_out_dir(&args.out)?;
    let opts = SweepOptions {
        out: args.out,
        resume: args.resume,
        mode: args.mode,
        progress: !args.common.quiet,
        force: args.common.force,
    };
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
    print!("{}", sweep::output::table(&results));
    Ok(())
}

fn tune(args: TuneArgs) -> anyhow::Result<()> {
    args.common.apply()?;
    let (sc, name) = catalog::scenario_or_file(&args.scenario)?;
    if let Some(out) = &args.out {
        output::check_out_file(out)?;
    }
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
