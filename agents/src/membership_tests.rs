use super::*;
use surveil_world::comms::{LossModel, Partition};

/// Every member's news heard from itself (one hop), in a roster of 3.
const ONE_HOP: [u8; 3] = [1; 3];

fn comms(detector: Detector) -> CommsSpec {
    CommsSpec {
        detector,
        ..CommsSpec::default()
    }
}

/// UAV 0 of 3 hears 1 and 2 every tick until 2 falls silent after
/// its update heard at 40; `suspect_after = 10`.
#[test]
fn a_silent_peer_is_declared_exactly_suspect_after_ticks_later_and_rejoins() {
    for detector in [Detector::Timeout, Detector::Gossip] {
        let mut m = Membership::new(0, 3, &comms(detector));
        let mut fresh = vec![-1; 3];
        let mut declared_at = None;
        for now in 1..=60 {
            m.begin();
            m.heard(1, now);
            fresh[1] = now - 1;
            if now <= 40 || now == 55 {
                m.heard(2, now);
                fresh[2] = now - 1;
            }
            let c = m.settle(now, &fresh, &ONE_HOP).clone();
            if now == 1 {
                assert_eq!(c.first_heard, vec![1, 2], "{detector:?}");
            }
            if c.declared == vec![2] {
                declared_at = Some(now);
            }
            assert!(m.is_alive(1) && m.is_alive(0));
            match now {
                50..55 => assert!(!m.is_alive(2), "{detector:?}, tick {now}"),
                55 => assert_eq!(c.rejoined, vec![2], "{detector:?}"),
                _ => {}
            }
        }
        assert_eq!(
            declared_at,
            Some(50),
            "{detector:?}: last heard at 40, plus 10"
        );
        // Heard at 55, silent again: declared at 65 (or later, adapting),
        // past this run.
        assert!(m.is_alive(2));
    }
}

/// A peer never heard is declared after `suspect_after` by the timeout
/// detector; by gossip one tick later in a roster of three, where the
/// gossip starts a member not heard yet at two hops (it might be a chain
/// away, its first news a tick late).
#[test]
fn a_never_heard_peer_is_declared_at_suspect_after() {
    for (detector, at) in [(Detector::Timeout, 4), (Detector::Gossip, 5)] {
        let c = CommsSpec {
            suspect_after: 4,
            ..comms(detector)
        };
        // UAV 1 of 3 hears 2 every tick, never 0.
        let mut m = Membership::new(1, 3, &c);
        let mut fresh = vec![-1; 3];
        let hops = [2, 0, 1];
        for now in 1..=at {
            m.begin();
            m.heard(2, now);
            fresh[2] = now - 1;
            let declared = m.settle(now, &fresh, &hops).declared.clone();
            let expected = if now == at { vec![0] } else { vec![] };
            assert_eq!(declared, expected, "{detector:?} at {now}");
        }
        assert!(!m.is_alive(0) && m.is_alive(1));
    }
}

/// Peer 2's own link to UAV 0 is dead from tick 10 on, but peer 1 hears
/// it and says so (the freshness moves on): the gossip detector never
/// declares it; the timeout detector does, ten ticks later.
#[test]
fn a_peer_heard_by_others_is_not_declared_by_gossip() {
    for (detector, wrongly) in [(Detector::Gossip, false), (Detector::Timeout, true)] {
        let mut m = Membership::new(0, 3, &comms(detector));
        let mut fresh = vec![-1; 3];
        let mut declared = false;
        for now in 1..200 {
            m.begin();
            m.heard(1, now);
            fresh[1] = now - 1;
            if now < 10 {
                m.heard(2, now);
            }
            // Through peer 1's digest: one tick older.
            fresh[2] = now - 2;
            declared |= !m.settle(now, &fresh, &ONE_HOP).declared.is_empty();
        }
        assert_eq!(declared, wrongly, "{detector:?}");
    }
}

/// Peers 1 and 2 of UAV 0's three are heard until tick 40 and fall
/// silent together (both crashed at 40), or only peer 2 does; every
/// `(channel, first declaration)`.
fn declared_after_silence(c: &CommsSpec, both: bool) -> Option<Tick> {
    let mut m = Membership::new(0, 3, c);
    let mut fresh = vec![-1; 3];
    for now in 1..400 {
        m.begin();
        for (p, f) in fresh.iter_mut().enumerate().skip(1) {
            if now <= 40 || (p == 1 && !both) {
                *f = now - 1;
            }
        }
        if !m.settle(now, &fresh, &ONE_HOP).declared.is_empty() {
            return Some(now);
        }
    }
    None
}

