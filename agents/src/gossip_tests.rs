use super::*;

impl Gossip {
    /// [`Gossip::outgoing`] of an agent in a swarm of four or fewer peers,
    /// where every record is due from every peer.
    fn outgoing_all(&mut self, now: Tick) -> GossipMsg {
        self.outgoing(now, RELAYS)
    }
}
use std::sync::Arc;
use surveil_world::comms::LossModel;
use surveil_world::messages::ViewId;

fn lossy() -> CommsSpec {
    CommsSpec {
        loss: LossModel::Iid { rate: 0.1 },
        ..CommsSpec::default()
    }
}

fn update(t: Tick, from: UavId, stale: Vec<Stale>, records: Vec<Record>) -> Arc<PeerUpdate> {
    Arc::new(PeerUpdate {
        t,
        from,
        pose: Pose::default(),
        seen: vec![from * 10 + t as u32],
        passed: vec![],
        plan_hash: 0,
        view: ViewId::NONE,
        full_view: None,
        gossip: GossipMsg { stale, records },
    })
}

fn stale(uav: UavId, age: u32, gaps: u64) -> Stale {
    Stale {
        uav,
        age,
        gaps,
        hops: 1,
    }
}

/// A sender vouches for every member it does not list at
/// `t − 1 − delay`, and for a listed one `age` ticks earlier; the
/// freshness is the max over everything heard, and never goes back.
#[test]
fn freshness_is_the_best_any_heard_sender_vouches_for() {
    let mut g = Gossip::new(0, 4, &lossy());
    // Update 9 from 1: it lists 2 (heard at 5) and vouches for 3 at 8.
    g.hear(&[update(9, 1, vec![stale(2, 3, 0)], vec![])], |_, _, _| {});
    assert_eq!(g.fresh(), &[-1, 9, 5, 8]);
    // Update 9 from 3 lists 2 too, older: no change; 3 vouches for 1 at
    // 8, behind what 1 said itself.
    g.hear(&[update(9, 3, vec![stale(2, 6, 0)], vec![])], |_, _, _| {});
    assert_eq!(g.fresh(), &[-1, 9, 5, 9]);
    // Of two updates of one tick, one not listing 2 vouches for it.
    let both = [
        update(10, 1, vec![stale(2, 1, 0)], vec![]),
        update(10, 3, vec![], vec![]),
    ];
    g.hear(&both, |_, _, _| {});
    assert_eq!(g.fresh()[2], 9);
}

/// What a digest says is missing is answered with the record, once per
/// round trip; a record newer than the asker's freshness is sent too.
#[test]
fn a_record_a_digest_lacks_is_sent_and_not_again_before_the_want_can_show_it() {
    let mut b = Gossip::new(1, 3, &lossy());
    // B heard 2's updates 3 and 4 (and its own 4).
    b.hear(&[update(3, 2, vec![], vec![])], |_, _, _| {});
    b.hear(&[update(4, 2, vec![], vec![])], |_, _, _| {});
    b.keep_own(4, Pose::default(), &[14], &[]);
    // A's update 5: it knows 2 alive at 4 but lacks its record of 3
    // (bit 1 of the ticks from 4 down), and lacks B's record of 4.
    let a = update(5, 0, vec![stale(2, 0, 0b10), stale(1, 0, 0b1)], vec![]);
    b.hear(&[a], |_, _, _| {});
    let out = b.outgoing_all(6);
    let sent: Vec<(UavId, u32)> = out.records.iter().map(|r| (r.origin, r.back)).collect();
    assert_eq!(sent, vec![(1, 2), (2, 3)], "B's own 4 and 2's 3");
    assert_eq!(out.records[1].seen, vec![23]);
    // Asked again by the next digest (sent before A could have heard the
    // answer): not sent again; asked after the round trip: sent again.
    b.hear(
        &[update(6, 0, vec![stale(2, 0, 0b100)], vec![])],
        |_, _, _| {},
    );
    assert!(b.outgoing_all(7).records.is_empty());
    b.hear(
        &[update(7, 0, vec![stale(2, 0, 0b1000)], vec![])],
        |_, _, _| {},
    );
    assert_eq!(b.outgoing_all(8).records.len(), 1);
    // A digest whose freshness of 2 is older asks for what came after.
    let mut c = Gossip::new(1, 3, &lossy());
    c.hear(&[update(4, 2, vec![], vec![])], |_, _, _| {});
    c.hear(&[update(4, 0, vec![stale(2, 2, 0)], vec![])], |_, _, _| {});
    let got: Vec<u32> = c.outgoing_all(5).records.iter().map(|r| r.back).collect();
    assert_eq!(got, vec![1], "2's record of 4, newer than what 0 knew");
}

