//! Every run mode gives the same outcome for the same setup, with and
//! without failures, and processes mode leaves nothing behind.

use crate::common::*;
use surveil_coordinator::runtime::{inline, processes, threads};
use surveil_world::failure::{FailureKind, FailureRecord, FailureSpec};
use surveil_world::reports::{Declaration, Recovery, RecoveryKind};

#[test]
fn inline_threads_and_processes_agree_on_three_uavs() {
    let s = setup(3, 400, vec![]);
    let reference = deterministic(&inline::run_trial(&s));
    let t = threads::run_trial(&s).unwrap();
    assert_eq!(deterministic(&t), reference, "threads differs from inline");
    let prefix = test_prefix("agree");
    let p = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert_eq!(
        deterministic(&p),
        reference,
        "processes differs from inline"
    );
    assert!(p.events.failures.is_empty());
    assert_eq!(p.events.deadline_misses, 0);
    assert_eq!(
        p.timing.mode,
        surveil_coordinator::runtime::RunMode::Processes
    );
    assert_nothing_left(&prefix);
}

#[test]
fn agent_killed_at_200_of_1000_is_detected_and_nothing_remains() {
    let crash = FailureSpec {
        uav: 1,
        tick: 200,
        kind: FailureKind::Crash,
    };
    let s = setup(3, 1000, vec![crash]);
    let prefix = test_prefix("crash");
    let p = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert_eq!(p.series.max_age.len(), 1000, "the run completes");
    assert_eq!(
        p.events.failures,
        vec![FailureRecord {
            uav: 1,
            kind: Some(FailureKind::Crash),
            planned: Some(200),
            detected: 200,
            // Last heard at 200 (its update of 199), declared after the
            // default 10 ticks of silence by both live agents.
            declared_by: vec![
                Declaration { by: 0, tick: 210 },
                Declaration { by: 2, tick: 210 },
            ],
        }]
    );
    assert_eq!(
        p.events.deadline_misses, 0,
        "a planned crash is no deadline miss"
    );
    assert_eq!(p.timing.detection_ms.len(), 1);
    assert_nothing_left(&prefix);
    // The crashed UAV's path stops at the crash; the others fly on.
    let paths = p.paths.as_ref().unwrap();
    assert_eq!(paths[1].end(), 201);
    assert_eq!(paths[0].end(), 1001);
    let reference = deterministic(&inline::run_trial(&s));
    assert_eq!(deterministic(&p), reference);
    assert_eq!(deterministic(&threads::run_trial(&s).unwrap()), reference);
    // And the failure mattered: without it the run is different.
    assert_ne!(
        deterministic(&inline::run_trial(&setup(3, 1000, vec![]))),
        reference
    );
}

#[test]
fn silent_uav_flies_on_is_declared_and_modes_agree() {
    let silent = FailureSpec {
        uav: 0,
        tick: 50,
        kind: FailureKind::Silent,
    };
    let mut s = setup(2, 150, vec![silent]);
    s.deadline_ms = 200;
    let i = inline::run_trial(&s);
    assert_eq!(i.events.failures.len(), 1);
    assert_eq!(i.events.failures[0].detected, 50);
    let paths = i.paths.as_ref().unwrap();
    assert_eq!(paths[0].end(), 151, "a silent UAV keeps flying");
    let reference = deterministic(&i);
    assert_eq!(deterministic(&threads::run_trial(&s).unwrap()), reference);
    let prefix = test_prefix("silent");
    let p = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert_eq!(deterministic(&p), reference);
    assert_nothing_left(&prefix);
}

#[test]
fn two_processes_runs_at_once_do_not_interfere() {
    // Same prefix on purpose: only the run ids keep them apart.
    let prefix = test_prefix("pair");
    let a = setup(2, 600, vec![]);
    let mut b = setup(3, 500, vec![]);
    b.seed = 7;
    let (ra, rb) = std::thread::scope(|s| {
        let ha = s.spawn(|| processes::run_trial(&a, &options(&prefix)).unwrap());
        let hb = s.spawn(|| processes::run_trial(&b, &options(&prefix)).unwrap());
        (ha.join().unwrap(), hb.join().unwrap())
    });
    assert_eq!(deterministic(&ra), deterministic(&inline::run_trial(&a)));
    assert_eq!(deterministic(&rb), deterministic(&inline::run_trial(&b)));
    assert_nothing_left(&prefix);
}

