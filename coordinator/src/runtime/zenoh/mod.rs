//! Zenoh mode, and the world and agent commands for runs across hosts.
//!
//! `--mode zenoh` runs each trial as local processes talking over TCP on
//! the loopback: the coordinator starts a world process (`surveil
//! zenoh-world`), which listens on a free port and writes its endpoint
//! into the run directory; then one `surveil agent --connect ...` per UAV.
//! Agents get their setup from the world ([`join`]), exactly as agents
//! started by hand on other machines do. A crash is a real `SIGKILL` of
//! the agent process by the world, detected through the agent's zenoh
//! token or the deadline.
//!
//! `surveil world SCENARIO --listen ...` (`crate::lab::serve`) hosts a whole
//! scenario, one trial after another, with a [`Host`] of this module, for
//! agents started by hand ([`join::run_agent`]); see the README, "Running
//! a swarm across machines".
//!
//! **The one place of the `zenoh` cargo feature.** What the rest of the
//! crate names exists with or without it: the options, the arguments of
//! the hidden `zenoh-world` command, the error a refused agent gets, the
//! scenario hash and the entry points ([`run_trial`], [`world_child_main`],
//! [`run_agent`], [`Host`]). Built without the feature, each entry point
//! returns [`RunError::NotBuilt`] (`absent.rs`), so `surveil world`,
//! `surveil agent` and `--mode zenoh` exist and say how to get them, as
//! `--trace` does; the implementation (`local`, `host`, `join`,
//! `transport`) is compiled only with it.

// Compiled in test builds with the feature too, so the suite (which runs
// with every feature) tests what a build without it says.
#[cfg(any(not(feature = "zenoh"), test))]
#[cfg_attr(feature = "zenoh", allow(dead_code))]
mod absent;
#[cfg(feature = "zenoh")]
mod host;
#[cfg(feature = "zenoh")]
pub mod join;
#[cfg(feature = "zenoh")]
mod local;
#[cfg(feature = "zenoh")]
pub mod transport;

#[cfg(not(feature = "zenoh"))]
pub use absent::{Host, host_on_loopback, run_agent, run_trial, world_child_main};
#[cfg(feature = "zenoh")]
pub use host::Host;
#[cfg(feature = "zenoh")]
pub use join::run_agent;
#[cfg(feature = "zenoh")]
pub use local::{host_on_loopback, run_trial, world_child_main};

use super::TrialSetup;
use std::path::PathBuf;
use std::time::Duration;
use surveil_world::messages::UavId;

/// Whether this binary was built with zenoh (the `zenoh` cargo feature).
pub const BUILT: bool = cfg!(feature = "zenoh");

/// Run folders of zenoh mode are `surveil-zenoh-<run id>` under
/// [`ZenohOptions::run_root`].
pub const RUN_DIR_PREFIX: &str = "surveil-zenoh-";

/// How a zenoh-mode trial is started.
#[derive(Clone, Debug)]
pub struct ZenohOptions {
    /// The executable that understands `zenoh-world` and `agent` (default:
    /// this one).
    pub exe: Option<PathBuf>,
    /// Where run directories are made (default: the system temp dir).
    pub run_root: PathBuf,
    /// How long agents get to exit on their own after the world is done
    /// before they are killed. 5 s: they exit right after their `bye`.
    pub exit_grace: Duration,
}

impl Default for ZenohOptions {
    fn default() -> Self {
        Self {
            exe: None,
            run_root: std::env::temp_dir(),
            exit_grace: Duration::from_secs(5),
        }
    }
}

/// Arguments of the hidden `surveil zenoh-world` command.
#[derive(Clone, Debug, clap::Args)]
pub struct WorldChildArgs {
    /// The trial's run directory: `setup.json` in; `endpoint`, `ready`
    /// and `outcome.json` out.
    #[arg(long)]
    pub run_dir: PathBuf,
    /// The coordinator's pid: a child whose parent is already gone exits.
    #[arg(long)]
    pub parent: u32,
}

/// How the world is hosted.
#[derive(Clone, Debug)]
pub struct HostOptions {
    /// Endpoints to listen on (`tcp/0.0.0.0:7447`).
    pub listen: Vec<String>,
    /// How long each trial waits for all its agents to join.
    pub wait_agents: Duration,
    /// The agents are this world's sibling processes (started by the same
    /// coordinator), so a crash is a real `SIGKILL`; otherwise the world
    /// tells the agent to stop.
    pub local_agents: bool,
    /// At most one tick per this (see [`ZenohWorld::set_pace`]).
    pub pace: Option<Duration>,
    /// Report agents joining, lost and back on stderr.
    pub verbose: bool,
    /// Created once every agent of a trial has joined, just before tick 0
    /// (zenoh mode's coordinator watches it, as in processes mode).
    pub ready_file: Option<std::path::PathBuf>,
}

/// How `surveil agent` joins.
#[derive(Clone, Debug)]
pub struct AgentOptions {
    /// The world's endpoints (`tcp/HOST:PORT`).
    pub connect: Vec<String>,
    pub uav: UavId,
    /// Refuse any scenario but this one.
    pub expect: Option<String>,
    /// How long to wait for the world to answer and to open a trial.
    pub wait: Duration,
}

/// A world refused this agent, or speaks another protocol version: the
/// user's input is wrong (exit code 2).
#[derive(Debug, thiserror::Error)]
#[error("{world}: {reason}")]
pub struct JoinRefused {
    pub world: String,
    pub reason: String,
}

/// Why an agent could not run.
#[derive(Debug, thiserror::Error)]
pub enum AgentError {
    /// No world answered within the bound.
    #[error("no surveil world answered at {world} within {secs} s")]
    NoWorld { world: String, secs: u64 },
    /// A world answered with something unreadable.
    #[error("{world}: unreadable answer: {detail}")]
    Garbled { world: String, detail: String },
}

pub use super::processes::{die_with_parent, hand_over};

/// The hash of a scenario as run: FNV-1a (64 bit) over the JSON of every
/// trial's setup, in order. It names exactly what the agents will fly, and
/// needs no hashing crate.
pub fn scenario_hash<'a>(setups: impl IntoIterator<Item = &'a TrialSetup>) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for s in setups {
        let json = serde_json::to_vec(s).expect("TrialSetup serialises");
        for b in json.into_iter().chain([b'\n']) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}