/// The digest lists exactly the members heard late or with records
/// missing; relayed records are handed to the agent and kept.
#[test]
fn the_digest_lists_stale_members_and_gaps_and_relayed_records_are_kept() {
    let mut a = Gossip::new(0, 3, &lossy());
    for t in 0..6 {
        if t != 3 {
            a.hear(&[update(t, 1, vec![], vec![])], |_, _, _| {});
        }
    }
    // At 7 (due 6): 1 is fresh at 5 (age 1) and its record of 3 is
    // missing; 2, vouched for by 1 at 4 (age 2), has no record held up to
    // then (ticks 4 to 0: bits 2 to 6).
    let d = a.outgoing_all(7).stale;
    let two = Stale {
        hops: 2,
        ..stale(2, 2, 0b111_1100)
    };
    assert_eq!(d, vec![stale(1, 1, 0b1000), two]);
    let record = Record {
        origin: 1,
        back: 4,
        pose: Pose::default(),
        seen: vec![13],
        passed: vec![],
    };
    let mut merged = vec![];
    a.hear(&[update(7, 2, vec![], vec![record])], |o, t, r| {
        merged.push((o, t, r.seen.clone()))
    });
    assert_eq!(merged, vec![(1, 3, vec![13])]);
    // At 8 (due 7): 2 vouches for 1 at 6 (two hops from here), whose
    // record of 6 was never heard (bit 1); its record of 3 is no longer
    // missing.
    let via_two = Stale {
        hops: 2,
        ..stale(1, 1, 0b10)
    };
    assert_eq!(a.outgoing_all(8).stale[0], via_two);
}

/// On perfect links nothing is ever missing: no record is kept, and the
/// digest is empty while everyone is heard.
#[test]
fn perfect_links_keep_no_records_and_send_empty_digests() {
    let mut g = Gossip::new(0, 3, &CommsSpec::default());
    for t in 0..5 {
        let both = [update(t, 1, vec![], vec![]), update(t, 2, vec![], vec![])];
        g.hear(&both, |_, _, _| {});
        g.keep_own(t, Pose::default(), &[], &[]);
    }
    assert!(g.held.is_empty());
    assert_eq!(g.outgoing_all(5), GossipMsg::default());
}

/// In a swarm of 100 a record another peer lacks is relayed by about
/// `RELAYS` of the 99 peers that hold it at a tick (a hash chooses them),
/// while an agent always re-sends its own.
#[test]
fn in_a_large_swarm_about_relays_peers_relay_a_record_and_every_origin_resends() {
    let mut relayed = 0;
    let mut own = 0;
    let trials = 2000;
    for k in 0..trials {
        let mut b = Gossip::new(1, 100, &lossy());
        let t = 10 + k;
        b.hear(&[update(t, 2, vec![], vec![])], |_, _, _| {});
        b.keep_own(t, Pose::default(), &[], &[]);
        // Peer 0 lacks both records of `t`.
        let ask = vec![stale(1, 0, 0b1), stale(2, 0, 0b1)];
        b.hear(&[update(t + 1, 0, ask, vec![])], |_, _, _| {});
        for r in b.outgoing(t + 2, 99).records {
            match r.origin {
                1 => own += 1,
                _ => relayed += 1,
            }
        }
    }
    assert_eq!(own, trials);
    let share = relayed as f64 / trials as f64;
    let expected = RELAYS as f64 / 99.0;
    assert!(
        (share - expected).abs() < 0.3 * expected,
        "{share} against {expected}"
    );
}

/// News of a member travels one hop a tick along a chain, and each agent
/// knows how many: 0 hears 1, 1 hears 2, 2 hears 3; at 0, member 3 is
/// fresh three ticks late over three hops, member 2 two ticks late over
/// two. Of equally fresh news the shorter path counts, and staler news
/// over a shorter path does not replace fresher news over a longer one.
#[test]
fn freshness_knows_the_hops_its_news_travelled() {
    // What 1 sends at `t`: 2 left out (heard from itself at `t − 1`),
    // 3 listed one tick older over two hops.
    let mut g = Gossip::new(0, 4, &lossy());
    for t in 2..6 {
        let digest = vec![Stale {
            hops: 2,
            ..stale(3, 1, 0)
        }];
        g.hear(&[update(t, 1, digest, vec![])], |_, _, _| {});
    }
    assert_eq!(&g.fresh()[1..], &[5, 4, 3]);
    assert_eq!(&g.hops()[1..], &[1, 2, 3]);
    // 2's own update of 5 (heard directly: a shorter path to news as
    // fresh as 1 gave of it) and news of 3 at 2 over one hop (staler).
    let direct = update(5, 2, vec![stale(3, 2, 0)], vec![]);
    g.hear(&[direct], |_, _, _| {});
    assert_eq!(&g.fresh()[1..], &[5, 5, 3]);
    assert_eq!(&g.hops()[1..], &[1, 1, 3]);
    let mut h = Gossip::new(0, 4, &lossy());
    h.hear(
        &[update(
            4,
            2,
            vec![Stale {
                hops: 2,
                ..stale(3, 1, 0)
            }],
            vec![],
        )],
        |_, _, _| {},
    );
    h.hear(&[update(4, 1, vec![stale(3, 1, 0)], vec![])], |_, _, _| {});
    assert_eq!((h.fresh()[3], h.hops()[3]), (2, 2), "as fresh, shorter");
}

