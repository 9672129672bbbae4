//! Tests of `--set` parsing and of writing values into scenario text.

use super::*;

fn values(arg: &str) -> Vec<serde_json::Value> {
    Parameter::parse(arg)
        .unwrap()
        .values
        .iter()
        .map(to_json)
        .collect()
}

#[test]
fn both_index_spellings_are_one_path() {
    let a = FieldPath::parse("failures.0.tick").unwrap();
    let b = FieldPath::parse("failures[0].tick").unwrap();
    assert_eq!(a, b);
    assert_eq!(a.to_string(), "failures[0].tick");
    let deep = FieldPath::parse("comms.partitions[1].groups[0][2]").unwrap();
    assert_eq!(deep.to_string(), "comms.partitions[1].groups[0][2]");
    for bad in [
        "", "a..b", ".a", "a.", "0.tick", "a[x]", "a[1", "a b", "a[0]x",
    ] {
        assert!(FieldPath::parse(bad).is_err(), "{bad:?} accepted");
    }
}

#[test]
fn values_split_at_top_level_commas_only() {
    use serde_json::json;
    assert_eq!(
        values("comms.loss.rate=0,0.1, 0.5"),
        [json!(0), json!(0.1), json!(0.5)]
    );
    assert_eq!(
        values(r#"comms.loss={model="iid",rate=0.1},{ model = "range", range = 0.3 }"#),
        [
            json!({"model": "iid", "rate": 0.1}),
            json!({"model": "range", "range": 0.3})
        ]
    );
    assert_eq!(
        values(r#"x=[1,2],"a,b",'c,d',corner,true"#),
        [
            json!([1, 2]),
            json!("a,b"),
            json!("c,d"),
            json!("corner"),
            json!(true)
        ]
    );
    assert_eq!(
        values(r#"x="say \"hi\", then go""#),
        [json!("say \"hi\", then go")]
    );
}

#[test]
fn bad_arguments_name_themselves_and_the_fault() {
    for (arg, want) in [
        ("uav.count", "PATH=V1"),
        ("uav.count=3,,5", "empty value"),
        ("uav.count=3,", "empty value"),
        ("uav.count=3,3", "given twice"),
        ("uav.count=[1,2", "unclosed"),
        ("uav.count=1]", "unmatched"),
        ("uav.count=\"x", "unclosed"),
        ("uav.count=1.2.3", "not a TOML value"),
        ("uav..count=1", "empty part"),
    ] {
        let e = Parameter::parse(arg).unwrap_err().to_string();
        assert!(e.starts_with(&format!("--set {arg}: ")), "{e}");
        assert!(e.contains(want), "{arg}: {e}");
    }
}

const TEXT: &str = "# a scenario\nticks = 100\n\n[uav]\ncount = 5 # five\nspeed = 0.2\n\n[[variants]]\npolicy = { policy = \"mrp\" }\n\n[[failures]]\nuav = 2\ntick = 40\nkind = \"crash\"\n";

fn set(path: &str, value: &str) -> Result<String, String> {
    let mut doc: DocumentMut = TEXT.parse().unwrap();
    let v = parse_value(value).unwrap();
    apply(&mut doc, &FieldPath::parse(path).unwrap(), &v)?;
    Ok(doc.to_string())
}

#[test]
fn values_land_in_place_and_other_lines_stay() {
    let out = set("uav.count", "3").unwrap();
    assert_eq!(out.lines().nth(4), Some("count = 3"));
    assert_eq!(
        out.lines().count(),
        TEXT.lines().count(),
        "no line added or lost:\n{out}"
    );
    let out = set("failures.0.tick", "500").unwrap();
    assert_eq!(out.lines().nth(12), Some("tick = 500"));
    let out = set("variants[0].policy.w0", "-3.5").unwrap();
    let back: toml::Table = out.parse().unwrap();
    assert_eq!(back["variants"][0]["policy"]["w0"].as_float(), Some(-3.5));
    assert_eq!(out.lines().count(), TEXT.lines().count(), "{out}");
    // A table the file does not have is created.
    let out = set("comms.loss", r#"{model="iid",rate=0.1}"#).unwrap();
    let back: toml::Table = out.parse().unwrap();
    assert_eq!(back["comms"]["loss"]["rate"].as_float(), Some(0.1));
    let out = set("failures.0", r#"{uav=1,tick=7,kind="silent"}"#).unwrap();
    let back: toml::Table = out.parse().unwrap();
    assert_eq!(back["failures"][0]["tick"].as_integer(), Some(7));
}

#[test]
fn paths_through_what_is_not_there_are_refused() {
    for (path, want) in [
        (
            "failures.1.tick",
            "`failures` has 1 entry, numbered from 0: there is no entry 1",
        ),
        ("failures.tick", "give an index first"),
        ("ticks.x", "`ticks` is an integer, not a table"),
        ("uav.0", "`uav` is a table, not a list"),
        ("failures.0", "give an inline table"),
    ] {
        let e = set(path, "1").unwrap_err();
        assert!(e.contains(want), "{path}: {e}");
    }
}

#[test]
fn axis_labels_name_what_differs() {
    use crate::lab::sweep::labels::short_labels;
    let tables = values(
        "comms.loss={model=\"burst\",p_enter=0.0,p_exit=0.2},{model=\"burst\",p_enter=0.05,p_exit=0.2}",
    );
    assert_eq!(short_labels(&tables), ["p_enter=0.0", "p_enter=0.05"]);
    let lists = values(
        "failures=[],[{uav=1,tick=5,kind=\"crash\"}],[{uav=1,tick=5,kind=\"crash\"},{uav=2,tick=9,kind=\"crash\"}]",
    );
    assert_eq!(short_labels(&lists), ["none", "UAV 1", "UAVs 1, 2"]);
    let plain = values("uav.positions=[[0.5,0.5]],[[0.1,0.1],[0.9,0.9]]");
    assert_eq!(short_labels(&plain), ["1 entry", "2 entries"]);
    let numbers = values("ticks=10,20");
    assert_eq!(short_labels(&numbers), ["10", "20"]);
}

/// A table swept in one number is plotted against that number; two
/// differing fields, or a differing text, stay categories; failure lists
/// of different lengths are drawn against their lengths.
#[test]
fn tables_differing_in_one_number_give_a_numeric_axis() {
    use crate::lab::sweep::labels::{Axis, axis};
    let burst = values(
        "comms.loss={model=\"burst\",p_enter=0.0,p_exit=0.2},{model=\"burst\",p_enter=0.05,p_exit=0.2},{model=\"burst\",p_enter=0.2,p_exit=0.2}",
    );
    let numbers = |a: Axis| match a {
        Axis::Numbers { title, xs } => Some((title, xs)),
        Axis::Categories(_) => None,
    };
    assert_eq!(
        numbers(axis("comms.loss", &burst)),
        Some(("comms.loss.p_enter".into(), vec![0.0, 0.05, 0.2]))
    );
    let two = values(
        "comms.loss={model=\"burst\",p_enter=0.0,p_exit=0.2},{model=\"burst\",p_enter=0.05,p_exit=0.3}",
    );
    assert_eq!(numbers(axis("comms.loss", &two)), None);
    let text = values("comms.loss={model=\"iid\",rate=0.1},{model=\"range\",rate=0.1}");
    assert_eq!(numbers(axis("comms.loss", &text)), None);
    let lists = values(
        "failures=[],[{uav=1,tick=5,kind=\"crash\"}],[{uav=1,tick=5,kind=\"crash\"},{uav=2,tick=9,kind=\"crash\"}]",
    );
    assert_eq!(
        numbers(axis("failures", &lists)),
        Some(("failures (entries)".into(), vec![0.0, 1.0, 2.0]))
    );
}
