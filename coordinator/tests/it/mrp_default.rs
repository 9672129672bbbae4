//! `policy = "mrp"` with no weights on a setting no experiment ships
//! (12 × 8 cells, 4 UAVs, tick rule): within 3× the bound and better
//! than the target policy on every UAV, which the analytic pair
//! (`w0 = −1/V`, `w1 = +1/V`) and the default pair without its spread are
//! not: the spread rule breaks the tie between UAVs that fly one pair
//! (on these 3 trials the default gives 63.0, the target policy 113.3,
//! the analytic pair 164.0, the default pair unspread 214.3).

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
[[variants]]
name = "analytic"
policy = { policy = "mrp", w0 = -25.0, w1 = 25.0 }
[[variants]]
name = "unspread"
policy = { policy = "mrp", spread = { w0 = 0.0, w1 = 0.0 } }
"#;

#[test]
fn default_mrp_beats_the_target_policy_within_three_bounds() {
    let sc = Scenario::parse(SCENARIO, Path::new("mrp-default.toml")).unwrap();
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let r = run_scenario(&sc, "mrp-default", &opts).unwrap();
    let [mrp, target, analytic, unspread] = &r.summary.variants[..] else {
        panic!("four variants")
    };
    assert!(mrp.ratio <= 3.0, "mrp {} x the bound", mrp.ratio);
    assert!(
        mrp.worst_age_mean < target.worst_age_mean,
        "mrp {} against target {}",
        mrp.worst_age_mean,
        target.worst_age_mean
    );
    for other in [analytic, unspread] {
        assert!(
            other.ratio > 3.0 && other.worst_age_mean > target.worst_age_mean,
            "{} {} x the bound, {} against target {}",
            other.name,
            other.ratio,
            other.worst_age_mean,
            target.worst_age_mean
        );
    }
}
