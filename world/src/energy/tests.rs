use super::*;
use crate::age_map::AgeMap;
use crate::failure::FailureKind;
use crate::geometry::Pose;
use crate::health::Wear;
use crate::messages::Command;
use crate::motion::MotionSpec;
use crate::sensor::SensingRule;
use crate::world::{World, WorldConfig};

fn tank(capacity: f64) -> EnergySpec {
    EnergySpec {
        capacity,
        per_tick: 1.0,
        reserve: 0.0,
    }
}

fn base(x: f64, slots: u32, recharge: Tick) -> BaseSpec {
    BaseSpec {
        at: vec![x, 0.5],
        slots,
        recharge,
    }
}

/// A 10 × 1 row of unit cells, one cell per tick, UAVs starting at the
/// cells `at`, the last `spares` on the ground.
fn world(at: &[u32], capacity: f64, bases: Vec<BaseSpec>, spares: u32) -> World {
    worn_world(at, capacity, bases, spares, vec![])
}

/// [`world`] with each UAV's wear.
fn worn_world(
    at: &[u32],
    capacity: f64,
    bases: Vec<BaseSpec>,
    spares: u32,
    wear: Vec<Option<Wear>>,
) -> World {
    let grid = Grid::new(10, 1, 1.0);
    let cfg = WorldConfig {
        grid,
        r_sensor: 0.5,
        speed: 1.0,
        sensing: SensingRule::Tick,
        motion: MotionSpec::Kinematic,
        ticks: 1000,
        fleet: vec![],
        priorities: None,
        energy: Some(EnergyConfig {
            uavs: vec![tank(capacity); at.len()],
            bases,
            spares,
            wear,
        }),
    };
    let starts: Vec<Pose> = at
        .iter()
        .map(|&c| Pose {
            pos: grid.centre(c),
            heading: 0.0,
        })
        .collect();
    World::new(cfg, &starts, AgeMap::for_grid(&grid))
}

fn go(w: &mut World, uav: u32, x: f64, land: bool) -> Command {
    Command {
        t: w.now(),
        uav,
        target: Point::new(x, 0.5),
        plan_hash: 0,
        land,
    }
}

/// Hovering uses a tick's energy each tick: a 5-tick tank runs dry on
/// the fifth, the UAV is out of the run and the energy-out is recorded
/// once, with the tick it ran dry.
#[test]
fn a_uav_that_runs_dry_in_the_air_is_an_energy_out() {
    let mut w = world(&[3], 5.0, vec![base(0.5, 1, 10)], 0);
    for k in 0..4 {
        let c = go(&mut w, 0, 3.5, false);
        w.step(&[c]);
        assert_eq!(w.power().unwrap().energy(0), 4.0 - k as f64);
        assert!(w.is_alive(0));
    }
    let c = go(&mut w, 0, 3.5, false);
    w.step(&[c]);
    assert!(!w.is_alive(0));
    assert_eq!(w.take_losses(), vec![(0, FailureKind::EnergyOut)]);
    assert_eq!(w.take_losses(), vec![]);
    assert_eq!(w.endurance().unwrap().energy_outs, vec![(0, 5)]);
}

/// A UAV that commands a base with `land` lands when it reaches it,
/// charges `capacity / recharge` a tick seeing nothing, and takes off
/// from the base when it commands anything else.
#[test]
fn landing_charges_and_take_off_leaves_from_the_base() {
    let mut w = world(&[3], 10.0, vec![base(0.5, 1, 20)], 0);
    for _ in 0..3 {
        let c = go(&mut w, 0, 0.5, true);
        w.step(&[c]);
    }
    let p = w.power().unwrap();
    assert_eq!(p.landed(0), Some(0));
    assert_eq!(p.energy(0), 7.0);
    assert_eq!(p.observe(0).free, vec![0]);
    for _ in 0..4 {
        let c = go(&mut w, 0, 0.5, true);
        w.step(&[c]);
        assert!(w.tick_message(0).seen.is_empty());
    }
    // 4 ticks at 10 / 20 a tick.
    assert_eq!(w.power().unwrap().energy(0), 9.0);
    let c = go(&mut w, 0, 9.5, false);
    w.step(&[c]);
    let p = w.power().unwrap();
    assert_eq!(p.landed(0), None);
    assert_eq!(p.energy(0), 8.0);
    assert_eq!(w.pose(0).pos, Point::new(1.5, 0.5));
    let rec = w.endurance().unwrap();
    assert_eq!(rec.landings, vec![1]);
    assert_eq!(rec.airborne, vec![4]);
}

