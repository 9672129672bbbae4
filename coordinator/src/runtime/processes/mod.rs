//! Processes mode: the coordinator (the calling process) creates the run's
//! iceoryx2 services, then starts one agent process per UAV and one world
//! process, all the same executable run as `surveil child ...` (the child
//! side is in `child.rs`). Each agent process holds its own
//! [`surveil_agents::Agent`] and map copy and sees its peers only through
//! `PeerUpdate`s.
//!
//! The run directory (one per trial, `surveil-run-<run id>`, removed at
//! the end) holds `setup.json` (the [`TrialSetup`]), `run.json` (the
//! [`IoxRun`]), [`READY_FILE`] once all are connected, `outcome.json` once
//! the world is done, and `error-<child>` from a child that failed. JSON
//! rather than the message codec because policy specs are internally
//! tagged enums, which bincode cannot read back; serde_json's
//! `float_roundtrip` keeps floats exact.
//!
//! A crash is a real `SIGKILL` sent by the world process at the start of
//! the planned tick; the world sees the agent's node dead in iceoryx2 and
//! stops waiting for it. A child that ends before the world is ready (a
//! start-up failure) fails the run at once, naming it; one that fails
//! later is declared failed by the world (as a crash would be) and
//! reported once by the coordinator. Children ask the kernel to `SIGKILL`
//! them if the coordinator dies, so a killed coordinator leaves no process
//! behind; its files and its run folder name it (pid and start time, see
//! [`cleanup::RunId`]), and the next run removes them once it is gone.

mod child;

use super::lockstep::READY_TIMEOUT;
use super::{RunError, TrialOutcome, TrialSetup};
use crate::runtime::transport::busy::BUSY_LIMIT;
use crate::runtime::transport::iceoryx::{self, IoxRun, IoxServices, cleanup};
pub use child::{CHILD_EXIT_ENV, ChildArgs, ChildRole, child_main, hand_to_coordinator};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};
use surveil_world::failure::{FailureKind, FailurePlan};

/// Environment variable naming the iceoryx2 file prefix of runs started
/// from this process (and inherited by its children), so that tests can
/// isolate runs and check that nothing of theirs is left behind.
pub const PREFIX_ENV: &str = crate::env::IOX_PREFIX;

/// Written into the run directory by the world once every agent is
/// connected, just before tick 0.
pub const READY_FILE: &str = "ready";

/// Run folders are `surveil-run-<run id>` under [`ProcessOptions::run_root`].
pub const RUN_DIR_PREFIX: &str = "surveil-run-";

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
    /// Extra environment of every child: fault-injection hooks in tests
    /// ([`CHILD_EXIT_ENV`]); empty otherwise.
    pub child_env: Vec<(String, String)>,
}

impl Default for ProcessOptions {
    fn default() -> Self {
        Self {
            exe: None,
            run_root: std::env::temp_dir(),
            // A malformed value is refused by `env::check` at start-up.
            prefix: crate::env::iox_prefix()
                .ok()
                .flatten()
                .unwrap_or_else(|| iceoryx::DEFAULT_PREFIX.into()),
            exit_grace: Duration::from_secs(5),
            child_env: vec![],
        }
    }
}

/// Hands a failed child's error line to its coordinator `parent`, which
/// reports it: written whole, then renamed, so the coordinator never reads
/// half. `false` when no coordinator can hear it (it is gone, or the file
/// cannot be written); the caller then prints it.
pub fn hand_over(parent: u32, run_dir: &Path, tag: &str, line: &str) -> bool {
    if nix::unistd::getppid().as_raw() as u32 != parent {
        return false;
    }
    crate::files::write_atomic(&error_file(run_dir, tag), line.as_bytes()).is_ok()
}

/// Dies with the coordinator `parent`, and does not start if it is
/// already gone.
pub fn die_with_parent(parent: u32) -> anyhow::Result<()> {
    nix::sys::prctl::set_pdeathsig(nix::sys::signal::Signal::SIGKILL)?;
    if nix::unistd::getppid().as_raw() as u32 != parent {
        anyhow::bail!("the coordinator (pid {parent}) is gone");
    }
    Ok(())
}

/// Where a child's error line is handed to the coordinator.
pub(super) fn error_file(run_dir: &Path, tag: &str) -> PathBuf {
    run_dir.join(format!("error-{tag}"))
}

pub(super) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// One child of a trial, and how it ended once reaped.
pub(super) struct Kid {
    /// `None` for the world, else the UAV.
    pub(super) uav: Option<u32>,
    pub(super) child: Child,
    pub(super) ended: Option<ExitStatus>,
}

