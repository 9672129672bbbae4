//! MRP's decisions in the paper's two-cell cases, and its pruned search against the plain scan.
use super::*;
use crate::agent::{Agent, AgentConfig};
use crate::distance::euclidean::Euclidean;
use surveil_world::messages::{PeerUpdate, UavId};
use surveil_world::rng::{Purpose, stream, uniform};
use surveil_world::{AgeMap, Grid, Pose, World, WorldConfig};

const V: f64 = 0.1;

fn pose(x: f64) -> Pose {
    Pose {
        pos: Point::new(x, 0.5),
        heading: 0.0,
    }
}

/// UAV 1's choice in the 1-D, two-cell world of Fig. 10 (cells 1 unit
/// apart, centres at x = 0.5 and 1.5): `true` for the left cell.
fn mrp_goes_left(w: MrpWeights, x1: f64, x2: f64, t1: f64, t2: f64) -> bool {
    let grid = Grid::new(2, 1, 1.0);
    let now = 1000;
    let map = AgeMap::from_last_seen(vec![now - t1 as i64, now - t2 as i64]);
    let peers = [(1 as UavId, pose(0.5 + x2))];
    let ctx = Context {
        grid: &grid,
        map: &map,
        now,
        me: 0,
        pose: pose(0.5 + x1),
        peers: &peers,
        speed: V,
        r_sensor: 0.5,
        sensing: Default::default(),
        membership_changed: false,
        pose_as_heard: None,
        heard: None,
    };
    MrpPolicy::new(w, Box::new(Euclidean)).best(&ctx).cell == 0
}

/// Fig. 10: UAV 2 (right of cell 2) will take cell 2; UAV 1 should go
/// left iff `T2 + (x2 − 1)/V ≤ T1 + (2 − x1)/V`. With `x2 − x1 = 1`
/// the paper's rearrangement is exact and the MRP with the analytic
/// weights must make the optimal choice every time.
#[test]
fn fig10_two_uavs_two_cells_choice_is_optimal() {
    let mut rng = stream(1, 0, 0, Purpose::Policy);
    let (mut agree, mut agree_neg, mut total) = (0, 0, 0);
    for _ in 0..500 {
        let x1 = uniform(&mut rng, 0.05, 0.95);
        let x2 = x1 + 1.0;
        let t1 = uniform(&mut rng, 40.0, 80.0).round();
        let t2 = uniform(&mut rng, 40.0, 80.0).round();
        let lhs = t2 + (x2 - 1.0) / V;
        let rhs = t1 + (2.0 - x1) / V;
        if (lhs - rhs).abs() < 1e-6 {
            continue; // a tie: either choice is optimal
        }
        let optimal_left = lhs <= rhs;
        total += 1;
        agree +=
            (mrp_goes_left(MrpWeights::analytic(V), x1, x2, t1, t2) == optimal_left) as u32;
        let neg = MrpWeights {
            w0: -1.0 / V,
            w1: -1.0 / V,
        };
        agree_neg += (mrp_goes_left(neg, x1, x2, t1, t2) == optimal_left) as u32;
    }
    assert!(total > 400);
    assert_eq!(agree, total);
    assert!(
        agree_neg < total,
        "the other sign should be distinguishable"
    );
}

