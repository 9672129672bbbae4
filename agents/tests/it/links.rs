//! What the agents make of lossy links, end to end over their own radios
//! with UAVs held where the test puts them (the range channel then gives
//! the links a test chooses): a sighting crosses a peer to an agent out
//! of range of its origin, a lost update is sent again, a live peer that
//! only others hear is not declared, nor one at the far end of a long
//! chain, and a survivor of a mass crash declares its peers as fast as
//! one in touch, unless its channel could have cut it off. Each
//! behaviour is run switched off too (`relay = false`, `detector =
//! "timeout"`) and must then fail, or (the hops, the isolation rule) has
//! its switched-off run named in the test's note.

use std::sync::Arc;
use surveil_agents::{Agent, AgentConfig};
use surveil_world::comms::{CommsSpec, Detector, LossModel, Partition};
use surveil_world::messages::{PeerUpdate, Report, TickMsg, UavId};
use surveil_world::{AgeMap, Grid, Point, Pose, Tick};

/// A line of cells 0.1 wide (at least ten, and as many as the UAVs
/// need); UAVs held at `xs`.
struct Net {
    agents: Vec<Agent>,
    poses: Vec<Pose>,
    inbox: Vec<Arc<PeerUpdate>>,
}

impl Net {
    fn new(xs: &[f64], comms: &CommsSpec) -> Self {
        // Every UAV over a cell of the line.
        let far = xs.iter().fold(0.0f64, |a, &x| a.max(x));
        let grid = Grid::new(10.max((far / 0.1) as u32 + 1), 1, 0.1);
        let agents = (0..xs.len() as UavId)
            .map(|uav| {
                Agent::new(AgentConfig {
                    uav,
                    roster: xs.len(),
                    grid,
                    r_sensor: 0.05,
                    speed: 0.1,
                    policy: surveil_agents::PolicySpec::new(surveil_agents::policy::TargetSpec {
                        w0: None,
                        distance: Default::default(),
                        search: Default::default(),
                    }),
                    initial: AgeMap::for_grid(&grid),
                    seed: 5,
                    trial: 0,
                    comms: comms.clone(),
                    fleet: None,
                    priorities: None,
                    endurance: None,
                    sensing: Default::default(),
                })
            })
            .collect();
        let poses = xs
            .iter()
            .map(|&x| Pose {
                pos: Point::new(x, 0.05),
                heading: 0.0,
            })
            .collect();
        Self {
            agents,
            poses,
            inbox: vec![],
        }
    }

    /// Tick `t`, `seen` naming the cells each UAV sees; the reports.
    fn step(&mut self, t: Tick, seen: &[(UavId, u32)]) -> Vec<Report> {
        let mut out = vec![];
        let mut reports = vec![];
        for (i, a) in self.agents.iter_mut().enumerate() {
            for u in &self.inbox {
                a.receive(Arc::clone(u));
            }
            let tick = TickMsg {
                t,
                uav: i as UavId,
                pose: self.poses[i],
                seen: seen
                    .iter()
                    .filter(|&&(u, _)| u as usize == i)
                    .map(|&(_, c)| c)
                    .collect(),
                passed: vec![],
                last: false,
                energy: None,
            };
            let (update, answer) = a.on_tick(&tick);
            out.extend(update.map(Arc::new));
            reports.push(answer.report);
        }
        self.inbox = out;
        reports
    }
}

/// UAVs at 0, 0.25 and 0.5 with a range of 0.3: 0 and 2 never hear each
/// other, 1 hears both.
fn chain(comms: CommsSpec) -> Net {
    let comms = CommsSpec {
        loss: LossModel::Range { range: 0.3 },
        ..comms
    };
    Net::new(&[0.0, 0.25, 0.5], &comms)
}

