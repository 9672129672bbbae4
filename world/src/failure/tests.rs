//! Tests of the failure plan and the referee.

use super::*;
use crate::AgeMap;
use crate::geometry::{Point, Pose};
use crate::grid::Grid;
use crate::messages::Report;
use crate::motion::MotionSpec;
use crate::reports::{Declaration, MessageCounts, Recovery, RecoveryKind, Suspicions};
use crate::world::WorldConfig;

fn world(uavs: u32) -> World {
    let grid = Grid::new(4, 4, 1.0);
    let cfg = WorldConfig {
        grid,
        r_sensor: 0.5,
        speed: 1.0,
        sensing: Default::default(),
        motion: MotionSpec::Kinematic,
        ticks: 50,
        fleet: vec![],
        priorities: None,
        energy: None,
    };
    let starts: Vec<Pose> = (0..uavs)
        .map(|i| Pose {
            pos: grid.centre(i),
            heading: 0.0,
        })
        .collect();
    World::new(cfg, &starts, AgeMap::for_grid(&grid))
}

fn cmd(t: Tick, uav: UavId, hash: u64) -> Answer {
    Answer {
        command: Command {
            t,
            uav,
            target: Point::new(3.5, 3.5),
            plan_hash: hash,
            land: false,
        },
        report: Report::default(),
    }
}

/// An answer whose report declares `declared` and rejoins `rejoined`.
fn said(t: Tick, uav: UavId, hash: u64, declared: &[UavId], rejoined: &[UavId]) -> Answer {
    let mut a = cmd(t, uav, hash);
    a.report = Report {
        sent: 2,
        delivered: 1,
        lost: 1,
        declared: declared.to_vec(),
        rejoined: rejoined.to_vec(),
        bytes: 10,
    };
    a
}

fn spec(uav: UavId, tick: Tick, kind: FailureKind) -> FailureSpec {
    FailureSpec { uav, tick, kind }
}

#[test]
fn plan_rejects_unknown_uav_duplicates_and_tick_zero() {
    let c = FailureKind::Crash;
    assert!(matches!(
        FailurePlan::new(&[spec(3, 5, c)], 3),
        Err(FailurePlanError::NoSuchUav { uav: 3, count: 3 })
    ));
    assert!(matches!(
        FailurePlan::new(&[spec(1, 5, c), spec(1, 9, FailureKind::Silent)], 3),
        Err(FailurePlanError::Twice { uav: 1 })
    ));
    assert!(matches!(
        FailurePlan::new(&[spec(0, 0, c)], 3),
        Err(FailurePlanError::TooEarly { .. })
    ));
}

