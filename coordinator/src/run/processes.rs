//! Processes mode: the coordinator (the calling process) creates the run's
//! iceoryx2 services, then starts one agent process per UAV and one world
//! process, all the same executable run as `surveil child ...`. Each agent
//! process holds its own [`surveil_agents::Agent`] and map copy and sees
//! its peers only through `PeerUpdate`s.
//!
//! The run directory (one per trial, removed at the end) holds
//! `setup.json` (the [`TrialSetup`]), `run.json` (the [`IoxRun`]),
//! [`READY_FILE`] once all are connected and, once the world is done,
//! `outcome.json`. JSON rather than the message
//! codec because policy specs are internally tagged enums, which bincode
//! cannot read back; serde_json's `float_roundtrip` keeps floats exact.
//!
//! A crash is a real `SIGKILL` sent by the world process at the start of
//! the planned tick; the world sees the agent's node dead in iceoryx2 and
//! stops waiting for it. Children ask the kernel to `SIGKILL` them if the
//! coordinator dies, so a killed coordinator leaves no process behind;
//! its files are removed by the next run, which cleans every dead node
//! under the same prefix before it starts.

use super::lockstep::{READY_TIMEOUT, agent_idle_bound, drive_agent, drive_world};
use super::{RunError, TrialOutcome, TrialSetup};
use crate::transport::WorldLink;
use crate::transport::iceoryx::{self, IoxAgent, IoxRun, IoxServices, IoxWorld};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use surveil_world::failure::FailurePlan;

/// Environment variable naming the iceoryx2 file prefix of runs started
/// from this process (and inherited by its children), so that tests can
/// isolate runs and check that nothing of theirs is left behind.
pub const PREFIX_ENV: &str = "SURVEIL_IOX_PREFIX";

/// Written into the run directory by the world once every agent is
/// connected, just before tick 0.
pub const READY_FILE: &str = "ready";

/// How a processes-mode trial is started.
#[derive(Clone, Debug)]
pub struct ProcessOptions {
    /// The executable that understands `child ...` (default: this one).
    pub exe: Option<PathBuf>,
    /// Where run directories are made (default: the system temp dir).
    pub run_root: PathBuf,
    /// iceoryx2 file prefix (default: `$SURVEIL_IOX_PREFIX`, else
    /// [`iceoryx::DEFAULT_PREFIX`]).
    pub prefix: String,
    /// How long agents get to exit on their own after the world is done
    /// before they are killed. 5 s: they exit right after their last tick.
    pub exit_grace: Duration,
}

impl Default for ProcessOptions {
    fn default() -> Self {
        Self {
            exe: None,
            run_root: std::env::temp_dir(),
            prefix: std::env::var(PREFIX_ENV).unwrap_or_else(|_| iceoryx::DEFAULT_PREFIX.into()),
            exit_grace: Duration::from_secs(5),
        }
    }
}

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

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn child_err(role: impl Into<String>, detail: impl Into<String>) -> RunError {
    RunError::Child {
        role: role.into(),
        detail: detail.into(),
    }
}

/// Children of one trial; dropping it kills and reaps whatever still runs.
struct Children {
    world: Option<Child>,
    agents: Vec<Option<Child>>,
}

