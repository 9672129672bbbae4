//! What a trace costs: one trial of Table 1's 5-UAV setting (MRP and SD,
//! 25×25 cells, 3000 ticks), inline, without a trace, traced and written
//! as Parquet as `--trace` does (believed max ages, no belief map), and
//! with every agent's belief map as `--trace-beliefs all` does. Needs the `trace`
//! feature (`cargo bench -p surveil-coordinator --features trace --bench
//! trace`); the whole-run figure is `surveil run experiments/table1-5.toml
//! --out o` against the same with `--trace` (experiments/README.md).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use surveil_coordinator::lab::scenario::shipped;
use surveil_coordinator::runtime::{RunMode, TraceRequest, run_trial};

fn bench_trace(c: &mut Criterion) {
    let sc = shipped::scenario("table1-5").expect("a shipped experiment");
    let out = std::env::temp_dir().join(format!("surveil-bench-trace-{}", std::process::id()));
    let mut group = c.benchmark_group("trace");
    group.sample_size(10);
    for v in sc.variants() {
        let mut setup = sc.trial(&v, sc.seed, 0);
        group.bench_function(BenchmarkId::new(&v.name, "untraced"), |b| {
            b.iter(|| black_box(run_trial(RunMode::Inline, &setup).unwrap()))
        });
        let written = |b: &mut criterion::Bencher,
                       setup: &surveil_coordinator::runtime::TrialSetup| {
            // A new folder each time, as a run writes new files: renaming
            // over an old file makes ext4 flush it to the disk first.
            let mut k = 0u64;
            b.iter(|| {
                let mut o = run_trial(RunMode::Inline, setup).unwrap();
                let t = o.trace.take().unwrap();
                let g = &setup.world.grid;
                k += 1;
                let dir = out.join(k.to_string());
                surveil_coordinator::lab::trace::write_trial(&dir, &v.name, 0, g, t, &o.series)
                    .unwrap();
            })
        };
        setup.trace = Some(TraceRequest::default());
        group.bench_function(BenchmarkId::new(&v.name, "traced"), |b| written(b, &setup));
        setup.trace = Some(TraceRequest {
            belief_maps: (0..sc.uav.count).collect(),
        });
        group.bench_function(BenchmarkId::new(&v.name, "traced-all-maps"), |b| {
            written(b, &setup)
        });
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, bench_trace);
criterion_main!(benches);