/// A base holds `slots` UAVs: a second one asking to land at a full base
/// keeps flying (and using energy) until a slot is free.
#[test]
fn a_full_base_leaves_the_next_uav_in_the_air() {
    let mut w = world(&[0, 1], 50.0, vec![base(0.5, 1, 10)], 0);
    for _ in 0..2 {
        let a = go(&mut w, 0, 0.5, true);
        let b = go(&mut w, 1, 0.5, true);
        w.step(&[a, b]);
    }
    let p = w.power().unwrap();
    assert_eq!((p.landed(0), p.landed(1)), (Some(0), None));
    let e = p.energy(1);
    let a = go(&mut w, 0, 5.5, false);
    let b = go(&mut w, 1, 0.5, true);
    w.step(&[a, b]);
    let p = w.power().unwrap();
    assert_eq!((p.landed(0), p.landed(1)), (None, Some(0)));
    assert_eq!(p.energy(1), e - 1.0);
}

/// Spares start on the ground at the bases (slots filled in base order),
/// full, and their start cells are not seen at tick 0.
#[test]
fn spares_start_landed_and_see_nothing() {
    let w = world(
        &[2, 5, 7],
        10.0,
        vec![base(0.5, 1, 10), base(9.5, 2, 10)],
        2,
    );
    let p = w.power().unwrap();
    assert_eq!(
        (p.landed(0), p.landed(1), p.landed(2)),
        (None, Some(0), Some(1))
    );
    assert_eq!(w.pose(1).pos, Point::new(0.5, 0.5));
    assert_eq!(w.pose(2).pos, Point::new(9.5, 0.5));
    assert!(w.tick_message(1).seen.is_empty());
    assert_eq!(w.tick_message(0).seen, vec![2]);
    assert_eq!(w.truth().last_seen(5), w.truth().last_seen(4));
    assert_eq!(p.observe(0).free, vec![0, 1]);
}

#[test]
fn every_field_is_checked() {
    let bad = |s: EnergySpec| s.check().unwrap_err().field;
    assert_eq!(bad(tank(-1.0)), "capacity");
    assert_eq!(
        bad(EnergySpec {
            per_tick: 0.0,
            ..tank(5.0)
        }),
        "per_tick"
    );
    assert_eq!(
        bad(EnergySpec {
            per_tick: 6.0,
            ..tank(5.0)
        }),
        "per_tick"
    );
    assert_eq!(
        bad(EnergySpec {
            reserve: 5.0,
            ..tank(5.0)
        }),
        "reserve"
    );
    assert_eq!(
        bad(EnergySpec {
            reserve: -0.1,
            ..tank(5.0)
        }),
        "reserve"
    );
    assert!(tank(5.0).check().is_ok());
    let grid = Grid::new(10, 1, 1.0);
    let e = base(10.5, 1, 5).check(&grid).unwrap_err();
    assert_eq!((e.field.as_str(), e.value.as_str()), ("at", "10.5"));
    assert_eq!(base(1.0, 0, 5).check(&grid).unwrap_err().field, "slots");
    assert_eq!(base(1.0, 1, 0).check(&grid).unwrap_err().field, "recharge");
    let three = BaseSpec {
        at: vec![1.0, 0.5, 2.0],
        ..base(1.0, 1, 5)
    };
    assert_eq!(three.check(&grid).unwrap_err().field, "at");
    assert!(base(10.0, 1, 5).check(&grid).is_ok());
    let cfg = |bases: Vec<BaseSpec>, spares| EnergyConfig {
        uavs: vec![tank(5.0); 4],
        bases,
        spares,
        wear: vec![],
    };
    // Without spares all start full and come home together: one slot
    // each.
    let e = cfg(vec![base(1.0, 3, 5)], 0).check().unwrap_err();
    assert_eq!((e.field.as_str(), e.value.as_str()), ("uav.count", "4"));
    assert!(e.allowed.contains("3 slots without spares"), "{e}");
    assert!(cfg(vec![base(1.0, 4, 5)], 0).check().is_ok());
    assert_eq!(cfg(vec![], 0).check().unwrap_err().field, "bases");
    assert_eq!(
        cfg(vec![base(1.0, 3, 5)], 4).check().unwrap_err().field,
        "uav.spares"
    );
    let e = cfg(vec![base(1.0, 1, 5)], 2).check().unwrap_err();
    assert!(e.allowed.contains("1 slots"), "{e}");
    assert!(cfg(vec![base(1.0, 3, 5)], 3).check().is_ok());
}

fn wears(shows: Tick, fails_after: Tick) -> Option<Wear> {
    Some(Wear { shows, fails_after })
}

