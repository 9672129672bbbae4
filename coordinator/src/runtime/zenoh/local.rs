//! Zenoh mode's trials on this host: the coordinator's side
//! ([`run_trial`]: a world process and one agent process per UAV, over TCP
//! on the loopback) and the world process's ([`world_child_main`]).
//! Compiled with the `zenoh` feature only (see [`super`]).

use super::host::Host;
use super::{
    HostOptions, RUN_DIR_PREFIX, WorldChildArgs, ZenohOptions, die_with_parent, scenario_hash,
};
use crate::files::write_atomic;
use crate::runtime::lockstep::READY_TIMEOUT;
use crate::runtime::processes::{Children, Kid, READY_FILE, finish, io};
use crate::runtime::{RunError, TrialOutcome, TrialSetup};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};
use surveil_world::failure::FailurePlan;

/// The file in the run directory where the world writes its endpoint.
const ENDPOINT_FILE: &str = "endpoint";

/// Runs one trial in zenoh mode.
pub fn run_trial(setup: &TrialSetup, opts: &ZenohOptions) -> Result<TrialOutcome, RunError> {
    FailurePlan::new(&setup.failures, setup.uavs())?;
    let dir = opts.run_root.join(format!(
        "{RUN_DIR_PREFIX}{}",
        crate::runtime::zenoh::transport::run_id()
    ));
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let result = run_in(setup, opts, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn run_in(setup: &TrialSetup, opts: &ZenohOptions, dir: &Path) -> Result<TrialOutcome, RunError> {
    let setup_path = dir.join("setup.json");
    let json = serde_json::to_vec(setup).expect("TrialSetup serialises");
    std::fs::write(&setup_path, json).map_err(io(&setup_path))?;
    let exe = match &opts.exe {
        Some(e) => e.clone(),
        None => std::env::current_exe().map_err(io(Path::new("current_exe")))?,
    };
    let me = std::process::id().to_string();
    let run_dir = dir.display().to_string();
    let spawn = |uav: Option<u32>, args: Vec<String>| -> Result<Kid, RunError> {
        let mut cmd = Command::new(&exe);
        cmd.args(args)
            .args(["--parent", &me, "--run-dir", &run_dir]);
        Kid::start(&mut cmd, uav)
    };
    let mut kids = Children {
        world: None,
        agents: vec![],
    };
    kids.world = Some(spawn(None, vec!["zenoh-world".into()])?);
    let endpoint = wait_endpoint(dir, &mut kids)?;
    for k in 0..setup.uavs() as u32 {
        let args = ["agent", "--connect", &endpoint, "--uav", &k.to_string()];
        kids.agents.push(spawn(
            Some(k),
            args.iter().map(|s| s.to_string()).collect(),
        )?);
    }
    finish(setup, kids, dir, opts.exit_grace)
}

/// Waits (bounded) for the world to write its endpoint.
fn wait_endpoint(dir: &Path, kids: &mut Children) -> Result<String, RunError> {
    let path = dir.join(ENDPOINT_FILE);
    let until = Instant::now() + READY_TIMEOUT;
    loop {
        if let Ok(s) = std::fs::read_to_string(&path) {
            return Ok(s.trim().to_string());
        }
        let world = kids.world.as_mut().expect("world started");
        if let Some(status) = world.reap() {
            return Err(world.failure(dir, "ended before listening", status));
        }
        if Instant::now() >= until {
            return Err(RunError::Timeout {
                what: "the world's endpoint".into(),
                ms: READY_TIMEOUT.as_millis() as u64,
            });
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Entry point of `surveil zenoh-world`: hosts the one trial of
/// `args.run_dir` on a free loopback port, for agents of the same parent.
pub fn world_child_main(args: &WorldChildArgs) -> anyhow::Result<()> {
    use anyhow::Context;
    die_with_parent(args.parent)?;
    let setup_path = args.run_dir.join("setup.json");
    let bytes = std::fs::read(&setup_path).with_context(|| setup_path.display().to_string())?;
    let setup: TrialSetup = serde_json::from_slice(&bytes).context("setup.json")?;
    let opts = HostOptions {
        listen: vec![],
        wait_agents: READY_TIMEOUT,
        local_agents: true,
        pace: None,
        verbose: false,
        ready_file: Some(args.run_dir.join(READY_FILE)),
    };
    let (host, endpoint) = host_on_loopback(opts, &scenario_hash([&setup]), setup.uavs(), 1)?;
    write_atomic(&args.run_dir.join(ENDPOINT_FILE), endpoint.as_bytes())?;
    let outcome = host.run_trial(&setup)?;
    write_atomic(
        &args.run_dir.join("outcome.json"),
        &serde_json::to_vec(&outcome)?,
    )?;
    Ok(())
}

/// A host on `tcp/127.0.0.1:<free port>` (whatever `opts.listen` says),
/// and that endpoint. The port is found by binding port 0 and letting go,
/// so another process may take it first: then the next one is tried.
pub fn host_on_loopback(
    mut opts: HostOptions,
    hash: &str,
    uavs: usize,
    total: u64,
) -> Result<(Host, String), RunError> {
    let mut last = None;
    for _ in 0..5 {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .map_err(io(Path::new("127.0.0.1:0")))?
            .port();
        let endpoint = format!("tcp/127.0.0.1:{port}");
        opts.listen = vec![endpoint.clone()];
        match Host::open(opts.clone(), hash.to_string(), uavs, total) {
            Ok(h) => return Ok((h, endpoint)),
            Err(e) => last = Some(e),
        }
    }
    Err(last.expect("tried at least once"))
}
