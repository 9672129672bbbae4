//! The scenario loader names the file, the field and the value of every
//! mistake, in one line.

use std::path::Path;
use surveil_coordinator::lab::scenario::{Scenario, ScenarioLoadError};

const GOOD: &str = r#"
ticks = 100
warmup = 10
[area]
r_sensor = 0.1
[uav]
count = 2
speed = 0.2
[policy]
policy = "target"
"#;

fn err(text: &str) -> String {
    let e = Scenario::parse(text, Path::new("bad.toml")).expect_err("must be rejected");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert!(msg.starts_with("bad.toml"), "names the file: {msg}");
    msg
}

#[test]
fn good_scenario_loads() {
    let sc = Scenario::parse(GOOD, Path::new("good.toml")).unwrap();
    assert_eq!(sc.grid().len(), 25);
    assert_eq!(sc.lower_bound(), 12.5);
}

/// The bound is `cells · c / (UAVs · V)`: twice the speed halves it, half
/// the speed doubles it.
#[test]
fn the_lower_bound_scales_with_speed() {
    let at = |v: &str| {
        Scenario::parse(
            &GOOD.replace("speed = 0.2", &format!("speed = {v}")),
            Path::new("g.toml"),
        )
        .unwrap()
        .lower_bound()
    };
    assert_eq!(at("0.4"), 6.25);
    assert_eq!(at("0.1"), 25.0);
}

#[test]
fn unknown_field_is_named() {
    let msg = err(&GOOD.replace("count = 2", "count = 2\nsped = 1"));
    assert!(
        msg.contains("uav.sped") && msg.contains("unknown field"),
        "{msg}"
    );
}

#[test]
fn wrong_type_names_field_and_value() {
    let msg = err(&GOOD.replace("speed = 0.2", "speed = \"fast\""));
    assert!(msg.contains("uav.speed") && msg.contains("fast"), "{msg}");
}

#[test]
fn negative_speed_is_rejected() {
    let msg = err(&GOOD.replace("speed = 0.2", "speed = -0.2"));
    assert!(msg.contains("uav.speed") && msg.contains("-0.2"), "{msg}");
}

#[test]
fn zero_cells_is_rejected() {
    let msg = err(&GOOD.replace("r_sensor = 0.1", "r_sensor = 5.0"));
    assert!(
        msg.contains("area.r_sensor") && msg.contains("wider than the area"),
        "{msg}"
    );
}

#[test]
fn more_uavs_than_cells_is_rejected() {
    let msg = err(&GOOD.replace("count = 2", "count = 26"));
    assert!(msg.contains("uav.count") && msg.contains("26"), "{msg}");
}

#[test]
fn unknown_policy_is_named() {
    let msg = err(&GOOD.replace("\"target\"", "\"tagret\""));
    assert!(
        msg.contains("policy.policy") && msg.contains("tagret"),
        "{msg}"
    );
}

#[test]
fn warmup_must_leave_a_window() {
    let msg = err(&GOOD.replace("warmup = 10", "warmup = 100"));
    assert!(msg.contains("warmup") && msg.contains("100"), "{msg}");
}

#[test]
fn missing_field_names_its_table() {
    let msg = err(&GOOD.replace("count = 2\n", ""));
    assert!(
        msg.contains("`uav.count`") && msg.contains("missing"),
        "{msg}"
    );
}

#[test]
fn explicit_starts_need_one_position_per_uav() {
    let msg = err(&GOOD.replace(
        "speed = 0.2",
        "speed = 0.2\nstart = \"explicit\"\npositions = [[0.1, 0.1]]",
    ));
    assert!(msg.contains("uav.positions"), "{msg}");
}

#[test]
fn duplicate_variant_names_are_rejected() {
    let text = GOOD.replace(
        "[policy]\npolicy = \"target\"",
        "[[variants]]\npolicy = { policy = \"target\" }\n[[variants]]\npolicy = { policy = \"target\" }",
    );
    let msg = err(&text);
    assert!(msg.contains("variants[1].name"), "{msg}");
}

#[test]
fn unreadable_file_is_a_read_error() {
    let e = Scenario::load(Path::new("/nonexistent/surveil/x.toml")).unwrap_err();
    assert!(matches!(e, ScenarioLoadError::Read { .. }));
}
