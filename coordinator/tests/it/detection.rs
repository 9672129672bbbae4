//! What the agents' failure detection makes of the swarm's worst cases,
//! run whole: most of the swarm lost at once (the shipped
//! `experiments/failures/mass-crash.toml`, three UAVs of which two crash
//! at tick 1000), an agent cut off alone, and a long strip whose peers
//! are heard over chains of hops (`experiments/links/strip-range.toml`).

use std::path::{Path, PathBuf};
use surveil_coordinator::lab::experiment::summary::{RunResults, VariantSummary};
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::scenario::Scenario;
use surveil_world::comms::{LossModel, Partition};
use surveil_world::reports::Suspicions;

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../experiments")
        .join(name)
}

/// A shipped scenario with `trials` trials and only the variants named
/// in `keep`.
fn scenario(name: &str, trials: u32, keep: &[&str]) -> Scenario {
    let path = shipped(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut sc = Scenario::parse(&text, &path).unwrap_or_else(|e| panic!("{e}"));
    sc.trials = trials;
    sc.variants
        .retain(|v| v.name.as_deref().is_some_and(|n| keep.contains(&n)));
    sc
}

fn run(sc: &Scenario) -> RunResults {
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    run_scenario(sc, "detection", &opts).unwrap()
}

fn variant<'a>(r: &'a RunResults, name: &str) -> &'a VariantSummary {
    r.summary.variants.iter().find(|v| v.name == name).unwrap()
}

/// `(false, unreachable, rejoins)` summed over a variant's trials.
fn suspicions(v: &VariantSummary) -> (u64, u64, u64) {
    v.events.iter().fold((0, 0, 0), |(f, u, r), e| {
        let Suspicions {
            false_suspicions,
            unreachable,
            rejoins,
        } = e.suspicions;
        (f + false_suspicions, u + unreachable, r + rejoins)
    })
}

/// Two of three UAVs crash at 1000 on perfect links: the survivor, which
/// hears nobody from then on, declares both at 1010 (`suspect_after`
/// after their last updates), as an agent in touch would, and SD plans
/// alone from then. On a channel that could cut it off (a range limit,
/// here one that never cuts), the same silence might be its own: it
/// waits `suspect_max` (300) and SD's worst age is far higher. (With the
/// old rule, waiting whenever nobody is in touch, the first run would
/// declare at 1300 too.)
#[test]
fn a_survivor_of_two_crashes_declares_them_at_suspect_after() {
    let at_once = scenario("failures/mass-crash.toml", 3, &["sd"]);
    let mut waits = at_once.clone();
    waits.comms.loss = LossModel::Range { range: 10.0 };
    let (at_once, waits) = (run(&at_once), run(&waits));
    for (r, at) in [(&at_once, 1010), (&waits, 1300)] {
        for e in &variant(r, "sd").events {
            for f in &e.failures {
                let by: Vec<_> = f.declared_by.iter().map(|d| (d.by, d.tick)).collect();
                assert_eq!(by, vec![(0, at)], "UAV {}", f.uav);
            }
        }
    }
    let (now, late) = (variant(&at_once, "sd"), variant(&waits, "sd"));
    eprintln!("sd: {:?} against {:?}", now.worst_ages, late.worst_ages);
    assert!(now.worst_age_mean + 200.0 < late.worst_age_mean);
}

/// UAV 0 of three is cut off alone from 1000 to 1200 (a partition; its
/// peers alive): its peers, in touch with each other, declare it at 1010
/// (no path joined them: unreachable, not false); it, hearing nobody on
/// a channel that can cut it off, declares nobody before `suspect_max`
/// (300 ticks), so nobody by the heal; both rejoin it after.
#[test]
fn an_agent_cut_off_alone_declares_nobody_before_suspect_max() {
    let mut sc = scenario("failures/mass-crash.toml", 1, &["sd"]);
    sc.failures.clear();
    sc.ticks = 2000;
    sc.comms.partitions = vec![Partition {
        from: 1000,
        to: 1200,
        groups: vec![vec![1, 2]],
    }];
    assert_eq!(suspicions(variant(&run(&sc), "sd")), (0, 2, 2));
}

/// The same mass crash, SD's worst age: the survivor's first pass over
/// the whole area, entered where the ages it holds say (`first_sweep`),
/// keeps it within 1.3 × the survivor's bound (625 ticks); the reactive
/// policy sweeping from where it happens to be, blind to those ages
/// (`first_sweep = false`), did not (848.2 over the file's 10 trials).
#[test]
fn a_lone_survivor_sweeps_the_area_first_by_the_ages_it_holds() {
    let path = shipped("failures/mass-crash.toml");
    let text = std::fs::read_to_string(&path).unwrap()
        + "\n[[variants]]\nname = \"sd-blind\"\npolicy = { policy = \"sd\", first_sweep = false }\n";
    let mut sc = Scenario::parse(&text, &path).unwrap_or_else(|e| panic!("{e}"));
    sc.trials = 3;
    sc.variants
        .retain(|v| matches!(v.name.as_deref(), Some("sd" | "sd-blind")));
    let r = run(&sc);
    let (aware, blind) = (variant(&r, "sd"), variant(&r, "sd-blind"));
    eprintln!("sd: {:?} against {:?}", aware.worst_ages, blind.worst_ages);
    assert!(
        aware.worst_age_mean <= 1.3 * 625.0,
        "{}",
        aware.worst_age_mean
    );
    assert!(
        blind.worst_age_mean > 1.3 * 625.0,
        "{}",
        blind.worst_age_mean
    );
}

/// The shipped strip (`links/strip-range.toml`, 60 × 10 cells, 12 UAVs,
/// radio range 0.3), one SD trial of 2000 ticks: most peers are heard
/// only over chains of hops, and the chains do break (declarations with
/// no radio path, each taken back), but the gossip detector declares no
/// peer while a path to it holds. The timeout detector (one link's own
/// silence) made 394 false declarations in the same trial. (The hop
/// rule alone is not what this checks: with chains of at most 11 hops
/// and no delay, their latency stays inside the adaptive window here;
/// the agents' long-chain test is where it shows.)
#[test]
fn peers_heard_over_chains_are_declared_only_where_no_path_holds() {
    let mut sc = scenario("links/strip-range.toml", 1, &["sd"]);
    sc.ticks = 2000;
    sc.warmup = 1000;
    let (wrong, unreachable, rejoins) = suspicions(variant(&run(&sc), "sd"));
    eprintln!("false {wrong}, unreachable {unreachable}, rejoins {rejoins}");
    assert_eq!(wrong, 0);
    assert!(unreachable > 0 && rejoins > 0);
}
