//! Same scenario and seed ⇒ byte-identical summary, whatever the number of
//! worker threads and however often it runs.

use std::path::Path;
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::output::{max_age_csv, summary_json};
use surveil_coordinator::lab::scenario::Scenario;

const SCENARIO: &str = r#"
seed = 3
trials = 6
ticks = 400
warmup = 100
[area]
r_sensor = 0.05
[uav]
count = 2
speed = 0.1
[[variants]]
policy = { policy = "target" }
[[variants]]
name = "target-slow-w0"
policy = { policy = "target", w0 = -5.0 }
"#;

fn run_with_threads(n: usize) -> (String, String) {
    let sc = Scenario::parse(SCENARIO, Path::new("det.toml")).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap();
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let r = pool.install(|| run_scenario(&sc, "det", &opts)).unwrap();
    (summary_json(&r), max_age_csv(&r))
}

#[test]
fn summary_is_identical_across_thread_counts_and_runs() {
    let one = run_with_threads(1);
    let two = run_with_threads(2);
    let three = run_with_threads(3);
    let again = run_with_threads(2);
    assert_eq!(one, two);
    assert_eq!(one, three);
    assert_eq!(one, again);
}

#[test]
fn a_different_seed_gives_different_starts() {
    let sc = Scenario::parse(SCENARIO, Path::new("det.toml")).unwrap();
    assert_ne!(sc.starts(3, 0), sc.starts(4, 0));
    assert_ne!(sc.starts(3, 0), sc.starts(3, 1));
}