/// UAV 0 sees cell 7 at tick 20; UAV 2, out of its range, has it from
/// UAV 1 two ticks later. Relaying off, it never does.
#[test]
fn a_sighting_reaches_an_agent_out_of_range_through_a_peer_between() {
    for (relay, heard) in [(true, true), (false, false)] {
        let mut net = chain(CommsSpec {
            relay,
            ..CommsSpec::default()
        });
        for t in 0..=22 {
            let seen: &[(UavId, u32)] = if t == 20 { &[(0, 7)] } else { &[] };
            net.step(t, seen);
        }
        let last = net.agents[2].map().last_seen(7);
        assert_eq!(
            last == 20,
            heard,
            "relay {relay}: cell 7 last seen at {last}"
        );
    }
}

/// UAV 0's update of tick 20 is lost on every link (a one-tick partition
/// cuts it off); its sighting of that tick reaches the others when their
/// digests ask for it. Relaying off, it is lost.
#[test]
fn a_lost_update_is_sent_again() {
    for (relay, heard) in [(true, true), (false, false)] {
        let comms = CommsSpec {
            relay,
            partitions: vec![Partition {
                from: 20,
                to: 21,
                groups: vec![vec![0], vec![1, 2]],
            }],
            ..CommsSpec::default()
        };
        let mut net = Net::new(&[0.0, 0.1, 0.2], &comms);
        for t in 0..=24 {
            let seen: &[(UavId, u32)] = if t == 20 { &[(0, 7)] } else { &[] };
            net.step(t, seen);
        }
        for a in &net.agents[1..] {
            let last = a.map().last_seen(7);
            assert_eq!(last == 20, heard, "relay {relay}: {last}");
        }
    }
}

/// UAV 2 never hears UAV 0 on its own link, but UAV 1 hears both: with
/// the gossip detector (relaying on or off, the digests vouch for it) 0
/// is never declared; one agent's silence (`timeout`) declares it.
#[test]
fn a_peer_only_others_hear_is_not_declared_by_gossip() {
    let cases = [
        (Detector::Gossip, true, false),
        (Detector::Gossip, false, false),
        (Detector::Timeout, true, true),
    ];
    for (detector, relay, wrongly) in cases {
        let mut net = chain(CommsSpec {
            detector,
            relay,
            ..CommsSpec::default()
        });
        let mut declared = vec![];
        for t in 0..300 {
            for (i, r) in net.step(t, &[]).iter().enumerate() {
                declared.extend(r.declared.iter().map(|&d| (t, i, d)));
            }
        }
        assert_eq!(
            !declared.is_empty(),
            wrongly,
            "{detector:?}, relay {relay}: {declared:?}"
        );
    }
}

/// Under Gilbert–Elliott bursts (a link bad a fifth of the time, for five
/// ticks on average) no live peer of four is ever declared by gossip in
/// 1000 ticks; one agent's silence declares many.
#[test]
fn no_live_peer_is_declared_under_burst_loss_by_gossip() {
    let count = |detector| {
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
        let mut net = Net::new(&[0.0, 0.1, 0.2, 0.3], &comms);
        (0..1000)
            .map(|t| {
                net.step(t, &[])
                    .iter()
                    .map(|r| r.declared.len())
                    .sum::<usize>()
            })
            .sum::<usize>()
    };
    assert_eq!(count(Detector::Gossip), 0);
    let timeout = count(Detector::Timeout);
    assert!(timeout > 10, "timeout declared {timeout}");
}

/// UAV 3 of four falls silent at tick 50 (it stops sending) under 30 %
/// independent loss: every other agent declares it within
/// `suspect_after + 5` ticks, and nobody else is declared.
#[test]
fn a_silent_peer_is_declared_by_every_agent_within_the_window_under_loss() {
    let comms = CommsSpec {
        loss: LossModel::Iid { rate: 0.3 },
        ..CommsSpec::default()
    };
    let mut net = Net::new(&[0.0, 0.1, 0.2, 0.3], &comms);
    let mut declared = vec![];
    for t in 0..120 {
        let reports = net.step(t, &[]);
        if t >= 50 {
            net.inbox.retain(|u| u.from != 3);
        }
        for (i, r) in reports.iter().enumerate().take(3) {
            declared.extend(r.declared.iter().map(|&d| (i, d, t)));
        }
    }
    assert_eq!(declared.len(), 3, "{declared:?}");
    for &(_, d, t) in &declared {
        // Last update sent at 49: declared at 50 + 10 with perfect links.
        assert!(d == 3 && (55..=65).contains(&t), "{declared:?}");
    }
}

