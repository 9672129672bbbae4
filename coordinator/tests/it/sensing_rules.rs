//! A scenario's `[sensing] rule` end to end: it reaches the world and
//! every agent, the summary names it beside the bound proven for it, and
//! real policy runs at half a cell and at two cells a tick, with one UAV
//! and with three, never go below that bound under any rule.

use std::path::Path;
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::scenario::Scenario;
use surveil_world::sensor::SensingRule;

/// 8×8 cells of 0.125, the target policy and MRP (analytic weights), 1200
/// ticks of which 400 warm-up, 3 random starts.
fn scenario(rule: Option<SensingRule>, uavs: u32, cells_per_tick: f64) -> Scenario {
    let sensing = rule.map_or(String::new(), |r| format!("[sensing]\nrule = \"{r}\"\n"));
    let text = format!(
        "seed = 19\ntrials = 3\nticks = 1200\nwarmup = 400\n[area]\nr_sensor = 0.0625\n[uav]\ncount = {uavs}\nspeed = {}\n{sensing}[[variants]]\npolicy = {{ policy = \"target\" }}\n[[variants]]\npolicy = {{ policy = \"mrp\", w0 = {}, w1 = {} }}\n",
        cells_per_tick * 0.125,
        -1.0 / (cells_per_tick * 0.125),
        1.0 / (cells_per_tick * 0.125),
    );
    Scenario::parse(&text, Path::new("sensing.toml")).unwrap()
}

#[test]
fn a_scenario_without_a_rule_senses_by_dwell_and_the_rule_reaches_every_agent() {
    assert_eq!(scenario(None, 1, 1.0).sensing(), SensingRule::Dwell);
    for rule in SensingRule::ALL {
        let sc = scenario(Some(rule), 3, 1.0);
        let setup = sc.trial(&sc.variants()[0], sc.seed, 0);
        assert_eq!(setup.world.sensing, rule);
        for uav in 0..3 {
            assert_eq!(setup.agent(uav).sensing, rule);
        }
    }
}

#[test]
fn runs_at_half_and_two_cells_a_tick_stay_at_or_above_their_rules_bound() {
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    for rule in SensingRule::ALL {
        for uavs in [1, 3] {
            for v in [0.5, 2.0] {
                let sc = scenario(Some(rule), uavs, v);
                let s = run_scenario(&sc, "sensing", &opts).unwrap().summary;
                assert_eq!(s.sensing, rule);
                assert_eq!(s.lower_bound, sc.lower_bound_under(rule));
                for var in &s.variants {
                    let best = *var.worst_ages.iter().min().unwrap() as f64;
                    assert!(
                        best >= s.lower_bound,
                        "{rule}, {uavs} UAVs at {v} cells a tick: {} scored {best} below {}",
                        var.name,
                        s.lower_bound
                    );
                }
            }
        }
    }
}

/// The bound the summary reports is the rule's: `N/m` under tick
/// whatever the speed, `N·c/ΣV` under dwell, under half of that under
/// swept.
#[test]
fn the_summary_reports_the_bound_proven_for_its_rule() {
    let (tick, dwell, swept) = (
        scenario(Some(SensingRule::Tick), 2, 0.5).lower_bound(),
        scenario(Some(SensingRule::Dwell), 2, 0.5).lower_bound(),
        scenario(Some(SensingRule::Swept), 2, 0.5).lower_bound(),
    );
    assert_eq!(tick, 32.0);
    assert_eq!(dwell, 64.0);
    assert!(swept > 0.0 && swept < dwell / 2.0, "{swept}");
}
