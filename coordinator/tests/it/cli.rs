//! The command line as a newcomer meets it: bad input is one line on
//! stderr with exit code 2 and leaves nothing behind; a good run writes
//! its results and the same run twice writes the same summary.

use crate::cli_common::*;
use std::process::{Command, Output};

fn surveil(args: &[&str]) -> Output {
    Command::new(surveil_bin())
        .args(args)
        .output()
        .expect("surveil runs")
}

#[test]
fn bad_scenario_exits_2_with_one_line_and_no_output() {
    let dir = scratch("cli-bad");
    let file = dir.join("bad.toml");
    std::fs::write(&file, "ticks = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 1\nspeed = -3\n[policy]\npolicy = \"target\"\n")
        .unwrap();
    let out = dir.join("out");
    let o = surveil(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.toml") && err.contains("uav.speed") && err.contains("-3"),
        "{err}"
    );
    assert!(!out.exists(), "no partial output");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_experiment_exits_2() {
    let o = surveil(&["reproduce", "fig99"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fig99"));
}

#[test]
fn run_writes_results_and_repeats_byte_for_byte() {
    let dir = scratch("cli-good");
    let file = scenario(&dir, 300, "");
    let mut summaries = vec![];
    for k in 0..2 {
        let out = dir.join(format!("out{k}"));
        let o = surveil(&[
            "run",
            file.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value =
            serde_json::from_slice(&o.stdout).expect("--json prints one object");
        assert!(json["lower_bound"].as_f64().unwrap() > 0.0);
        assert!(json["variants"][0]["worst_age_mean"].as_f64().unwrap() > 0.0);
        for f in [
            "summary.json",
            "max_age.csv",
            "timing.json",
            "max_age.png",
            "max_age.svg",
        ] {
            assert!(out.join(f).is_file(), "{f} written");
        }
        let summary = std::fs::read(out.join("summary.json")).unwrap();
        assert_eq!(summary, o.stdout, "--json prints what summary.json holds");
        summaries.push(summary);
    }
    assert_eq!(summaries[0], summaries[1]);
    std::fs::remove_dir_all(&dir).ok();
}