/// Runs two MRP agents over the two cells of Fig. 9 and returns, per
/// tick of the last 20, the cell each UAV is over.
fn fig9_run(w: MrpWeights) -> Vec<(u32, u32)> {
    let grid = Grid::new(2, 1, 1.0);
    let cfg = WorldConfig {
        grid,
        r_sensor: 0.5,
        speed: V,
        sensing: Default::default(),
        motion: Default::default(),
        ticks: 80,
        fleet: vec![],
        priorities: None,
        energy: None,
    };
    // UAV 0 nearer cell 0, UAV 1 nearer cell 1.
    let starts = [pose(0.8), pose(1.3)];
    let mut world = World::new(cfg, &starts, AgeMap::for_grid(&grid));
    let spec = crate::PolicySpec::new(crate::policy::MrpSpec {
        w0: Some(w.w0),
        w1: Some(w.w1),
        per_uav: vec![],
        units: Default::default(),
        spread: None,
        distance: Default::default(),
        search: Default::default(),
    });
    let mut agents: Vec<Agent> = (0..2)
        .map(|uav| {
            Agent::new(AgentConfig {
                uav,
                roster: 2,
                comms: Default::default(),
                fleet: None,
                priorities: None,
                endurance: None,
                grid,
                r_sensor: 0.5,
                sensing: Default::default(),
                speed: V,
                policy: spec.clone(),
                initial: AgeMap::for_grid(&grid),
                seed: 1,
                trial: 0,
            })
        })
        .collect();
    let mut inbox = vec![];
    let mut over = vec![];
    while !world.finished() {
        let mut out = vec![];
        let mut cmds = vec![];
        for tick in world.tick_messages() {
            let a = &mut agents[tick.uav as usize];
            for u in &inbox {
                a.receive(PeerUpdate::clone(u));
            }
            let (u, c) = a.on_tick(&tick);
            out.extend(u);
            cmds.push(c.command);
        }
        world.step(&cmds);
        inbox = out;
        if world.now() > 60 {
            over.push((
                grid.cell_at(world.pose(0).pos),
                grid.cell_at(world.pose(1).pos),
            ));
        }
    }
    over
}

/// Fig. 9: the best policy is for each UAV to fly to its nearest cell
/// and stay there.
#[test]
fn fig9_each_uav_holds_its_nearest_cell() {
    let over = fig9_run(MrpWeights::analytic(V));
    assert!(over.iter().all(|&o| o == (0, 1)), "{over:?}");
    let neg = fig9_run(MrpWeights {
        w0: -1.0 / V,
        w1: -1.0 / V,
    });
    assert!(neg.iter().any(|&o| o != (0, 1)));
}

/// The cell UAV 0 flies to at each tick of 0..40 on the 2×1 grid of
/// Fig. 10, sitting between the cells and seeing cell 0 every tick,
/// while peer 1 sits on cell 1 and reports it until it falls silent
/// after its update of tick 19. `w1` is so large that a peer on cell
/// 1 keeps UAV 0 on cell 0 for a hundred ticks.
fn targets_with_a_silent_peer(suspect_after: u32) -> Vec<u32> {
    let grid = Grid::new(2, 1, 1.0);
    let spec = crate::PolicySpec::new(crate::policy::MrpSpec {
        w0: Some(-10.0),
        w1: Some(100.0),
        per_uav: vec![],
        units: Default::default(),
        spread: None,
        distance: Default::default(),
        search: Default::default(),
    });
    let mut a = Agent::new(AgentConfig {
        uav: 0,
        roster: 2,
        comms: surveil_world::comms::CommsSpec {
            suspect_after,
            ..Default::default()
        },
        grid,
        r_sensor: 0.5,
        sensing: Default::default(),
        speed: V,
        policy: spec,
        initial: AgeMap::for_grid(&grid),
        seed: 1,
        trial: 0,
        fleet: None,
        priorities: None,
        endurance: None,
    });
    (0..40)
        .map(|t| {
            if (1..=20).contains(&t) {
                a.receive(PeerUpdate {
                    t: t - 1,
                    from: 1,
                    pose: pose(1.5),
                    seen: vec![1],
                    passed: vec![],
                    plan_hash: 0,
                    view: Default::default(),
                    full_view: None,
                    gossip: Default::default(),
                });
            }
            let tick = surveil_world::messages::TickMsg {
                t,
                uav: 0,
                pose: pose(1.0),
                seen: vec![0],
                passed: vec![],
                last: false,
                energy: None,
            };
            grid.cell_at(a.on_tick(&tick).1.command.target)
        })
        .collect()
}

/// The peer last heard at 20 is declared at 30 and leaves the
/// nearest-peer term then: UAV 0 goes for cell 1 at once. Without
/// detection (switched off by a silence longer than the run) it
/// still believes the peer holds cell 1.
#[test]
fn a_declared_peer_leaves_the_peer_term_at_the_tick_it_is_declared() {
    let with = targets_with_a_silent_peer(10);
    assert!(with[1..30].iter().all(|&c| c == 0), "{with:?}");
    assert!(with[30..].iter().all(|&c| c == 1), "{with:?}");
    let without = targets_with_a_silent_peer(1_000_000);
    assert!(without[1..].iter().all(|&c| c == 0), "{without:?}");
}

