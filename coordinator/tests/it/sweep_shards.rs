//! Sharded sweeps through the real binary: shards run as plain local
//! processes and merged give the unsharded sweep's files byte for byte;
//! an interrupted shard resumes; merges of the wrong shards are refused
//! (exit 2, one line, nothing written).

use crate::cli_common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

pub fn surveil(args: &[&str]) -> Output {
    Command::new(surveil_bin())
        .args(args)
        .output()
        .expect("surveil runs")
}

pub fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "{:?}: {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Every file under `dir`, relative to it, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, at: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(at).unwrap().flatten() {
            let p = e.path();
            match p.is_dir() {
                true => walk(root, &p, out),
                false => out.push(p.strip_prefix(root).unwrap().to_owned()),
            }
        }
    }
    let mut out = vec![];
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// `a` and `b` hold the same files with the same bytes (as `cmp` would
/// say); `skip` names sub-folders of `b` that `a` lacks on purpose.
pub fn same_tree(a: &Path, b: &Path, skip: &[&str]) {
    let fa = files(a);
    let fb: Vec<PathBuf> = files(b)
        .into_iter()
        .filter(|f| !skip.iter().any(|s| f.starts_with(s)))
        .collect();
    assert_eq!(
        fa,
        fb,
        "{} and {} hold other files",
        a.display(),
        b.display()
    );
    assert!(fa.iter().any(|f| f.ends_with("sweep.json")), "{fa:?}");
    for f in &fa {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{} differs from the unsharded sweep's", f.display());
    }
}

/// The estimates the shards printed (`estimated cost E cell-UAV-ticks`).
fn estimate(stdout: &[u8]) -> u64 {
    let s = String::from_utf8_lossy(stdout);
    let at = s.find("estimated cost ").expect("an estimate") + "estimated cost ".len();
    s[at..].split(' ').next().unwrap().parse().unwrap()
}

/// The detectors study in four shards, each a process of its own running
/// at the same time, merged: every file is the unsharded sweep's. One
/// trial a point (the study's ten would take minutes here); the largest
/// shard's estimate is within 1.3x of the smallest's.
#[test]
fn four_shards_of_the_detectors_study_merge_to_the_unsharded_bytes() {
    let dir = scratch("shards-detectors");
    let study =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/studies/detectors.sweep.toml");
    let study = study.to_str().unwrap();
    let full = dir.join("full");
    let base = ["sweep", study, "--trials", "1", "--quiet"];
    let mut a = base.to_vec();
    a.extend(["--out", full.to_str().unwrap()]);
    ok(&surveil(&a));
    let outs: Vec<PathBuf> = (0..4).map(|k| dir.join(format!("shard{k}"))).collect();
    let children: Vec<Child> = (0..4)
        .map(|k| {
            let spec = format!("{k}/4");
            let mut a = base.to_vec();
            a.extend([
                "--threads",
                "1",
                "--shard",
                &spec,
                "--out",
                outs[k].to_str().unwrap(),
            ]);
            Command::new(surveil_bin())
                .args(&a)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut estimates = vec![];
    for c in children {
        let o = c.wait_with_output().unwrap();
        ok(&o);
        estimates.push(estimate(&o.stdout));
    }
    let merged = dir.join("merged");
    let mut a = vec!["sweep", "merge", merged.to_str().unwrap()];
    a.extend(outs.iter().map(|o| o.to_str().unwrap()));
    let o = surveil(&a);
    ok(&o);
    same_tree(&full, &merged, &[]);
    let (max, min) = (
        estimates.iter().max().unwrap(),
        estimates.iter().min().unwrap(),
    );
    assert!(*max as f64 <= 1.3 * *min as f64, "estimates {estimates:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A small sweep: 3 points, 3 trials each, one variant.
fn small<'a>(file: &'a str, ticks: &'a str, trials: &'a str, out: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        file,
        "--set",
        ticks,
        "--trials",
        trials,
        "--threads",
        "1",
        "--quiet",
        "--out",
        out,
    ]
}

/// A shard held by `SURVEIL_TEST_SWEEP_HOLD=2` after its second saved
/// trial and ended by SIGTERM: its merge is refused as unfinished, then
/// `--resume` runs only the rest and the merge is the unsharded sweep.
#[test]
fn an_interrupted_shard_is_refused_then_resumes_to_the_same_bytes() {
    let dir = scratch("shards-resume");
    let file = scenario(&dir, 200, "");
    let file = file.to_str().unwrap();
    let ticks = "ticks=100,150,200";
    let path = |n: &str| dir.join(n).to_str().unwrap().to_owned();
    let (full, s0, s1, merged) = (path("full"), path("s0"), path("s1"), path("merged"));
    ok(&surveil(&small(file, ticks, "3", &full)));
    let mut a = small(file, ticks, "3", &s1);
    a.extend(["--shard", "1/2"]);
    ok(&surveil(&a));

    let mut a = small(file, ticks, "3", &s0);
    a.extend(["--shard", "0/2"]);
    let mut child = Command::new(surveil_bin())
        .args(&a)
        .env("SURVEIL_TEST_SWEEP_HOLD", "2")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_line(&mut child, "holding after 2 saved trial(s)");
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    assert!(kill.unwrap().success());
    let until = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        assert!(
            std::time::Instant::now() < until,
            "no end within 60 s of SIGTERM"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let o = surveil(&["sweep", "merge", &merged, &s0, &s1]);
    refused(&o, &["unfinished", "shard 0/2", "--resume"]);
    assert!(!Path::new(&merged).exists(), "a refused merge wrote");

    let mut a = small(file, ticks, "3", &s0);
    a.extend(["--shard", "0/2", "--resume"]);
    let o = surveil(&a);
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("(2 resumed)"), "{err}");
    ok(&surveil(&["sweep", "merge", &merged, &s0, &s1]));
    same_tree(Path::new(&full), Path::new(&merged), &[]);
    std::fs::remove_dir_all(&dir).ok();
}

/// Waits (at most 120 s) for `child` to print `line` on stderr.
fn wait_for_line(child: &mut Child, line: &str) {
    let stderr = child.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        use std::io::BufRead;
        for l in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            let _ = tx.send(l);
        }
    });
    let until = std::time::Instant::now() + std::time::Duration::from_secs(120);
    loop {
        let left = until.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(l) if l.contains(line) => return,
            Ok(_) => {}
            Err(e) => {
                let _ = child.kill();
                panic!("never saw {line:?}: {e}");
            }
        }
    }
}

