//! A heterogeneous fleet and a priority map give byte-identical
//! summaries in inline, threads and processes modes, and the summary of a
//! run with priorities holds the weighted maximum age.

use crate::common::*;
use std::path::Path;
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario_with};
use surveil_coordinator::lab::output::summary_json;
use surveil_coordinator::lab::scenario::Scenario;
use surveil_coordinator::runtime::{inline, processes, threads};

/// 12×12 cells, 2 fast UAVs (one cell a tick) and 2 slow (half), every
/// policy that uses the fleet's speeds.
const FLEET: &str = r#"
seed = 7
trials = 2
ticks = 300
warmup = 60
[area]
r_sensor = 0.5
width = 12
height = 12
[uav]
count = 4
speed = 1.0
[[uav.fleet]]
count = 2
[[uav.fleet]]
count = 2
speed = 0.5
[[variants]]
policy = { policy = "target" }
[[variants]]
policy = { policy = "mrp" }
[[variants]]
policy = { policy = "sd", ga = { population = 8, generations = 4 } }
[[variants]]
policy = { policy = "cyclic" }
"#;

/// 12×12 cells, 3 UAVs, a road of weight 4 along the third row.
const PRIORITIES: &str = r#"
seed = 7
trials = 2
ticks = 300
warmup = 60
[area]
r_sensor = 0.5
width = 12
height = 12
[uav]
count = 3
speed = 1.0
[[priorities.areas]]
rect = [0, 2, 12, 3]
weight = 4
[[variants]]
policy = { policy = "target" }
[[variants]]
policy = { policy = "mrp" }
[[variants]]
policy = { policy = "sd", ga = { population = 8, generations = 4 } }
[[variants]]
policy = { policy = "cyclic" }
"#;

fn parse(text: &str) -> Scenario {
    Scenario::parse(text, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The summary bytes in each mode.
fn summaries(sc: &Scenario, tag: &str) -> [String; 3] {
    let opts = RunOptions {
        progress: false,
        force: true,
        ..RunOptions::default()
    };
    let run = |runner: &surveil_coordinator::lab::experiment::TrialRunner| {
        summary_json(&run_scenario_with(sc, tag, &opts, runner).unwrap())
    };
    let prefix = test_prefix(tag);
    let out = [
        run(&|s| Ok(inline::try_run_trial(s)?)),
        run(&|s| Ok(threads::run_trial(s)?)),
        run(&|s| Ok(processes::run_trial(s, &options(&prefix))?)),
    ];
    assert_nothing_left(&prefix);
    out
}

#[test]
fn fleet_summaries_are_identical_in_every_mode() {
    let sc = parse(FLEET);
    let [inline, threads, processes] = summaries(&sc, "fleet");
    assert_eq!(threads, inline, "threads differs from inline");
    assert_eq!(processes, inline, "processes differs from inline");
    // The fleet's bound: 144 cells over 1 + 1 + 0.5 + 0.5 cells a tick.
    let v: serde_json::Value = serde_json::from_str(&inline).unwrap();
    assert_eq!(v["lower_bound"], 48.0);
    assert!(v["variants"][0].get("max_weighted_age").is_none());
}

#[test]
fn priority_summaries_are_identical_in_every_mode_and_hold_the_weighted_age() {
    let sc = parse(PRIORITIES);
    let [inline, threads, processes] = summaries(&sc, "prio");
    assert_eq!(threads, inline, "threads differs from inline");
    assert_eq!(processes, inline, "processes differs from inline");
    let v: serde_json::Value = serde_json::from_str(&inline).unwrap();
    for variant in v["variants"].as_array().unwrap() {
        let w = &variant["max_weighted_age"];
        let plain = variant["worst_age_max"].as_f64().unwrap();
        let weighted = w["worst_max"].as_f64().unwrap();
        // Weights are at least 1 and at most 4.
        assert!(weighted >= plain && weighted <= 4.0 * plain, "{variant}");
        assert_eq!(w["worst"].as_array().unwrap().len(), 2);
    }
}
