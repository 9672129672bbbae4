//! The run modes through the real CLI: `surveil run SCENARIO --mode M
//! --out DIR`. Each test isolates its iceoryx2 files with its own
//! `SURVEIL_IOX_PREFIX` and its run directories with its own `TMPDIR`.
//! The library-level versions of these tests are `modes` and `processes`.

use crate::cli_common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const BOUND: Duration = Duration::from_secs(120);

/// The iceoryx2 prefix of one test, unique to this test process too: two
/// suites at once on one machine (two checkouts) must not see each
/// other's live runs as files left behind.
fn pfx(tag: &str) -> String {
    format!("svit_{tag}_{}_", std::process::id())
}

fn command(scenario: &Path, mode: &str, out: &Path, prefix: &str, tmp: &Path) -> Command {
    let mut c = Command::new(surveil_bin());
    c.arg("run")
        .arg(scenario)
        .args(["--mode", mode, "--quiet", "--out"])
        .arg(out)
        .env("SURVEIL_IOX_PREFIX", prefix)
        .env("TMPDIR", tmp)
        .stdout(Stdio::null());
    c
}

/// Runs to the end and returns summary.json's bytes.
fn run(scenario: &Path, mode: &str, dir: &Path, prefix: &str) -> Vec<u8> {
    std::fs::create_dir_all(dir).unwrap();
    let out = dir.join(format!("out-{mode}-{}", prefix.len()));
    let status = command(scenario, mode, &out, prefix, dir).status().unwrap();
    assert!(status.success(), "surveil run --mode {mode} failed");
    std::fs::read(out.join("summary.json")).unwrap()
}

fn spawn(scenario: &Path, mode: &str, dir: &Path, prefix: &str) -> Child {
    command(scenario, mode, &dir.join("out-bg"), prefix, dir)
        .spawn()
        .unwrap()
}

/// A scenario that keeps every process alive for `ms`: UAV 0 goes silent
/// at tick 1 and the world waits out the deadline.
fn stalled(dir: &Path, ms: u64) -> PathBuf {
    let extra = format!(
        "[runtime]\ndeadline_ms = {ms}\n\n[[failures]]\nuav = 0\ntick = 1\nkind = \"silent\"\n"
    );
    scenario(dir, 20, &extra)
}

