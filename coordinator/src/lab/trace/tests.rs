//! Tests of the trace as written: it changes no figure, it reads back as
//! written, it is the same in every run mode, and an agent's learned
//! cells rebuild the belief it reported.

use super::*;
use crate::lab::experiment::{RunOptions, run_scenario};
use crate::lab::output::summary_json;
use crate::lab::plot::test_support::Scratch;
use crate::lab::scenario::Scenario;
use crate::runtime::{RunMode, run_trial};
use std::path::Path;

/// Table 1's 5-UAV setting, short, with a crash, lossy links and a
/// partition: every kind of event shows.
const TEXT: &str = r#"
seed = 2008
trials = 2
ticks = 400
warmup = 100
[area]
r_sensor = 0.02
[uav]
count = 5
speed = 0.04
[ages]
initial = "random"
max = 30
[[variants]]
name = "mrp"
policy = { policy = "mrp" }
[[variants]]
name = "sd"
policy = { policy = "sd" }
[[failures]]
uav = 2
tick = 150
kind = "crash"
[comms]
loss = { model = "iid", rate = 0.2 }
[[comms.partitions]]
from = 250
to = 300
groups = [[0, 1], [3, 4]]
"#;

fn scenario() -> Scenario {
    Scenario::parse(TEXT, Path::new("traced.toml")).unwrap()
}

fn options(trace: Option<&Path>, mode: RunMode) -> RunOptions {
    RunOptions {
        progress: false,
        mode,
        trace: trace.map(|out| TraceOptions {
            out: out.to_path_buf(),
            beliefs: BeliefMaps::parse("all").unwrap(),
        }),
        ..RunOptions::default()
    }
}

#[test]
fn a_traced_run_writes_the_same_summary() {
    let sc = scenario();
    let plain = run_scenario(&sc, "traced", &options(None, RunMode::Inline)).unwrap();
    let dir = Scratch::new("trace-summary");
    for mode in [RunMode::Inline, RunMode::Threads] {
        let traced = run_scenario(&sc, "traced", &options(Some(&dir.0), mode)).unwrap();
        assert_eq!(summary_json(&traced), summary_json(&plain), "{mode:?}");
        let m = Manifest::read(&dir.0).unwrap();
        assert_eq!((m.version, m.trials, m.uavs), (TRACE_VERSION, 2, 5));
        assert_eq!(m.variants, ["mrp", "sd"]);
        assert_eq!(m.beliefs, mode == RunMode::Inline);
        for v in ["mrp", "sd"] {
            for t in 0..2 {
                let back = read_trial(&dir.0, &m, v, t).unwrap();
                assert_eq!(back.max_age.len(), 400);
                assert_eq!(back.trace.uavs.len(), 5 * 400);
            }
        }
    }
}

/// Each trial's trace reads back exactly as the trial recorded it.
#[test]
fn a_trace_reads_back_as_written() {
    let sc = scenario();
    let mut setup = sc.trial(&sc.variants()[1], 2008, 1);
    setup.trace = Some(crate::runtime::TraceRequest {
        belief_maps: vec![0, 3],
    });
    let out = run_trial(RunMode::Inline, &setup).unwrap();
    let trace = out.trace.expect("traced");
    let dir = Scratch::new("trace-roundtrip");
    write_trial(
        &dir.0,
        "sd",
        1,
        &setup.world.grid,
        trace.clone(),
        &out.series,
    )
    .unwrap();
    let kinds: Vec<_> = trace.events.iter().map(|e| e.kind).collect();
    for k in surveil_world::trace::EventKind::ALL {
        assert!(
            kinds.contains(&k) || k == surveil_world::trace::EventKind::Silent,
            "{k:?}"
        );
    }
    let m = Manifest {
        beliefs: true,
        belief_maps: vec![0, 3],
        ..manifest_of(&sc)
    };
    let back = read_trial(&dir.0, &m, "sd", 1).unwrap();
    assert_eq!(back.trace, trace);
    assert_eq!(back.max_age, out.series.max_age);
    assert_eq!(back.mean_age, out.series.mean_age);
}

fn manifest_of(sc: &Scenario) -> Manifest {
    Manifest {
        format: "surveil-trace".into(),
        version: TRACE_VERSION,
        scenario: "traced".into(),
        seed: sc.seed,
        ticks: sc.ticks,
        warmup: sc.warmup,
        uavs: sc.uav.count,
        lower_bound: sc.lower_bound(),
        grid: layout::GridInfo::of(&sc.grid()),
        mode: RunMode::Inline,
        beliefs: false,
        belief_maps: vec![],
        variants: vec!["sd".into()],
        trials: 2,
        tables: Manifest::table_list(),
    }
}

/// What the world saw is the same whichever mode ran the trial.
#[test]
fn the_world_side_of_a_trace_is_the_same_in_every_mode() {
    let sc = scenario();
    let mut setup = sc.trial(&sc.variants()[0], 2008, 0);
    setup.trace = Some(crate::runtime::TraceRequest::default());
    let inline = run_trial(RunMode::Inline, &setup).unwrap().trace.unwrap();
    let threads = run_trial(RunMode::Threads, &setup).unwrap().trace.unwrap();
    assert_eq!(inline.uavs, threads.uavs);
    assert_eq!(inline.sightings, threads.sightings);
    assert_eq!(inline.events, threads.events);
    assert_eq!(inline.initial, threads.initial);
    assert!(inline.beliefs.recorded && !threads.beliefs.recorded);
}

/// An agent's learned cells, applied in order, give at every tick the max
/// age it believed then: the journal misses no raise of its map.
#[test]
fn learned_cells_rebuild_each_agents_belief() {
    let sc = scenario();
    let mut setup = sc.trial(&sc.variants()[1], 2008, 0);
    setup.trace = Some(crate::runtime::TraceRequest {
        belief_maps: (0..5).collect(),
    });
    let trace = run_trial(RunMode::Inline, &setup).unwrap().trace.unwrap();
    let b = &trace.beliefs;
    let cells = setup.world.grid.len();
    let mut checked = 0;
    for agent in 0..5u32 {
        let mut seen = vec![0i64; cells];
        for &(c, s) in &trace.initial {
            seen[c as usize] = s;
        }
        let rows: Vec<usize> = (0..b.learned.tick.len())
            .filter(|&i| b.learned.uav[i] == agent)
            .collect();
        let mut next = 0;
        for i in (0..b.max_age.tick.len()).filter(|&i| b.max_age.uav[i] == agent) {
            let t = b.max_age.tick[i];
            while next < rows.len() && b.learned.tick[rows[next]] <= t {
                let r = rows[next];
                let c = b.learned.cell[r] as usize;
                seen[c] = seen[c].max(b.learned.seen[r]);
                next += 1;
            }
            assert_eq!(
                t - seen.iter().min().unwrap(),
                b.max_age.max_age[i],
                "agent {agent} tick {t}"
            );
            checked += 1;
        }
    }
    // The crashed UAV 2 believes nothing from tick 150 on.
    assert_eq!(checked, 4 * 400 + 150);
}
