//! The child side of processes mode: `surveil child --role world|agent`.
//!
//! A child reports nothing itself: when it fails, `main` hands its error
//! line to the coordinator through [`hand_to_coordinator`] (a file in the
//! run folder), and the coordinator reports it once, naming the child.
//! Only a child whose coordinator is gone prints its own error.
//!
//! Fault injection: [`CHILD_EXIT_ENV`] makes one child fail during
//! start-up, like the small fixture programs of dora-rs'
//! `tests/fault_tolerance/`. Used by `an_agent_dying_at_start_up_fails_the_run_naming_it`
//! (coordinator/tests/it/processes.rs) and
//! `f_the_error_of_a_failing_child_is_printed_once` (coordinator/tests/it/runtime_cli.rs).

use super::READY_FILE;
use crate::runtime::lockstep::{READY_TIMEOUT, agent_idle_bound, drive_agent, drive_world};
use crate::runtime::transport::iceoryx::{self, IoxAgent, IoxRun, IoxWorld};
use crate::runtime::transport::{TransportError, WorldLink};
use crate::runtime::{RunError, RunMode, TrialSetup};
use std::path::PathBuf;
use surveil_world::failure::FailurePlan;

/// Test-only fault-injection hook: `SURVEIL_TEST_CHILD_EXIT=world` or
/// `=agent-<uav>` makes that child fail during start-up, right after
/// opening its iceoryx2 ports, with the error a stopped child used to die
/// of (`iceoryx2 wait: InterruptSignal`, marked as injected): a typed
/// error wrapped in another, so that a test also sees how it is printed.
/// Unset (always, outside tests), it changes nothing.
pub const CHILD_EXIT_ENV: &str = crate::env::TEST_CHILD_EXIT;

/// Which child this process is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ChildRole {
    World,
    Agent,
}

/// Arguments of the hidden `surveil child` subcommand.
#[derive(Clone, Debug, clap::Args)]
pub struct ChildArgs {
    #[arg(long, value_enum)]
    pub role: ChildRole,
    /// The trial's run directory.
    #[arg(long)]
    pub run_dir: PathBuf,
    /// The UAV, for an agent.
    #[arg(long)]
    pub uav: Option<u32>,
    /// The coordinator's pid: a child whose parent is already gone exits.
    #[arg(long)]
    pub parent: u32,
    /// For the world: agent process ids, in UAV order.
    #[arg(long, value_delimiter = ',')]
    pub agent_pids: Vec<i32>,
}

impl ChildArgs {
    /// `world` or `agent-<uav>`: how files and [`CHILD_EXIT_ENV`] name it.
    pub fn tag(&self) -> String {
        match (self.role, self.uav) {
            (ChildRole::World, _) => "world".into(),
            (ChildRole::Agent, Some(k)) => format!("agent-{k}"),
            (ChildRole::Agent, None) => "agent".into(),
        }
    }
}

/// Hands a failed child's error line to its coordinator, which reports
/// it (see the module docs); `false` when none can hear it.
pub fn hand_to_coordinator(args: &ChildArgs, line: &str) -> bool {
    super::hand_over(args.parent, &args.run_dir, &args.tag(), line)
}

/// The injected start-up failure, if [`CHILD_EXIT_ENV`] names this child.
fn injected_failure(args: &ChildArgs) -> Result<(), RunError> {
    match crate::env::test_child_exit().ok().flatten() {
        Some(who) if who == args.tag() => Err(RunError::Transport(TransportError::Iceoryx {
            op: "wait".into(),
            detail: format!("InterruptSignal (injected: {CHILD_EXIT_ENV}={who})"),
        })),
        _ => Ok(()),
    }
}

/// Entry point of `surveil child`: runs the world or one agent of the
/// trial in `args.run_dir`.
pub fn child_main(args: &ChildArgs) -> anyhow::Result<()> {
    use anyhow::Context;
    super::die_with_parent(args.parent)?;
    iceoryx::quiet_logs();
    let setup_path = args.run_dir.join("setup.json");
    let bytes = std::fs::read(&setup_path).with_context(|| setup_path.display().to_string())?;
    let setup: TrialSetup = serde_json::from_slice(&bytes).context("setup.json")?;
    let run_path = args.run_dir.join("run.json");
    let run_json = std::fs::read(&run_path).with_context(|| run_path.display().to_string())?;
    let run: IoxRun = serde_json::from_slice(&run_json).context("run.json")?;
    match args.role {
        ChildRole::World => {
            let pids = args.agent_pids.iter().map(|&p| Some(p)).collect();
            let mut link = IoxWorld::open(&run, pids)?;
            injected_failure(args)?;
            link.wait_ready(READY_TIMEOUT)?;
            // Every port of the run exists: tell watchers the run is on.
            let ready = args.run_dir.join(READY_FILE);
            std::fs::write(&ready, b"").with_context(|| ready.display().to_string())?;
            let outcome = drive_world(&setup, &mut link, RunMode::Processes)?;
            let bytes = serde_json::to_vec(&outcome)?;
            crate::files::write_atomic(&args.run_dir.join("outcome.json"), &bytes)?;
        }
        ChildRole::Agent => {
            let uav = args.uav.context("--uav is required for an agent")?;
            if uav as usize >= setup.uavs() {
                anyhow::bail!("no agent {uav} in the setup");
            }
            let cfg = setup.agent(uav);
            let plan = FailurePlan::new(&setup.failures, setup.uavs())?;
            let mut link = IoxAgent::open(&run, uav)?;
            injected_failure(args)?;
            drive_agent(cfg, &plan, &mut link, agent_idle_bound(&setup))?;
        }
    }
    Ok(())
}
