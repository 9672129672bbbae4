//! Recovery from a crash, with perfect and lossy links, on the shipped
//! `table1-5` (five UAVs, 25×25 cells, MRP against SD) with UAV 2 crashed
//! at tick 1000, 5000 ticks of which 2500 are warm-up, and fewer trials
//! than the shipped 50. Four survivors give a lower bound of 625 / 4 =
//! 156.25 ticks.
//!
//! The agents must find out themselves (ten ticks of silence) and SD must
//! re-plan over the four it believes alive; every run mode must give the
//! same bytes. Switched off (`replan = false`, or `suspect_after` longer
//! than the run) SD's mean worst age is 4139.5 and the first test fails.

use crate::common::{deterministic, options, test_prefix};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use surveil_coordinator::lab::experiment::summary::{RunResults, VariantSummary};
use surveil_coordinator::lab::experiment::{RunOptions, run_scenario};
use surveil_coordinator::lab::scenario::Scenario;
use surveil_coordinator::runtime::{inline, processes, threads};

const BOUND: f64 = 625.0 / 4.0;
const TRIALS: u32 = 4;

fn shipped() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/table1-5.toml")
}

/// The shipped scenario with the crash, `trials` trials and `comms`
/// (a `[comms]` table, or nothing).
fn scenario(trials: u32, comms: &str) -> Scenario {
    let path = shipped();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let line = match line.split(" = ").next() {
            Some("trials") => format!("trials = {trials}"),
            Some("ticks") => "ticks = 5000".into(),
            Some("warmup") => "warmup = 2500".into(),
            _ => line.to_owned(),
        };
        out.push_str(&line);
        out.push('\n');
    }
    assert_eq!(
        out.matches("= 5000").count() + out.matches("= 2500").count(),
        2,
        "{out}"
    );
    out.push_str("\n[[failures]]\nuav = 2\ntick = 1000\nkind = \"crash\"\n");
    out.push_str(comms);
    Scenario::parse(&out, &path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(sc: &Scenario) -> RunResults {
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    run_scenario(sc, "table1-5-crash", &opts).unwrap()
}

fn variant<'a>(r: &'a RunResults, name: &str) -> &'a VariantSummary {
    let v = r.summary.variants.iter().find(|v| v.name == name).unwrap();
    eprintln!(
        "{name}: worst ages {:?} (mean {}), disagreeing ticks {}, {:?}",
        v.worst_ages, v.worst_age_mean, v.plan_disagreeing_ticks, v.messages
    );
    v
}

fn lossless() -> &'static RunResults {
    static R: OnceLock<RunResults> = OnceLock::new();
    R.get_or_init(|| run(&scenario(TRIALS, "")))
}

/// Trial 0 of every variant: the same bytes in inline, threads and
/// processes mode.
fn assert_modes_agree(sc: &Scenario, tag: &str) {
    for v in sc.variants() {
        let s = sc.trial(&v, sc.seed, 0);
        let reference = deterministic(&inline::run_trial(&s));
        let t = threads::run_trial(&s).unwrap();
        // A missed deadline is the machine's doing, not a mode's: said
        // as such before the bytes are compared.
        assert_eq!(t.events.deadline_misses, 0, "{}: threads missed", v.name);
        assert_eq!(deterministic(&t), reference, "{}: threads", v.name);
        let prefix = test_prefix(tag);
        let p = processes::run_trial(&s, &options(&prefix)).unwrap();
        assert_eq!(p.events.deadline_misses, 0, "{}: processes missed", v.name);
        assert_eq!(deterministic(&p), reference, "{}: processes", v.name);
    }
}