/// Replicated planning across processes: every agent detects the crash
/// from the silence (10 ticks after the last update it heard, at 100),
/// proposes the same view over the two survivors and re-plans at that
/// very tick, and the world records that they all flew one new plan from
/// there on. All of it must match inline mode. With `replan = false` (or
/// detection off) there is no new plan and this fails.
#[test]
fn space_decomposition_replans_at_the_detection_tick_identically_in_every_mode() {
    let crash = FailureSpec {
        uav: 2,
        tick: 100,
        kind: FailureKind::Crash,
    };
    let mut s = setup(3, 300, vec![crash]);
    s.policy = surveil_agents::PolicySpec::new(surveil_agents::policy::SdSpec::default());
    let i = inline::run_trial(&s);
    assert_eq!(i.events.failures.len(), 1);
    let by: Vec<_> = i.events.failures[0]
        .declared_by
        .iter()
        .map(|d| (d.by, d.tick))
        .collect();
    assert_eq!(by, vec![(0, 110), (1, 110)]);
    // Every live agent flew the same plan at every tick, before and after
    // the re-plan that the crash forces, without a leader.
    let pa = &i.events.plan_agreement;
    assert_eq!(pa.disagreeing_ticks, 0, "{pa:?}");
    assert_eq!(
        pa.recoveries,
        vec![Recovery {
            kind: RecoveryKind::Failure,
            uav: Some(2),
            tick: 100,
            agreed_at: Some(110),
        }],
        "no re-plan after the crash"
    );
    let reference = deterministic(&i);
    assert_eq!(deterministic(&threads::run_trial(&s).unwrap()), reference);
    let prefix = test_prefix("sd");
    let p = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert_eq!(deterministic(&p), reference);
    assert_nothing_left(&prefix);
}

/// The cyclic strategy's replicated slot plan, and its re-spacing when a
/// peer's updates stop, give the same run in every mode; the survivors
/// agree on every plan.
#[test]
fn cyclic_respaces_identically_in_every_mode() {
    let crash = FailureSpec {
        uav: 1,
        tick: 120,
        kind: FailureKind::Crash,
    };
    let mut s = setup(3, 300, vec![crash]);
    s.policy = surveil_agents::PolicySpec::new(surveil_agents::policy::CyclicSpec::default());
    let i = inline::run_trial(&s);
    assert_eq!(i.events.failures.len(), 1);
    assert_eq!(i.events.plan_agreement.disagreeing_ticks, 0);
    let reference = deterministic(&i);
    assert_eq!(deterministic(&threads::run_trial(&s).unwrap()), reference);
    let prefix = test_prefix("cyclic");
    let p = processes::run_trial(&s, &options(&prefix)).unwrap();
    assert_eq!(deterministic(&p), reference);
    assert_nothing_left(&prefix);
}

/// After a crash the survivors re-space: on 12×12 cells (a 144-step
/// tour) 3 UAVs keep every cell within 48 ticks, and the 2 survivors,
/// evenly re-spaced, within 72; without re-spacing the crashed UAV's slot
/// leaves a gap of 96.
#[test]
fn cyclic_survivors_respace_evenly_after_a_crash() {
    let crash = FailureSpec {
        uav: 1,
        tick: 120,
        kind: FailureKind::Crash,
    };
    let mut s = setup(3, 700, vec![crash]);
    s.policy = surveil_agents::PolicySpec::new(surveil_agents::policy::CyclicSpec::default());
    let o = inline::run_trial(&s);
    let worst = |from: usize, to: usize| o.series.max_age[from..to].iter().copied().max().unwrap();
    let before = worst(60, 120);
    let after = worst(400, 700);
    assert!(before <= 50, "3 UAVs before the crash: worst age {before}");
    assert!(
        after <= 75,
        "2 survivors after re-spacing: worst age {after}"
    );
}

/// SD with `inside = "tour"`: every UAV laps the closed tour of its own
/// rectangle, so once all are on their tours no cell waits longer than
/// the longest of those tours. On 12×12 cells 3 UAVs get 48-cell strips
/// (a 48-step tour each); the paper's in-rectangle target policy leaves
/// cells waiting longer.
#[test]
fn sd_with_rectangle_tours_keeps_every_cell_within_the_longest_tour() {
    use surveil_agents::policy::sd::{SdSpec, inside::Inside};
    let s = setup(3, 700, vec![]);
    let run = |inside| {
        let mut s = s.clone();
        s.policy = surveil_agents::PolicySpec::new(SdSpec {
            inside,
            ..Default::default()
        });
        let o = inline::run_trial(&s);
        assert_eq!(o.events.plan_agreement.disagreeing_ticks, 0);
        o.series.max_age[400..700].iter().copied().max().unwrap()
    };
    let tour = run(Inside::Tour);
    let target = run(Inside::Target);
    assert!(tour <= 48, "SD with rectangle tours: worst age {tour}");
    assert!(target > tour, "target {target}, tour {tour}");
}
