//! Processes mode as the operating system sees it: one process per UAV
//! plus the world; a coordinator killed mid-run leaves no process behind
//! and nothing the next run does not remove; a child stopped and
//! continued is no failure; a child dying at start-up fails the run at
//! once, naming it.
//!
//! `killed_coordinator_fixture` is not a test of its own: it is the
//! coordinator that `a_killed_coordinator_leaves_nothing_after_the_next_run`
//! starts (this test binary, re-run with `--ignored --exact`) and kills.

use crate::common::*;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use surveil_coordinator::runtime::{RunError, inline, processes};
use surveil_world::failure::{FailureKind, FailureSpec};

const BOUND: Duration = Duration::from_secs(60);

/// A setup whose world sits in a long deadline wait at tick 1 (UAV 0 is
/// silent from there), keeping every process alive for a while.
fn stalled_setup(uavs: u32, stall_ms: u64) -> surveil_coordinator::runtime::TrialSetup {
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
    assert_nothing_of_any_run_left(&prefix);
    assert!(run_folders(&root).is_empty());
    let _ = std::fs::remove_dir_all(root);
}

const FIXTURE_PREFIX: &str = "SURVEIL_TEST_FIXTURE_PREFIX";
const FIXTURE_ROOT: &str = "SURVEIL_TEST_FIXTURE_ROOT";

#[test]
#[ignore = "fixture: run by a_killed_coordinator_leaves_nothing_after_the_next_run"]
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

/// Regression: after a `kill -9` the next run removed the iceoryx2 files
/// but never the run folder, so folders piled up.
#[test]
fn a_killed_coordinator_leaves_nothing_after_the_next_run() {
    let prefix = test_prefix("killed");
    let root = run_root("killed");
    let mut fixture = Command::new(std::env::current_exe().unwrap())
        .args([
            "--ignored",
            "--exact",
            "processes::killed_coordinator_fixture",
            "--nocapture",
        ])
        .env(FIXTURE_PREFIX, &prefix)
        .env(FIXTURE_ROOT, &root)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let marker = root.display().to_string();
    let kids = wait_for_children(fixture.id(), &marker, 4);
    // Kill mid-run, once the world has every agent connected (the CLI
    // tests kill at early moments too).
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
    assert_eq!(run_folders(&root).len(), 1, "the killed run's folder");
    let s = setup(2, 100, vec![]);
    let opts = processes::ProcessOptions {
        run_root: root.clone(),
        ..options(&prefix)
    };
    let out = processes::run_trial(&s, &opts).unwrap();
    assert_eq!(deterministic(&out), deterministic(&inline::run_trial(&s)));
    let leftovers = every_file_with_prefix(&prefix);
    assert!(leftovers.is_empty(), "stale files remain: {leftovers:?}");
    assert_eq!(
        run_folders(&root),
        Vec::<PathBuf>::new(),
        "run folders remain"
    );
    let _ = std::fs::remove_dir_all(root);
}

/// The children of `pid` started with `--role <role>`, once there is one
/// (bounded).
fn child_with_role(pid: u32, marker: &str, role: &str) -> u32 {
    let tag = format!("--role {role}");
    let until = Instant::now() + BOUND;
    loop {
        if let Some(k) = children_of(pid)
            .into_iter()
            .find(|&k| cmdline(k).contains(marker) && cmdline(k).contains(&tag))
        {
            return k;
        }
        assert!(Instant::now() < until, "no {role} child");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Stops `pid` for 0.3 s (SIGSTOP, then SIGCONT): what a loaded machine,
/// a debugger or a closed laptop lid does to a child.
fn stop_and_continue(pid: u32) {
    use nix::sys::signal::{Signal, kill};
    let p = nix::unistd::Pid::from_raw(pid as i32);
    kill(p, Signal::SIGSTOP).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    kill(p, Signal::SIGCONT).unwrap();
}

/// Regression: iceoryx2's `InterruptSignal` (a wait interrupted by the
/// stop) killed the child, and the run recorded a failure or died. 0.3 s
/// is well inside the 1000 ms deadline, so nothing may be declared.
/// Five runs, each stopping an agent and then the world mid-run.
#[test]
fn a_stopped_and_continued_child_is_no_failure() {
    let s = setup(3, 12_000, vec![]);
    let reference = deterministic(&inline::run_trial(&s));
    let prefix = test_prefix("stop");
    for round in 0..5 {
        let root = run_root(&format!("stop{round}"));
        let marker = root.display().to_string();
        let opts = processes::ProcessOptions {
            run_root: root.clone(),
            ..options(&prefix)
        };
        let out = std::thread::scope(|sc| {
            let h = sc.spawn(|| processes::run_trial(&s, &opts));
            let me = std::process::id();
            let agent = child_with_role(me, &marker, "agent");
            let world = child_with_role(me, &marker, "world");
            let until = Instant::now() + BOUND;
            while !ready_file_exists(&root) {
                assert!(Instant::now() < until, "the run never started");
                std::thread::sleep(Duration::from_millis(2));
            }
            for pid in [agent, world] {
                assert!(
                    !is_dead(pid),
                    "round {round}: the run ended before the stop"
                );
                stop_and_continue(pid);
            }
            h.join().unwrap()
        });
        let out = out.unwrap_or_else(|e| panic!("round {round}: {e}"));
        assert!(
            out.events.failures.is_empty(),
            "round {round}: {:?}",
            out.events
        );
        assert_eq!(deterministic(&out), reference, "round {round}");
        let _ = std::fs::remove_dir_all(root);
    }
    assert_nothing_of_any_run_left(&prefix);
}

/// Regression: an agent that died during start-up was noticed only when
/// the world gave up waiting for it, after the 30 s ready timeout. The
/// agent fails through the fault-injection hook [`processes::CHILD_EXIT_ENV`].
#[test]
fn an_agent_dying_at_start_up_fails_the_run_naming_it() {
    let s = setup(3, 100, vec![]);
    let prefix = test_prefix("startup");
    let root = run_root("startup");
    let opts = processes::ProcessOptions {
        run_root: root.clone(),
        child_env: vec![(processes::CHILD_EXIT_ENV.into(), "agent-1".into())],
        ..options(&prefix)
    };
    let err = processes::run_trial(&s, &opts).expect_err("an agent died");
    // Not the world's "not all endpoints connected" after the timeout.
    let RunError::Child { role, detail } = &err else {
        panic!("not a child's failure: {err}");
    };
    assert_eq!(role, "UAV 1 agent", "{err}");
    assert!(
        detail.contains("during start-up with exit status: 1"),
        "{err}"
    );
    assert!(
        detail.contains("InterruptSignal (injected"),
        "its error: {err}"
    );
    assert_nothing_of_any_run_left(&prefix);
    assert!(run_folders(&root).is_empty());
    let _ = std::fs::remove_dir_all(root);
}
