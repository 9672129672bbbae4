//! Mean worst age of every single-UAV policy on the paper's Fig. 5/6
//! setting (`experiments/fig5.toml`: unit square, `r_sensor = 0.025`,
//! `V = 0.03`, 20×20 cells), over its random starts.
//!
//! `cargo run --release -p surveil-coordinator --example compare_policies -- [TRIALS] [POLICY...]`
//!
//! `TRIALS` defaults to 50. Policies are named as results name them
//! (`target`, `sum-of-value`, `potential-field`, `planning-h1` ..
//! `planning-h3`, `random`); all of them by default. `potential-field=W`
//! with eight comma-separated weights (forward row, then left row) runs
//! the potential field with those weights, e.g. the ones the
//! `tune_potential_field` example prints.

use rayon::prelude::*;
use surveil_agents::PolicySpec;
use surveil_coordinator::catalog;
use surveil_coordinator::run::inline::run_trial;

fn parse(name: &str) -> PolicySpec {
    match name {
        "target" => PolicySpec::Target {
            w0: None,
            distance: Default::default(),
            search: Default::default(),
        },
        "sum-of-value" => PolicySpec::SumOfValue {
            w0: None,
            distance: Default::default(),
        },
        "potential-field" => PolicySpec::PotentialField {
            weights: surveil_agents::policy::potential_field::DEFAULT_WEIGHTS,
        },
        "random" => PolicySpec::Random {},
        _ if name.starts_with("planning-h") => PolicySpec::Planning {
            horizon: name["planning-h".len()..].parse().expect("planning-hN"),
        },
        _ if name.starts_with("potential-field=") => {
            let w: Vec<f64> = name["potential-field=".len()..]
                .split(',')
                .map(|s| s.parse().expect("a weight"))
                .collect();
            assert_eq!(w.len(), 8, "potential-field= needs 8 weights");
            PolicySpec::PotentialField {
                weights: [[w[0], w[1], w[2], w[3]], [w[4], w[5], w[6], w[7]]],
            }
        }
        _ => panic!("unknown policy {name}"),
    }
}

fn main() {
    let mut args = std::env::args().skip(1).peekable();
    let trials: u64 = match args.peek().and_then(|a| a.parse().ok()) {
        Some(n) => {
            args.next();
            n
        }
        None => 50,
    };
    let mut names: Vec<String> = args.collect();
    if names.is_empty() {
        names = [
            "target",
            "sum-of-value",
            "potential-field",
            "planning-h1",
            "planning-h2",
            "planning-h3",
            "random",
        ]
        .map(String::from)
        .to_vec();
    }
    let sc = catalog::scenario("fig5").expect("shipped");
    let grid = sc.grid();
    println!(
        "{} trials, {}x{} cells of {}, V {}, {} ticks, warm-up {}, lower bound {:.1}",
        trials,
        grid.nx,
        grid.ny,
        grid.cell,
        sc.uav.speed,
        sc.ticks,
        sc.warmup,
        sc.lower_bound()
    );
    println!(
        "{:<18} {:>10} {:>6} {:>6}",
        "policy", "mean worst", "min", "max"
    );
    for name in &names {
        let spec = parse(name);
        let variant = sc.variant_with(name, &spec);
        let worst: Vec<i64> = (0..trials)
            .into_par_iter()
            .map(|t| run_trial(&sc.trial(&variant, sc.seed, t)).metrics.worst_age)
            .collect();
        let mean = worst.iter().sum::<i64>() as f64 / trials as f64;
        println!(
            "{:<18} {:>10.1} {:>6} {:>6}",
            spec.name(),
            mean,
            worst.iter().min().unwrap(),
            worst.iter().max().unwrap()
        );
    }
}
