//! Tests of the trace the referee records: its sightings rebuild the
//! world's own max-age series, and its events and UAV rows say what the
//! referee decided.

use super::*;
use crate::failure::{FailureKind, FailurePlan, FailureSpec, Referee};
use crate::geometry::{Point, Pose};
use crate::grid::Grid;
use crate::initial::InitialAges;
use crate::messages::{Command, Report};
use crate::motion::MotionSpec;
use crate::world::WorldConfig;

/// Two UAVs on 6 × 5 cells at 0.3 cells a tick (so that credits fall
/// inside ticks as well as on their ends), chasing scripted
/// targets, UAV 1 planned to fail at `fail` (crash or silent), random
/// initial ages; every live UAV but a silent one answers.
fn run(kind: FailureKind, fail: Tick) -> (World, Trace) {
    let grid = Grid::new(6, 5, 1.0);
    let cfg = WorldConfig {
        grid,
        r_sensor: 0.5,
        speed: 0.3,
        motion: MotionSpec::Kinematic,
        ticks: 120,
        fleet: vec![],
        priorities: None,
        sensing: crate::sensor::SensingRule::Dwell,
        energy: None,
    };
    let starts = [
        Pose {
            pos: grid.centre(0),
            heading: 0.0,
        },
        Pose {
            pos: grid.centre(29),
            heading: 0.0,
        },
    ];
    let initial = InitialAges::Random { max: 40 }.map(&grid, 3, 0);
    let mut world = World::new(cfg, &starts, initial);
    let spec = FailureSpec {
        uav: 1,
        tick: fail,
        kind,
    };
    let plan = FailurePlan::new(&[spec], 2).unwrap();
    let partition = crate::comms::Partition {
        from: 30,
        to: 60,
        groups: vec![vec![0], vec![1]],
    };
    let mut referee = Referee::new(plan.clone(), 2).record_trace(&[partition]);
    let corners = [
        grid.centre(5),
        grid.centre(29),
        grid.centre(24),
        grid.centre(0),
    ];
    while !world.finished() {
        let t = world.now();
        referee.begin_tick(&mut world);
        let answers: Vec<Answer> = (0..2)
            .filter(|&u| world.is_alive(u) && !plan.silent(u, t) && !referee.is_declared(u))
            .map(|u| Answer {
                command: Command {
                    t,
                    uav: u,
                    target: corners[((t / 13) as usize + 2 * u as usize) % 4],
                    plan_hash: 7,
                    land: false,
                },
                report: Report {
                    lost: (t % 5 == 0) as u32,
                    declared: if t == fail + 10 && u == 0 {
                        vec![1]
                    } else {
                        vec![]
                    },
                    ..Report::default()
                },
            })
            .collect();
        referee.end_tick(&mut world, &answers);
    }
    let (_, trace) = referee.into_parts();
    (world, trace.expect("a trace was asked for"))
}

/// The max and mean age of every tick and the final map, rebuilt from
/// the trace alone: the initial last-seen ticks, then at each tick `T`
/// the sightings stamped before `T`.
fn rebuilt(trace: &Trace, cells: usize, ticks: Tick) -> (Vec<Tick>, Vec<f64>, Vec<Tick>) {
    let mut seen = vec![0 as Tick; cells];
    for &(c, s) in &trace.initial {
        seen[c as usize] = s;
    }
    let mut order: Vec<usize> = (0..trace.sightings.len()).collect();
    order.sort_by_key(|&i| trace.sightings.tick[i]);
    let mut next = 0;
    let (mut max, mut mean) = (vec![], vec![]);
    let mut apply = |upto: Tick, seen: &mut Vec<Tick>| {
        while next < order.len() && trace.sightings.tick[order[next]] < upto {
            let i = order[next];
            let c = trace.sightings.cell[i] as usize;
            seen[c] = seen[c].max(trace.sightings.tick[i]);
            next += 1;
        }
    };
    for t in 1..=ticks {
        apply(t, &mut seen);
        max.push(t - seen.iter().min().unwrap());
        mean.push(seen.iter().map(|&s| (t - s) as f64).sum::<f64>() / cells as f64);
    }
    apply(Tick::MAX, &mut seen);
    (max, mean, seen)
}

#[test]
fn sightings_rebuild_the_ages_of_every_tick() {
    for kind in [FailureKind::Crash, FailureKind::Silent] {
        let (world, trace) = run(kind, 50);
        assert!(!trace.initial.is_empty(), "random initial ages are listed");
        let cells = world.grid().len();
        let (max, mean, last) = rebuilt(&trace, cells, world.config().ticks);
        assert_eq!(max, world.series().max_age, "{kind:?}");
        for (t, (a, b)) in mean.iter().zip(&world.series().mean_age).enumerate() {
            assert!(
                (a - b).abs() < 1e-9,
                "{kind:?} mean age of tick {}: {a} against {b}",
                t + 1
            );
        }
        assert_eq!(last, world.truth().as_slice(), "{kind:?}: the final map");
    }
}