/// A UAV's wear shows after `shows` ticks of flight: from then on it and
/// every UAV hear how many ticks it has left, and its worn part fails
/// `fails_after` ticks later, a loss in the air of kind `worn`.
#[test]
fn a_worn_uav_still_flying_when_its_part_fails_is_lost() {
    let mut w = worn_world(
        &[3, 5],
        50.0,
        vec![base(0.5, 2, 10)],
        0,
        vec![wears(2, 3), None],
    );
    let mut left = vec![];
    for _ in 0..5 {
        let p = w.power().unwrap();
        left.push((p.observe(0).fails_in, p.observe(1).worn.clone()));
        assert!(w.is_alive(0));
        let (a, b) = (go(&mut w, 0, 3.5, false), go(&mut w, 1, 5.5, false));
        w.step(&[a, b]);
    }
    let none = (None, vec![]);
    assert_eq!(
        left,
        vec![
            none.clone(),
            none,
            (Some(3), vec![(0, 3)]),
            (Some(2), vec![(0, 2)]),
            (Some(1), vec![(0, 1)])
        ]
    );
    assert!(!w.is_alive(0) && w.is_alive(1));
    assert_eq!(w.take_losses(), vec![(0, FailureKind::Worn)]);
    let rec = w.endurance().unwrap();
    assert_eq!((rec.worn_outs, rec.energy_outs), (vec![(0, 5)], vec![]));
    assert_eq!(w.power().unwrap().observe(1).worn, vec![]);
}

/// A worn UAV that lands is retired: it stays on the ground whatever it
/// commands, frees its slot and leaves the roll call; a UAV whose wear
/// has not shown lands and takes off as ever.
#[test]
fn a_worn_uav_that_lands_is_retired_for_good() {
    let mut w = worn_world(
        &[1, 2],
        50.0,
        vec![base(0.5, 1, 10)],
        0,
        vec![wears(1, 10), wears(40, 1)],
    );
    for _ in 0..2 {
        let c = go(&mut w, 0, 0.5, true);
        w.step(&[c]);
    }
    let p = w.power().unwrap();
    assert_eq!(p.landed(0), Some(0));
    assert!(p.retired(0));
    let o = p.observe(1);
    assert_eq!((o.free, o.ground, o.worn), (vec![1], vec![], vec![]));
    assert_eq!(p.observe(0).fails_in, None);
    for _ in 0..3 {
        let (a, b) = (go(&mut w, 0, 9.5, false), go(&mut w, 1, 0.5, true));
        w.step(&[a, b]);
    }
    let p = w.power().unwrap();
    assert_eq!((p.landed(0), p.landed(1)), (Some(0), Some(0)));
    assert!(!p.retired(1));
    assert_eq!(w.pose(0).pos, Point::new(0.5, 0.5));
    assert!(w.tick_message(0).seen.is_empty());
    let rec = w.endurance().unwrap();
    assert_eq!((rec.retired, rec.landings), (vec![(0, 1)], vec![1, 1]));
    let b = go(&mut w, 1, 9.5, false);
    w.step(&[b]);
    assert_eq!(w.power().unwrap().landed(1), None);
}

/// Each departure (an airborne UAV's first tick commanding a landing) is
/// recorded with the worst max age from its tick to the next departure's
/// (the last one: to the run's end); commanding a landing on and on, or
/// on the ground, is no new departure.
#[test]
fn each_departure_carries_the_worst_age_until_the_next() {
    let mut w = world(&[2, 8], 50.0, vec![base(0.5, 2, 10)], 0);
    for t in 0..12 {
        let a = go(&mut w, 0, 0.5, t >= 3);
        let b = go(&mut w, 1, if t >= 7 { 0.5 } else { 8.5 }, t >= 7);
        w.step(&[a, b]);
    }
    let m = &w.series().max_age;
    let worst = |from: usize, to: usize| *m[from - 1..to - 1].iter().max().unwrap();
    let rec = w.endurance().unwrap();
    assert_eq!(
        rec.handovers,
        vec![(0, 3, worst(3, 7)), (1, 7, worst(7, 13))]
    );
    assert!(worst(7, 13) > worst(3, 7), "ages grow once both leave");
    // One line in JSON, and back.
    let json = serde_json::to_string(&rec).unwrap();
    let line = format!("\"handovers\":\"0@3:{} 1@7:{}\"", worst(3, 7), worst(7, 13));
    assert!(json.contains(&line), "{json}");
    let back: EnduranceRecord = serde_json::from_str(&json).unwrap();
    assert_eq!(back, rec);
    let bad = json.replace("0@3:", "0-3:");
    let e = serde_json::from_str::<EnduranceRecord>(&bad).unwrap_err();
    assert!(e.to_string().contains("hand-over `0-3:"), "{e}");
}
