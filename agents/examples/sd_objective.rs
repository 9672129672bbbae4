//! Which space-decomposition objective is worth its compute? Compares the
//! analytic estimate (flight + tour length) and the short simulated one
//! (2 tours after settling) as predictors of the *long* simulated worst
//! age (12 tours after settling) of candidate partitions, and the quality
//! of the plans the GA finds with each (about a minute in release):
//! `cargo run --release -p surveil-agents --example sd_objective`.

use std::time::Instant;
use surveil_agents::optimize::pcga::GaConfig;
use surveil_agents::partition::{self, Rect};
use surveil_agents::policy::sd::estimate::{Estimator, SdObjective};
use surveil_agents::policy::sd::{self, SdSpec};
use surveil_world::messages::UavId;
use surveil_world::rng::{Purpose, normal, stream, uniform, unit};
use surveil_world::{Grid, Point, Pose, Tick};

const V: f64 = 0.04;
const LONG: u32 = 12;

fn estimator(objective: SdObjective) -> Estimator {
    SdSpec {
        objective,
        ..SdSpec::default()
    }
    .estimator(Grid::new(25, 25, V), V, V / 2.0)
}

/// Ranks with ties averaged.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        for &k in &idx[i..=j] {
            r[k] = (i + j) as f64 / 2.0;
        }
        i = j + 1;
    }
    r
}

fn spearman(a: &[f64], b: &[f64]) -> f64 {
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = ra.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = rb.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

fn random_uavs(m: usize, rng: &mut surveil_world::rng::ChaCha8Rng) -> Vec<(UavId, Pose)> {
    (0..m as UavId)
        .map(|u| {
            let pos = Point::new(uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 1.0));
            let heading = uniform(rng, -std::f64::consts::PI, std::f64::consts::PI);
            (u, Pose { pos, heading })
        })
        .collect()
}

/// Worst estimate over the partitions with the given owners.
fn worst(
    rects: &[Rect],
    owner: &[usize],
    uavs: &[(UavId, Pose)],
    f: impl Fn(&Rect, Pose) -> Tick,
) -> f64 {
    rects
        .iter()
        .zip(owner)
        .map(|(r, &i)| f(r, uavs[i].1))
        .max()
        .unwrap_or(0) as f64
}

fn main() {
    let (ea, es) = (
        estimator(SdObjective::Analytic),
        estimator(SdObjective::Simulated),
    );
    let grid = ea.grid;
    println!("m  set   rho(analytic) rho(sim2)  us/cand(analytic) us/cand(sim2)");
    for m in [3usize, 5, 10] {
        let mut rng = stream(7, m as u64, 0, Purpose::Optimizer);
        for (label, near) in [("near", true), ("rand", false)] {
            let (mut a, mut s, mut t) = (vec![], vec![], vec![]);
            let (mut ta, mut ts) = (0.0, 0.0);
            for _ in 0..40 {
                let uavs = random_uavs(m, &mut rng);
                let genes: Vec<f64> = if near {
                    partition::balanced_genes(&grid, m)
                        .into_iter()
                        .map(|g| {
                            g.floor() + (g.fract() + 0.08 * normal(&mut rng)).clamp(0.01, 0.99)
                        })
                        .collect()
                } else {
                    (0..m - 1).map(|_| 2.0 * unit(&mut rng)).collect()
                };
                let rects = partition::decode(&grid, &genes, m);
                let owner = sd::greedy(&grid, &rects, &uavs);
                let c = Instant::now();
                a.push(worst(&rects, &owner, &uavs, |r, p| ea.analytic(r, p.pos)));
                ta += c.elapsed().as_secs_f64();
                let c = Instant::now();
                s.push(worst(&rects, &owner, &uavs, |r, p| es.simulate(r, p, 2)));
                ts += c.elapsed().as_secs_f64();
                t.push(worst(&rects, &owner, &uavs, |r, p| es.simulate(r, p, LONG)));
            }
            println!(
                "{m:2} {label}  {:12.3} {:9.3}  {:17.1} {:13.1}",
                spearman(&a, &t),
                spearman(&s, &t),
                ta * 1e6 / 40.0,
                ts * 1e6 / 40.0
            );
        }
    }
    println!("m  objective  long-run worst of GA plan (mean of 5)  bound  plan secs (mean)");
    for m in [3usize, 5, 10] {
        for objective in [SdObjective::Analytic, SdObjective::Simulated] {
            let est = estimator(objective);
            let (mut sum, mut secs) = (0.0, 0.0);
            for trial in 0..5 {
                let uavs = random_uavs(m, &mut stream(9, trial, 0, Purpose::Starts));
                let c = Instant::now();
                let p = sd::plan(
                    &est,
                    &GaConfig::default(),
                    &uavs,
                    &mut stream(9, trial, 0, Purpose::Plan),
                );
                secs += c.elapsed().as_secs_f64();
                let owner: Vec<usize> = p.owner.iter().map(|&u| u as usize).collect();
                sum += worst(&p.rects, &owner, &uavs, |r, pose| {
                    es.simulate(r, pose, LONG)
                });
            }
            println!(
                "{m:2} {objective:?}  {:10.1}  {:6.1}  {:8.3}",
                sum / 5.0,
                625.0 / m as f64,
                secs / 5.0
            );
        }
    }
}