impl Children {
    fn reap_agents(&mut self) {
        for slot in &mut self.agents {
            if let Some(c) = slot
                && matches!(c.try_wait(), Ok(Some(_)))
            {
                *slot = None;
            }
        }
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        for c in self
            .world
            .iter_mut()
            .chain(self.agents.iter_mut().flatten())
        {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// Runs one trial in processes mode.
pub fn run_trial(setup: &TrialSetup, opts: &ProcessOptions) -> Result<TrialOutcome, RunError> {
    FailurePlan::new(&setup.failures, setup.uavs())?;
    iceoryx::quiet_logs();
    iceoryx::cleanup_dead_nodes(&opts.prefix)?;
    let run = IoxRun::new(setup.uavs(), &opts.prefix);
    let services = IoxServices::create(&run)?;
    let dir = opts.run_root.join(format!("surveil-run-{}", run.run_id));
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let result = run_in(setup, opts, &run, &dir);
    // Whatever happened, the children are reaped by now: clean what the
    // killed ones left, then let go of the services.
    services.cleanup_dead_nodes();
    drop(services);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn run_in(
    setup: &TrialSetup,
    opts: &ProcessOptions,
    run: &IoxRun,
    dir: &Path,
) -> Result<TrialOutcome, RunError> {
    let setup_path = dir.join("setup.json");
    let setup_json = serde_json::to_vec(setup).expect("TrialSetup serialises");
    std::fs::write(&setup_path, setup_json).map_err(io(&setup_path))?;
    let run_path = dir.join("run.json");
    let run_json = serde_json::to_vec(run).expect("IoxRun serialises");
    std::fs::write(&run_path, run_json).map_err(io(&run_path))?;
    let exe = match &opts.exe {
        Some(e) => e.clone(),
        None => std::env::current_exe().map_err(io(Path::new("current_exe")))?,
    };
    let me = std::process::id().to_string();
    let spawn = |role: &str, extra: Vec<String>| -> Result<Child, RunError> {
        Command::new(&exe)
            .args(["child", "--role", role, "--parent", &me, "--run-dir"])
            .arg(dir)
            .args(extra)
            .env(PREFIX_ENV, &run.prefix)
            .stdin(Stdio::null())
            .spawn()
            .map_err(|e| child_err(role, format!("cannot start {}: {e}", exe.display())))
    };
    let mut kids = Children {
        world: None,
        agents: vec![],
    };
    for k in 0..setup.uavs() {
        kids.agents
            .push(Some(spawn("agent", vec!["--uav".into(), k.to_string()])?));
    }
    let pids: Vec<String> = kids
        .agents
        .iter()
        .flatten()
        .map(|c| c.id().to_string())
        .collect();
    kids.world = Some(spawn(
        "world",
        vec![format!("--agent-pids={}", pids.join(","))],
    )?);
    wait_world(setup, &mut kids)?;
    let grace = Instant::now() + opts.exit_grace;
    while kids.agents.iter().any(Option::is_some) && Instant::now() < grace {
        kids.reap_agents();
        std::thread::sleep(Duration::from_millis(5));
    }
    drop(kids); // kills and reaps any agent still there
    let out_path = dir.join("outcome.json");
    let bytes = std::fs::read(&out_path).map_err(io(&out_path))?;
    serde_json::from_slice(&bytes).map_err(|e| child_err("world", format!("outcome.json: {e}")))
}

/// Waits for the world process to finish, reaping agents as they exit.
/// Bounded by the longest a correct run can take: start-up plus every
/// tick at its full deadline, plus a margin.
fn wait_world(setup: &TrialSetup, kids: &mut Children) -> Result<(), RunError> {
    let ticks = setup.world.ticks.max(0) as u64;
    let bound = READY_TIMEOUT
        + Duration::from_millis(ticks.saturating_mul(setup.deadline_ms + 100))
        + Duration::from_secs(30);
    let until = Instant::now() + bound;
    loop {
        kids.reap_agents();
        let world = kids.world.as_mut().expect("world started");
        match world.try_wait() {
            Ok(Some(status)) if status.success() => return Ok(()),
            Ok(Some(status)) => return Err(child_err("world", format!("ended with {status}"))),
            Ok(None) if Instant::now() >= until => {
                return Err(RunError::Timeout {
                    what: "the world process".into(),
                    ms: bound.as_millis() as u64,
                });
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(e) => return Err(child_err("world", e.to_string())),
        }
    }
}

/// Entry point of `surveil child`: runs the world or one agent of the
/// trial in `args.run_dir`.
pub fn child_main(args: &ChildArgs) -> anyhow::Result<()> {
    use anyhow::Context;
    // Die with the coordinator, and do not start if it is already gone.
    nix::sys::prctl::set_pdeathsig(nix::sys::signal::Signal::SIGKILL)?;
    if nix::unistd::getppid().as_raw() as u32 != args.parent {
        anyhow::bail!("the coordinator (pid {}) is gone", args.parent);
    }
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
            link.wait_ready(READY_TIMEOUT)?;
            // Every port of the run exists: tell watchers the run is on.
            let ready = args.run_dir.join(READY_FILE);
            std::fs::write(&ready, b"").with_context(|| ready.display().to_string())?;
            let outcome = drive_world(&setup, &mut link, super::RunMode::Processes)?;
            let tmp = args.run_dir.join("outcome.json.tmp");
            std::fs::write(&tmp, serde_json::to_vec(&outcome)?).context("outcome.json.tmp")?;
            std::fs::rename(&tmp, args.run_dir.join("outcome.json")).context("outcome.json")?;
        }
        ChildRole::Agent => {
            let uav = args.uav.context("--uav is required for an agent")?;
            if uav as usize >= setup.uavs() {
                anyhow::bail!("no agent {uav} in the setup");
            }
            let cfg = setup.agent(uav);
            let plan = FailurePlan::new(&setup.failures, setup.uavs())?;
            let mut link = IoxAgent::open(&run, uav)?;
            drive_agent(cfg, &plan, &mut link, agent_idle_bound(&setup))?;
        }
    }
    Ok(())
}