fn wait_until(what: &str, mut ok: impl FnMut() -> bool) {
    let until = Instant::now() + BOUND;
    while !ok() {
        assert!(Instant::now() < until, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn a_summary_json_is_identical_in_every_mode() {
    let dir = scratch("modes");
    let sc = scenario(&dir, 600, "");
    let inline = run(&sc, "inline", &dir, &pfx("a"));
    assert_eq!(run(&sc, "threads", &dir, &pfx("a")), inline);
    assert_eq!(run(&sc, "processes", &dir, &pfx("a")), inline);
    assert_eq!(
        run(&sc, "processes", &dir, &pfx("a")),
        inline,
        "a second run"
    );
}

#[test]
fn b_one_os_process_per_uav_plus_the_world() {
    let dir = scratch("procs");
    let sc = stalled(&dir, 3000);
    let mut child = spawn(&sc, "processes", &dir, &pfx("b"));
    // Count roles, not children: a child caught between fork and exec
    // still shows the coordinator's command line.
    let roles = |kids: &[(u32, String)]| {
        let count = |r: &str| kids.iter().filter(|k| k.1.contains(r)).count();
        (count("--role agent"), count("--role world"))
    };
    let mut kids = vec![];
    wait_until("3 agent and 1 world children", || {
        kids = children(child.id());
        roles(&kids) == (3, 1)
    });
    assert_eq!(kids.len(), 4, "nothing else was started: {kids:#?}");
    assert!(child.wait().unwrap().success());
}

#[test]
fn c_agent_killed_at_200_of_1000_is_recorded_and_nothing_remains() {
    let dir = scratch("crash");
    let sc = scenario(
        &dir,
        1000,
        "[[failures]]\nuav = 1\ntick = 200\nkind = \"crash\"\n",
    );
    let summary = run(&sc, "processes", &dir, &pfx("c"));
    let v: serde_json::Value = serde_json::from_slice(&summary).unwrap();
    let record = [("uav", 1.into()), ("detected", 200.into())];
    assert!(has_object(&v, &record), "no failure record in {v}");
    assert_eq!(run(&sc, "inline", &dir, &pfx("c")), summary);
    assert!(
        iox_files(&pfx("c")).is_empty(),
        "{:?}",
        iox_files(&pfx("c"))
    );
}

#[test]
fn d_two_runs_at_once_do_not_interfere() {
    let dir = scratch("pair");
    let sc = scenario(&dir, 800, "");
    let inline = run(&sc, "inline", &dir, &pfx("d"));
    let (x, y) = std::thread::scope(|s| {
        let a = s.spawn(|| run(&sc, "processes", &dir.join("x"), &pfx("d")));
        let b = s.spawn(|| run(&sc, "processes", &dir.join("y"), &pfx("d")));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!((x == inline, y == inline), (true, true));
    assert!(iox_files(&pfx("d")).is_empty());
}

/// Regression: after a `kill -9` the next run removed the iceoryx2 files
/// but not the run folder, so folders piled up in the temp folder.
#[test]
fn e_after_a_killed_coordinator_the_next_run_starts_and_cleans() {
    let dir = scratch("killed");
    let sc = stalled(&dir, 60_000);
    let mut child = spawn(&sc, "processes", &dir, &pfx("e"));
    // Once the world has every agent connected (its ready marker).
    wait_until("the run to start", || {
        std::fs::read_dir(&dir)
            .into_iter()
            .flatten()
            .flatten()
            .any(|e| e.path().join("ready").exists())
    });
    let kids: Vec<u32> = children(child.id()).into_iter().map(|k| k.0).collect();
    child.kill().unwrap();
    child.wait().unwrap();
    wait_until("the children to die", || kids.iter().all(|&k| is_dead(k)));
    assert!(
        !iox_files(&pfx("e")).is_empty(),
        "a killed run leaves files"
    );
    assert_eq!(run_folders(&dir).len(), 1, "and its run folder");
    let sc2 = scenario(&dir, 100, "");
    run(&sc2, "processes", &dir, &pfx("e"));
    assert_eq!(run_files(&pfx("e")), Vec::<PathBuf>::new());
    assert_eq!(run_folders(&dir), Vec::<PathBuf>::new());
}

/// Regression: a child's error was printed twice, its causes repeated
/// (`transport: X: X`), and by the child rather than by the coordinator
/// naming it. The
/// child fails through the fault-injection hook `SURVEIL_TEST_CHILD_EXIT`
/// (see `coordinator/src/runtime/processes/child.rs`).
#[test]
fn f_the_error_of_a_failing_child_is_printed_once() {
    let dir = scratch("once");
    let sc = scenario(&dir, 100, "");
    for (who, named) in [
        ("world", "world process"),
        ("agent-1", "UAV 1 agent process"),
    ] {
        let out = command(&sc, "processes", &dir.join("out"), &pfx("f"), &dir)
            .env("SURVEIL_TEST_CHILD_EXIT", who)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{who}: {err}");
        let said = err.matches("InterruptSignal (injected").count();
        assert_eq!(said, 1, "{who}: the error, once:\n{err}");
        // By the coordinator: the line that says it names the child.
        let line = err.lines().find(|l| l.contains("(injected")).unwrap();
        assert!(
            line.contains(named),
            "{who}: not by the coordinator:\n{err}"
        );
    }
    assert_eq!(run_files(&pfx("f")), Vec::<PathBuf>::new());
    assert_eq!(run_folders(&dir), Vec::<PathBuf>::new());
}

/// Regression: a coordinator killed in its first ~50 ms, while iceoryx2
/// was still creating nodes, services and ports, left files that no
/// later run removed (tags and configs in their "being created" state).
/// Each kill, at a fixed early moment or a random one, is followed by one
/// more run with the same prefix and temp folder; then nothing of either
/// run may remain.
#[test]
fn g_after_a_kill_at_an_early_moment_the_next_run_removes_everything() {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos() as u64;
    // `None`: as soon as the run folder exists (services made, children
    // starting), whatever the load.
    let mut moments: Vec<Option<u64>> = [0, 5, 10, 15, 20, 25, 30, 40, 50, 80]
        .into_iter()
        .map(Some)
        .collect();
    moments.extend([Some(nanos % 50), Some(50 + nanos / 7 % 250), None]);
    for (i, moment) in moments.into_iter().enumerate() {
        let dir = scratch(&format!("early{i}"));
        let sc = stalled(&dir, 60_000);
        let mut child = spawn(&sc, "processes", &dir, &pfx("g"));
        match moment {
            Some(ms) => std::thread::sleep(Duration::from_millis(ms)),
            None => wait_until("a run folder", || !run_folders(&dir).is_empty()),
        }
        let at = moment.map_or("the run folder's creation".into(), |ms| format!("{ms} ms"));
        child.kill().unwrap();
        child.wait().unwrap();
        let marker = dir.display().to_string();
        wait_until("the killed run's children to die", || {
            processes_mentioning(&marker).into_iter().all(is_dead)
        });
        let sc2 = scenario(&dir, 100, "");
        run(&sc2, "processes", &dir, &pfx("g"));
        assert_eq!(run_files(&pfx("g")), Vec::<PathBuf>::new(), "kill at {at}");
        assert_eq!(run_folders(&dir), Vec::<PathBuf>::new(), "kill at {at}");
    }
}

/// Regression: an agent killed by a signal was reported as "did not
/// answer within the deadline … raise `deadline_ms`". It is reported as
/// ended by that signal, and not as late. The kill comes after the world
/// is ready (its run folder's `ready` file) and long before the end (UAV
/// 0 is silent, so every tick waits out the 300 ms deadline).
#[test]
fn h_an_agent_killed_by_a_signal_is_reported_as_killed_not_late() {
    let dir = scratch("signal");
    let sc = stalled(&dir, 300);
    let mut cmd = command(&sc, "processes", &dir.join("out"), &pfx("h"), &dir);
    let mut child = cmd.stderr(Stdio::piped()).spawn().unwrap();
    wait_until("the world to be ready", || {
        run_folders(&dir).iter().any(|f| f.join("ready").exists())
    });
    let agent1 = children(child.id())
        .into_iter()
        .find(|(_, line)| line.contains("--role agent") && line.contains("--uav 1"))
        .expect("agent 1 runs");
    let killed = Command::new("kill")
        .args(["-KILL", &agent1.0.to_string()])
        .status();
    assert!(killed.unwrap().success());
    let mut err = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
    assert!(child.wait().unwrap().success(), "{err}");
    assert!(
        err.contains("UAV 1 agent") && err.contains("SIGKILL"),
        "{err}"
    );
    assert!(!err.contains("did not answer"), "{err}");
}
