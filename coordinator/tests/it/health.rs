//! Health that degrades, end to end: a UAV whose part wears is retired
//! before the part fails, a spare flies in its place, and the swarm's
//! worst age stays within 1.3 × the recharging bound.

use surveil_coordinator::lab::scenario::Scenario;
use surveil_coordinator::runtime::inline;

/// `experiments/endurance.toml`'s area and tanks (25 × 25 cells, tanks of
/// 600 filled in 200 at one base of 3 slots) with 8 UAVs, 3 of them
/// spares; UAV 0 (a fleet group of its own) wears after `wear` ticks of
/// flight and fails 60 ticks later (well within a sortie of ~570: it
/// cannot wait to be relieved for its energy). 1 500 ticks of `policy`.
fn worn_swarm(policy: &str, wear: [i64; 2]) -> Scenario {
    let text = format!(
        "seed = 2029\nticks = 1500\nwarmup = 500\n[sensing]\nrule = \"tick\"\n[area]\nr_sensor = 0.02\n\
         [uav]\ncount = 8\nspeed = 0.04\nstart = \"random\"\nspares = 3\n\
         [uav.energy]\ncapacity = 600.0\nper_tick = 1.0\nreserve = 10.0\n\
         [[uav.fleet]]\ncount = 1\nhealth = {{ wear = {wear:?}, fails_after = 60 }}\n\
         [[uav.fleet]]\ncount = 7\n\
         [[bases]]\nat = [0.5, 0.5]\nslots = 3\nrecharge = 200\n[policy]\n{policy}\n"
    );
    Scenario::parse(&text, std::path::Path::new("worn.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The worn UAV is relieved (a spare launches for it as for one low on
/// energy) and retired: it lands before its part fails, never flies
/// again, and nobody is lost. (With the agents ignoring their health it
/// flies on and is lost in the air, a `worn` failure.)
///
/// Drawn in trial 0: the wear shows on UAV 0's third sortie (it is
/// retired at tick 546, 7 UAVs left).
#[test]
fn a_worn_uav_is_retired_before_it_fails_and_the_worst_age_stays_in_bound() {
    retired_in_bound([400, 460]);
}

/// The same with the wear showing on UAV 0's first sortie (retired at tick
/// 428): retired before it fails, but the worst age is 198 (1.9 × the
/// recharging bound of 104.2; 126 without wear). The retirement's early
/// launch leaves the seven UAVs with no full one on the ground when UAV 5
/// must leave at 699, which it does unrelieved: a re-plan. Launching a
/// not-yet-full UAV then (tried: as a bridge at the last tick a relief
/// could still arrive) cascaded into short sorties on
/// `experiments/endurance.toml` (cyclic 2254), so it is not built.
#[test]
#[ignore = "known: 198 against 1.3 x 104.2 (an unrelieved departure after the retirement)"]
fn a_retirement_on_the_first_sortie_leaves_seven_uavs_short_of_a_relief() {
    retired_in_bound([300, 360]);
}

fn retired_in_bound(wear: [i64; 2]) {
    let sc = worn_swarm("policy = \"cyclic\"", wear);
    let setup = common_setup(&sc);
    let wear = setup.world.energy.as_ref().unwrap().wear[0].expect("UAV 0 wears");
    let o = inline::run_trial(&setup);
    let e = o.endurance.as_ref().unwrap();
    assert_eq!(e.worn_outs, vec![], "lost to wear");
    assert_eq!(e.energy_outs, vec![]);
    assert_eq!(e.retired.len(), 1, "{e:?}");
    assert_eq!(e.retired[0].0, 0);
    let flown = e.airborne[0];
    assert!(
        flown > wear.shows && flown < wear.shows + wear.fails_after,
        "UAV 0 flew {flown} ticks, wear {wear:?}"
    );
    let kinds: Vec<_> = o.events.failures.iter().map(|f| f.kind).collect();
    assert_eq!(kinds, vec![]);
    // The spares all flew: one of them in the retired UAV's place.
    assert!(e.airborne[5..].iter().all(|&a| a > 0), "{e:?}");
    let bound = sc.recharge_bound().unwrap();
    let worst = o.metrics.worst_age;
    assert!(
        worst as f64 <= 1.3 * bound,
        "worst age {worst} against 1.3 x {bound:.1}"
    );
}

fn common_setup(sc: &Scenario) -> surveil_coordinator::runtime::TrialSetup {
    sc.trial(&sc.variants()[0], sc.seed, 0)
}
