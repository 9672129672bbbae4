//! Endurance end to end: UAVs with tanks, one base and a spare, flown by
//! the shipped replicated policies. No UAV may run out of energy, the
//! UAVs must actually land and relaunch, and every run mode must give
//! the same outcome (summary included).

use crate::common::*;
use surveil_coordinator::runtime::{RunMode, inline, run_trial};

/// 12 × 12 cells, 4 UAVs (one a spare) whose tanks last 150 ticks and
/// fill in 40 at one base in the middle with 2 slots; `policy` TOML.
fn endurance(policy: &str, ticks: i64) -> surveil_coordinator::runtime::TrialSetup {
    let extra = format!(
        "spares = 1\n[uav.energy]\ncapacity = 150.0\nper_tick = 1.0\nreserve = 4.0\n[[bases]]\nat = [0.5, 0.5]\nslots = 2\nrecharge = 40\n[policy]\n{policy}\n"
    );
    built(&scenario(4, ticks, &extra))
}

/// `experiments/endurance.toml`'s swarm (25 × 25 cells, 7 UAVs of which
/// 2 spares, tanks of 600 filled in 200 at one base of 3 slots) for 1 500
/// ticks under `policy`, with tanks of `capacity`.
fn table1_swarm(policy: &str, capacity: f64) -> surveil_coordinator::runtime::TrialSetup {
    let text = format!(
        "seed = 2029\nticks = 1500\nwarmup = 500\n[sensing]\nrule = \"tick\"\n[area]\nr_sensor = 0.02\n[uav]\ncount = 7\nspeed = 0.04\nstart = \"random\"\nspares = 2\n[uav.energy]\ncapacity = {capacity:?}\nper_tick = 1.0\nreserve = 10.0\n[[bases]]\nat = [0.5, 0.5]\nslots = 3\nrecharge = 200\n[policy]\n{policy}\n"
    );
    let sc =
        surveil_coordinator::lab::scenario::Scenario::parse(&text, std::path::Path::new("e.toml"))
            .unwrap_or_else(|e| panic!("{e}"));
    built(&sc)
}

/// The hand-over: a relief meets the leaver's slot where the leaver is
/// and takes it without a re-spacing, so the cyclic strategy keeps the
/// worst age of the same five airborne UAVs with endless tanks, to the
/// tick, while every UAV is relieved about every 570 ticks.
#[test]
fn a_hand_over_keeps_the_cyclic_worst_age_of_endless_tanks() {
    keeps_the_worst_age_of_endless_tanks("policy = \"cyclic\"");
}

/// The same with SD lapping its rectangles' tours: a relief intercepts
/// the point of the leaver's tour where the leaver would be and rides it
/// (`SdPolicy::tour_relief`), so the swap costs no cell a longer wait
/// than with endless tanks.
#[test]
fn a_hand_over_keeps_the_sd_tour_worst_age_of_endless_tanks() {
    keeps_the_worst_age_of_endless_tanks("policy = \"sd\"\ninside = \"tour\"");
}

/// `policy` on [`table1_swarm`]'s tanks of 600: at least 10 landings, no
/// energy-out, and the worst age of the same swarm with endless tanks.
fn keeps_the_worst_age_of_endless_tanks(policy: &str) {
    let o = inline::run_trial(&table1_swarm(policy, 600.0));
    let e = o.endurance.as_ref().unwrap();
    assert!(e.landings.iter().sum::<u32>() >= 10, "{e:?}");
    assert_eq!(e.energy_outs, vec![]);
    let base = inline::run_trial(&table1_swarm(policy, 1e9))
        .metrics
        .worst_age;
    assert_eq!(o.metrics.worst_age, base, "with endless tanks {base}");
}

/// No UAV runs dry: with tanks of 150 ticks over 1 500 ticks,
/// every UAV must leave and land several times; none may run dry. (With
/// the UAVs ignoring their energy every airborne UAV runs dry at tick
/// 150.)
#[test]
fn no_uav_runs_out_of_energy_and_every_one_recharges() {
    for policy in [
        "policy = \"sd\"",
        "policy = \"cyclic\"",
        "policy = \"target\"",
    ] {
        let o = inline::run_trial(&endurance(policy, 1500));
        let e = o
            .endurance
            .as_ref()
            .expect("an energy model records endurance");
        assert_eq!(e.energy_outs, vec![], "{policy}: energy-outs");
        for (u, &l) in e.landings.iter().enumerate() {
            assert!(l >= 2, "{policy}: uav {u} landed {l} times: {e:?}");
        }
        let kinds: Vec<_> = o.events.failures.iter().map(|f| f.kind).collect();
        assert_eq!(kinds, vec![], "{policy}");
        // Airborne at most the tank's share of a cycle, and the spare flew.
        for (u, &a) in e.airborne.iter().enumerate() {
            assert!(
                a > 0 && a <= 1500 * 150 / (150 + 40) + 150,
                "{policy}: uav {u} {a}"
            );
        }
    }
}

/// Landing, recharging, silence and launch are the same in inline,
/// threads and processes mode, to the byte.
#[test]
fn endurance_is_identical_in_every_mode() {
    let s = endurance("policy = \"sd\"", 400);
    let a = inline::run_trial(&s);
    assert!(a.endurance.as_ref().unwrap().landings.iter().sum::<u32>() > 0);
    let key = |o: &surveil_coordinator::runtime::TrialOutcome| {
        format!(
            "{}{}",
            deterministic(o),
            serde_json::to_string(&o.endurance).unwrap()
        )
    };
    let b = run_trial(RunMode::Threads, &s).unwrap();
    assert_eq!(key(&a), key(&b), "threads");
    let mut p = s.clone();
    p.deadline_ms = 5000;
    let c =
        surveil_coordinator::runtime::processes::run_trial(&p, &options(&test_prefix("endure")))
            .unwrap();
    assert_eq!(key(&a), key(&c), "processes");
}

/// `experiments/endurance.toml` itself, every variant (the SD tour
/// variant's relief and its taking over the leaver's tour included),
/// cut to its first 1 500 ticks (two rotations of every UAV's place):
/// the outcome and endurance record are the same in inline, threads and
/// processes mode, to the byte.
#[test]
fn the_shipped_endurance_swarm_is_identical_in_every_mode() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/endurance.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let sc = surveil_coordinator::lab::scenario::Scenario::parse(&text, &path)
        .unwrap_or_else(|e| panic!("{e}"));
    let key = |o: &surveil_coordinator::runtime::TrialOutcome| {
        format!(
            "{}{}",
            deterministic(o),
            serde_json::to_string(&o.endurance).unwrap()
        )
    };
    let prefix = test_prefix("endure_shipped");
    for v in sc.variants() {
        let mut s = sc.trial(&v, sc.seed, 0);
        s.world.ticks = 1500;
        let a = inline::run_trial(&s);
        assert!(a.endurance.as_ref().unwrap().landings.iter().sum::<u32>() >= 5);
        let b = run_trial(RunMode::Threads, &s).unwrap();
        assert_eq!(key(&a), key(&b), "{}: threads", v.name);
        s.deadline_ms = 5000;
        let c = surveil_coordinator::runtime::processes::run_trial(&s, &options(&prefix)).unwrap();
        assert_eq!(key(&a), key(&c), "{}: processes", v.name);
    }
    assert_nothing_left(&prefix);
}
