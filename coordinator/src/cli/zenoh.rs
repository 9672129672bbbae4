//! `surveil world` and `surveil agent` (runs across hosts over zenoh), and
//! the hidden world process of `--mode zenoh`: arguments and entry points.
//! The work is in `crate::runtime::zenoh`.

use crate::lab::experiment::RunOptions;
use crate::lab::output;
use crate::lab::scenario::Scenario;
use crate::lab::scenario::shipped;
use crate::lab::serve::{WorldOptions, serve_scenario};
use crate::runtime::RunMode;
use crate::runtime::zenoh::{self as net, HostOptions, WorldChildArgs};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct WorldArgs {
    /// Scenario TOML file; without one, the embedded default runs.
    scenario: Option<PathBuf>,
    /// Endpoint(s) to listen on, e.g. `tcp/0.0.0.0:7447`.
    #[arg(long, required = true)]
    listen: Vec<String>,
    /// Seconds each trial waits for all its agents before giving up
    /// (naming the missing UAVs).
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..86_400))]
    wait_agents: u64,
    /// Start at most one tick every this many ms (fly in real time); the
    /// results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..3_600_000))]
    tick_ms: Option<u64>,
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
    /// No progress bar and no reports of agents joining and leaving.
    #[arg(long, short)]
    quiet: bool,
    /// Run even if the memory estimate exceeds the memory available.
    #[arg(long)]
    force: bool,
}

#[derive(clap::Args)]
pub struct AgentArgs {
    /// The world's endpoint, e.g. `tcp/192.168.1.10:7447`.
    #[arg(long, required = true)]
    connect: Vec<String>,
    /// The UAV this agent flies (0-based).
    #[arg(long)]
    uav: u32,
    /// Refuse to fly any scenario but this one (the hash the world prints).
    #[arg(long)]
    scenario_hash: Option<String>,
    /// Seconds to wait for the world to answer and to open each trial.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..86_400))]
    wait: u64,
    /// The coordinator's pid, for agents it starts (internal).
    #[arg(long, hide = true)]
    parent: Option<u32>,
    /// The coordinator's run directory, for agents it starts (internal).
    #[arg(long, hide = true)]
    run_dir: Option<PathBuf>,
}

pub fn world(args: WorldArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.out {
        output::check_out_dir(dir)?;
    }
    let (sc, name) = match &args.scenario {
        Some(path) => Scenario::load_named(path)?,
        None => shipped::default_scenario()?,
    };
    let quiet = args.quiet || args.json;
    let opts = WorldOptions {
        host: HostOptions {
            listen: args.listen,
            wait_agents: Duration::from_secs(args.wait_agents),
            local_agents: false,
            pace: args.tick_ms.map(Duration::from_millis),
            verbose: !args.quiet,
            ready_file: None,
        },
        run: RunOptions {
            seed: args.seed,
            trials: args.trials,
            progress: !quiet,
            record_paths: args.out.is_some(),
            mode: RunMode::Zenoh,
            force: args.force,
            origin: args.scenario.as_ref().map(|p| p.display().to_string()),
            trace: None,
        },
    };
    let results = serve_scenario(&sc, &name, &opts)?;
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

/// An agent; one started by a coordinator hands its error line over
/// (see [`hand_over`]).
pub fn agent(args: AgentArgs, one_line: fn(&anyhow::Error) -> String) -> anyhow::Result<()> {
    let run = || -> anyhow::Result<()> {
        if let Some(parent) = args.parent {
            net::die_with_parent(parent)?;
        }
        net::run_agent(&net::AgentOptions {
            connect: args.connect.clone(),
            uav: args.uav,
            expect: args.scenario_hash.clone(),
            wait: Duration::from_secs(args.wait),
        })?;
        Ok(())
    };
    let tag = format!("agent-{}", args.uav);
    hand_over(args.parent.zip(args.run_dir.clone()), &tag, run(), one_line)
}

/// The world process of a zenoh-mode trial.
pub fn world_child(args: WorldChildArgs, one_line: fn(&anyhow::Error) -> String) -> ExitCode {
    let result = net::world_child_main(&args);
    let to = Some((args.parent, args.run_dir));
    match hand_over(to, "world", result, one_line) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("surveil: error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

/// A failed child's error goes to its coordinator, which reports it once,
/// naming the child; passed on (to be printed) when no coordinator can
/// hear it. An agent started by hand (`to` is `None`) passes it on.
fn hand_over(
    to: Option<(u32, PathBuf)>,
    tag: &str,
    result: anyhow::Result<()>,
    one_line: fn(&anyhow::Error) -> String,
) -> anyhow::Result<()> {
    match (result, to) {
        (Err(e), Some((parent, dir))) if net::hand_over(parent, &dir, tag, &one_line(&e)) => {
            std::process::exit(1)
        }
        (r, _) => r,
    }
}
