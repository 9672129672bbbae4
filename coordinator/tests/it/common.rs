//! Shared fixtures of the run-mode tests: a small deterministic setup,
//! the outcome fields every mode must reproduce, and the iceoryx2 files a
//! prefix owns.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use surveil_coordinator::lab::scenario::Scenario;
use surveil_coordinator::runtime::processes::ProcessOptions;
use surveil_coordinator::runtime::{TrialOutcome, TrialSetup};
use surveil_world::failure::{FailureKind, FailureSpec};

/// A 12×12 scenario of `uavs` target-policy UAVs at seeded random points,
/// one cell per tick, `ticks` long (a quarter of it warm-up), with `extra`
/// TOML appended (more tables, or `[policy]` fields).
pub fn scenario(uavs: u32, ticks: i64, extra: &str) -> Scenario {
    let text = format!(
        "seed = 42\nticks = {ticks}\nwarmup = {}\n[area]\nr_sensor = {}\n[uav]\ncount = {uavs}\nspeed = {}\nstart = \"random-point\"\n{extra}\n",
        ticks / 4,
        0.5 / 12.0,
        1.0 / 12.0,
    );
    Scenario::parse(&text, Path::new("common.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// Trial 0 of [`scenario`] with the target policy and `failures`, paths
/// recorded.
pub fn setup(uavs: u32, ticks: i64, failures: Vec<FailureSpec>) -> TrialSetup {
    let mut extra = String::from("[policy]\npolicy = \"target\"\n");
    for f in failures {
        let kind = match f.kind {
            FailureKind::Crash => "crash",
            FailureKind::Silent => "silent",
            FailureKind::EnergyOut => "energy-out",
            FailureKind::Worn => "worn",
        };
        extra.push_str(&format!(
            "[[failures]]\nuav = {}\ntick = {}\nkind = \"{kind}\"\n",
            f.uav, f.tick
        ));
    }
    built(&scenario(uavs, ticks, &extra))
}

/// Trial 0 of the first variant of `sc`, paths recorded.
pub fn built(sc: &Scenario) -> TrialSetup {
    let mut s = sc.trial(&sc.variants()[0], sc.seed, 0);
    s.record_paths = Some(usize::MAX);
    s
}

/// Everything of an outcome that must not depend on the mode, as JSON.
pub fn deterministic(o: &TrialOutcome) -> String {
    serde_json::to_string(&(&o.series, &o.metrics, &o.paths, &o.events)).unwrap()
}

/// Process options with the test binary and a prefix of our own.
pub fn options(prefix: &str) -> ProcessOptions {
    ProcessOptions {
        exe: Some(PathBuf::from(env!("CARGO_BIN_EXE_surveil"))),
        prefix: prefix.to_string(),
        ..ProcessOptions::default()
    }
}

/// The prefix of one test in this test process. Every module's tests run
/// at once in one process, so a tag must be unique across the whole
/// binary, not only its file; and the process id keeps apart two test
/// processes at once (two checkouts' suites on one machine): a test
/// checking that its prefix left nothing would otherwise see the other
/// process's live run. (Each run's node counter is removed with the run,
/// so a prefix per process piles nothing up.)
pub fn test_prefix(tag: &str) -> String {
    format!("svt_{tag}_{}_", std::process::id())
}

/// Fails the test, naming them, if [`files_with_prefix`] finds any.
#[track_caller]
pub fn assert_nothing_left(prefix: &str) {
    let left = files_with_prefix(prefix);
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// Fails the test, naming them, if [`every_file_with_prefix`] finds any.
#[track_caller]
pub fn assert_nothing_of_any_run_left(prefix: &str) {
    let left = every_file_with_prefix(prefix);
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// Files whose name starts with `prefix` in the shared-memory folder and
/// anywhere under iceoryx2's root folder, except the one node-counter
/// segment (`<prefix>…_node.<version>.global_mgmt`) that iceoryx2 keeps
/// per prefix for good by design: it belongs to no run, every run with
/// the prefix shares it, and only removing it while no process uses the
/// prefix is safe.
pub fn files_with_prefix(prefix: &str) -> Vec<PathBuf> {
    let mut found = vec![];
    for root in ["/dev/shm", "/tmp/iceoryx2"] {
        walk(Path::new(root), prefix, &mut found);
    }
    found.retain(|p| !p.to_string_lossy().ends_with(".global_mgmt"));
    found
}

/// Every file of a run under `prefix` in the shared-memory folder and
/// anywhere under iceoryx2's root folder, its node counter included: each
/// run has a prefix of its own under the test's (`<prefix>p…s…n…_`), so
/// nothing of a finished or cleaned run may remain at all. Only the node
/// counter of `prefix` itself (`<prefix><hex>_node.….global_mgmt`) is
/// left out: runs from before per-run prefixes made it, and it belongs
/// to no run.
pub fn every_file_with_prefix(prefix: &str) -> Vec<PathBuf> {
    let mut found = vec![];
    for root in ["/dev/shm", "/tmp/iceoryx2"] {
        walk(Path::new(root), prefix, &mut found);
    }
    found.retain(|p| {
        let name = p.file_name().unwrap_or_default().to_string_lossy();
        let rest = &name[prefix.len().min(name.len())..];
        !(rest.ends_with(".global_mgmt") && rest.starts_with(|c: char| c.is_ascii_hexdigit()))
    });
    found
}

/// The run folders (`surveil-run-*`) under `root`.
pub fn run_folders(root: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("surveil-run-"))
        .map(|e| e.path())
        .collect()
}

fn walk(dir: &Path, prefix: &str, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if e.file_name().to_string_lossy().starts_with(prefix) {
            found.push(p.clone());
        }
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            walk(&p, prefix, found);
        }
    }
}

/// Child pids of every thread of this process.
pub fn children_of(pid: u32) -> Vec<u32> {
    let mut kids = vec![];
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return kids;
    };
    for t in tasks.flatten() {
        if let Ok(s) = std::fs::read_to_string(t.path().join("children")) {
            kids.extend(s.split_whitespace().filter_map(|p| p.parse::<u32>().ok()));
        }
    }
    kids.sort();
    kids
}

/// The command line of a process, arguments joined by spaces.
pub fn cmdline(pid: u32) -> String {
    std::fs::read(format!("/proc/{pid}/cmdline"))
        .map(|b| String::from_utf8_lossy(&b).replace('\0', " "))
        .unwrap_or_default()
}
