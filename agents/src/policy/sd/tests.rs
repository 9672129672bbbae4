//! Tests of the space decomposition: replicated agreement, exact cover,
//! assignment sense and re-planning on membership change.

use super::*;
use crate::optimize::pcga::GaConfig;
use crate::policy::spec::PolicySpec;
use surveil_world::Tick;
use crate::swarm::Swarm;
use surveil_world::comms::CommsSpec;
use surveil_world::{AgeMap, Grid};

const V: f64 = 0.04;

fn grid() -> Grid {
    Grid::new(25, 25, V)
}

fn starts() -> Vec<Pose> {
    [(0.1, 0.1), (0.9, 0.85), (0.2, 0.9), (0.55, 0.4)]
        .iter()
        .map(|&(x, y)| Pose {
            pos: Point::new(x, y),
            heading: 0.3,
        })
        .collect()
}

fn spec() -> PolicySpec {
    crate::PolicySpec::new(SdSpec {
        ga: GaConfig {
            population: 12,
            generations: 8,
            ..GaConfig::default()
        },
        ..SdSpec::default()
    })
}

/// Runs independent agents in lockstep for `ticks` ticks and returns
/// each tick's plan hashes, one per agent.
fn run(ticks: i64) -> Vec<Vec<u64>> {
    let mut swarm = Swarm::new(grid(), &starts(), &spec(), &CommsSpec::default(), ticks);
    let answers = swarm.run();
    answers
        .iter()
        .map(|a| a.iter().map(|a| a.command.plan_hash).collect())
        .collect()
}

#[test]
fn independent_agents_agree_on_the_plan() {
    let hashes = run(5);
    assert!(hashes[0].iter().all(|&h| h == 0), "no plan at tick 0");
    for h in &hashes[1..] {
        assert!(h[0] != 0 && h.iter().all(|&x| x == h[0]), "{h:?}");
    }
    // The plan is the one computed directly from the start poses.
    let SdSpec { ga, .. } = spec().get::<SdSpec>().unwrap().clone();
    let est = SdSpec::default().estimator(grid(), V, V / 2.0);
    let uavs: Vec<(UavId, Pose)> = starts()
        .into_iter()
        .enumerate()
        .map(|(i, p)| (i as UavId, p))
        .collect();
    let direct = plan(&est, &ga, &uavs, &mut rng::stream(42, 3, 0, Purpose::Plan));
    assert_eq!(hashes[1][0], direct.hash());
    // Another trial draws other numbers (the hash is not a constant).
    let other = plan(&est, &ga, &uavs, &mut rng::stream(42, 4, 0, Purpose::Plan));
    assert_eq!(other.rects.len(), 4);
}

#[test]
fn plan_covers_the_grid_and_gives_every_uav_one_rectangle() {
    let est = SdSpec::default().estimator(grid(), V, V / 2.0);
    let uavs: Vec<(UavId, Pose)> = starts()
        .into_iter()
        .enumerate()
        .map(|(i, p)| (i as UavId, p))
        .collect();
    let p = plan(
        &est,
        &GaConfig::default(),
        &uavs,
        &mut rng::stream(1, 0, 0, Purpose::Plan),
    );
    let mut owners = p.owner.clone();
    owners.sort_unstable();
    assert_eq!(owners, vec![0, 1, 2, 3]);
    let mut count = vec![0; grid().len()];
    for r in &p.rects {
        for c in r.cells(&grid()) {
            count[c as usize] += 1;
        }
    }
    assert!(count.iter().all(|&k| k == 1));
    // The bottleneck cannot beat a quarter of the cells, and the GA
    // (seeded with the balanced partition) should come close to it.
    assert!(p.bottleneck >= 625 / 4, "{}", p.bottleneck);
    assert!(p.bottleneck <= 625 / 4 + 40, "{}", p.bottleneck);
    assert!(p.evaluations > 0);
}

/// Two UAVs in opposite corners: each must get the half it sits in
/// (the other assignment adds a long flight to the bottleneck).
#[test]
fn each_uav_gets_the_part_it_is_in() {
    let g = Grid::new(10, 10, 1.0);
    let est = SdSpec::default().estimator(g, 1.0, 0.5);
    let at = |x, y| Pose {
        pos: Point::new(x, y),
        heading: 0.0,
    };
    let uavs = [(0, at(9.5, 9.5)), (1, at(0.5, 0.5))];
    let p = plan(
        &est,
        &GaConfig::default(),
        &uavs,
        &mut rng::stream(1, 0, 0, Purpose::Plan),
    );
    for &(u, pose) in &uavs {
        let r = p.rect_of(u).unwrap();
        let (ix, iy) = g.coords(g.cell_at(pose.pos));
        assert!(r.contains(ix, iy), "{u}: {r:?}");
    }
}

