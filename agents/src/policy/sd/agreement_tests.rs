//! Detection, re-planning and the agreement rule, end to end over the
//! agents' own radios: crashes declared at the tick the rule says, every
//! live agent on the new plan at once, and partitioned agents back on
//! one plan after the partition heals under loss (and not without the
//! rule).

use super::*;
use surveil_world::comms::{LossModel, Partition};

fn sd(replan: bool, agree: bool) -> PolicySpec {
    match spec() {
        PolicySpec::Sd(s) => PolicySpec::Sd(SdSettings { replan, agree, ..s }),
        _ => unreachable!(),
    }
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
/// and after the heal, rejoining at different ticks, they propose
/// different views. The rule brings all four to one view (the plan's
/// inputs) and one plan; without it (`agree = false`) they end on
/// different views (whose plans may still coincide: a plan changes
/// little with a pose one tick apart).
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
    let run = |agree: bool| {
        let mut swarm = Swarm::new(grid(), &starts(), &sd(true, agree), &comms, 160);
        let answers = swarm.run();
        let members: Vec<Vec<UavId>> = swarm
            .agents
            .iter()
            .map(|a| (0..4).filter(|&u| a.membership().is_alive(u)).collect())
            .collect();
        let views: Vec<_> = swarm.inbox.iter().map(|u| u.view).collect();
        (answers, members, views)
    };
    let (answers, members, views) = run(true);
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
    let (_, _, views) = run(false);
    assert!(
        views.iter().any(|&v| v != views[0]),
        "agree off, yet {views:?}"
    );
}
