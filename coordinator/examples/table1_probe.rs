//! Probes of paper Table 1 (worst age of MRP and SD with 3, 5 and 10
//! UAVs on the shipped `table1-N` scenarios: unit square, 25 × 25 cells,
//! V one cell per tick) with policies the shipped scenarios do not carry:
//! the analytic MRP weights, other signs and sizes of `w1`, heterogeneous
//! per-UAV weights, SD with the simulated objective.
//!
//! `cargo run --release -p surveil-coordinator --example table1_probe -- [POLICY,...] [TRIALS]`
//!
//! Policies (comma list, default `mrp,mrp-neg,sd`): `mrp` (analytic
//! weights), `mrp-neg` (`w1 = −1/V`), `mrp:K` (`w1 = K/V`), `mrp2:A:B`
//! (`w0 = A/V, w1 = B/V`), `mrp-het[:K]`, `sd`, `sd-sim`. `TRIALS`
//! defaults to each scenario's own (50).

use std::time::Instant;
use surveil_agents::PolicySpec;
use surveil_agents::policy::mrp::MrpWeights;
use surveil_agents::policy::sd::SdSettings;
use surveil_agents::policy::sd::estimate::SdObjective;
use surveil_coordinator::catalog;
use surveil_coordinator::run::inline::run_trial;

const V: f64 = 0.04;

fn policy(name: &str) -> PolicySpec {
    match name {
        "mrp" => PolicySpec::Mrp {
            w0: None,
            w1: None,
            per_uav: vec![],
            distance: Default::default(),
            search: Default::default(),
        },
        "mrp-neg" => PolicySpec::Mrp {
            w0: Some(-1.0 / V),
            w1: Some(-1.0 / V),
            per_uav: vec![],
            distance: Default::default(),
            search: Default::default(),
        },
        "sd" => PolicySpec::Sd(SdSettings::default()),
        "sd-sim" => PolicySpec::Sd(SdSettings {
            objective: SdObjective::Simulated,
            ..SdSettings::default()
        }),
        // Per-UAV weights, a symmetric swarm made asymmetric: identical
        // weights let two UAVs that meet make identical decisions forever.
        // `mrp-het` is `mrp-het:1`; `mrp-het:K` has w1 = K/V.
        "mrp-het" => policy("mrp-het:1"),
        other if other.starts_with("mrp-het:") => {
            let k: f64 = other[8..].parse().expect("mrp-het:K needs a number");
            PolicySpec::Mrp {
                w0: None,
                w1: None,
                per_uav: (0..10)
                    .map(|i| MrpWeights {
                        w0: -(1.0 + 0.2 * i as f64) / V,
                        w1: k / V,
                    })
                    .collect(),
                distance: Default::default(),
                search: Default::default(),
            }
        }
        // `mrp2:A:B`: w0 = A/V, w1 = B/V.
        other if other.starts_with("mrp2:") => {
            let ab: Vec<f64> = other[5..]
                .split(':')
                .map(|x| x.parse().expect("mrp2:A:B"))
                .collect();
            PolicySpec::Mrp {
                w0: Some(ab[0] / V),
                w1: Some(ab[1] / V),
                per_uav: vec![],
                distance: Default::default(),
                search: Default::default(),
            }
        }
        // `mrp:K`: w0 = -1/V, w1 = K/V.
        other if other.starts_with("mrp:") => PolicySpec::Mrp {
            w0: Some(-1.0 / V),
            w1: Some(other[4..].parse::<f64>().expect("mrp:K needs a number") / V),
            per_uav: vec![],
            distance: Default::default(),
            search: Default::default(),
        },
        other => panic!("unknown policy {other}"),
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let names = args.next().unwrap_or_else(|| "mrp,mrp-neg,sd".into());
    let trials: Option<u64> = args.next().map(|t| t.parse().expect("TRIALS is a number"));
    println!("policy   m  worst(mean) worst(min..max) mean-max  bound  ratio  secs");
    for name in names.split(',') {
        for m in [3usize, 5, 10] {
            let sc = catalog::scenario(&format!("table1-{m}")).expect("shipped");
            let variant = sc.variant_with(name, &policy(name));
            let start = Instant::now();
            let (mut worst, mut mean_max) = (vec![], vec![]);
            for trial in 0..trials.unwrap_or(sc.trials as u64) {
                let out = run_trial(&sc.trial(&variant, sc.seed, trial));
                worst.push(out.metrics.worst_age as f64);
                mean_max.push(out.metrics.mean_max_age);
            }
            let n = worst.len() as f64;
            let w = worst.iter().sum::<f64>() / n;
            let mm = mean_max.iter().sum::<f64>() / n;
            let lo = worst.iter().copied().fold(f64::MAX, f64::min);
            let hi = worst.iter().copied().fold(0.0, f64::max);
            let bound = sc.lower_bound();
            println!(
                "{name:8} {m:2} {w:10.1} {lo:7.0}..{hi:<7.0} {mm:8.1} {bound:6.1} {:6.2} {:5.1}",
                w / bound,
                start.elapsed().as_secs_f64()
            );
        }
    }
}
