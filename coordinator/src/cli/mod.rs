//! The `surveil` command line: parsing, and exit codes (2 for the
//! user's input, 1 for anything else). Each command's work is a flow of
//! [`flows`] over the library; a user's binary gets the whole command
//! line, with its own policies, from [`main_with`].

mod args;
mod exit;
mod flows;
mod shards;
mod zenoh;

use crate::runtime::processes;
use args::*;
use clap::{Parser, Subcommand};
use std::process::ExitCode;
use surveil_agents::Registry;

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
    World(zenoh::WorldArgs),
    /// Fly one UAV of a world started with `surveil world` (zenoh).
    Agent(zenoh::AgentArgs),
    /// The world process of a zenoh-mode trial (internal).
    #[command(hide = true)]
    ZenohWorld(crate::runtime::zenoh::WorldChildArgs),
}

/// The `surveil` command line with the shipped policies.
pub fn main() -> ExitCode {
    main_with(Registry::shipped())
}

/// The whole `surveil` command line with the policies of `registry`
/// (e.g. `Registry::shipped().with::<MyPolicy>()`): every command and run
/// mode. Processes and zenoh mode start this same binary for the world
/// and the agents, so they know the same policies.
pub fn main_with(registry: Registry) -> ExitCode {
    if let Err(e) = registry.install() {
        eprintln!("surveil: error: {e}");
        return ExitCode::FAILURE;
    }
    let cli = Cli::parse();
    if let Command::Child(args) = &cli.command {
        return child(args);
    }
    if let Command::ZenohWorld(args) = cli.command {
        return zenoh::world_child(args, one_line);
    }
    match crate::env::check()
        .map_err(anyhow::Error::from)
        .and_then(|()| dispatch(cli))
    {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("surveil: error: {}", one_line(&e));
            ExitCode::from(if exit::is_input_error(&e) { 2 } else { 1 })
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
        Command::Run(args) => flows::run(args),
        Command::Reproduce(args) => flows::reproduce(args),
        Command::Sweep(args) => flows::sweep(args),
        // Handled by `child` before dispatch; kept total for the match.
        Command::Child(args) => processes::child_main(&args),
        Command::Tune(args) => flows::tune(args),
        Command::List => {
            print!("{}", crate::lab::scenario::shipped::listing()?);
            print!("{}", crate::lab::sweep::study::listing()?);
            Ok(())
        }
        Command::Bench(args) => flows::bench(args),
        Command::Replay(args) => {
            let out = args.out.unwrap_or_else(|| args.dir.join("replay.html"));
            let opts = crate::lab::replay::ReplayOptions {
                trial: args.trial,
                variant: args.variant,
            };
            crate::lab::replay::write(&args.dir, &opts, &out)?;
            eprintln!(
                "replay of {} written to {}",
                args.dir.display(),
                out.display()
            );
            Ok(())
        }
        Command::Report(args) => {
            let out = args.out.unwrap_or_else(|| args.dir.join("report.html"));
            crate::lab::report::write(&args.dir, &out)?;
            eprintln!(
                "report of {} written to {}",
                args.dir.display(),
                out.display()
            );
            Ok(())
        }
        Command::World(args) => zenoh::world(args),
        Command::Agent(args) => zenoh::agent(args, one_line),
        // Handled before dispatch; kept total for the match.
        Command::ZenohWorld(args) => crate::runtime::zenoh::world_child_main(&args),
    }
}