/// The pairs rule (spec module doc): UAV `i` flies `per_uav[i mod n]`,
/// for any `n`, so one pair for 2 UAVs and 5 pairs for 2 are both
/// accepted and mean what the rule says; a shared pair beside the list
/// is refused.
#[test]
fn uav_i_flies_pair_i_mod_n_for_any_number_of_pairs() {
    let pair = |k: f64| MrpWeights { w0: -k, w1: k };
    let spec = |per_uav: Vec<MrpWeights>| MrpSpec {
        per_uav,
        ..Default::default()
    };
    let one = spec(vec![pair(1.0)]);
    let five = spec((1..=5).map(|k| pair(k as f64)).collect());
    for s in [&one, &five] {
        assert_eq!(crate::PolicyDef::check(s), Ok(()));
        assert_eq!(crate::PolicyDef::check_for(s, 2), Ok(()));
        assert_eq!(crate::PolicyDef::check_tuned(s, 2), Ok(()));
    }
    assert_eq!(one.weights_of(1, 1.0), pair(1.0));
    assert_eq!(five.weights_of(1, 1.0), pair(2.0));
    // Seven UAVs on five pairs: UAVs 5 and 6 take pairs 0 and 1.
    assert_eq!(five.weights_of(5, 1.0), pair(1.0));
    assert_eq!(five.weights_of(6, 1.0), pair(2.0));
    let both = MrpSpec {
        w0: Some(-3.0),
        ..one.clone()
    };
    let e = crate::PolicyDef::check(&both).unwrap_err();
    assert_eq!(e.field, "w0");
}

/// Scaled weights are multiplied by `B/s`; weights without units are
/// ticks per unit distance as written; the default is [`spec::DEFAULT`]
/// in scaled units.
#[test]
fn scaled_units_multiply_by_the_bound_over_the_spacing() {
    let legacy = MrpSpec {
        w0: Some(-2.0),
        w1: Some(3.0),
        ..Default::default()
    };
    let scaled = MrpSpec {
        units: spec::WeightUnits::Scaled,
        ..legacy.clone()
    };
    assert_eq!(legacy.weights_of(0, 50.0), MrpWeights { w0: -2.0, w1: 3.0 });
    assert_eq!(
        scaled.weights_of(0, 50.0),
        MrpWeights {
            w0: -100.0,
            w1: 150.0
        }
    );
    let (f0, f1) = spec::DEFAULT_SPREAD.factors(3);
    assert_eq!(
        MrpSpec::default().weights_of(3, 10.0),
        MrpWeights {
            w0: spec::DEFAULT.w0 * 10.0 * f0,
            w1: spec::DEFAULT.w1 * 10.0 * f1
        }
    );
}

/// The spread's factors lie in `[1 − σ, 1 + σ]`, differ between UAVs,
/// spread over the range for any swarm size (every half of it holds
/// some of 4 UAVs' factors) and depend on the UAV alone.
#[test]
fn spread_factors_are_a_rule_of_the_uav_id() {
    let s = spec::Spread { w0: 0.5, w1: 0.25 };
    let f: Vec<(f64, f64)> = (0..12).map(|i| s.factors(i)).collect();
    for &(a, b) in &f {
        assert!((0.5..=1.5).contains(&a) && (0.75..=1.25).contains(&b), "{f:?}");
    }
    for i in 0..12 {
        for j in 0..i {
            assert_ne!(f[i], f[j], "UAVs {i} and {j}");
        }
    }
    for m in 4..12 {
        let below = f[..m].iter().filter(|x| x.0 < 1.0).count();
        assert!(below > 0 && below < m, "{m}: {f:?}");
    }
    // With no spread written and weights written, no spread is flown.
    let written = MrpSpec {
        w0: Some(-1.0),
        ..Default::default()
    };
    assert_eq!(written.spread_of(), None);
    assert_eq!(MrpSpec::default().spread_of(), Some(spec::DEFAULT_SPREAD));
}
