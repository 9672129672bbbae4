//! Zenoh mode gives the outcome of inline mode, with and without failures
//! and lossy links; a killed agent process is found through its token;
//! nothing is left behind. Every wait is bounded.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;
use surveil_coordinator::runtime::zenoh::{self, HostOptions, ZenohOptions, host_on_loopback};
use surveil_coordinator::runtime::{RunMode, TrialSetup, inline};
use surveil_world::failure::{FailureKind, FailureSpec};

fn surveil() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_surveil"))
}

/// Options with the test binary and run directories under `root`.
fn options(root: &Path) -> ZenohOptions {
    std::fs::create_dir_all(root).unwrap();
    ZenohOptions {
        exe: Some(surveil()),
        run_root: root.to_path_buf(),
        ..ZenohOptions::default()
    }
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("svz-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `s` in zenoh mode under a fresh run root, checks the run left no
/// file there, and returns the outcome.
fn run_zenoh(s: &TrialSetup, tag: &str) -> surveil_coordinator::runtime::TrialOutcome {
    let root = scratch(tag);
    let out = zenoh::run_trial(s, &options(&root)).unwrap();
    let left: Vec<_> = std::fs::read_dir(&root).unwrap().flatten().collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    std::fs::remove_dir_all(&root).unwrap();
    out
}

#[test]
fn zenoh_and_inline_agree_on_three_uavs() {
    let s = setup(3, 400, vec![]);
    let z = run_zenoh(&s, "agree");
    assert_eq!(deterministic(&z), deterministic(&inline::run_trial(&s)));
    assert!(z.events.failures.is_empty());
    assert_eq!(z.timing.mode, RunMode::Zenoh);
}

#[test]
fn agent_killed_at_200_of_1000_is_detected_and_modes_agree() {
    let crash = FailureSpec {
        uav: 1,
        tick: 200,
        kind: FailureKind::Crash,
    };
    let s = setup(3, 1000, vec![crash]);
    let z = run_zenoh(&s, "crash");
    let f = &z.events.failures;
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(
        (f[0].uav, f[0].kind, f[0].detected),
        (1, Some(FailureKind::Crash), 200)
    );
    assert_eq!(z.paths.as_ref().unwrap()[1].end(), 201);
    assert_eq!(deterministic(&z), deterministic(&inline::run_trial(&s)));
}

#[test]
fn silent_uav_is_declared_and_modes_agree() {
    let silent = FailureSpec {
        uav: 0,
        tick: 50,
        kind: FailureKind::Silent,
    };
    let mut s = setup(2, 150, vec![silent]);
    s.deadline_ms = 200;
    let z = run_zenoh(&s, "silent");
    assert_eq!(z.events.failures.len(), 1);
    assert_eq!(deterministic(&z), deterministic(&inline::run_trial(&s)));
}

/// Peer updates matter to MRP; the seeded loss model drops the same ones
/// on top of the real network as in inline mode.
#[test]
fn lossy_links_drop_the_same_updates_as_inline() {
    let extra = "[policy]\npolicy = \"mrp\"\n[comms]\nloss = { model = \"iid\", rate = 0.3 }\n";
    let s = built(&scenario(3, 300, extra));
    let z = run_zenoh(&s, "loss");
    assert_eq!(deterministic(&z), deterministic(&inline::run_trial(&s)));
}

/// Three UAVs under SD for 300 ticks, UAV 2 crashed at 100.
fn sd_with_a_crash() -> TrialSetup {
    let crash = FailureSpec {
        uav: 2,
        tick: 100,
        kind: FailureKind::Crash,
    };
    let mut s = setup(3, 300, vec![crash]);
    s.policy = surveil_agents::PolicySpec::new(surveil_agents::policy::SdSpec::default());
    s
}

/// Replicated planning over the network: every agent re-plans after the
/// crash from what the world relayed, and all agree as in inline mode.
#[test]
fn space_decomposition_replans_identically_over_zenoh() {
    let s = sd_with_a_crash();
    let z = run_zenoh(&s, "sd");
    assert_eq!(deterministic(&z), deterministic(&inline::run_trial(&s)));
}

#[test]
fn two_zenoh_runs_at_once_agree_with_inline() {
    let a = setup(2, 300, vec![]);
    let mut b = setup(3, 300, vec![]);
    b.seed = 7;
    let (ra, rb) = std::thread::scope(|s| {
        let ha = s.spawn(|| run_zenoh(&a, "pair-a"));
        let hb = s.spawn(|| run_zenoh(&b, "pair-b"));
        (ha.join().unwrap(), hb.join().unwrap())
    });
    assert_eq!(deterministic(&ra), deterministic(&inline::run_trial(&a)));
    assert_eq!(deterministic(&rb), deterministic(&inline::run_trial(&b)));
}

/// Agent processes started here; killed and reaped when dropped.
struct Agents(Vec<Child>);

impl Drop for Agents {
    fn drop(&mut self) {
        for c in &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// With a deadline of an hour, only the killed agent's vanished token can
/// end the wait for its command: a run that finishes within the bound was
/// told by liveliness (switch the token off and this test fails).
#[test]
fn a_sigkilled_agent_is_found_through_its_token_not_the_deadline() {
    let crash = FailureSpec {
        uav: 0,
        tick: 5,
        kind: FailureKind::Crash,
    };
    let mut s = setup(2, 20, vec![crash]);
    s.deadline_ms = 3_600_000;
    let opts = HostOptions {
        listen: vec![],
        wait_agents: Duration::from_secs(30),
        local_agents: true,
        pace: None,
        verbose: false,
        ready_file: None,
    };
    let (host, endpoint) = host_on_loopback(opts, &zenoh::scenario_hash([&s]), 2, 1).unwrap();
    let me = std::process::id().to_string();
    let _agents = Agents(
        (0..2)
            .map(|k| {
                Command::new(surveil())
                    .args(["agent", "--connect", &endpoint, "--uav", &k.to_string()])
                    .args(["--parent", &me])
                    .stdin(Stdio::null())
                    .spawn()
                    .unwrap()
            })
            .collect(),
    );
    // Not a scoped thread: a failing test must not wait out the hour.
    let (tx, rx) = std::sync::mpsc::channel();
    let world = std::thread::spawn(move || {
        let _ = tx.send(host.run_trial(&s));
    });
    let outcome = rx
        .recv_timeout(Duration::from_secs(120))
        .expect("the crash was not detected through the agent's token")
        .unwrap();
    world.join().unwrap();
    assert_eq!(outcome.events.failures.len(), 1);
    assert_eq!(outcome.events.failures[0].detected, 5);
}

/// Bursty links and a crash under SD: the gossip, the relayed records and
/// the views give zenoh mode the bytes of inline mode.
#[test]
fn bursts_and_a_crash_agree_with_inline_over_zenoh() {
    let mut s = sd_with_a_crash();
    s.comms.loss = surveil_world::comms::LossModel::Burst {
        p_enter: 0.05,
        p_exit: 0.2,
        rate_bad: 1.0,
        rate_good: 0.0,
    };
    let z = run_zenoh(&s, "burst");
    let i = inline::run_trial(&s);
    assert!(i.events.messages.lost > 0 && i.events.messages.add_up());
    assert_eq!(deterministic(&z), deterministic(&i));
}
