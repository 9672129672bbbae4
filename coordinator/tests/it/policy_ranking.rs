//! The paper's single-UAV comparisons (§2) on a small seeded scenario:
//! the target-based policy keeps the worst age lower than the random
//! policy and than the sum-of-value policy (its Fig. 5), and, as the paper
//! reports, lower than finite-horizon planning. No policy beats the honest
//! lower bound.

use std::path::Path;
use std::sync::OnceLock;
use surveil_coordinator::lab::experiment::summary::RunResults;
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::scenario::Scenario;

/// 10×10 cells of 0.1 (r_sensor 0.05), V 0.06: the Fig. 5 ratio of speed
/// to cell side (0.6), a lower bound of 100 · 0.1 / 0.06 = 166.7 ticks,
/// 3000 ticks of which the first 1000 are warm-up, 6 random starts shared
/// by every policy.
const SCENARIO: &str = r#"
seed = 2026
trials = 6
ticks = 3000
warmup = 1000
[area]
r_sensor = 0.05
[uav]
count = 1
speed = 0.06
start = "random-point"
[[variants]]
policy = { policy = "target" }
[[variants]]
policy = { policy = "random" }
[[variants]]
policy = { policy = "sum-of-value" }
[[variants]]
policy = { policy = "planning", horizon = 1 }
[[variants]]
policy = { policy = "planning", horizon = 2 }
"#;

fn results() -> &'static RunResults {
    static R: OnceLock<RunResults> = OnceLock::new();
    R.get_or_init(|| {
        let sc = Scenario::parse(SCENARIO, Path::new("ranking.toml")).unwrap();
        let opts = RunOptions {
            progress: false,
            ..RunOptions::default()
        };
        run_scenario(&sc, "ranking", &opts).unwrap()
    })
}

fn score(name: &str) -> f64 {
    let v = results()
        .summary
        .variants
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variant {name}"));
    eprintln!("{name}: mean worst age {}", v.worst_age_mean);
    v.worst_age_mean
}

#[test]
fn target_beats_random() {
    let (t, r) = (score("target"), score("random"));
    assert!(t < r, "target {t} vs random {r}");
}

#[test]
fn target_beats_sum_of_value() {
    let (t, s) = (score("target"), score("sum-of-value"));
    assert!(t < s, "target {t} vs sum-of-value {s}");
}

#[test]
fn target_beats_planning_h2() {
    let (t, p) = (score("target"), score("planning-h2"));
    assert!(t < p, "target {t} vs planning-h2 {p}");
}

/// Whatever the policy, no trial beats the lower bound `cells · c / V`.
#[test]
fn nothing_beats_the_lower_bound() {
    let s = &results().summary;
    assert!(
        (s.lower_bound - 100.0 * 0.1 / 0.06).abs() < 1e-9,
        "{}",
        s.lower_bound
    );
    for v in &s.variants {
        let best = *v.worst_ages.iter().min().unwrap() as f64;
        assert!(
            best >= s.lower_bound,
            "{} scored {best} below {}",
            v.name,
            s.lower_bound
        );
    }
}
