//! Fixtures of the tests that run the real `surveil` binary (cargo builds
//! it once, with the tests' own profile and features, and names it in
//! `CARGO_BIN_EXE_surveil`): scratch folders, a small scenario file, the
//! files and processes a run may leave behind.

// Some serve only the zenoh or trace tests, compiled with their feature.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Child;

/// The `surveil` binary under test.
pub fn surveil_bin() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_surveil"))
}

/// A fresh, empty scratch folder for one test, removed when the test
/// ends well (a failed test's folder stays, to be looked at).
pub fn scratch(tag: &str) -> Scratch {
    let d = std::env::temp_dir().join(format!("surveil-it-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    Scratch(d)
}

/// See [`scratch`]: a folder, used as a `Path`.
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A 3-UAV scenario on a 10 × 10 grid, `ticks` long, with extra TOML
/// (`[[failures]]`, `[runtime]`) appended.
pub fn scenario(dir: &Path, ticks: u32, extra: &str) -> PathBuf {
    let text = format!(
        r#"name = "runtime-it"
seed = 5
trials = 1
ticks = {ticks}
warmup = {warmup}

[area]
width = 1.0
height = 1.0
r_sensor = 0.05

[uav]
count = 3
speed = 0.1
start = "random"

[policy]
policy = "target"
{extra}
"#,
        warmup = ticks / 4
    );
    let p = dir.join("scenario.toml");
    std::fs::write(&p, text).expect("scenario file");
    p
}

/// Files of an iceoryx2 prefix left in the shared-memory folder or under
/// iceoryx2's root, except the per-prefix node counter iceoryx2 keeps for
/// good by design.
pub fn iox_files(prefix: &str) -> Vec<PathBuf> {
    fn walk(dir: &Path, prefix: &str, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = e.path();
            if e.file_name().to_string_lossy().starts_with(prefix)
                && !p.to_string_lossy().ends_with(".global_mgmt")
            {
                out.push(p.clone());
            }
            if p.is_dir() {
                walk(&p, prefix, out);
            }
        }
    }
    let mut out = vec![];
    walk(Path::new("/dev/shm"), prefix, &mut out);
    walk(Path::new("/tmp/iceoryx2"), prefix, &mut out);
    out
}

/// Every file of a run under `prefix`: like [`iox_files`], but with the
/// node counters of the runs (each run has a prefix of its own under the
/// test's, `<prefix>p…s…n…_`), so that nothing of a finished or removed
/// run may remain at all. Only the counter of `prefix` itself, made by
/// runs from before per-run prefixes, is left out.
pub fn run_files(prefix: &str) -> Vec<PathBuf> {
    fn walk(dir: &Path, prefix: &str, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(rest) = name.strip_prefix(prefix) {
                let own_counter = rest.ends_with(".global_mgmt")
                    && rest.starts_with(|c: char| c.is_ascii_hexdigit());
                if !own_counter {
                    out.push(p.clone());
                }
            }
            if p.is_dir() {
                walk(&p, prefix, out);
            }
        }
    }
    let mut out = vec![];
    walk(Path::new("/dev/shm"), prefix, &mut out);
    walk(Path::new("/tmp/iceoryx2"), prefix, &mut out);
    out
}

/// The run folders (`surveil-run-*`) in `dir`.
pub fn run_folders(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("surveil-run-"))
        .map(|e| e.path())
        .collect()
}

/// Every process on the machine whose command line mentions `marker`
/// (children of a killed coordinator belong to no one we know).
pub fn processes_mentioning(marker: &str) -> Vec<u32> {
    let mut out = vec![];
    for e in std::fs::read_dir("/proc").into_iter().flatten().flatten() {
        let Ok(pid) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let line = std::fs::read(e.path().join("cmdline"))
            .map(|b| String::from_utf8_lossy(&b).replace('\0', " "))
            .unwrap_or_default();
        if line.contains(marker) {
            out.push(pid);
        }
    }
    out
}

/// Child pids of `pid` (all its threads), with their command lines.
pub fn children(pid: u32) -> Vec<(u32, String)> {
    let mut out = vec![];
    for t in std::fs::read_dir(format!("/proc/{pid}/task"))
        .into_iter()
        .flatten()
        .flatten()
    {
        let Ok(s) = std::fs::read_to_string(t.path().join("children")) else {
            continue;
        };
        for k in s.split_whitespace().filter_map(|p| p.parse::<u32>().ok()) {
            let line = std::fs::read(format!("/proc/{k}/cmdline"))
                .map(|b| String::from_utf8_lossy(&b).replace('\0', " "))
                .unwrap_or_default();
            out.push((k, line));
        }
    }
    out
}

/// Whether a process is gone or a zombie.
pub fn is_dead(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(s) => s
            .rsplit(')')
            .next()
            .is_some_and(|r| r.trim_start().starts_with('Z')),
    }
}

/// Whether any JSON object anywhere in `v` has all the given fields.
pub fn has_object(v: &serde_json::Value, fields: &[(&str, serde_json::Value)]) -> bool {
    match v {
        serde_json::Value::Object(m) => {
            fields.iter().all(|(k, want)| m.get(*k) == Some(want))
                || m.values().any(|x| has_object(x, fields))
        }
        serde_json::Value::Array(a) => a.iter().any(|x| has_object(x, fields)),
        _ => false,
    }
}

/// Children of one test, killed and reaped on drop.
pub struct Procs(pub Vec<Child>);

impl Drop for Procs {
    fn drop(&mut self) {
        for c in &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}
