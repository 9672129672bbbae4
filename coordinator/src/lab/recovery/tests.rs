//! Tests of the recovery metric on synthetic max-age series, each built
//! tick by tick from a rule `f(tick)`.

use super::*;
use surveil_world::failure::FailureKind;

/// The series of ticks `1..=ticks` with max age `f(tick)`.
fn series(ticks: Tick, f: impl Fn(Tick) -> Tick) -> Vec<Tick> {
    (1..=ticks).map(f).collect()
}

fn crash(uav: UavId, tick: Tick) -> Event {
    Event {
        tick,
        kind: EventKind::Failure {
            uav,
            kind: FailureKind::Crash,
        },
    }
}

/// Flat at 100; a crash at 500 lets the max age climb one a tick to 300
/// at tick 700; at 701 it is back at 100.
fn step_up_and_back(t: Tick) -> Tick {
    match t {
        ..500 => 100,
        500..=700 => 100 + (t - 500),
        _ => 100,
    }
}

#[test]
fn a_step_up_and_back_recovers_the_tick_after_its_peak() {
    let s = series(1000, step_up_and_back);
    let r = measure_span(&s, 500, 1001).unwrap();
    assert_eq!(r.peak, 300);
    assert_eq!(r.peak_after, 200);
    assert_eq!(r.level, 100.0);
    assert_eq!(r.recovered_after, Some(201));

    let sum = summarise(&[crash(2, 500)], &[&s, &s]);
    assert_eq!(sum.len(), 1);
    let e = &sum[0];
    assert_eq!(
        (e.event.as_str(), e.tick, e.until),
        ("UAV 2 crash", 500, 1001)
    );
    assert_eq!((e.trials, e.recovered), (2, 2));
    assert_eq!((e.peak_mean, e.level_mean), (300.0, 100.0));
    assert_eq!(e.recovery_ticks_mean, Some(201.0));
    assert_eq!(e.recovery_ticks, vec![Some(201), Some(201)]);
}

#[test]
fn unbounded_growth_never_recovers_and_says_so() {
    // The dead UAV's region is never flown over again.
    let s = series(1000, |t| if t < 500 { 100 } else { 100 + (t - 500) });
    let r = measure_span(&s, 500, 1001).unwrap();
    assert_eq!(r.peak, 600);
    assert_eq!(r.recovered_after, None);

    let ok = series(1000, step_up_and_back);
    let sum = summarise(&[crash(1, 500)], &[&s, &ok]);
    let e = &sum[0];
    assert_eq!((e.trials, e.recovered), (2, 1));
    assert_eq!(e.recovery_ticks, vec![None, Some(201)]);
    // The mean is over the trials that recovered only.
    assert_eq!(e.recovery_ticks_mean, Some(201.0));

    let never = summarise(&[crash(1, 500)], &[&s]);
    let json = serde_json::to_value(&never[0]).unwrap();
    assert_eq!(json["recovery_ticks_mean"], serde_json::Value::Null);
    assert_eq!(json["recovered"], 0);
}

#[test]
fn a_rising_tail_with_dips_never_recovers() {
    // Growth of one a tick with a 20 % dip every 10th tick: after the
    // peak the next dip falls within 10 % of the tail's median, but the
    // tail is still climbing.
    let s = series(1000, |t| {
        let grown = 100 + (t - 500).max(0);
        if t % 10 == 0 { grown * 8 / 10 } else { grown }
    });
    let r = measure_span(&s, 500, 1001).unwrap();
    assert_eq!(r.recovered_after, None, "{r:?}");
}

#[test]
fn two_events_each_keep_their_own_span() {
    // A crash at 300 peaks at 400 and settles at 150 by tick 401; a second
    // crash at 600 peaks at 900 and settles at 200 from tick 801.
    let s = series(1000, |t| match t {
        ..300 => 100,
        300..=400 => 300 + (t - 300),
        401..600 => 150,
        600..=800 => 700 + (t - 600),
        _ => 200,
    });
    let sum = summarise(&[crash(0, 300), crash(3, 600)], &[&s]);
    let (a, b) = (&sum[0], &sum[1]);
    assert_eq!((a.until, a.peak_mean, a.level_mean), (600, 400.0, 150.0));
    assert_eq!(a.recovery_ticks, vec![Some(101)]);
    assert_eq!((b.event.as_str(), b.until), ("UAV 3 crash", 1001));
    assert_eq!((b.peak_mean, b.level_mean), (900.0, 200.0));
    assert_eq!(b.recovery_ticks, vec![Some(201)]);
}

