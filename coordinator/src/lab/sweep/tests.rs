//! Tests of resolving a sweep's points: grid order, the trial override,
//! fingerprints, and the errors a bad `--set` gives.

use super::*;

/// A 3-UAV target-policy scenario with a crash at tick 40.
const TEXT: &str = "name = \"tiny\"\nticks = 100\nwarmup = 10\n\n[area]\nr_sensor = 0.1\n\n[uav]\ncount = 3\nspeed = 0.2\n\n[policy]\npolicy = \"target\"\n\n[[failures]]\nuav = 2\ntick = 40\nkind = \"crash\"\n";

fn source(text: &str) -> Source {
    Source {
        name: "tiny".into(),
        path: "s.toml".into(),
        text: text.into(),
        weights: Box::new(|w| Err(format!("no weights file {w}"))),
    }
}

fn prepared(sets: &[&str]) -> Result<Sweep, SweepError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    prepare(&source(TEXT), &sets, None)
}

fn error(sets: &[&str]) -> String {
    match prepared(sets) {
        Ok(_) => panic!("{sets:?} accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn points_follow_grid_order_first_parameter_slowest() {
    let s = prepared(&["uav.count=3,4,5", "failures.0.tick=20,50"]).unwrap();
    let got: Vec<(u32, i64)> = s
        .points
        .iter()
        .map(|p| (p.scenario.uav.count, p.scenario.failures[0].tick))
        .collect();
    assert_eq!(got, [(3, 20), (3, 50), (4, 20), (4, 50), (5, 20), (5, 50)]);
    assert_eq!(
        s.points[3].values,
        [serde_json::json!(4), serde_json::json!(50)]
    );
    assert!(s.points.iter().enumerate().all(|(i, p)| p.index == i));
}

#[test]
fn trials_override_every_point_and_changes_its_fingerprint() {
    let sets = ["ticks=100,200".to_string()];
    let own = prepare(&source(TEXT), &sets, None).unwrap();
    let ten = prepare(&source(TEXT), &sets, Some(10)).unwrap();
    assert!(own.points.iter().all(|p| p.scenario.trials == 1));
    assert!(ten.points.iter().all(|p| p.scenario.trials == 10));
    assert_ne!(own.points[0].fingerprint, ten.points[0].fingerprint);
    assert_ne!(own.points[0].fingerprint, own.points[1].fingerprint);
    let again = prepare(&source(TEXT), &sets, None).unwrap();
    assert_eq!(own.points[1].fingerprint, again.points[1].fingerprint);
    // Any edit of the scenario shows, even one no parameter touches.
    let edited = prepare(
        &source(&TEXT.replace("speed = 0.2", "speed = 0.1")),
        &sets,
        None,
    );
    assert_ne!(
        own.points[0].fingerprint,
        edited.unwrap().points[0].fingerprint
    );
}

#[test]
fn a_bad_value_names_its_argument_and_the_usual_scenario_error() {
    let e = error(&["uav.count=3,0"]);
    assert!(
        e.starts_with("--set uav.count=3,0, value 0: s.toml:9: field `uav.count` = 0"),
        "{e}"
    );
    let e = error(&["uav.start=corner,nowhere"]);
    assert!(
        e.starts_with("--set uav.start=corner,nowhere, value nowhere: s.toml:"),
        "{e}"
    );
    assert!(e.contains("`uav.start`") && e.contains("nowhere"), "{e}");
}

#[test]
fn a_path_the_schema_lacks_is_the_usual_unknown_field() {
    let e = error(&["uav.cout=3"]);
    assert!(e.starts_with("--set uav.cout=3, value 3: s.toml:"), "{e}");
    assert!(e.contains("field `uav.cout`: unknown field `cout`"), "{e}");
    // A table the file does not have, but the schema does, is fine.
    let s = prepared(&["comms.suspect_after=5,20"]).unwrap();
    assert_eq!(s.points[1].scenario.comms.suspect_after, 20);
    let s = prepared(&[r#"comms.loss={model="iid",rate=0.1},{model="range",range=0.3}"#]).unwrap();
    assert_eq!(s.points.len(), 2);
}

#[test]
fn a_path_through_nothing_names_its_argument() {
    let e = error(&["failures.3.tick=5"]);
    assert_eq!(
        e,
        "--set failures.3.tick=5: `failures` has 1 entry, numbered from 0: there is no entry 3"
    );
}

#[test]
fn an_error_in_another_field_names_the_point() {
    // Shortening the run leaves the planned crash at tick 40 outside it.
    let e = error(&["ticks=100,30"]);
    assert!(
        e.starts_with("at ticks = 30: s.toml:17: field `failures[0].tick` = 40"),
        "{e}"
    );
}

#[test]
fn the_grid_is_refused_before_it_is_built_when_too_large_or_doubled() {
    let many: Vec<String> = (1..=101).map(|i| i.to_string()).collect();
    let a = format!("ticks={}", many.join(","));
    let b = format!("warmup={}", many.join(","));
    let e = error(&[&a, &b]);
    assert!(e.contains("101 × 101"), "{e}");
    let e = error(&["failures.0.tick=20", "failures[0].tick=30"]);
    assert!(e.contains("the same field"), "{e}");
    assert!(matches!(prepared(&[]), Err(SweepError::NoParameters)));
}

#[test]
fn fnv1a_matches_its_published_test_vectors() {
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
}
