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
use surveil_coordinator::tune::{SquareSetting, mean_worst_age, tune};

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
    let setting = SquareSetting {
        n: 10,
        cell: 0.1,
        speed: 0.06,
        uavs: 1,
        ticks: 3000,
        warmup: 1000,
        seed: 7,
    };
    let build = |x: &[f64], trial: u64| {
        setting.setup(
            &PolicySpec::PotentialField {
                weights: weights(x),
            },
            trial,
        )
    };
    let x0: Vec<f64> = DEFAULT_WEIGHTS.iter().flatten().copied().collect();
    let cfg = IsisConfig {
        generations,
        ..IsisConfig::default()
    };
    let r = tune(build, k, &[(-1.0, 1.0); 8], Some(&x0), &cfg, seed);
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
        "on 50 fresh trials: tuned {tuned:.1}, default {default:.1}; lower bound {}",
        setting.n * setting.n
    );
}