impl Kid {
    /// Starts `cmd` (stdin closed) as the world (`uav` `None`) or an agent.
    pub(super) fn start(cmd: &mut Command, uav: Option<u32>) -> Result<Kid, RunError> {
        let role = if uav.is_some() { "agent" } else { "world" };
        let child = cmd
            .stdin(Stdio::null())
            .spawn()
            .map_err(|e| RunError::Child {
                role: role.into(),
                detail: format!("cannot start {}: {e}", cmd.get_program().to_string_lossy()),
            })?;
        Ok(Kid {
            uav,
            child,
            ended: None,
        })
    }

    fn tag(&self) -> String {
        self.uav.map_or("world".into(), |k| format!("agent-{k}"))
    }

    fn role(&self) -> String {
        self.uav
            .map_or("world".into(), |k| format!("UAV {k} agent"))
    }

    pub(super) fn reap(&mut self) -> Option<ExitStatus> {
        if self.ended.is_none() {
            self.ended = self.child.try_wait().ok().flatten();
        }
        self.ended
    }

    /// The run error of this child having ended with `status` (`what`
    /// says when), with the error line it handed over, if any.
    pub(super) fn failure(&self, dir: &Path, what: &str, status: ExitStatus) -> RunError {
        let pid = self.child.id();
        let mut detail = format!("pid {pid} {what} with {status}");
        if let Ok(line) = std::fs::read_to_string(error_file(dir, &self.tag())) {
            detail = format!("{detail}: {line}");
        }
        RunError::Child {
            role: self.role(),
            detail,
        }
    }
}

/// Children of one trial; dropping it kills and reaps whatever still runs.
pub(super) struct Children {
    pub(super) world: Option<Kid>,
    pub(super) agents: Vec<Kid>,
}