/// Every live agent declares UAV 2 at 1010 (last heard at 1000, ten
/// ticks of silence), SD's four agree on a new plan at that very tick,
/// and both policies recover: SD within 1.3×, MRP within 2.5× the bound.
#[test]
fn after_a_crash_sd_replans_at_detection_and_both_policies_recover() {
    let r = lossless();
    let sd = variant(r, "sd");
    assert!(sd.worst_age_mean <= 1.3 * BOUND, "sd {}", sd.worst_age_mean);
    // The ratio is of the four survivors' bound, the fleet's beside it.
    let s = &r.summary;
    assert_eq!((s.alive_lower_bound, s.alive_uavs), (Some(BOUND), Some(4)));
    assert_eq!(s.lower_bound, 125.0);
    assert_eq!(sd.ratio, sd.worst_age_mean / BOUND);
    assert_eq!(sd.full_fleet_ratio, Some(sd.worst_age_mean / 125.0));
    assert_eq!(sd.plan_disagreeing_ticks, 0);
    for e in &sd.events {
        let by: Vec<_> = e.failures[0]
            .declared_by
            .iter()
            .map(|d| (d.by, d.tick))
            .collect();
        assert_eq!(by, vec![(0, 1010), (1, 1010), (3, 1010), (4, 1010)]);
        assert_eq!(e.plan_agreement.recoveries[0].agreed_at, Some(1010));
    }
    let mrp = variant(r, "mrp");
    assert!(
        mrp.worst_age_mean <= 2.5 * BOUND,
        "mrp {}",
        mrp.worst_age_mean
    );
}

#[test]
fn a_crash_gives_the_same_bytes_in_every_mode() {
    assert_modes_agree(&scenario(1, ""), "rec_crash");
}

/// 30 % of peer updates lost: every mode still gives the same bytes, and
/// SD stays within 1.5× of its lossless worst age.
#[test]
fn iid_loss_of_30_percent_is_identical_in_every_mode_and_sd_stays_near_lossless() {
    let comms = "[comms]\nloss = { model = \"iid\", rate = 0.3 }\n";
    let sc = scenario(TRIALS, comms);
    let v = sc.variants().into_iter().find(|v| v.name == "sd").unwrap();
    let outcomes: Vec<_> = (0..TRIALS as u64)
        .map(|t| inline::run_trial(&sc.trial(&v, sc.seed, t)))
        .collect();
    let worst: Vec<i64> = outcomes.iter().map(|o| o.metrics.worst_age).collect();
    let mean = worst.iter().sum::<i64>() as f64 / worst.len() as f64;
    let m = &outcomes[0].events.messages;
    assert!(m.lost > 0 && m.lost + m.delivered <= m.sent, "{m:?}");
    let base = variant(lossless(), "sd").worst_age_mean;
    eprintln!("sd at 30 % loss: worst ages {worst:?}, mean {mean}");
    assert!(mean <= 1.5 * base, "sd {mean} against {base}");
    assert_modes_agree(&scenario(1, comms), "iid30");
}

/// Half of all peer updates lost, and one agent's own silence as the
/// detector: peers are suspected falsely and heard again all the time,
/// yet processes mode ends (every wait is bounded) with the bytes inline
/// mode gives.
#[test]
fn iid_loss_of_half_ends_in_processes_mode_as_inline() {
    let comms = "[comms]\ndetector = \"timeout\"\nloss = { model = \"iid\", rate = 0.5 }\n";
    let sc = scenario(1, comms);
    let v = sc.variants().into_iter().find(|v| v.name == "sd").unwrap();
    let s = sc.trial(&v, sc.seed, 0);
    let i = inline::run_trial(&s);
    assert!(i.events.suspicions.false_suspicions > 0);
    let p = processes::run_trial(&s, &options(&test_prefix("iid50"))).unwrap();
    assert_eq!(deterministic(&p), deterministic(&i));
}

/// Gilbert–Elliott bursts (a fifth of the time bad) and the crash: every
/// mode gives the same bytes (gossip, relayed records and views
/// included), every copy sent is delivered, lost, addressed to the
/// crashed UAV or in flight at the end, and the planned crash is no
/// deadline miss. (False suspicions are not zero here: with the crash a
/// burst on the links left can silence a live peer to everyone for
/// longer than its window, 0.6 a trial over 10 trials at the default
/// `adapt = 2`; `agents/tests/it/links.rs` holds the claim without a crash.)
#[test]
fn bursts_and_a_crash_give_the_same_bytes_in_every_mode_and_the_counts_add_up() {
    let comms = "[comms]\nloss = { model = \"burst\", p_enter = 0.05, p_exit = 0.2 }\n";
    let sc = scenario(1, comms);
    for v in sc.variants() {
        let o = inline::run_trial(&sc.trial(&v, sc.seed, 0));
        let m = &o.events.messages;
        assert!(
            m.add_up() && m.to_failed > 0 && m.in_flight > 0,
            "{}: {m:?}",
            v.name
        );
        assert_eq!(o.events.deadline_misses, 0, "{}", v.name);
    }
    assert_modes_agree(&sc, "burst");
}