fn channel(loss: LossModel, partitions: Vec<Partition>) -> CommsSpec {
    CommsSpec {
        loss,
        partitions,
        suspect_max: Some(60),
        ..comms(Detector::Gossip)
    }
}

/// A survivor whose every peer fell silent at once declares them at
/// `suspect_after` where its channel could hardly have silenced them
/// (perfect links, 30 % independent loss: 0.3²⁰ for ten ticks of two
/// peers), later under bursts (ten ticks of two bursty links are still
/// likely, 25 are not), as an agent in touch does; where the channel can
/// cut it off (a range, a partition) it waits `suspect_max`, since it
/// cannot tell that from its peers' crash.
#[test]
fn an_agent_that_hears_nobody_declares_by_what_its_channel_can_do() {
    let none = LossModel::None {};
    let iid = LossModel::Iid { rate: 0.3 };
    let burst = LossModel::Burst {
        p_enter: 0.05,
        p_exit: 0.2,
        rate_bad: 1.0,
        rate_good: 0.0,
    };
    let range = LossModel::Range { range: 0.3 };
    let cut = vec![Partition {
        from: 1000,
        to: 2000,
        groups: vec![vec![1, 2]],
    }];
    for (loss, cuts, at) in [
        (none.clone(), vec![], 50),
        (iid, vec![], 50),
        (burst, vec![], 40 + 25),
        (range, vec![], 100),
        (none, cut, 100),
    ] {
        let c = channel(loss.clone(), cuts.clone());
        let what = format!("{loss:?}, {} partitions", cuts.len());
        assert_eq!(declared_after_silence(&c, true), Some(at), "{what}");
        // One peer still heard: in touch, whatever the channel.
        assert_eq!(declared_after_silence(&c, false), Some(50), "{what}");
    }
}

/// An agent cut off alone from tick 1 (it hears nobody, ever) declares
/// nobody before `suspect_max` where the channel can cut it off; on
/// perfect links the same silence is its peers' and is declared at 10.
#[test]
fn an_agent_cut_off_alone_declares_nobody_before_suspect_max() {
    let cut = vec![Partition {
        from: 0,
        to: 500,
        groups: vec![vec![0], vec![1, 2]],
    }];
    for (c, at) in [
        (channel(LossModel::None {}, cut), 60),
        (channel(LossModel::None {}, vec![]), 10),
    ] {
        let mut m = Membership::new(0, 3, &c);
        let fresh = vec![-1; 3];
        let mut first = None;
        for now in 1..100 {
            m.begin();
            let d = &m.settle(now, &fresh, &ONE_HOP).declared;
            if !d.is_empty() && first.is_none() {
                first = Some(now);
                assert_eq!(d, &vec![1, 2]);
            }
        }
        assert_eq!(first, Some(at), "{:?}", c.partitions);
    }
}

/// A peer whose silence reached an age of 29 ticks before it was refuted
/// gets a window of `adapt × 29 = 58` ticks for a while; without
/// adapting, 10.
#[test]
fn a_refuted_silence_widens_that_peers_window() {
    for (adapt, at) in [(2.0, 58), (0.0, 10)] {
        let c = CommsSpec {
            adapt,
            suspect_max: Some(100),
            ..comms(Detector::Gossip)
        };
        let mut m = Membership::new(0, 3, &c);
        let mut fresh = vec![-1; 3];
        let mut declared = vec![];
        for now in 1..300 {
            m.begin();
            fresh[1] = now - 1;
            // Peer 2: heard until 100, silent 100..130 (refuted after 30
            // ticks), heard again, silent for good from 200.
            if now <= 100 || (130..=200).contains(&now) {
                fresh[2] = now - 1;
            }
            if m.settle(now, &fresh, &ONE_HOP).declared.contains(&2) {
                declared.push(now);
            }
        }
        let last = *declared.last().unwrap();
        assert_eq!(last, 200 + at, "adapt {adapt}: {declared:?}");
    }
}

