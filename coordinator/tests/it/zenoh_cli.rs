//! The zenoh commands through the real CLI, on the loopback: `--mode
//! zenoh` gives inline's summary byte for byte; `surveil world` refuses a
//! wrong scenario hash or UAV in one line with exit code 2, and names the
//! agents that never came. Every wait is bounded.

use crate::cli_common::*;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BOUND: Duration = Duration::from_secs(120);

fn free_endpoint() -> String {
    let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    format!("tcp/127.0.0.1:{}", l.local_addr().unwrap().port())
}

/// `surveil run SCENARIO --trials 2 --mode MODE --json`: its stdout.
fn summary(scenario: &Path, mode: &str) -> Vec<u8> {
    let out = Command::new(surveil_bin())
        .arg("run")
        .arg(scenario)
        .args(["--mode", mode, "--trials", "2", "--json"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "surveil run --mode {mode} failed: {err}"
    );
    out.stdout
}

fn world(scenario: &Path, endpoint: &str, extra: &[&str]) -> Child {
    Command::new(surveil_bin())
        .arg("world")
        .arg(scenario)
        .args(["--listen", endpoint, "--quiet"])
        .args(extra)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn agent(endpoint: &str, uav: u32, extra: &[&str]) -> Command {
    let mut c = Command::new(surveil_bin());
    c.args([
        "agent",
        "--connect",
        endpoint,
        "--uav",
        &uav.to_string(),
        "--wait",
        "30",
    ])
    .args(extra)
    .stdin(Stdio::null());
    c
}

fn one_line_exit_2(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
    assert!(err.contains(needle), "{needle:?} not in {err}");
}

/// The shape of `experiments/failures/table1-5-*.toml`, small: MRP and
/// SD, a crash that SD re-plans around, 30 % of peer updates lost.
const FAILURES_AND_LOSS: &str = r#"name = "zenoh-it"
seed = 2008
trials = 1
ticks = 300
warmup = 100
[area]
r_sensor = 0.05
[uav]
count = 3
speed = 0.1
start = "random"
[[variants]]
name = "mrp"
policy = { policy = "mrp" }
[[variants]]
name = "sd"
policy = { policy = "sd" }
[[failures]]
uav = 2
tick = 120
kind = "crash"
[comms]
loss = { model = "iid", rate = 0.3 }
"#;

#[test]
fn mode_zenoh_prints_the_summary_of_inline_with_a_crash_and_loss() {
    let dir = scratch("zenoh-mode");
    let sc = dir.join("failures-and-loss.toml");
    std::fs::write(&sc, FAILURES_AND_LOSS).unwrap();
    let inline = summary(&sc, "inline");
    let zenoh = summary(&sc, "zenoh");
    assert_eq!(
        String::from_utf8_lossy(&zenoh),
        String::from_utf8_lossy(&inline)
    );
}

#[test]
fn a_wrong_scenario_hash_or_uav_is_refused_in_one_line() {
    let dir = scratch("zenoh-refuse");
    let sc = scenario(&dir, 50, "");
    let ep = free_endpoint();
    let _world = Procs(vec![world(&sc, &ep, &["--wait-agents", "60"])]);
    let out = agent(&ep, 0, &["--scenario-hash", "0123456789abcdef"])
        .output()
        .unwrap();
    one_line_exit_2(&out, "scenario hash");
    let out = agent(&ep, 7, &[]).output().unwrap();
    one_line_exit_2(&out, "no uav 7");
}

#[test]
fn agents_that_never_come_are_named() {
    let dir = scratch("zenoh-missing");
    let sc = scenario(&dir, 50, "");
    let ep = free_endpoint();
    let mut procs = Procs(vec![world(&sc, &ep, &["--wait-agents", "3"])]);
    for k in [0, 2] {
        procs
            .0
            .push(agent(&ep, k, &[]).stderr(Stdio::null()).spawn().unwrap());
    }
    let until = Instant::now() + BOUND;
    let status = loop {
        if let Some(s) = procs.0[0].try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < until, "the world never gave up");
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut err = String::new();
    use std::io::Read;
    procs.0[0]
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(status.code(), Some(1), "{err}");
    assert!(err.contains("uav 1 did not join"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "not one line: {err}");
}

/// With no world at the endpoint, an agent gives up within its wait.
#[test]
fn an_agent_without_a_world_gives_up_within_its_wait() {
    let out = Command::new(surveil_bin())
        .args([
            "agent",
            "--connect",
            &free_endpoint(),
            "--uav",
            "0",
            "--wait",
            "1",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no surveil world answered"), "{err}");
}
