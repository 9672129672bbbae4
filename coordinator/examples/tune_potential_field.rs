//! Tunes the eight weights of the potential-field policy with ISIS on a
//! small scenario (10×10 cells of 0.1, `V = 0.06`: the Fig. 5 ratio of
//! speed to cell side, lower bound 100) and prints them in the form the
//! `compare_policies` example takes (`potential-field=w1,...,w8`).
//!
//! `cargo run --release -p surveil-coordinator --example tune_potential_field -- [K] [GENERATIONS] [SEED]`
//!
//! Defaults: 8 trials per evaluation, 40 generations, ISIS seed 1, search
//! from the default (pure attraction) weights in the box `[-1, 1]^8`. The
//! policy only uses the direction of its output, so weights are defined up
//! to a positive factor; the box merely fixes the scale.

use surveil_agents::PolicySpec;
use surveil_agents::optimize::isis::IsisConfig;
use surveil_agents::policy::potential_field::{DEFAULT_WEIGHTS, Weights};
use surveil_coordinator::scenario::Scenario;
use surveil_coordinator::tune::{mean_worst_age, tune};

/// 10×10 cells of 0.1 (`r_sensor` 0.05), V 0.06: the Fig. 5 ratio of speed
/// to cell side; random points as starts.
const SETTING: &str = "seed = 7\nticks = 3000\nwarmup = 1000\n[area]\nr_sensor = 0.05\n[uav]\ncount = 1\nspeed = 0.06\nstart = \"random-point\"\n[policy]\npolicy = \"potential-field\"\n";

fn weights(x: &[f64]) -> Weights {
    [[x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]]]
}

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let k = args.first().copied().unwrap_or(8);
    let generations = args.get(1).copied().unwrap_or(40) as usize;
    let seed = args.get(2).copied().unwrap_or(1);
    let sc = Scenario::parse(SETTING, std::path::Path::new("tune_potential_field")).expect("valid");
    let build = |x: &[f64], trial: u64| {
        let policy = PolicySpec::PotentialField {
            weights: weights(x),
        };
        sc.trial(&sc.variant_with("potential-field", &policy), sc.seed, trial)
    };
    let x0: Vec<f64> = DEFAULT_WEIGHTS.iter().flatten().copied().collect();
    let cfg = IsisConfig {
        generations,
        ..IsisConfig::default()
    };
    let r = tune(build, k, &[(-1.0, 1.0); 8], Some(&x0), &cfg, seed, &|_| {});
    for h in &r.history {
        println!(
            "gen {:>3} width {:.4} incumbent {:>7.1} best candidate {:>7.1}{}",
            h.index,
            h.width,
            h.incumbent_value,
            h.candidate_value,
            if h.improved { "  *" } else { "" }
        );
    }
    let fresh = 1_000_000..1_000_050;
    let tuned = mean_worst_age(&build, &r.best, fresh.clone());
    let default = mean_worst_age(&build, &x0, fresh);
    let list: Vec<String> = r.best.iter().map(|w| format!("{w:.4}")).collect();
    println!("tuned weights potential-field={}", list.join(","));
    println!(
        "on 50 fresh trials: tuned {tuned:.1}, default {default:.1}; lower bound {:.1}",
        sc.lower_bound()
    );
}
