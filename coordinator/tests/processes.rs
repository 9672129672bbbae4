//! Processes mode as the operating system sees it: one process per UAV
//! plus the world, and a coordinator killed mid-run leaves no process
//! behind and nothing the next run cannot clean.
//!
//! `killed_coordinator_fixture` is not a test of its own: it is the
//! coordinator that `a_killed_coordinator_leaves_nothing_the_next_run_cannot_clean`
//! starts (this test binary, re-run with `--ignored --exact`) and kills.

mod common;

use common::*;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use surveil_coordinator::run::{inline, processes};
use surveil_world::failure::{FailureKind, FailureSpec};

const BOUND: Duration = Duration::from_secs(60);

/// A setup whose world sits in a long deadline wait at tick 1 (UAV 0 is
/// silent from there), keeping every process alive for a while.
fn stalled_setup(uavs: u32, stall_ms: u64) -> surveil_coordinator::run::TrialSetup {
    let silent = FailureSpec {
        uav: 0,
        tick: 1,
        kind: FailureKind::Silent,
    };
    let mut s = setup(uavs, 20, vec![silent]);
    s.deadline_ms = stall_ms;
    s
}

fn run_root(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("svt-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Children of `pid` whose command line mentions `marker`, once there
/// are `want` of them (bounded).
fn wait_for_children(pid: u32, marker: &str, want: usize) -> Vec<u32> {
    let until = Instant::now() + BOUND;
    loop {
        let kids: Vec<u32> = children_of(pid)
            .into_iter()
            .filter(|&k| cmdline(k).contains(marker))
            .collect();
        if kids.len() >= want {
            return kids;
        }
        assert!(
            Instant::now() < until,
            "only {} of {want} children",
            kids.len()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Whether a run directory under `root` has the world's ready marker.
fn ready_file_exists(root: &std::path::Path) -> bool {
    std::fs::read_dir(root).is_ok_and(|d| {
        d.flatten()
            .any(|e| e.path().join(processes::READY_FILE).exists())
    })
}

fn is_dead(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        // State is the field after the parenthesised command name.
        Ok(s) => s
            .rsplit(')')
            .next()
            .is_some_and(|r| r.trim_start().starts_with('Z')),
    }
}

#[test]
fn one_os_process_per_uav_plus_the_world() {
    let uavs = 4;
    let s = stalled_setup(uavs, 3000);
    let prefix = test_prefix("procs");
    let root = run_root("procs");
    let marker = root.display().to_string();
    let opts = processes::ProcessOptions {
        run_root: root.clone(),
        ..options(&prefix)
    };
    std::thread::scope(|sc| {
        let h = sc.spawn(|| processes::run_trial(&s, &opts).unwrap());
        let kids = wait_for_children(std::process::id(), &marker, uavs as usize + 1);
        let lines: Vec<String> = kids.iter().map(|&k| cmdline(k)).collect();
        let agents = lines.iter().filter(|l| l.contains("--role agent")).count();
        let worlds = lines.iter().filter(|l| l.contains("--role world")).count();
        assert_eq!((agents, worlds), (uavs as usize, 1), "{lines:#?}");
        let distinct: std::collections::BTreeSet<u32> = kids.iter().copied().collect();
        assert_eq!(distinct.len(), uavs as usize + 1);
        let out = h.join().unwrap();
        assert_eq!(deterministic(&out), deterministic(&inline::run_trial(&s)));
    });
    let left: Vec<u32> = children_of(std::process::id())
        .into_iter()
        .filter(|&k| cmdline(k).contains(&marker))
        .collect();
    assert!(left.is_empty(), "children left: {left:?}");
    assert!(files_with_prefix(&prefix).is_empty());
    let _ = std::fs::remove_dir_all(root);
}

const FIXTURE_PREFIX: &str = "SURVEIL_TEST_FIXTURE_PREFIX";
const FIXTURE_ROOT: &str = "SURVEIL_TEST_FIXTURE_ROOT";

#[test]
#[ignore = "fixture: run by a_killed_coordinator_leaves_nothing_the_next_run_cannot_clean"]
fn killed_coordinator_fixture() {
    let (Ok(prefix), Ok(root)) = (std::env::var(FIXTURE_PREFIX), std::env::var(FIXTURE_ROOT))
    else {
        return;
    };
    let opts = processes::ProcessOptions {
        run_root: root.into(),
        ..options(&prefix)
    };
    // Stalls for a minute at tick 1; the test kills us long before.
    let _ = processes::run_trial(&stalled_setup(3, 60_000), &opts);
}

#[test]
fn a_killed_coordinator_leaves_nothing_the_next_run_cannot_clean() {
    let prefix = test_prefix("killed");
    let root = run_root("killed");
    let mut fixture = Command::new(std::env::current_exe().unwrap())
        .args([
            "--ignored",
            "--exact",
            "killed_coordinator_fixture",
            "--nocapture",
        ])
        .env(FIXTURE_PREFIX, &prefix)
        .env(FIXTURE_ROOT, &root)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let marker = root.display().to_string();
    let kids = wait_for_children(fixture.id(), &marker, 4);
    // Kill mid-run, not mid-start: once the world has every agent
    // connected. (A process killed while iceoryx2 is still creating its
    // ports can leave stale files no cleanup removes; that start-up
    // window is a known limit, not what this tests.)
    let until = Instant::now() + BOUND;
    while !ready_file_exists(&root) {
        assert!(Instant::now() < until, "the fixture's run never started");
        std::thread::sleep(Duration::from_millis(5));
    }
    fixture.kill().unwrap(); // SIGKILL: no cleanup of any kind
    fixture.wait().unwrap();
    let until = Instant::now() + BOUND;
    while !kids.iter().all(|&k| is_dead(k)) {
        assert!(
            Instant::now() < until,
            "children outlived their coordinator"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        !files_with_prefix(&prefix).is_empty(),
        "a killed run should leave stale files for the next run to clean"
    );
    let s = setup(2, 100, vec![]);
    let out = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert_eq!(deterministic(&out), deterministic(&inline::run_trial(&s)));
    let leftovers = files_with_prefix(&prefix);
    assert!(leftovers.is_empty(), "stale files remain: {leftovers:?}");
    let _ = std::fs::remove_dir_all(root);
}
