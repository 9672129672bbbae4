//! Tunes the target policy's `w0` for one UAV on the paper's Fig. 8
//! setting (25×25 cells of 0.04, `r_sensor = 0.02`, `V = 0.04`) with ISIS,
//! as the paper does in §2, and prints how far the optimum lands from the
//! analytical `-1/V = -25`.
//!
//! `cargo run --release -p surveil-coordinator --example tune_w0 -- [K] [GENERATIONS] [SEED]`
//!
//! `K` trials (random starts) per evaluation, default 8; 30 generations of
//! 8 candidates; ISIS seed 1. The search starts from the middle of the box
//! `[-80, -5]`, not from `-25`, so landing near `-25` is a finding.

use surveil_agents::optimize::isis::IsisConfig;
use surveil_agents::{PolicySpec, default_w0};
use surveil_coordinator::catalog;
use surveil_coordinator::tune::{mean_worst_age, tune};

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let k = args.first().copied().unwrap_or(8);
    let generations = args.get(1).copied().unwrap_or(30) as usize;
    let seed = args.get(2).copied().unwrap_or(1);
    let sc = catalog::scenario("fig8").expect("shipped");
    let build = |x: &[f64], trial: u64| {
        let policy = PolicySpec::Target {
            w0: Some(x[0]),
            distance: Default::default(),
            search: Default::default(),
        };
        sc.trial(&sc.variant_with("target", &policy), sc.seed, trial)
    };
    let cfg = IsisConfig {
        generations,
        ..IsisConfig::default()
    };
    let r = tune(build, k, &[(-80.0, -5.0)], None, &cfg, seed, &|_| {});
    for h in &r.history {
        println!(
            "gen {:>3} width {:.4} incumbent w0 {:>8.3} -> {:>7.1} | best candidate {:>8.3} -> {:>7.1}{}",
            h.index,
            h.width,
            h.incumbent[0],
            h.incumbent_value,
            h.candidate[0],
            h.candidate_value,
            if h.improved { "  *" } else { "" }
        );
    }
    // An independent check on 50 fresh trials (ids past every tuning trial).
    let fresh = 1_000_000..1_000_050;
    let tuned = mean_worst_age(&build, &r.best, fresh.clone());
    let paper = mean_worst_age(&build, &[default_w0(sc.uav.speed)], fresh.clone());
    // The landscape on the same fresh trials, to judge how flat it is.
    for w0 in [-200.0, -100.0, -50.0, -25.0, -12.5, -5.0, -2.0] {
        let m = mean_worst_age(&build, &[w0], fresh.clone());
        println!("landscape w0 {w0:>7.1} -> {m:.1}");
    }
    println!(
        "tuned w0 {:.3} (mean of its tuning evaluations {:.1}); -1/V = {:.3}; \
         on 50 fresh trials: tuned {:.1}, -1/V {:.1}; lower bound {}",
        r.best[0],
        r.best_mean,
        default_w0(sc.uav.speed),
        tuned,
        paper,
        sc.lower_bound()
    );
}
