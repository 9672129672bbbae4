//! Paper Table 1: worst age of MRP and SD with 3, 5 and 10 UAVs on the
//! unit square (25 × 25 cells of 0.04, `r_sensor` 0.02, `V` 0.04), random
//! start positions and headings, averaged over trials. A measurement, not
//! a check: run it with
//! `cargo test --release -p surveil-coordinator --test table1 -- --ignored --nocapture`.
//! `TABLE1_TRIALS` (default 50), `TABLE1_TICKS` (default 3000) and
//! `TABLE1_WARMUP` (default 1000) override the run length, and
//! `TABLE1_POLICIES` (comma list of `mrp`, `mrp-neg`, `mrp:K` for `w1 = K/V`, `mrp2:A:B` for
//! `w0 = A/V, w1 = B/V`, `mrp-het[:K]`, `sd`,
//! `sd-sim`) the
//! rows.

use std::time::Instant;
use surveil_agents::policy::mrp::MrpWeights;
use surveil_agents::policy::sd::SdSettings;
use surveil_agents::policy::sd::estimate::SdObjective;
use surveil_agents::{AgentConfig, PolicySpec};
use surveil_coordinator::run::{TrialSetup, inline::run_trial};
use surveil_world::rng::{Purpose, stream, uniform};
use surveil_world::{AgeMap, Grid, Point, Pose, WorldConfig};

const V: f64 = 0.04;

fn env_or(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// One trial of `m` UAVs flying `policy`; start poses from the trial's
/// `Starts` stream.
fn setup(m: usize, policy: &PolicySpec, trial: u64, ticks: i64, warmup: i64) -> TrialSetup {
    let seed = 1;
    let grid = Grid::new(25, 25, V);
    let mut r = stream(seed, trial, 0, Purpose::Starts);
    let starts: Vec<Pose> = (0..m)
        .map(|_| Pose {
            pos: Point::new(uniform(&mut r, 0.0, 1.0), uniform(&mut r, 0.0, 1.0)),
            heading: uniform(&mut r, -std::f64::consts::PI, std::f64::consts::PI),
        })
        .collect();
    let agents = (0..m as u32)
        .map(|uav| AgentConfig {
            uav,
            grid,
            r_sensor: V / 2.0,
            speed: V,
            policy: policy.clone(),
            initial: AgeMap::for_grid(&grid),
            seed,
            trial,
        })
        .collect();
    TrialSetup {
        trial,
        world: WorldConfig {
            grid,
            r_sensor: V / 2.0,
            speed: V,
            motion: Default::default(),
            ticks,
        },
        starts,
        initial: AgeMap::for_grid(&grid),
        agents,
        warmup,
        record_paths: false,
        failures: vec![],
        deadline_ms: surveil_coordinator::run::DEFAULT_DEADLINE_MS,
    }
}

fn policy(name: &str) -> PolicySpec {
    match name {
        "mrp" => PolicySpec::Mrp {
            w0: None,
            w1: None,
            per_uav: vec![],
            distance: Default::default(),
        },
        "mrp-neg" => PolicySpec::Mrp {
            w0: Some(-1.0 / V),
            w1: Some(-1.0 / V),
            per_uav: vec![],
            distance: Default::default(),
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
            }
        }
        // `mrp:K`: w0 = -1/V, w1 = K/V.
        other if other.starts_with("mrp:") => PolicySpec::Mrp {
            w0: Some(-1.0 / V),
            w1: Some(other[4..].parse::<f64>().expect("mrp:K needs a number") / V),
            per_uav: vec![],
            distance: Default::default(),
        },
        other => panic!("unknown policy {other}"),
    }
}

#[test]
#[ignore = "measurement; minutes in release"]
fn table1() {
    let trials = env_or("TABLE1_TRIALS", 50);
    let ticks = env_or("TABLE1_TICKS", 3000) as i64;
    let warmup = env_or("TABLE1_WARMUP", 1000) as i64;
    let names = std::env::var("TABLE1_POLICIES").unwrap_or_else(|_| "mrp,mrp-neg,sd".into());
    println!("trials {trials}, ticks {ticks}, warmup {warmup}");
    println!("policy   m  worst(mean) worst(min..max) mean-max  bound  ratio  secs");
    for name in names.split(',') {
        for m in [3usize, 5, 10] {
            let spec = policy(name);
            let start = Instant::now();
            let (mut worst, mut mean_max) = (vec![], vec![]);
            for trial in 0..trials {
                let out = run_trial(&setup(m, &spec, trial, ticks, warmup));
                worst.push(out.metrics.worst_age as f64);
                mean_max.push(out.metrics.mean_max_age);
            }
            let n = worst.len() as f64;
            let w = worst.iter().sum::<f64>() / n;
            let mm = mean_max.iter().sum::<f64>() / n;
            let lo = worst.iter().copied().fold(f64::MAX, f64::min);
            let hi = worst.iter().copied().fold(0.0, f64::max);
            let bound = 625.0 / m as f64;
            println!(
                "{name:8} {m:2} {w:10.1} {lo:7.0}..{hi:<7.0} {mm:8.1} {bound:6.1} {:6.2} {:5.1}",
                w / bound,
                start.elapsed().as_secs_f64()
            );
        }
    }
}