#[test]
fn one_row_per_uav_and_tick_with_the_pose_the_tick_finds() {
    let (world, trace) = run(FailureKind::Crash, 50);
    let u = &trace.uavs;
    assert_eq!(u.len(), 2 * 120);
    assert_eq!(u.tick[0..4], [0, 0, 1, 1]);
    assert_eq!(u.uav[0..4], [0, 1, 0, 1]);
    assert_eq!((u.x[0], u.y[0]), (0.5, 0.5));
    // 0.3 a tick toward cell 5's centre (5.5, 0.5).
    assert!((u.x[2] - 0.8).abs() < 1e-12 && u.y[2] == 0.5, "{}", u.x[2]);
    assert_eq!((u.target_x[0], u.target_y[0]), (5.5, 0.5));
    // UAV 1 is gone from tick 50 on: not alive, no answer, held still.
    let row = |t: usize| 2 * t + 1;
    assert!(u.alive[row(49)] && u.answered[row(49)]);
    assert!(!u.alive[row(50)] && !u.answered[row(50)]);
    assert_eq!((u.x[row(50)], u.y[row(50)]), (u.x[row(119)], u.y[row(119)]));
    assert_eq!(u.plan_hash[0], 7);
    // The last row of UAV 0 is the pose the last tick found, one step
    // short of where the world ends.
    let end = world.pose(0).pos;
    let last = Point::new(u.x[row(119) - 1], u.y[row(119) - 1]);
    assert!((last.x - end.x).hypot(last.y - end.y) <= 0.3 + 1e-9);
}

#[test]
fn events_say_what_the_referee_decided() {
    let (_, trace) = run(FailureKind::Crash, 50);
    let kinds = |k: EventKind| -> Vec<(Tick, Option<UavId>, Option<UavId>)> {
        (trace.events.iter())
            .filter(|e| e.kind == k)
            .map(|e| (e.tick, e.uav, e.by))
            .collect()
    };
    assert_eq!(kinds(EventKind::Crash), [(50, Some(1), None)]);
    assert_eq!(kinds(EventKind::Failed), [(50, Some(1), None)]);
    assert_eq!(kinds(EventKind::Declared), [(60, Some(1), Some(0))]);
    assert_eq!(kinds(EventKind::Partition), [(30, None, None)]);
    assert_eq!(kinds(EventKind::Heal), [(60, None, None)]);
    let part = trace.events.iter().find(|e| e.kind == EventKind::Partition);
    assert_eq!(part.unwrap().detail, "0 | 1");
    // A lost update every fifth tick, counted for each answering agent.
    let lost = kinds(EventKind::Lost);
    assert_eq!(lost.len(), 2 * 10 + 14);
    assert!(trace.events.windows(2).all(|w| w[0].tick <= w[1].tick));
    let (_, silent) = run(FailureKind::Silent, 50);
    let s: Vec<_> = silent
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Silent)
        .collect();
    assert_eq!(s.len(), 1);
    assert_eq!((s[0].tick, s[0].uav), (50, Some(1)));
}

/// Recording a trace changes nothing the referee or the world decide.
#[test]
fn a_traced_run_is_the_untraced_run() {
    let (world, _) = run(FailureKind::Crash, 50);
    let grid = *world.grid();
    let mut plain = World::new(
        world.config().clone(),
        &[
            Pose {
                pos: grid.centre(0),
                heading: 0.0,
            },
            Pose {
                pos: grid.centre(29),
                heading: 0.0,
            },
        ],
        InitialAges::Random { max: 40 }.map(&grid, 3, 0),
    );
    let plan = FailurePlan::new(
        &[FailureSpec {
            uav: 1,
            tick: 50,
            kind: FailureKind::Crash,
        }],
        2,
    )
    .unwrap();
    let mut referee = Referee::new(plan, 2);
    let corners = [
        grid.centre(5),
        grid.centre(29),
        grid.centre(24),
        grid.centre(0),
    ];
    while !plain.finished() {
        let t = plain.now();
        referee.begin_tick(&mut plain);
        let answers: Vec<Answer> = (0..2)
            .filter(|&u| plain.is_alive(u) && !referee.is_declared(u))
            .map(|u| Answer {
                command: Command {
                    t,
                    uav: u,
                    target: corners[((t / 13) as usize + 2 * u as usize) % 4],
                    plan_hash: 7,
                    land: false,
                },
                report: Report::default(),
            })
            .collect();
        referee.end_tick(&mut plain, &answers);
    }
    assert_eq!(plain.series(), world.series());
    assert!(referee.into_parts().1.is_none());
}