#[test]
fn the_level_is_the_new_one_not_the_old() {
    // Settled at 100 before the crash, at 150 after it (one UAV fewer):
    // recovered when back near 150, never back near 100.
    let s = series(1000, |t| match t {
        ..500 => 100,
        500..=600 => 200 + (t - 500),
        _ => 150,
    });
    let r = measure_span(&s, 500, 1001).unwrap();
    assert_eq!(r.level, 150.0);
    assert_eq!(r.recovered_after, Some(101));
}

#[test]
fn the_band_is_ten_percent_above_the_level() {
    // A decay after the peak: 300, 250, ..., 112 (+12 %), 109 (+9 %), 100.
    let decay = [300, 250, 200, 160, 125, 112, 109, 105];
    let s = series(400, |t| match t {
        ..100 => 100,
        100..=107 => decay[(t - 100) as usize],
        _ => 100,
    });
    let r = measure_span(&s, 100, 401).unwrap();
    assert_eq!(r.recovered_after, Some(6), "the first tick at 109");
}

#[test]
fn an_event_without_effect_recovers_at_once() {
    let s = series(400, |t| 100 + t % 7);
    let r = measure_span(&s, 100, 401).unwrap();
    assert_eq!(r.recovered_after, Some(0));
    assert!(measure_span(&s, 500, 600).is_none(), "after the run");
}

#[test]
fn events_are_read_from_the_scenario_and_labelled_by_scenario_ids() {
    let text = "ticks = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 3\nspeed = 0.2\n[policy]\npolicy = \"target\"\n[[failures]]\nuav = 2\ntick = 40\nkind = \"crash\"\n[[failures]]\nuav = 0\ntick = 10\nkind = \"silent\"\n[[comms.partitions]]\nfrom = 20\nto = 60\ngroups = [[0], [1, 2]]\n";
    let sc = Scenario::parse(text, std::path::Path::new("e.toml")).unwrap();
    let ev = events(&sc);
    let labels: Vec<(Tick, String, bool)> = ev
        .iter()
        .map(|e| (e.tick, e.label(), e.measured()))
        .collect();
    assert_eq!(
        labels,
        [
            (10, "UAV 0 goes silent".to_owned(), true),
            (20, "partition starts".to_owned(), false),
            (40, "UAV 2 crash".to_owned(), true),
            (60, "partition heals".to_owned(), true),
        ]
    );
    let two = text.replace(
        "groups = [[0], [1, 2]]\n",
        "groups = [[0], [1, 2]]\n[[comms.partitions]]\nfrom = 70\nto = 80\ngroups = [[0, 1]]\n",
    );
    let sc = Scenario::parse(&two, std::path::Path::new("e.toml")).unwrap();
    let last = events(&sc).last().unwrap().label();
    assert_eq!(last, "partition 1 heals");
}

/// A run's summary carries the recovery after each planned failure, and
/// its max-age picture marks it; a run without events has no `recovery`
/// key at all, so summaries written before it existed stay the same.
#[test]
fn summaries_and_plots_carry_recovery_only_with_events() {
    use crate::lab::experiment::{RunOptions, run_scenario};
    let base = "ticks = 300\nwarmup = 50\ntrials = 2\n[area]\nr_sensor = 0.05\n[uav]\ncount = 3\nspeed = 0.1\n[policy]\npolicy = \"target\"\n";
    let quiet = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let sc = Scenario::parse(base, std::path::Path::new("r.toml")).unwrap();
    let plain = run_scenario(&sc, "plain", &quiet).unwrap();
    assert!(plain.events.is_empty());
    let json = crate::lab::output::summary_json(&plain);
    assert!(!json.contains("recovery"), "{json}");

    let crash = format!("{base}[[failures]]\nuav = 2\ntick = 150\nkind = \"crash\"\n");
    let sc = Scenario::parse(&crash, std::path::Path::new("r.toml")).unwrap();
    let r = run_scenario(&sc, "crash", &quiet).unwrap();
    let rec = &r.summary.variants[0].recovery;
    assert_eq!(rec.len(), 1);
    assert_eq!(
        (rec[0].event.as_str(), rec[0].tick, rec[0].until),
        ("UAV 2 crash", 150, 301)
    );
    assert_eq!(rec[0].trials, 2);
    let dir = crate::lab::plot::test_support::Scratch::new("recovery-marks");
    crate::lab::output::write_all(&r, &dir.0).unwrap();
    let svg = std::fs::read_to_string(dir.0.join("max_age.svg")).unwrap();
    assert!(svg.contains("UAV 2 crash"), "no marker label");
}
