use super::*;
use std::path::Path;

fn tiny() -> Scenario {
    let text = "seed = 3\ntrials = 2\nticks = 300\nwarmup = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 1\nspeed = 0.12\nstart = \"random-point\"\n[policy]\npolicy = \"target\"\n";
    Scenario::parse(text, Path::new("tiny.toml")).unwrap()
}

fn build(x: &[f64], t: u64) -> TrialSetup {
    let sc = tiny();
    let policy = surveil_agents::PolicySpec::new(surveil_agents::policy::TargetSpec {
        w0: Some(x[0]),
        distance: Default::default(),
        search: Default::default(),
    });
    sc.trial(&sc.variant_with("t", &policy), sc.seed, t)
}

#[test]
fn tuning_does_not_depend_on_the_thread_count() {
    let cfg = IsisConfig {
        population: 3,
        generations: 4,
        ..IsisConfig::default()
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| tune(build, 3, &[(-30.0, 0.0)], None, &cfg, 9, &|_, _| {}))
    };
    let one = run(1);
    assert_eq!(one, run(3));
    assert_eq!(one.evaluations, 4 * 4);
}

/// The early stop runs fewer trials and changes nothing: the same
/// result as ISIS on the full objective of every candidate.
#[test]
fn early_stop_runs_fewer_trials_and_finds_the_same_weights() {
    let cfg = IsisConfig {
        population: 4,
        generations: 4,
        ..IsisConfig::default()
    };
    // Two parts, the second the first at twice its scale: the worst
    // is the first's mean, known before the second part runs.
    let parts = [
        Part {
            build: Box::new(build),
            scale: 1.0,
        },
        Part {
            build: Box::new(build),
            scale: 2.0,
        },
    ];
    let ran = AtomicU64::new(0);
    let bounds = [(-30.0, 0.0)];
    let stopped = tune_parts(&parts, 8, &bounds, None, &cfg, 9, &|_, _| {}, &ran);
    let full = minimise(
        |x, g| mean_worst_age(&build, x, g * 8..(g + 1) * 8),
        &bounds,
        None,
        &cfg,
        9,
    );
    assert_eq!(stopped.best, full.best);
    assert_eq!(stopped.best_value, full.best_value);
    let ran = ran.into_inner();
    assert!(ran < 16 * stopped.evaluations as u64, "{ran} trials");
}

#[test]
fn generation_g_uses_trials_g_k_to_g_k_plus_k() {
    let x = [-8.0];
    let cfg = IsisConfig {
        population: 1,
        generations: 3,
        ..IsisConfig::default()
    };
    let r = tune(build, 2, &[(-8.0, -8.0)], Some(&x), &cfg, 0, &|_, _| {});
    for h in &r.history {
        let g = h.index;
        assert_eq!(
            h.incumbent_value,
            mean_worst_age(&build, &x, 2 * g..2 * g + 2)
        );
    }
}

#[test]
fn a_policy_without_weights_is_not_tunable() {
    let text = "ticks = 30\n[area]\nr_sensor = 0.1\n[uav]\ncount = 1\nspeed = 0.1\n[policy]\npolicy = \"random\"\n";
    let sc = Scenario::parse(text, Path::new("r.toml")).unwrap();
    let opts = TuneOptions {
        variant: None,
        trials: Some(1),
        generations: Some(1),
        population: Some(1),
        per_uav: false,
        seed: 1,
        progress: false,
    };
    let e = tune_scenario(&sc, "r", &opts).unwrap_err();
    assert!(e.to_string().contains("no tunable parameters"), "{e}");
}
