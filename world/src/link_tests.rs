//! Tests of the link models: rates over many draws within statistical
//! bounds, purity (the same question, the same answer, in any order) and
//! independence of different links.

use super::*;
use crate::comms::{CommsSpec, LossModel, Partition};

const SEED: u64 = 2008;
const HERE: Point = Point::new(0.0, 0.0);

fn links(loss: LossModel) -> Links {
    let spec = CommsSpec {
        loss,
        ..CommsSpec::default()
    };
    Links::new(&spec, SEED, 3)
}

/// Fraction of `0..ticks` lost on `from → to`.
fn loss_rate(l: &mut Links, from: UavId, to: UavId, ticks: Tick) -> f64 {
    let lost = (0..ticks)
        .filter(|&t| !l.heard(from, to, t, HERE, HERE))
        .count();
    lost as f64 / ticks as f64
}

/// `|x − p| ≤ 5 σ` for the mean of `n` Bernoulli(`p`) draws.
fn within(x: f64, p: f64, n: f64) -> bool {
    (x - p).abs() <= 5.0 * (p * (1.0 - p) / n).sqrt() + 1e-12
}

#[test]
fn iid_loses_at_its_rate_on_every_link() {
    for rate in [0.0, 0.1, 0.3, 0.5, 1.0] {
        let mut l = links(LossModel::Iid { rate });
        for (from, to) in [(0, 1), (1, 0), (3, 7)] {
            let x = loss_rate(&mut l, from, to, 40_000);
            assert!(within(x, rate, 40_000.0), "rate {rate} {from}->{to}: {x}");
        }
    }
}

#[test]
fn different_links_and_trials_lose_independently() {
    let rate = 0.3;
    let spec = CommsSpec {
        loss: LossModel::Iid { rate },
        ..CommsSpec::default()
    };
    let n = 40_000;
    let lost = |trial: u64, from: UavId, to: UavId| -> Vec<bool> {
        let mut l = Links::new(&spec, SEED, trial);
        (0..n).map(|t| !l.heard(from, to, t, HERE, HERE)).collect()
    };
    let base = lost(0, 0, 1);
    let others = [
        ("the reverse link", lost(0, 1, 0)),
        ("another receiver", lost(0, 0, 2)),
        ("another trial", lost(1, 0, 1)),
    ];
    for (name, other) in others {
        let both = base.iter().zip(&other).filter(|(x, y)| **x && **y).count();
        let x = both as f64 / n as f64;
        assert!(within(x, rate * rate, n as f64), "{name}: both lost {x}");
    }
}

#[test]
fn every_model_gives_the_same_answer_to_the_same_question() {
    let models = [
        LossModel::Iid { rate: 0.4 },
        LossModel::Burst {
            p_enter: 0.05,
            p_exit: 0.2,
            rate_bad: 0.9,
            rate_good: 0.05,
        },
    ];
    for loss in models {
        let mut forward = links(loss.clone());
        let answers: Vec<bool> = (0..3000)
            .map(|t| forward.heard(2, 4, t, HERE, HERE))
            .collect();
        // Asked again, backwards and by a fresh instance: the same.
        let mut fresh = links(loss.clone());
        for t in (0..3000).rev().step_by(7) {
            assert_eq!(fresh.heard(2, 4, t, HERE, HERE), answers[t as usize]);
            assert_eq!(forward.heard(2, 4, t, HERE, HERE), answers[t as usize]);
        }
        // A different seed is a different sequence.
        let spec = CommsSpec {
            loss,
            ..CommsSpec::default()
        };
        let mut reseeded = Links::new(&spec, SEED + 1, 3);
        let same = (0..3000)
            .filter(|&t| reseeded.heard(2, 4, t, HERE, HERE) == answers[t as usize])
            .count();
        assert!(same < 2900, "{same} of 3000 agree across seeds");
    }
}

