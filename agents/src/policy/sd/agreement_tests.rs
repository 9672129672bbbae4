//! Detection, re-planning and the agreement rule, end to end over the
//! agents' own radios: crashes declared at the tick the rule says, every
//! live agent on the new plan at once, and partitioned agents back on
//! one plan after the partition heals under loss (and not without the
//! rule).

use super::*;
use surveil_world::Tick;
use surveil_world::comms::{Detector, LossModel, Partition};

fn sd(replan: bool, agree: bool) -> PolicySpec {
    sd_with(replan, agree, true)
}

fn sd_with(replan: bool, agree: bool, reuse: bool) -> PolicySpec {
    PolicySpec::new(SdSpec {
        replan,
        agree,
        reuse,
        ..spec().get::<SdSpec>().unwrap().clone()
    })
}

/// `(tick, agent, peers it declared)`.
type Declared = Vec<(Tick, UavId, Vec<UavId>)>;

/// Hashes of the live agents at each tick, and the declarations.
fn crash_run(policy: &PolicySpec, delay: u32) -> (Vec<Vec<u64>>, Declared) {
    let comms = CommsSpec {
        delay,
        ..CommsSpec::default()
    };
    let mut swarm = Swarm::new(grid(), &starts(), policy, &comms, 60);
    swarm.crashes.push((3, 30));
    let mut hashes = vec![];
    let mut declared = vec![];
    for (t, answers) in swarm.run().into_iter().enumerate() {
        hashes.push(answers.iter().map(|a| a.command.plan_hash).collect());
        for a in answers.iter().filter(|a| !a.report.declared.is_empty()) {
            declared.push((t as Tick, a.command.uav, a.report.declared.clone()));
        }
    }
    (hashes, declared)
}

/// A crash at 30 (last update sent at 29, heard at 30 + delay) is
/// declared by every live agent at `30 + delay + suspect_after`, and all
/// of them fly one new plan from that very tick. Switched off
/// (`replan = false`) the old plan stays and this fails.
#[test]
fn a_crash_is_declared_after_suspect_after_and_all_replan_at_that_tick() {
    for delay in [0, 2] {
        let (hashes, declared) = crash_run(&sd(true, true), delay);
        let at = 30 + delay as Tick + 10;
        let expected: Vec<_> = (0..3).map(|u| (at, u, vec![3])).collect();
        assert_eq!(declared, expected, "delay {delay}");
        let old = hashes[at as usize - 1][0];
        let new = hashes[at as usize][0];
        assert!(old != 0 && new != old, "delay {delay}: no new plan at {at}");
        for (t, h) in hashes.iter().enumerate().skip(1 + delay as usize) {
            let want = if (t as Tick) < at { old } else { new };
            assert!(
                h.iter().all(|&x| x == want),
                "delay {delay}, tick {t}: {h:?}"
            );
        }
    }
    let (hashes, _) = crash_run(&sd(false, true), 0);
    assert_eq!(
        hashes[59][0], hashes[39][0],
        "replan = false keeps the plan"
    );
}

/// UAVs {0, 1} and {2, 3} cannot hear each other for ticks 20..60, and
/// 30 % of all messages are lost throughout: each side re-plans alone,
/// and after the heal all four end on one view (the plan's inputs) and
/// one plan. Either half of the rule does it here: the member set of all
/// four was planned before, so every agent proposes that view again
/// (`reuse`), and adopting the best view heard (`agree`) brings together
/// agents that proposed different ones. Without both they end on
/// different views (whose plans may still coincide: a plan changes little
/// with a pose one tick apart).
#[test]
fn partitioned_agents_end_on_one_plan_after_the_heal_and_not_without_the_rule() {
    let comms = CommsSpec {
        loss: LossModel::Iid { rate: 0.3 },
        partitions: vec![Partition {
            from: 20,
            to: 60,
            groups: vec![vec![0, 1], vec![2, 3]],
        }],
        ..CommsSpec::default()
    };
    let run = |agree: bool, reuse: bool| {
        let policy = sd_with(true, agree, reuse);
        let mut swarm = Swarm::new(grid(), &starts(), &policy, &comms, 160);
        let answers = swarm.run();
        let members: Vec<Vec<UavId>> = swarm
            .agents
            .iter()
            .map(|a| (0..4).filter(|&u| a.membership().is_alive(u)).collect())
            .collect();
        let views: Vec<_> = swarm.inbox.iter().map(|u| u.view).collect();
        (answers, members, views)
    };
    let (answers, members, views) = run(true, true);
    let split = &answers[50];
    assert_ne!(
        split[0].command.plan_hash, split[2].command.plan_hash,
        "split plans"
    );
    let end: Vec<u64> = answers[159].iter().map(|a| a.command.plan_hash).collect();
    assert!(end.iter().all(|&h| h == end[0] && h != 0), "{end:?}");
    assert!(
        members.iter().all(|m| *m == vec![0, 1, 2, 3]),
        "{members:?}"
    );
    assert!(views.iter().all(|&v| v == views[0]), "{views:?}");
    for (agree, reuse) in [(true, false), (false, true)] {
        let (_, _, views) = run(agree, reuse);
        assert!(
            views.iter().all(|&v| v == views[0]),
            "agree {agree}, reuse {reuse}: {views:?}"
        );
    }
    let (_, _, views) = run(false, false);
    assert!(
        views.iter().any(|&v| v != views[0]),
        "agree and reuse off, yet {views:?}"
    );
}