/// The records asked for come out once each, by origin then tick, as a
/// sorted list of every ask would give them: one tick's asks in the bit
/// masks, asks about other ticks (updates heard late) in the list beside;
/// and, limited to a span of ticks per origin, that list filtered.
#[test]
fn wanted_records_come_out_once_each_in_order() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(27);
    for case in 0..500 {
        let mut w = Wanted::new(4);
        let mut naive = vec![];
        let due0: Tick = rng.random_range(0..1000);
        for _ in 0..rng.random_range(1..8) {
            let origin: UavId = rng.random_range(0..4);
            let due = if rng.random_bool(0.8) {
                due0
            } else {
                due0 + rng.random_range(-80..80)
            };
            let gaps: u64 = if rng.random_bool(0.5) {
                rng.random()
            } else {
                0
            };
            let from = due + rng.random_range(-70..4);
            let to = from + rng.random_range(-2..70);
            w.ask(origin, due, gaps, from, to);
            naive.extend(
                (0..64)
                    .filter(|i| gaps >> i & 1 == 1)
                    .map(|i| (origin, due - i)),
            );
            naive.extend((from..=to).map(|t| (origin, t)));
        }
        naive.sort_unstable();
        naive.dedup();
        assert_eq!(w.asks(), naive, "case {case}");
        // Within bounds per origin: the same list, filtered.
        let bounds: Vec<(Tick, Tick)> = (0..4)
            .map(|_| {
                let lo = due0 + rng.random_range(-150..150);
                (lo, lo + rng.random_range(-5..200))
            })
            .collect();
        let within = |o: UavId| bounds[o as usize];
        let mut got = vec![(9, 9)];
        w.asks_within(within, &mut got);
        let kept: Vec<_> = naive
            .iter()
            .copied()
            .filter(|&(o, t)| (within(o).0..=within(o).1).contains(&t))
            .collect();
        assert_eq!(got, kept, "case {case}, within {bounds:?}");
        w.clear();
        assert!(w.asks().is_empty());
    }
}

/// On perfect links a member silent since its update of 9 (crashed) is
/// listed with its age until that age passes `2 · suspect_max + (roster −
/// 1)` = 602, then left out, and an absence no longer vouches for it
/// once its age here passes `suspect_max` = 300; where the channel can
/// cut the swarm apart (a range) it stays listed.
#[test]
fn a_long_silent_member_leaves_the_digest_where_the_channel_cannot_cut() {
    let range = CommsSpec {
        loss: surveil_world::comms::LossModel::Range { range: 0.3 },
        relay: false,
        ..CommsSpec::default()
    };
    for (comms, leaves) in [(CommsSpec::default(), true), (range, false)] {
        let mut g = Gossip::new(0, 3, &comms);
        let mut listed = vec![];
        for t in 0..700 {
            // 1 is heard every tick; 2 until its update of 9, and 1
            // lists it from then on, but for one absence at 400.
            let digest = if t > 10 && t != 400 {
                vec![stale(2, (t - 10) as u32, 0)]
            } else {
                vec![]
            };
            let mut heard = vec![update(t, 1, digest, vec![])];
            if t <= 9 {
                heard.push(update(t, 2, vec![], vec![]));
            }
            g.hear(&heard, |_, _, _| {});
            let out = g.outgoing_all(t + 1);
            listed.push(out.stale.iter().any(|e| e.uav == 2));
            g.keep_own(t + 1, Pose::default(), &[], &[]);
        }
        assert_eq!(g.fresh()[2] == 9, leaves, "the absence at 400 vouched");
        // Outgoing at `t + 1`: age `t − 9`.
        let last = listed.iter().rposition(|&l| l).unwrap();
        let expected = if leaves { 602 + 9 } else { 699 };
        assert_eq!(last, expected, "leaves {leaves}");
    }
}

/// Records are held in slots allocated as ticks reach them: with
/// `delay = 999999` (a span of two million ticks) an agent that heard 50
/// ticks holds 50 slots an origin, each record still found by its tick,
/// and a long run's rings stop at the span (the slots are reused).
#[test]
fn a_long_delay_holds_slots_for_the_ticks_heard_not_for_its_span() {
    let late = CommsSpec {
        delay: 999_999,
        suspect_after: 1_000_000,
        ..lossy()
    };
    let mut g = Gossip::new(0, 3, &late);
    for t in 0..50 {
        g.hear(&[update(t, 1, vec![], vec![])], |_, _, _| {});
        g.keep_own(t, Pose::default(), &[], &[]);
    }
    assert!(g.held.iter().all(|r| r.slots.len() <= 50));
    assert_eq!(g.held(1, 7).map(|h| h.seen.clone()), Some(vec![17]));
    assert!(g.held(2, 7).is_none());

    let mut short = Gossip::new(0, 2, &lossy());
    let len = (Gossip::span(0, surveil_world::comms::DEFAULT_WINDOW as Tick) + 1) as usize;
    for t in 0..3 * len as Tick {
        short.hear(&[update(t, 1, vec![], vec![])], |_, _, _| {});
    }
    assert_eq!(short.held[1].slots.len(), len);
    let last = 3 * len as Tick - 1;
    assert!(short.held(1, last).is_some());
    assert!(short.held(1, last - len as Tick).is_none());
}