/// Exit 2 and one line naming every word of `names`.
fn refused(o: &Output, names: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for n in names {
        assert!(err.contains(n), "{n:?} not in {err}");
    }
}

#[test]
fn merges_of_the_wrong_shards_exit_2_with_one_line_and_write_nothing() {
    let dir = scratch("shards-bad");
    let file = scenario(&dir, 200, "");
    let file = file.to_str().unwrap();
    let path = |n: &str| dir.join(n).to_str().unwrap().to_owned();
    let shard = |ticks: &str, trials: &str, k: &str, out: &str| {
        let mut a = small(file, ticks, "3", out);
        a[5] = trials;
        a.extend(["--shard", k]);
        ok(&surveil(&a));
    };
    let (a0, a1, a2) = (path("a0"), path("a1"), path("a2"));
    shard("ticks=100,150,200", "3", "0/3", &a0);
    shard("ticks=100,150,200", "3", "1/3", &a1);
    shard("ticks=100,150,200", "3", "2/3", &a2);
    let (grid, trials) = (path("grid"), path("trials"));
    shard("ticks=100,150,250", "3", "1/3", &grid);
    shard("ticks=100,150,200", "2", "1/3", &trials);
    let out = path("out");
    let merge = |dirs: &[&str]| {
        let mut a = vec!["sweep", "merge", &out];
        a.extend(dirs);
        surveil(&a)
    };
    refused(
        &merge(&[&a0, &grid, &a2]),
        &["another sweep", "ticks=100,150,250"],
    );
    refused(
        &merge(&[&a0, &trials, &a2]),
        &["another sweep", "--trials 2"],
    );
    refused(&merge(&[&a0, &a2]), &["shard(s) 1/3 missing"]);
    refused(&merge(&[&a0, &a1, &a1, &a2]), &["shard 1/3 given twice"]);
    refused(
        &merge(&[&a0, &a1, dir.to_str().unwrap()]),
        &["no shard.json"],
    );
    // Another seed is another scenario: its fingerprints differ.
    let text = std::fs::read_to_string(file).unwrap();
    let other = dir.join("seed.toml");
    std::fs::write(&other, text.replace("seed = 5", "seed = 6")).unwrap();
    let seed = path("seed");
    let mut a = small(other.to_str().unwrap(), "ticks=100,150,200", "3", &seed);
    a.extend(["--shard", "1/3"]);
    ok(&surveil(&a));
    refused(&merge(&[&a0, &seed, &a2]), &["another sweep", "changed"]);
    // Another version of surveil.
    let version = path("version");
    std::fs::create_dir_all(&version).unwrap();
    let m = std::fs::read_to_string(Path::new(&a1).join("shard.json")).unwrap();
    let v = format!("\"version\": \"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(m.contains(&v), "{m}");
    let m = m.replace(&v, "\"version\": \"0.0.0-other\"");
    std::fs::write(Path::new(&version).join("shard.json"), m).unwrap();
    refused(&merge(&[&a0, &version, &a2]), &["0.0.0-other"]);
    assert!(!Path::new(&out).exists(), "a refused merge wrote");
    // The right three merge, in any order.
    ok(&merge(&[&a2, &a0, &a1]));
    std::fs::remove_dir_all(&dir).ok();
}
