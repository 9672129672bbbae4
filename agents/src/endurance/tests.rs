use super::*;

/// A plan without places: the leaver leaves at its relief's launch.
fn none(_: UavId, _: Point, _: f64) -> Option<Tick> {
    None
}

fn tank() -> EnergySpec {
    EnergySpec {
        capacity: 100.0,
        per_tick: 1.0,
        reserve: 5.0,
    }
}

/// Three UAVs at speed 1, the last a spare, one base at the origin.
fn cfg() -> EnduranceConfig {
    EnduranceConfig {
        tanks: vec![tank(); 3],
        speeds: vec![1.0; 3],
        bases: vec![Point::new(0.0, 0.0)],
        airborne: 2,
        // No transit: a relief is asked for when the leaver's reserve is
        // as far off as the flight to it (no margin for the relief's
        // way to its place).
        transit: 0.0,
        hush: 0,
        delay: 0,
    }
}

fn obs(energy: f64, landed: Option<u32>, ground: Vec<(UavId, f64)>) -> EnergyObs {
    EnergyObs {
        energy,
        landed,
        free: vec![1],
        ground,
        fails_in: None,
        worn: vec![],
    }
}

fn at(x: f64) -> Pose {
    Pose {
        pos: Point::new(x, 0.0),
        heading: 0.0,
    }
}

/// What `e`, landed at base 0 at x = 0 with `energy`, decides at `now`
/// with `ground` on the ground and `peers` speaking.
fn at_base(
    e: &mut Endurance,
    now: Tick,
    energy: f64,
    ground: Vec<(UavId, f64)>,
    peers: &[(UavId, Pose)],
) -> Decision {
    e.decide(now, &obs(energy, Some(0), ground), at(0.0), peers, &none)
}

/// 10 away, 100 − 1 − 11 = 88 ≥ 5 keeps flying at 17; at 16 it leaves:
/// after one more step it could not fly the 11 ticks home and keep 5.
#[test]
fn a_uav_leaves_when_one_more_step_would_eat_into_the_reserve() {
    assert!(!must_leave(&tank(), 17.0, 10.0, 1.0));
    assert!(must_leave(&tank(), 16.9, 10.0, 1.0));
    let mut e = Endurance::new(cfg(), 0);
    let d = e.decide(50, &obs(17.0, None, vec![]), at(10.0), &[], &none);
    assert_eq!((d.land_at, d.speak), (None, true));
    let d = e.decide(51, &obs(16.0, None, vec![]), at(10.0), &[], &none);
    assert_eq!((d.land_at, d.speak), (Some(Point::new(0.0, 0.0)), false));
    assert_eq!(e.phase(), Phase::Leaving(0));
}

/// The spare launches when a peer will have to leave before the spare
/// could reach it, not before; only full, and the lower id first.
#[test]
fn a_spare_launches_ahead_of_the_uav_it_relieves() {
    let mut c = cfg();
    c.hush = 3;
    let mut e = Endurance::new(c, 2);
    assert_eq!(e.spares().collect::<Vec<_>>(), vec![2]);
    let peers = [(0, at(20.0)), (1, at(5.0))];
    // UAV 0 relaunched at 50 stays long; UAV 1 launched at 0: at 60 it
    // has 40, must leave at 5 away when 40 − k − 1 − 6 < 5: in 28 ticks;
    // the spare needs 5 to reach it.
    e.launched(0, 53);
    let ground = vec![(2, 100.0)];
    let d = at_base(&mut e, 60, 100.0, ground.clone(), &peers);
    assert!(d.land_at.is_some(), "stays on the ground: {d:?}");
    let d = at_base(&mut e, 84, 100.0, ground.clone(), &peers);
    // Launched, flying silently toward the UAV it relieves (UAV 1 at 5).
    assert_eq!(d.land_at, None, "{d:?}");
    assert_eq!(d.fly_to, Some(Point::new(5.0, 0.0)), "{d:?}");
    // Not full: it waits.
    let mut e = Endurance::new(cfg(), 2);
    e.launched(0, 50);
    let d = at_base(&mut e, 84, 99.0, vec![(2, 99.0)], &peers);
    assert!(d.land_at.is_some(), "{d:?}");
    // A lower id full on the ground takes the one launch needed.
    let mut c = cfg();
    c.tanks.push(tank());
    c.speeds.push(1.0);
    let mut e = Endurance::new(c, 3);
    e.launched(0, 50);
    let ground = vec![(2, 100.0), (3, 100.0)];
    let d = at_base(&mut e, 84, 100.0, ground, &peers);
    assert!(d.land_at.is_some(), "{d:?}");
}

