//! The example's binary runs its own policy in every run mode with one
//! result, and `tune` tunes its parameter: what a user's crate gets from
//! `main_with`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_voronoi");

/// Runs the binary with `args`, killed after `limit` (a bound, not a
/// measurement: a run here takes seconds).
fn voronoi(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the example binary starts");
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("voronoi {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("output");
    assert!(
        out.status.success(),
        "voronoi {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("surveil-voronoi-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 3 UAVs on 10 × 10 cells: small enough for processes mode in seconds.
fn scenario(dir: &Path, variants: &str) -> PathBuf {
    let text = format!(
        "name = \"voronoi-small\"\nseed = 4\ntrials = 2\nticks = 400\nwarmup = 100\n[sensing]\nrule = \"tick\"\n[area]\nr_sensor = 0.05\n[uav]\ncount = 3\nspeed = 0.1\n{variants}"
    );
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    path
}

const VARIANTS: &str = "[[variants]]\npolicy = { policy = \"voronoi\" }\n[[variants]]\nname = \"oldest\"\npolicy = { policy = \"voronoi\", k = 0.0 }\n";

#[test]
fn the_own_policy_gives_one_summary_in_every_mode() {
    let dir = scratch("modes");
    let file = scenario(&dir, VARIANTS);
    let file = file.to_str().unwrap();
    let limit = Duration::from_secs(300);
    let inline = voronoi(&["run", file, "--json", "-q"], limit).stdout;
    let summary: serde_json::Value = serde_json::from_slice(&inline).unwrap();
    let names: Vec<&str> = summary["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["voronoi", "oldest"]);
    for mode in ["threads", "processes"] {
        let out = voronoi(&["run", file, "--json", "-q", "--mode", mode], limit).stdout;
        assert!(out == inline, "{mode} mode differs from inline");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tune_tunes_the_own_parameter_and_a_scenario_reads_it_back() {
    let dir = scratch("tune");
    let file = scenario(&dir, VARIANTS);
    let weights = dir.join("k.toml");
    let args = [
        "tune",
        file.to_str().unwrap(),
        "--generations",
        "2",
        "--population",
        "2",
        "--trials",
        "2",
        "-q",
        "--out",
        weights.to_str().unwrap(),
    ];
    voronoi(&args, Duration::from_secs(300));
    let text = std::fs::read_to_string(&weights).unwrap();
    assert!(text.contains("policy = \"voronoi\""), "{text}");
    let k: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("k = "))
        .expect("the tuned k")
        .parse()
        .unwrap();
    assert!((0.0..=5.0).contains(&k), "{k}");
    // The file read back by a variant: the summary shows the tuned k.
    let with = scenario(
        &dir,
        "[[variants]]\npolicy = { policy = \"voronoi\" }\nweights = \"k.toml\"\n",
    );
    let out = voronoi(
        &["run", with.to_str().unwrap(), "--json", "-q"],
        Duration::from_secs(300),
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["variants"][0]["policy"]["k"].as_f64(), Some(k));
    let _ = std::fs::remove_dir_all(&dir);
}