impl Children {
    /// Reaps agents as they exit, until all have or `grace` has passed.
    /// Every agent is looked at each round: one that is stuck must not
    /// hide how those after it ended.
    pub(super) fn wait_agents(&mut self, grace: Duration) {
        let until = Instant::now() + grace;
        loop {
            let mut running = false;
            for a in &mut self.agents {
                running |= a.reap().is_none();
            }
            if !running || Instant::now() >= until {
                return;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        for k in self.world.iter_mut().chain(self.agents.iter_mut()) {
            if k.ended.is_none() {
                let _ = k.child.kill();
                let _ = k.child.wait();
            }
        }
    }
}

/// Runs one trial in processes mode.
pub fn run_trial(setup: &TrialSetup, opts: &ProcessOptions) -> Result<TrialOutcome, RunError> {
    FailurePlan::new(&setup.failures, setup.uavs())?;
    iceoryx::quiet_logs();
    sweep_run_dirs(&opts.run_root);
    let run = IoxRun::new(setup.uavs(), &opts.prefix);
    let services = match IoxServices::create(&run) {
        Ok(s) => s,
        Err(e) => {
            cleanup::remove_run_files(&run.prefix, &run.run_id);
            return Err(e.into());
        }
    };
    let dir = opts
        .run_root
        .join(format!("{RUN_DIR_PREFIX}{}", run.run_id));
    let result = std::fs::create_dir_all(&dir)
        .map_err(io(&dir))
        .and_then(|()| run_in(setup, opts, &run, &dir));
    // Whatever happened, the children are reaped by now: nothing uses the
    // run's files any more.
    services.remove(&run);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// Removes this user's run folders under `root` whose coordinator is
/// gone (a killed run's; see [`cleanup::RunId::owner_dead`]). Folders of
/// older runs, `<pid>-<n>-<hex>`, name no start time: they go when no
/// process has their pid, and a reused pid keeps them, the safe side.
fn sweep_run_dirs(root: &Path) {
    for e in std::fs::read_dir(root).into_iter().flatten().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(id) = name.strip_prefix(RUN_DIR_PREFIX) else {
            continue;
        };
        if !cleanup::owned_by_me(&e.path()) {
            continue;
        }
        let dead = match cleanup::RunId::parse(id) {
            Some(run) => run.owner_dead(),
            None => legacy_owner_dead(id),
        };
        if dead {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

fn legacy_owner_dead(id: &str) -> bool {
    let parts: Vec<&str> = id.split('-').collect();
    let Some(Ok(pid)) = parts.first().map(|p| p.parse::<u32>()) else {
        return false;
    };
    parts.len() == 3
        && cleanup::start_time(std::process::id()).is_some()
        && cleanup::start_time(pid).is_none()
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
    let spawn = |uav: Option<u32>, extra: Vec<String>| -> Result<Kid, RunError> {
        let role = if uav.is_some() { "agent" } else { "world" };
        let mut cmd = Command::new(&exe);
        cmd.args(["child", "--role", role, "--parent", &me, "--run-dir"])
            .arg(dir)
            .args(extra)
            .env(PREFIX_ENV, &run.prefix)
            .envs(opts.child_env.iter().map(|(k, v)| (k, v)));
        Kid::start(&mut cmd, uav)
    };
    let mut kids = Children {
        world: None,
        agents: vec![],
    };
    for k in 0..setup.uavs() as u32 {
        kids.agents
            .push(spawn(Some(k), vec!["--uav".into(), k.to_string()])?);
    }
    let pids: Vec<String> = kids
        .agents
        .iter()
        .map(|a| a.child.id().to_string())
        .collect();
    kids.world = Some(spawn(
        None,
        vec![format!("--agent-pids={}", pids.join(","))],
    )?);
    finish(setup, kids, dir, opts.exit_grace)
}

/// The end of a run whose children are started: waits for the world
/// ([`wait_world`]), gives the agents `grace` to exit, reports those that
/// ended badly, kills and reaps the rest, and reads the world's outcome.
pub(super) fn finish(
    setup: &TrialSetup,
    mut kids: Children,
    dir: &Path,
    grace: Duration,
) -> Result<TrialOutcome, RunError> {
    wait_world(setup, &mut kids, dir)?;
    kids.wait_agents(grace);
    report_agent_failures(setup, &kids, dir);
    drop(kids); // kills and reaps any agent still there
    let out_path = dir.join("outcome.json");
    let bytes = std::fs::read(&out_path).map_err(io(&out_path))?;
    serde_json::from_slice(&bytes).map_err(|e| RunError::Child {
        role: "world".into(),
        detail: format!("outcome.json: {e}"),
    })
}

/// Waits for the world process to finish, reaping agents as they exit.
/// An agent that ends before the world is ready fails the run at once
/// (the world would wait [`READY_TIMEOUT`] for it). Bounded by the
/// longest a correct run can take: start-up plus every tick at its full
/// deadline, plus a margin and the longest wait for a busy agent
/// ([`BUSY_LIMIT`]; a plan is a rare tick).
pub(super) fn wait_world(
    setup: &TrialSetup,
    kids: &mut Children,
    dir: &Path,
) -> Result<(), RunError> {
    let ticks = setup.world.ticks.max(0) as u64;
    let bound = READY_TIMEOUT
        + Duration::from_millis(ticks.saturating_mul(setup.deadline_ms + 100))
        + BUSY_LIMIT
        + Duration::from_secs(30);
    let until = Instant::now() + bound;
    let mut ready = false;
    loop {
        let ended = kids.agents.iter_mut().position(|a| a.reap().is_some());
        // Checked after reaping: an agent found ended while the world is
        // still not ready ended before the world could crash it.
        if !ready {
            ready = dir.join(READY_FILE).exists();
            if let (false, Some(k)) = (ready, ended) {
                let a = &kids.agents[k];
                let status = a.ended.expect("reaped");
                return Err(a.failure(dir, "ended during start-up", status));
            }
        }
        let world = kids.world.as_mut().expect("world started");
        match world.reap() {
            Some(status) if status.success() => return Ok(()),
            Some(status) => return Err(world.failure(dir, "ended", status)),
            None if Instant::now() >= until => {
                return Err(RunError::Timeout {
                    what: "the world process".into(),
                    ms: bound.as_millis() as u64,
                });
            }
            None => std::thread::sleep(Duration::from_millis(5)),
        }
    }
}

/// Reports, once each, the agents that ended badly during a run that
/// completed: the world declared each failed (it is in the outcome); this
/// says why. A planned crash's `SIGKILL` is no failure. Printed here, as
/// a warning, because the run itself succeeded. An agent still running
/// after the exit grace (about to be killed) is reported too: agents
/// leave as soon as the world is gone, so one that stays is stuck.
pub(super) fn report_agent_failures(setup: &TrialSetup, kids: &Children, dir: &Path) {
    use std::os::unix::process::ExitStatusExt;
    for a in &kids.agents {
        let Some(uav) = a.uav else {
            continue;
        };
        let Some(status) = a.ended else {
            eprintln!(
                "surveil: warning: UAV {uav} agent process: pid {} still running after the world ended; killed",
                a.child.id()
            );
            continue;
        };
        let planned = setup
            .failures
            .iter()
            .any(|f| f.uav == uav && f.kind == FailureKind::Crash);
        if status.success() || (planned && status.signal() == Some(libc::SIGKILL)) {
            continue;
        }
        eprintln!(
            "surveil: warning: {} (declared failed by the world)",
            a.failure(dir, "ended", status)
        );
    }
}
