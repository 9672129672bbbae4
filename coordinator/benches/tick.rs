//! One lockstep tick (every agent hears its peers, decides, the world
//! integrates and senses) for 1 and 10 UAVs on 25×25 and 1000×1000 cells,
//! with the target-based policy: the baseline for speed work.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use surveil_coordinator::lab::scenario::Scenario;
use surveil_coordinator::runtime::inline::Lockstep;

fn scenario(side: u32, uavs: u32) -> Scenario {
    let cell = 1.0 / side as f64;
    let text = format!(
        "ticks = 1000000\n[area]\nr_sensor = {}\n[uav]\ncount = {uavs}\nspeed = {cell}\n[policy]\npolicy = \"target\"\n",
        cell / 2.0
    );
    Scenario::parse(&text, Path::new("bench.toml")).expect("bench scenario")
}

fn bench_tick(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    group.sample_size(10);
    for side in [25u32, 1000] {
        for uavs in [1u32, 10] {
            let sc = scenario(side, uavs);
            let setup = sc.trial(&sc.variants()[0], 1, 0);
            let mut run = Lockstep::new(&setup).expect("no failures planned");
            let id = BenchmarkId::new(format!("{side}x{side}"), format!("{uavs}-uav"));
            group.bench_function(id, |b| b.iter(|| black_box(&mut run).step()));
        }
    }
    group.finish();
}

criterion_group!(benches, bench_tick);
criterion_main!(benches);