/// A landed UAV relaunched at `t0` is known to peers by its launch tick:
/// forgotten when declared, so it counts as staying until heard again.
#[test]
fn a_peer_heard_again_is_known_by_its_launch() {
    let mut e = Endurance::new(cfg(), 2);
    let peers = [(0, at(20.0)), (1, at(5.0))];
    e.launched(0, 50);
    e.launched(1, 80);
    let ground = vec![(2, 100.0)];
    let d = at_base(&mut e, 84, 100.0, ground.clone(), &peers);
    assert!(
        d.land_at.is_some(),
        "1 launched at 80 is nearly full: {d:?}"
    );
    e.gone(1);
    let d = e.decide(
        84,
        &obs(100.0, Some(0), ground),
        at(0.0),
        &peers[..1],
        &none,
    );
    assert_eq!(d.land_at, None, "one of two airborne is missing: {d:?}");
}

/// The UAV a launch relieves leaves at the tick its relief takes off,
/// before its tank makes it (UAV 1 at 84 could fly 4 more ticks), so
/// that its peers lose it when they first hear the relief; UAV 0, far
/// from leaving, stays.
#[test]
fn the_relieved_uav_leaves_at_its_reliefs_launch() {
    let ground = vec![(2, 100.0)];
    for (me, pose, e0, leaves) in [(1, at(5.0), 17.0, true), (0, at(20.0), 67.0, false)] {
        let mut e = Endurance::new(cfg(), me);
        e.launched(0, 50);
        let other = if me == 1 { (0, at(20.0)) } else { (1, at(5.0)) };
        let flying = obs(e0, None, ground.clone());
        let d = e.decide(83, &flying, pose, &[other], &none);
        assert_eq!(d.land_at, None, "UAV {me} flies at 83");
        let d = e.decide(
            84,
            &obs(e0 - 1.0, None, ground.clone()),
            pose,
            &[other],
            &none,
        );
        assert!(!must_leave(&tank(), e0 - 1.0, pose.pos.x, 1.0));
        assert_eq!(d.land_at.is_some(), leaves, "UAV {me} at 84: {d:?}");
    }
}

/// With a plan whose place for the leaver a relief from the base reaches
/// in 7 ticks, the leaver flies on until then, and the relief stays
/// silent until its peers declare the leaver (`hush` ticks more), flying
/// to the place; before its first update is heard, its peers do not count
/// it (`visible`).
#[test]
fn the_leaver_stays_until_its_relief_is_in_its_place() {
    let mut c = cfg();
    c.hush = 3;
    let seven = |_: UavId, _: Point, _: f64| Some(7);
    let ground = vec![(2, 100.0)];
    let peers = [(0, at(20.0)), (1, at(5.0))];
    let mut spare = Endurance::new(c.clone(), 2);
    spare.launched(0, 53);
    assert!(!spare.visible(84));
    let d = spare.decide(
        84,
        &obs(100.0, Some(0), ground.clone()),
        at(0.0),
        &peers,
        &seven,
    );
    assert_eq!(
        (d.land_at, d.relieve, d.speak),
        (None, Some(1), false),
        "{d:?}"
    );
    for t in 85..94 {
        let d = spare.decide(t, &obs(100.0, None, vec![]), at(1.0), &peers, &seven);
        assert_eq!((d.relieve, d.speak), (Some(1), t >= 94), "tick {t}");
    }
    let d = spare.decide(94, &obs(100.0, None, vec![]), at(1.0), &peers, &seven);
    assert!(d.speak && !spare.visible(94) && spare.visible(95), "{d:?}");
    let mut leaver = Endurance::new(c, 1);
    leaver.launched(0, 53);
    let other = [(0, at(20.0))];
    leaver.decide(
        83,
        &obs(40.0, None, ground.clone()),
        at(5.0),
        &other,
        &seven,
    );
    // (Its tank as the world has it, fuller than the peers' estimate,
    // so that only the pairing can make it leave.)
    for t in 84..=91 {
        let d = leaver.decide(t, &obs(40.0, None, ground.clone()), at(5.0), &other, &seven);
        assert_eq!(d.land_at.is_some(), t == 91, "tick {t}: {d:?}");
    }
}

/// The relief is asked for twice the longest transit earlier than the
/// flight to the leaver needs (the leaver waits for its relief to be in
/// its place, which can move on): with no transit the spare launches at
/// 83 (UAV 1, launched at 0 and 5 away, must leave at 88 and the spare
/// needs 5 ticks); with a transit of 2.5 (⌈2.5⌉ = 3), 6 ticks earlier.
#[test]
fn a_relief_is_asked_for_twice_the_transit_early() {
    let first_launch = |transit: f64| {
        let mut c = cfg();
        c.transit = transit;
        let mut e = Endurance::new(c, 2);
        e.launched(0, 53);
        let peers = [(0, at(20.0)), (1, at(5.0))];
        (60..90).find(|&t| {
            at_base(&mut e, t, 100.0, vec![(2, 100.0)], &peers)
                .land_at
                .is_none()
        })
    };
    assert_eq!(first_launch(0.0), Some(83));
    assert_eq!(first_launch(2.5), Some(77));
}
