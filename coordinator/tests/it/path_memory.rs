//! A run recorded for pictures keeps only the stretch of each UAV's path
//! the picture draws, so its memory follows the swarm, not the run's
//! length (a 30-UAV, 100 000-tick run kept 48 MB of positions before).

use std::path::Path;
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::plot::positions_drawn;
use surveil_coordinator::lab::scenario::Scenario;

const SCENARIO: &str = r#"
seed = 5
trials = 1
ticks = 3000
warmup = 100
[area]
r_sensor = 0.05
[uav]
count = 3
speed = 0.1
[policy]
policy = "target"
[[failures]]
uav = 2
tick = 2950
kind = "crash"
"#;

#[test]
fn recorded_paths_are_the_drawn_tail_at_absolute_ticks() {
    let sc = Scenario::parse(SCENARIO, Path::new("tail.toml")).unwrap();
    let opts = RunOptions {
        progress: false,
        record_paths: true,
        ..RunOptions::default()
    };
    let r = run_scenario(&sc, "tail", &opts).unwrap();
    let paths = r.paths[0].as_ref().expect("paths recorded");
    let keep = positions_drawn(3);
    assert!(keep < 3000, "the test needs a run longer than the tail");
    for (k, p) in paths.iter().enumerate() {
        assert_eq!(p.points.len(), keep, "UAV {k} keeps the drawn tail only");
    }
    assert_eq!(paths[0].end(), 3001, "the start and every tick's end");
    assert_eq!(paths[2].end(), 2951, "a crashed UAV stops recording");
    assert_eq!(paths[0].first, 3001 - keep);
}
