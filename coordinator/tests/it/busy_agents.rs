//! A healthy agent that computes for longer than the deadline is not
//! declared failed: the world waits while it is seen running
//! (`runtime::transport::busy`). Without that rule the result of a run
//! with a large SD genetic algorithm depended on the machine's load in
//! the concurrent modes (every agent plans at once, and a loaded machine
//! stretches a plan's wall time past the deadline).
//!
//! Here the deadline is the shortest accepted (100 ms) and the GA makes
//! each agent's first plan take about 0.3 s of CPU, so every agent misses
//! the deadline on any machine; switched off (`agent_busy` always
//! `false`), all three are declared failed at tick 1 and the bytes differ.

use crate::common::{assert_nothing_left, built, deterministic, options, scenario, test_prefix};
use surveil_coordinator::runtime::{inline, processes, threads};

#[test]
fn agents_planning_past_the_deadline_are_waited_for_in_every_mode() {
    let extra = "[policy]\npolicy = \"sd\"\nga = { population = 400, generations = 1000 }\n";
    let mut s = built(&scenario(3, 40, extra));
    s.deadline_ms = 100;
    let i = inline::run_trial(&s);
    assert!(i.events.failures.is_empty(), "{:?}", i.events.failures);
    let reference = deterministic(&i);
    let t = threads::run_trial(&s).unwrap();
    assert!(
        t.events.failures.is_empty(),
        "threads: {:?}",
        t.events.failures
    );
    assert_eq!(deterministic(&t), reference, "threads");
    let prefix = test_prefix("busy");
    let p = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert!(
        p.events.failures.is_empty(),
        "processes: {:?}",
        p.events.failures
    );
    assert_eq!(deterministic(&p), reference, "processes");
    assert_nothing_left(&prefix);
}