/// Twelve UAVs on a line 0.25 apart with a range of 0.3: each hears only
/// its neighbours, so the ends are eleven hops apart and their news is
/// ten ticks staler than a neighbour's. Nobody is declared in 300 ticks;
/// when the far end falls silent at 300 (its last update of 299), UAV 0
/// declares it `suspect_after` ticks after that update could have
/// crossed the chain, at 299 + 11 + 10, and nobody else is declared.
/// (With the hops not counted, the ends declare each other as soon as
/// their news is ten ticks old, at tick 10.)
#[test]
fn a_peer_at_the_far_end_of_a_long_chain_is_neither_declared_nor_flapping() {
    let xs: Vec<f64> = (0..12).map(|i| 0.25 * i as f64).collect();
    let comms = CommsSpec {
        loss: LossModel::Range { range: 0.3 },
        ..CommsSpec::default()
    };
    let mut net = Net::new(&xs, &comms);
    let mut changes = vec![];
    for t in 0..360 {
        let reports = net.step(t, &[]);
        if t >= 300 {
            net.inbox.retain(|u| u.from != 11);
        }
        for (i, r) in reports.iter().enumerate().take(11) {
            changes.extend(r.declared.iter().map(|&d| (t, i, d, "declared")));
            changes.extend(r.rejoined.iter().map(|&d| (t, i, d, "rejoined")));
        }
    }
    assert!(
        changes.iter().all(|c| c.2 == 11 && c.3 == "declared"),
        "{changes:?}"
    );
    let by_0: Vec<_> = changes.iter().filter(|c| c.1 == 0).collect();
    assert_eq!(by_0, vec![&(299 + 11 + 10, 0, 11, "declared")]);
    assert_eq!(changes.len(), 11, "{changes:?}");
}

/// UAVs 1 and 2 of three fall silent at tick 50 (both crash; their last
/// updates are of 49) on perfect links: UAV 0, hearing nobody, declares
/// both at 50 + `suspect_after`, as an agent in touch would. Cut off
/// alone by a partition from 50 (its peers alive), the same silence is
/// declared only after `suspect_max` (60 here), since its channel can cut
/// it off; its peers, in touch with each other, declare it at 60. (With
/// the old rule, waiting `suspect_max` whenever nobody is in touch, the
/// crash is declared at 110.)
#[test]
fn a_survivor_of_a_mass_crash_declares_at_once_and_an_agent_cut_off_waits() {
    for cut in [false, true] {
        let comms = CommsSpec {
            suspect_max: Some(60),
            partitions: if cut {
                vec![Partition {
                    from: 50,
                    to: 400,
                    groups: vec![vec![0], vec![1, 2]],
                }]
            } else {
                vec![]
            },
            ..CommsSpec::default()
        };
        let mut net = Net::new(&[0.0, 0.1, 0.2], &comms);
        let mut declared = vec![];
        for t in 0..200 {
            let reports = net.step(t, &[]);
            if t >= 50 && !cut {
                net.inbox.retain(|u| u.from == 0);
            }
            // Crashed, 1 and 2 report nothing from 50 on.
            let live = if cut || t < 50 { 3 } else { 1 };
            for (i, r) in reports.iter().enumerate().take(live) {
                declared.extend(r.declared.iter().map(|&d| (t, i as UavId, d)));
            }
        }
        if cut {
            assert_eq!(
                declared,
                vec![(60, 1, 0), (60, 2, 0), (110, 0, 1), (110, 0, 2)]
            );
        } else {
            assert_eq!(declared, vec![(60, 0, 1), (60, 0, 2)], "crash");
        }
    }
}