/// Each tick's plan hashes, by agent, of a run under `comms`.
fn hashes_under(policy: &PolicySpec, comms: &CommsSpec, ticks: Tick) -> Vec<Vec<u64>> {
    let mut swarm = Swarm::new(grid(), &starts(), policy, comms, ticks);
    let answers = swarm.run();
    answers
        .iter()
        .map(|a| a.iter().map(|a| a.command.plan_hash).collect())
        .collect()
}

fn lossy(rate: f64, relay: bool) -> CommsSpec {
    CommsSpec {
        loss: LossModel::Iid { rate },
        relay,
        ..CommsSpec::default()
    }
}

/// Under 30 % independent loss each agent's own link misses some start
/// pose, but relayed records bring every one within a few ticks: every
/// agent's first plan is the plan of the start poses, made by tick 5.
/// Relaying off, an agent that missed one waits for it until its patience
/// runs out (`1 + suspect_after`), and this fails.
#[test]
fn every_agent_plans_from_the_start_poses_under_loss() {
    let ga = spec().get::<SdSpec>().unwrap().ga.clone();
    let est = SdSpec::default().estimator(grid(), V, V / 2.0);
    let uavs: Vec<(UavId, Pose)> = (0..4).map(|i| (i, starts()[i as usize])).collect();
    let direct = plan(&est, &ga, &uavs, &mut rng::stream(42, 3, 0, Purpose::Plan)).hash();
    for (relay, soon) in [(true, true), (false, false)] {
        let hashes = hashes_under(&sd(true, true), &lossy(0.3, relay), 40);
        let firsts: Vec<(usize, u64)> = (0..4)
            .map(|u| {
                let t = hashes.iter().position(|h| h[u] != 0).unwrap();
                (t, hashes[t][u])
            })
            .collect();
        assert!(firsts.iter().all(|&(_, h)| h == direct), "{firsts:?}");
        assert_eq!(
            firsts.iter().all(|&(t, _)| t <= 5),
            soon,
            "relay {relay}: {firsts:?}"
        );
    }
}

/// Under bursts (a link bad a fifth of the time) the agents keep their
/// first plan for the whole run, all of them at every tick once planned:
/// the gossip detector declares nobody. One agent's silence (`timeout`)
/// declares live peers, and the plans change and split.
#[test]
fn sd_keeps_one_plan_under_burst_loss() {
    for (detector, kept) in [(Detector::Gossip, true), (Detector::Timeout, false)] {
        let comms = CommsSpec {
            detector,
            loss: LossModel::Burst {
                p_enter: 0.05,
                p_exit: 0.2,
                rate_bad: 1.0,
                rate_good: 0.0,
            },
            ..CommsSpec::default()
        };
        let hashes = hashes_under(&sd(true, true), &comms, 400);
        let start = hashes
            .iter()
            .position(|h| h.iter().all(|&x| x != 0))
            .unwrap();
        let first = hashes[start][0];
        let one = hashes[start..]
            .iter()
            .all(|h| h.iter().all(|&x| x == first));
        assert_eq!(one, kept, "{detector:?}");
    }
}

/// UAV 3 is cut off from the others for ticks 50..70 on perfect links:
/// declared at 60, taken back at 71. The re-plan without it is made, and
/// the plan flown before is given back at the rejoin, to every agent
/// alike (its member set was planned before; `a_member_set_planned_before
/// _costs_no_ga` checks that no GA runs for it).
#[test]
fn a_member_set_planned_before_gets_its_plan_back() {
    let comms = CommsSpec {
        partitions: vec![Partition {
            from: 50,
            to: 70,
            groups: vec![vec![0, 1, 2], vec![3]],
        }],
        ..CommsSpec::default()
    };
    let hashes = hashes_under(&sd(true, true), &comms, 100);
    let before = hashes[55][0];
    assert_ne!(hashes[65][0], before, "the split re-plans");
    assert!(hashes[80].iter().all(|&h| h == before), "{:?}", hashes[80]);
}