#[test]
fn a_membership_change_triggers_a_new_plan_over_the_believed_members() {
    let g = grid();
    let map = AgeMap::for_grid(&g);
    let mut sd = SdPolicy::new(0, 7, 0, SdSpec::default());
    let me = starts()[0];
    let all: Vec<(UavId, Pose)> = (1..4).map(|i| (i, starts()[i as usize])).collect();
    let decide = |now: Tick, peers: &[(UavId, Pose)], changed: bool, sd: &mut SdPolicy| {
        let c = Context {
            grid: &g,
            map: &map,
            now,
            me: 0,
            pose: me,
            peers,
            speed: V,
            r_sensor: V / 2.0,
            sensing: Default::default(),
            membership_changed: changed,
            pose_as_heard: (now > 0).then_some(me),
            heard: None,
        };
        sd.decide(&c);
        sd.plan().map(|p| p.rects.len())
    };
    assert_eq!(decide(0, &[], false, &mut sd), None);
    assert_eq!(decide(1, &all, true, &mut sd), Some(4));
    let h4 = sd.plan_hash();
    assert_eq!(decide(2, &all, false, &mut sd), Some(4));
    assert_eq!(sd.plan_hash(), h4, "same membership keeps the plan");
    assert_eq!(
        decide(3, &all[..2], false, &mut sd),
        Some(4),
        "no change believed"
    );
    assert_eq!(decide(4, &all[..2], true, &mut sd), Some(3));
    assert_ne!(sd.plan_hash(), h4);
    assert_eq!(sd.view().unwrap().members, vec![0, 1, 2]);
}

/// Inside an agent (with what it heard): the first view is made from the
/// start poses; a member leaving runs a GA for the new member set; its
/// rejoin proposes the old set's view again and reuses its plan, no GA.
/// Switched off (`reuse = false`) the rejoin runs a third GA.
#[test]
fn a_member_set_planned_before_costs_no_ga() {
    for (reuse, runs) in [(true, 2), (false, 3)] {
        let g = grid();
        let map = AgeMap::for_grid(&g);
        let settings = SdSpec {
            reuse,
            ..SdSpec::default()
        };
        let mut sd = SdPolicy::new(0, 7, 0, settings);
        let mut log = crate::pose_log::PoseLog::new(4, 8);
        for u in 0..4 {
            log.insert(u, 0, starts()[u as usize]);
        }
        // Every UAV drifts a little each tick.
        let at = |u: UavId, t: Tick| {
            let mut p = starts()[u as usize];
            p.pos.x += 1e-3 * t as f64;
            p
        };
        let mut decide = |now: Tick, alive: &[UavId], changed: bool, joined: bool| {
            for u in 0..4 {
                log.insert(u, now - 1, at(u, now - 1));
            }
            let heard = crate::decide::Heard {
                poses: &log,
                alive,
                joined,
                latest: now - 1,
                settled: now - 5,
                first: 1,
                patience: 11,
                hand_over: false,
                pairs: &[],
            };
            let peers: Vec<(UavId, Pose)> = alive[1..]
                .iter()
                .map(|&u| (u, starts()[u as usize]))
                .collect();
            let c = Context {
                grid: &g,
                map: &map,
                now,
                me: 0,
                pose: starts()[0],
                peers: &peers,
                speed: V,
                r_sensor: V / 2.0,
                sensing: Default::default(),
                membership_changed: changed,
                pose_as_heard: (now > 0).then_some(starts()[0]),
                heard: Some(&heard),
            };
            sd.decide(&c);
            (sd.plan().map(|p| p.rects.len()), sd.ga_runs())
        };
        assert_eq!(decide(1, &[0, 1, 2, 3], false, false), (Some(4), 1));
        assert_eq!(decide(20, &[0, 1, 2], true, false), (Some(3), 2));
        let (n, got) = decide(30, &[0, 1, 2, 3], true, true);
        assert_eq!((n, got), (Some(4), runs), "reuse {reuse}");
    }
}

#[path = "agreement_tests.rs"]
mod agreement;
