//! Lockstep throughput: ticks per second of the world/agent loop for 1, 3,
//! 10 and 30 agents in inline, threads and processes modes (1, 3 and 10
//! in zenoh mode, whose 31 processes would only measure the machine), and the
//! messaging share of a tick (`1 - inline tick time / mode tick time`:
//! the part of a tick that is transport and wake-ups, not world or
//! policy work). Processes mode times only the lockstep loop (the world's
//! own `run_ms`), not process start-up; so does zenoh mode (TCP on the
//! loopback, every peer update relayed by the world).
//!
//! `cargo bench -p surveil-coordinator --bench lockstep`

#[path = "../tests/it/common.rs"]
mod common;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::time::Duration;
use surveil_coordinator::runtime::{TrialSetup, inline, processes, threads};

const MODES: &[&str] = &[
    "inline",
    "threads",
    "processes",
    #[cfg(feature = "zenoh")]
    "zenoh",
];

const TICKS: i64 = 300;
const SIZES: [u32; 4] = [1, 3, 10, 30];

fn run_ms(mode: &str, s: &TrialSetup) -> f64 {
    match mode {
        "inline" => inline::run_trial(s).timing.run_ms,
        "threads" => threads::run_trial(s).unwrap().timing.run_ms,
        #[cfg(feature = "zenoh")]
        "zenoh" => {
            let opts = surveil_coordinator::runtime::zenoh::ZenohOptions {
                exe: Some(env!("CARGO_BIN_EXE_surveil").into()),
                ..Default::default()
            };
            surveil_coordinator::runtime::zenoh::run_trial(s, &opts)
                .unwrap()
                .timing
                .run_ms
        }
        _ => {
            processes::run_trial(s, &common::options("surveil_bench_"))
                .unwrap()
                .timing
                .run_ms
        }
    }
}

fn lockstep(c: &mut Criterion) {
    let mut table = vec![];
    for &mode in MODES {
        let mut g = c.benchmark_group(format!("lockstep/{mode}"));
        g.sample_size(10).measurement_time(Duration::from_secs(5));
        g.throughput(Throughput::Elements(TICKS as u64));
        for &n in SIZES.iter().filter(|&&n| mode != "zenoh" || n <= 10) {
            let s = common::setup(n, TICKS, vec![]);
            g.bench_function(format!("{n}"), |b| {
                b.iter_custom(|iters| {
                    let ms: f64 = (0..iters).map(|_| run_ms(mode, &s)).sum();
                    Duration::from_secs_f64(ms / 1e3)
                })
            });
            let ms = (0..3).map(|_| run_ms(mode, &s)).fold(f64::MAX, f64::min);
            table.push((mode, n, ms));
        }
        g.finish();
    }
    println!("\nmode        uavs   ticks/s   µs/tick   messaging share");
    for &(mode, n, ms) in &table {
        let inline_ms = table
            .iter()
            .find(|r| r.0 == "inline" && r.1 == n)
            .map(|r| r.2)
            .unwrap_or(ms);
        let share = 1.0 - inline_ms / ms;
        let per_tick = ms * 1e3 / TICKS as f64;
        let rate = TICKS as f64 / (ms / 1e3);
        println!("{mode:<10} {n:>5} {rate:>9.0} {per_tick:>9.1} {share:>12.2}");
    }
}

criterion_group!(benches, lockstep);
criterion_main!(benches);
