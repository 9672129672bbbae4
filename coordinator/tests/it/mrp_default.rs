//! `policy = "mrp"` with no weights on a setting no experiment ships
//! (12 × 8 cells, 4 UAVs, tick rule): within 3× the bound and better
//! than the target policy on every UAV, which the analytic pair and a
//! shared pair without its spread are not (the spread rule breaks the tie
//! between UAVs that fly one pair: with it off, the default pair gives
//! 214.3 against the target policy's 113.3, with it 63.0).

use std::path::Path;
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::scenario::Scenario;

const SCENARIO: &str = r#"
seed = 7
trials = 3
ticks = 800
warmup = 300
[sensing]
rule = "tick"
[area]
width = 0.48
height = 0.32
r_sensor = 0.02
[uav]
count = 4
speed = 0.04
start = "random"
[[variants]]
name = "mrp"
policy = { policy = "mrp" }
[[variants]]
name = "target"
policy = { policy = "target" }
"#;

#[test]
fn default_mrp_beats_the_target_policy_within_three_bounds() {
    let sc = Scenario::parse(SCENARIO, Path::new("mrp-default.toml")).unwrap();
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let r = run_scenario(&sc, "mrp-default", &opts).unwrap();
    let [mrp, target] = &r.summary.variants[..] else {
        panic!("two variants")
    };
    assert!(mrp.ratio <= 3.0, "mrp {} x the bound", mrp.ratio);
    assert!(
        mrp.worst_age_mean < target.worst_age_mean,
        "mrp {} against target {}",
        mrp.worst_age_mean,
        target.worst_age_mean
    );
}
