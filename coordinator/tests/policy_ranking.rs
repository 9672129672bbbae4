//! The paper's single-UAV comparisons (§2) on a small seeded scenario:
//! the target-based policy keeps the worst age lower than the random
//! policy and than the sum-of-value policy (its Fig. 5), and, as the paper
//! reports, lower than finite-horizon planning.

use surveil_agents::PolicySpec;
use surveil_coordinator::tune::{SquareSetting, mean_worst_age};

/// 10×10 cells of 0.1 (r_sensor 0.05), V 0.06: the Fig. 5 ratio of speed
/// to cell side (0.6), a 100-tick lower bound, 3000 ticks of which the
/// first 1000 are warm-up, 6 random starts.
fn setting() -> SquareSetting {
    SquareSetting {
        n: 10,
        cell: 0.1,
        speed: 0.06,
        uavs: 1,
        ticks: 3000,
        warmup: 1000,
        seed: 2026,
    }
}

fn score(spec: PolicySpec) -> f64 {
    let s = setting();
    let m = mean_worst_age(&|_: &[f64], t| s.setup(&spec, t), &[], 0..6);
    eprintln!("{}: mean worst age {m}", spec.name());
    m
}

fn target() -> PolicySpec {
    PolicySpec::Target {
        w0: None,
        distance: Default::default(),
    }
}

#[test]
fn target_beats_random() {
    let (t, r) = (score(target()), score(PolicySpec::Random {}));
    assert!(t < r, "target {t} vs random {r}");
}

#[test]
fn target_beats_sum_of_value() {
    let s = score(PolicySpec::SumOfValue {
        w0: None,
        distance: Default::default(),
    });
    let t = score(target());
    assert!(t < s, "target {t} vs sum-of-value {s}");
}

#[test]
fn target_beats_planning_h2() {
    let (t, p) = (score(target()), score(PolicySpec::Planning { horizon: 2 }));
    assert!(t < p, "target {t} vs planning-h2 {p}");
}

/// Whatever the policy, no run can beat the lower bound `cells / UAVs`.
#[test]
fn nothing_beats_the_lower_bound() {
    let bound = (setting().n * setting().n) as f64;
    for spec in [target(), PolicySpec::Planning { horizon: 1 }] {
        let m = score(spec.clone());
        assert!(m >= bound, "{} scored {m} below {bound}", spec.name());
    }
}