#[test]
fn spec_parses_kebab_case_and_rejects_unknown_fields() {
    let s: FailureSpec = serde_json::from_str(r#"{"uav":1,"tick":200,"kind":"silent"}"#).unwrap();
    assert_eq!(s, spec(1, 200, FailureKind::Silent));
    let extra = r#"{"uav":1,"tick":2,"kind":"crash","x":0}"#;
    assert!(serde_json::from_str::<FailureSpec>(extra).is_err());
    let caps = r#"{"uav":1,"tick":2,"kind":"Crash"}"#;
    assert!(serde_json::from_str::<FailureSpec>(caps).is_err());
}

#[test]
fn crash_is_injected_at_its_tick_and_detected_by_the_missing_command() {
    let plan = FailurePlan::new(&[spec(1, 3, FailureKind::Crash)], 2).unwrap();
    let mut w = world(2);
    let mut r = Referee::new(plan, 2);
    for t in 0..3 {
        assert!(r.begin_tick(&mut w).is_empty());
        assert_eq!(r.awaited(), vec![0, 1]);
        assert!(r.end_tick(&mut w, &[cmd(t, 0, 0), cmd(t, 1, 0)]).is_empty());
    }
    assert_eq!(r.begin_tick(&mut w), vec![1]);
    assert!(!w.is_alive(1));
    assert_eq!(w.tick_messages().len(), 1, "no Tick for the crashed UAV");
    assert_eq!(r.awaited(), vec![0, 1], "still awaited until detected");
    assert_eq!(r.end_tick(&mut w, &[cmd(3, 0, 0)]), vec![1]);
    assert_eq!(r.awaited(), vec![0]);
    let e = r.events();
    assert_eq!(e.deadline_misses, 0, "a planned crash is no deadline miss");
    assert_eq!(
        e.failures,
        vec![FailureRecord {
            uav: 1,
            kind: Some(FailureKind::Crash),
            planned: Some(3),
            detected: 3,
            declared_by: vec![],
        }]
    );
}

#[test]
fn silent_uav_keeps_flying_and_unplanned_miss_is_recorded() {
    let plan = FailurePlan::new(&[spec(0, 1, FailureKind::Silent)], 2).unwrap();
    assert!(!plan.silent(0, 0) && plan.silent(0, 1) && plan.silent(0, 7));
    assert!(!plan.silent(1, 7));
    let mut w = world(2);
    let mut r = Referee::new(plan, 2);
    r.begin_tick(&mut w);
    r.end_tick(&mut w, &[cmd(0, 0, 0), cmd(0, 1, 0)]);
    let before = w.pose(0).pos;
    r.begin_tick(&mut w);
    // UAV 0 silent; UAV 1 late (its command is for the wrong tick).
    assert_eq!(r.end_tick(&mut w, &[cmd(0, 1, 0)]), vec![0, 1]);
    assert!(w.is_alive(0));
    assert_ne!(w.pose(0).pos, before, "silent UAV flies on");
    let f = &r.events().failures;
    assert_eq!(f[0].kind, Some(FailureKind::Silent));
    assert_eq!((f[1].uav, f[1].kind, f[1].detected), (1, None, 1));
    // Declared UAVs are ignored from now on.
    r.begin_tick(&mut w);
    assert!(r.awaited().is_empty());
    assert!(r.end_tick(&mut w, &[cmd(2, 1, 0)]).is_empty());
    assert_eq!(
        r.events().deadline_misses,
        1,
        "the late one, not the planned silence"
    );
}

#[test]
fn plan_hash_disagreement_is_counted_from_its_first_tick() {
    let mut w = world(3);
    let mut r = Referee::new(FailurePlan::default(), 3);
    let hashes = [[5, 5, 5], [5, 6, 5], [1, 1, 1], [2, 2, 3]];
    for (t, h) in hashes.iter().enumerate() {
        let t = t as Tick;
        r.begin_tick(&mut w);
        // Duplicates of a UAV's command count once (the first).
        let mut cs: Vec<Answer> = (0..3).map(|u| cmd(t, u, h[u as usize])).collect();
        cs.push(cmd(t, 0, 99));
        r.end_tick(&mut w, &cs);
    }
    let pa = &r.events().plan_agreement;
    assert_eq!(pa.disagreeing_ticks, 2);
    assert_eq!(pa.first_disagreement, Some(1));
}

/// UAV 2 crashes at 3; agent 0 had falsely suspected it at 1 (and still
/// holds it failed), agent 1 declares it at 5, after a false suspicion of
/// agent 0 it takes back at 4. The plans agree on a new hash at 6.
#[test]
fn declarations_suspicions_rejoins_messages_and_recoveries_are_recorded() {
    let plan = FailurePlan::new(&[spec(2, 3, FailureKind::Crash)], 3).unwrap();
    let mut w = world(3);
    let mut r = Referee::new(plan, 3).with_partition_ends([4]);
    let ticks: [Vec<Answer>; 7] = [
        vec![
            said(0, 0, 7, &[], &[]),
            said(0, 1, 7, &[], &[]),
            cmd(0, 2, 7),
        ],
        vec![
            said(1, 0, 7, &[2], &[]),
            said(1, 1, 7, &[], &[]),
            cmd(1, 2, 7),
        ],
        vec![cmd(2, 0, 7), said(2, 1, 7, &[0], &[]), cmd(2, 2, 7)],
        vec![cmd(3, 0, 7), cmd(3, 1, 7)],
        vec![cmd(4, 0, 8), said(4, 1, 7, &[], &[0])],
        vec![cmd(5, 0, 8), said(5, 1, 7, &[2], &[])],
        vec![cmd(6, 0, 9), cmd(6, 1, 9)],
    ];
    for a in &ticks {
        r.begin_tick(&mut w);
        r.end_tick(&mut w, a);
    }
    let e = r.events();
    assert_eq!(
        e.failures[0].declared_by,
        vec![
            Declaration { by: 0, tick: 1 },
            Declaration { by: 1, tick: 5 }
        ]
    );
    assert_eq!(
        e.suspicions,
        Suspicions {
            false_suspicions: 2,
            unreachable: 0,
            rejoins: 1
        }
    );
    assert_eq!(
        e.messages,
        MessageCounts {
            sent: 14,
            delivered: 7,
            lost: 7,
            // UAV 2 answers nothing from 3 on: two copies due each tick.
            to_failed: 8,
            in_flight: 0,
            updates: 17,
            bytes: 70,
            max_bytes: 10,
        }
    );
    assert_eq!(
        e.plan_agreement.recoveries,
        vec![
            Recovery {
                kind: RecoveryKind::Failure,
                uav: Some(2),
                tick: 3,
                agreed_at: Some(6)
            },
            Recovery {
                kind: RecoveryKind::PartitionEnd,
                uav: None,
                tick: 4,
                agreed_at: Some(6)
            }
        ]
    );
    assert_eq!(e.plan_agreement.disagreeing_ticks, 2);
    assert!(!e.is_quiet());
}

/// A partition that heals back to the plan it split counts as agreed
/// again; a failure after which the plan never changes does not.
#[test]
fn agreement_back_on_the_old_plan_counts_only_after_disagreement() {
    let plan = FailurePlan::new(&[spec(2, 3, FailureKind::Crash)], 3).unwrap();
    let mut w = world(3);
    let mut r = Referee::new(plan, 3).with_partition_ends([2]);
    let hashes: [&[u64]; 6] = [
        &[5, 5, 5],
        &[5, 6, 5],
        &[5, 5, 5],
        &[5, 5],
        &[5, 5],
        &[5, 5],
    ];
    for (t, h) in hashes.iter().enumerate() {
        r.begin_tick(&mut w);
        let cs: Vec<Answer> = (0..h.len())
            .map(|u| cmd(t as Tick, u as UavId, h[u]))
            .collect();
        r.end_tick(&mut w, &cs);
    }
    let got: Vec<_> = r
        .events()
        .plan_agreement
        .recoveries
        .iter()
        .map(|x| (x.kind, x.tick, x.agreed_at))
        .collect();
    assert_eq!(
        got,
        vec![
            (RecoveryKind::PartitionEnd, 2, Some(2)),
            (RecoveryKind::Failure, 3, None)
        ]
    );
}

/// Reports as agents make them (each copy due at a tick judged by its
/// receiver's report then): every copy ends delivered or lost, addressed
/// to the crashed UAV, or in flight after the last tick, and the planned
/// crash is no deadline miss.
#[test]
fn every_copy_is_delivered_lost_addressed_to_the_failed_or_in_flight() {
    for delay in [0, 2] {
        let plan = FailurePlan::new(&[spec(2, 3, FailureKind::Crash)], 3).unwrap();
        let mut w = world(3);
        let mut r = Referee::new(plan, 3).with_delay(delay);
        let mut live_at: Vec<Vec<UavId>> = vec![];
        while !w.finished() {
            let t = w.now();
            r.begin_tick(&mut w);
            let live: Vec<UavId> = (0..3).filter(|&u| u != 2 || t < 3).collect();
            let sent_then = (t - 1 - delay as Tick)
                .try_into()
                .ok()
                .and_then(|i: usize| live_at.get(i));
            let answers: Vec<Answer> = live
                .iter()
                .map(|&u| {
                    let mut a = cmd(t, u, 1);
                    let heard = sent_then.map_or(0, |s| s.iter().filter(|&&x| x != u).count());
                    a.report = Report {
                        sent: 2,
                        delivered: heard as u32 / 2,
                        lost: heard as u32 - heard as u32 / 2,
                        bytes: 40 + u,
                        ..Report::default()
                    };
                    a
                })
                .collect();
            r.end_tick(&mut w, &answers);
            live_at.push(live);
        }
        let e = r.events();
        let m = e.messages;
        assert!(m.add_up(), "delay {delay}: {m:?}");
        assert_eq!(m.in_flight, 4 * (1 + delay as u64), "delay {delay}");
        // Due at ticks 3 to 49, two copies each (from UAVs 0 and 1).
        assert_eq!(m.to_failed, 2 * 47, "delay {delay}");
        assert_eq!((m.updates, m.max_bytes), (2 * 50 + 3, 42));
        assert_eq!(e.deadline_misses, 0, "a planned crash is no miss");
    }
}

/// With the links known, a declaration of a live peer is false when a
/// radio path joined the two over the `suspect_after` (2) ticks of
/// sending it is judged on, and unreachable when one of them had none:
/// UAV 2 is cut off from 0 and 1 during ticks 0..4 of sending, so agent
/// 0's declarations at 3 (judged on ticks 1 and 2) are of 1 (false:
/// they hear each other) and of 2 (unreachable); at 6 (ticks 4 and 5),
/// after the heal, of 2 again (false).
#[test]
fn a_declaration_is_false_where_a_path_existed_and_unreachable_where_none_did() {
    let cut = crate::comms::CommsSpec {
        suspect_after: 2,
        partitions: vec![crate::comms::Partition {
            from: 0,
            to: 4,
            groups: vec![vec![0, 1], vec![2]],
        }],
        ..Default::default()
    };
    for (links, expected) in [(true, (2, 1)), (false, (3, 0))] {
        let mut w = world(3);
        let r = Referee::new(FailurePlan::default(), 3);
        let mut r = if links { r.with_links(&cut, 1, 0) } else { r };
        for t in 0..7 {
            let declared: &[UavId] = match t {
                3 => &[1, 2],
                6 => &[2],
                _ => &[],
            };
            let answers = [said(t, 0, 7, declared, &[]), cmd(t, 1, 7), cmd(t, 2, 7)];
            r.begin_tick(&mut w);
            r.end_tick(&mut w, &answers);
        }
        let s = r.events().suspicions;
        assert_eq!(
            (s.false_suspicions, s.unreachable),
            expected,
            "links {links}"
        );
    }
}
