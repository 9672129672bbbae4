use super::*;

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
            let c = m.settle(now, &fresh).clone();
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

#[test]
fn a_never_heard_peer_is_declared_at_suspect_after() {
    for detector in [Detector::Timeout, Detector::Gossip] {
        let c = CommsSpec {
            suspect_after: 4,
            ..comms(detector)
        };
        // UAV 1 of 3 hears 2 every tick, never 0.
        let mut m = Membership::new(1, 3, &c);
        let mut fresh = vec![-1; 3];
        for now in 1..4 {
            m.begin();
            m.heard(2, now);
            fresh[2] = now - 1;
            assert!(m.settle(now, &fresh).declared.is_empty(), "{detector:?}");
        }
        m.begin();
        m.heard(2, 4);
        fresh[2] = 3;
        assert_eq!(m.settle(4, &fresh).declared, vec![0], "{detector:?}");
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
            declared |= !m.settle(now, &fresh).declared.is_empty();
        }
        assert_eq!(declared, wrongly, "{detector:?}");
    }
}

/// An agent that hears nobody (in touch with no one) waits
/// `suspect_max` before it declares anyone; one still in touch with a
/// peer declares the others at `suspect_after`.
#[test]
fn an_agent_that_hears_nobody_waits_suspect_max() {
    let c = CommsSpec {
        suspect_max: Some(60),
        ..comms(Detector::Gossip)
    };
    for (touch, at) in [(false, 60), (true, 10)] {
        let mut m = Membership::new(0, 3, &c);
        let mut fresh = vec![-1; 3];
        let mut first = None;
        for now in 1..100 {
            m.begin();
            if touch {
                m.heard(1, now);
                fresh[1] = now - 1;
            }
            let d = &m.settle(now, &fresh).declared;
            if d.contains(&2) && first.is_none() {
                first = Some(now);
            }
        }
        assert_eq!(first, Some(at), "in touch: {touch}");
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
            if m.settle(now, &fresh).declared.contains(&2) {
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
            if m.settle(now, &fresh).declared.contains(&2) {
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