#[test]
fn burst_chain_has_its_stationary_share_mean_burst_and_loss_rate() {
    let b = Burst {
        p_enter: 0.02,
        p_exit: 0.1,
    };
    let (rate_bad, rate_good) = (0.8, 0.1);
    let mut l = links(LossModel::Burst {
        p_enter: b.p_enter,
        p_exit: b.p_exit,
        rate_bad,
        rate_good,
    });
    let ticks = 200_000;
    let states: Vec<bool> = (0..ticks).map(|t| l.burst_state(1, 0, t, b)).collect();
    // The cache follows the chain's definition.
    for t in [0, 1, 2, 57, 999] {
        assert_eq!(
            states[t as usize],
            burst_bad(SEED, 3, 1, 0, t, b),
            "tick {t}"
        );
    }
    let pi = b.p_enter / (b.p_enter + b.p_exit);
    let bad = states.iter().filter(|&&s| s).count() as f64 / ticks as f64;
    // Correlated samples: allow for a mixing time of ~1/(p_enter + p_exit).
    let eff = ticks as f64 * (b.p_enter + b.p_exit) / 2.0;
    assert!(within(bad, pi, eff), "bad share {bad} against {pi}");
    let bursts = states.windows(2).filter(|w| !w[0] && w[1]).count() as f64;
    let mean_burst = states.iter().filter(|&&s| s).count() as f64 / bursts;
    assert!(
        (mean_burst - 1.0 / b.p_exit).abs() < 1.0,
        "mean burst {mean_burst}"
    );
    let expected = pi * rate_bad + (1.0 - pi) * rate_good;
    let x = loss_rate(&mut l, 1, 0, ticks);
    assert!((x - expected).abs() < 0.02, "loss {x} against {expected}");
    // Another link runs its own chain.
    let other: Vec<bool> = (0..ticks).map(|t| l.burst_state(0, 1, t, b)).collect();
    let both = states
        .iter()
        .zip(&other)
        .filter(|(x, y)| **x && **y)
        .count();
    assert!((both as f64 / ticks as f64 - pi * pi).abs() < 0.01);
}

#[test]
fn range_hears_within_the_range_only() {
    let mut l = links(LossModel::Range { range: 0.3 });
    let near = Point::new(0.29, 0.0);
    let far = Point::new(0.2, 0.25);
    assert!(l.heard(0, 1, 5, HERE, near));
    assert!(l.heard(1, 0, 5, near, HERE));
    assert!(!l.heard(0, 1, 5, HERE, far));
    assert!(!l.heard(1, 0, 6, far, HERE));
}

#[test]
fn partitions_cut_between_groups_during_their_window_only() {
    let spec = CommsSpec {
        partitions: vec![Partition {
            from: 10,
            to: 20,
            groups: vec![vec![0, 1], vec![2, 3]],
        }],
        ..CommsSpec::default()
    };
    let mut l = Links::new(&spec, SEED, 0);
    let mut h = |f, t, k| l.heard(f, t, k, HERE, HERE);
    assert!(h(0, 2, 9) && h(2, 0, 20), "outside the window");
    assert!(!h(0, 2, 10) && !h(3, 1, 19), "across groups");
    assert!(h(0, 1, 15) && h(3, 2, 15), "within a group");
    assert!(!h(4, 0, 15) && !h(2, 4, 15), "in no group: cut off");
    assert!(h(4, 0, 25));
}

/// The chance of a silence is the link model's own: for independent loss
/// `rate^(links · ticks)`; for bursts the fraction of ticks from which a
/// link of [`Links`] loses every message of the next `ticks`, within
/// statistical bounds; none for perfect links, certain for a range or a
/// scenario with partitions.
#[test]
fn the_chance_of_a_silence_is_the_link_models_own() {
    let iid = Silence::of(&CommsSpec {
        loss: LossModel::Iid { rate: 0.3 },
        ..CommsSpec::default()
    });
    assert!((iid.chance(2, 10) - 0.3f64.powi(20)).abs() < 1e-18);
    assert_eq!(iid.chance(3, 0), 1.0);
    assert_eq!(Silence::of(&CommsSpec::default()).chance(1, 1), 0.0);
    let range = LossModel::Range { range: 0.3 };
    assert_eq!(
        Silence::of(&CommsSpec {
            loss: range,
            ..CommsSpec::default()
        }),
        Silence::Unbounded
    );
    let cut = CommsSpec {
        partitions: vec![Partition {
            from: 5,
            to: 9,
            groups: vec![vec![0]],
        }],
        ..CommsSpec::default()
    };
    assert_eq!(Silence::of(&cut).chance(4, 100), 1.0);
    let loss = LossModel::Burst {
        p_enter: 0.05,
        p_exit: 0.2,
        rate_bad: 0.9,
        rate_good: 0.1,
    };
    let burst = Silence::of(&CommsSpec {
        loss: loss.clone(),
        ..CommsSpec::default()
    });
    let mut l = links(loss);
    let n = 200_000;
    let lost: Vec<bool> = (0..n).map(|t| !l.heard(0, 1, t, HERE, HERE)).collect();
    for s in [1, 3, 6] {
        let runs = lost.windows(s).filter(|w| w.iter().all(|&x| x)).count();
        let x = runs as f64 / (n as usize - s + 1) as f64;
        let p = burst.chance(1, s as Tick);
        // Overlapping windows are correlated: a looser bound than 5 σ of
        // independent draws, still far tighter than the chance itself.
        assert!((x - p).abs() < 0.1 * p, "{s} ticks: {x} against {p}");
        assert!((burst.chance(3, s as Tick) - p.powi(3)).abs() < 1e-15);
    }
}