/// The widened window is remembered for `ADAPT_MEMORY_FACTOR ×
/// suspect_max` ticks after the refutation, then forgotten: a silence
/// from 200 is declared after the widened 58 ticks, one from 1000 (870
/// ticks after the refutation at 130, past the 800 of memory) after the
/// plain 10.
#[test]
fn a_widened_window_is_forgotten_after_its_memory() {
    let c = CommsSpec {
        adapt: 2.0,
        suspect_max: Some(100),
        ..comms(Detector::Gossip)
    };
    assert_eq!(ADAPT_MEMORY_FACTOR * 100, 800);
    for (silent_from, at) in [(200, 58), (1000, 10)] {
        let mut m = Membership::new(0, 3, &c);
        let mut fresh = vec![-1; 3];
        let mut declared = vec![];
        for now in 1..1200 {
            m.begin();
            fresh[1] = now - 1;
            if now <= 100 || (130..=silent_from).contains(&now) {
                fresh[2] = now - 1;
            }
            if m.settle(now, &fresh, &ONE_HOP).declared.contains(&2) {
                declared.push(now);
            }
        }
        assert_eq!(
            declared.last().copied(),
            Some(silent_from + at),
            "silent from {silent_from}: {declared:?}"
        );
    }
}

/// A peer heard within half the window, rounded up, shows the agent it is
/// in touch with the swarm: 5 ticks for `suspect_after = 10`, 3 for 5.
#[test]
fn in_touch_is_half_the_window_rounded_up() {
    for (after, touch) in [(10, 5), (5, 3)] {
        let c = CommsSpec {
            suspect_after: after,
            ..comms(Detector::Gossip)
        };
        assert_eq!(Membership::new(0, 3, &c).in_touch_age(), touch);
    }
}

/// Peer 2 is heard only over a chain of `h` hops, each `1 + delay` ticks
/// late, so its freshest news is `(h − 1)(1 + delay)` ticks staler than a
/// neighbour's: with the hops counted it is neither declared nor taken
/// back, however long the chain; after it crashes at 100 (its last update
/// of 99) it is declared `suspect_after` ticks after that news could have
/// arrived. Counted as one hop (the old rule), a chain whose staleness
/// reaches `suspect_after` is declared while it is alive.
#[test]
fn a_peer_heard_over_a_chain_is_neither_declared_nor_flapping() {
    for delay in [0, 2] {
        let c = CommsSpec {
            delay,
            ..comms(Detector::Gossip)
        };
        let hop = 1 + delay as Tick;
        for h in [1, 2, 5, 12] {
            for counted in [true, false] {
                let mut m = Membership::new(0, 3, &c);
                let mut fresh = vec![-1 - delay as Tick; 3];
                let hops = [0, 1, if counted { h as u8 } else { 1 }];
                let mut changes = vec![];
                for now in 1..400 {
                    m.begin();
                    fresh[1] = now - hop;
                    let sent = now - h * hop;
                    if (0..100).contains(&sent) {
                        fresh[2] = sent;
                    }
                    let ch = m.settle(now, &fresh, &hops);
                    if ch.declared.contains(&2) || ch.rejoined.contains(&2) {
                        changes.push(now);
                    }
                }
                let crash = 99 + h * hop + c.suspect_after as Tick;
                let what = format!("delay {delay}, {h} hops, counted {counted}");
                if counted || h == 1 {
                    assert_eq!(changes, vec![crash], "{what}");
                } else if (h - 1) * hop >= c.suspect_after as Tick {
                    assert!(changes[0] < 100, "{what}: {changes:?}");
                }
            }
        }
    }
}

/// The sliding maximum of refuted silences equals the longest of every
/// silence kept for the memory's span, as first written (a list, expired
/// by `retain`, its maximum taken at each read).
#[test]
fn the_longest_refuted_silence_is_the_maximum_of_those_remembered() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
    for case in 0..200 {
        let memory: Tick = rng.random_range(1..60);
        let (mut fast, mut list) = (super::Refuted::default(), Vec::<(Tick, Tick)>::new());
        for now in 0..400 {
            if rng.random_bool(0.3) {
                let length = rng.random_range(0..50);
                fast.push(now, length);
                list.push((now, length));
            }
            fast.expire(now, memory);
            list.retain(|&(end, _)| now - end < memory);
            let naive = list.iter().map(|&(_, s)| s).max().unwrap_or(0);
            assert_eq!(fast.longest(), naive, "case {case}, tick {now}");
        }
    }
}
