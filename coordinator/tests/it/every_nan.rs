//! Every number field of a scenario refuses NaN and the infinities. The
//! fields are not listed by hand: each seed scenario below is parsed and
//! written back out through the scenario's own serde types, which writes
//! every field, defaults included, and then every float in that text is
//! replaced in turn by `nan`, `inf` and `-inf`. A new float field is
//! covered as soon as a seed writes it (every policy, motion model, loss
//! model, fleet group and priority area has one here).

use std::path::Path;
use surveil_coordinator::lab::catalog;
use surveil_coordinator::lab::scenario::shipped;
use surveil_coordinator::lab::scenario::{Scenario, ScenarioLoadError};

const BASE: &str =
    "seed = 1\nticks = 100\nwarmup = 10\n[area]\nr_sensor = 0.1\n[uav]\ncount = 2\nspeed = 0.2\n";

/// Scenarios that between them write every table and every variant of
/// every tagged table.
fn seeds() -> Vec<(String, String)> {
    let policies = [
        "policy = { policy = \"target\", w0 = -5.0, distance = { dubins = { turn_radius = 0.1 } } }",
        "policy = { policy = \"sum-of-value\", w0 = -5.0 }",
        "policy = { policy = \"potential-field\" }",
        "policy = { policy = \"planning\", horizon = 2 }",
        "policy = { policy = \"random\" }",
        "policy = { policy = \"mrp\", per_uav = [{ w0 = -1.0, w1 = 1.0 }] }",
        "policy = { policy = \"mrp\", units = \"scaled\", w0 = -0.5, w1 = 0.5 }",
        "policy = { policy = \"sd\", w0 = -5.0 }",
        "policy = { policy = \"cyclic\" }",
    ];
    let mut out = vec![];
    for (i, p) in policies.iter().enumerate() {
        out.push((format!("policy {i}"), format!("{BASE}[[variants]]\n{p}\n")));
    }
    let target = "[policy]\npolicy = \"target\"\n";
    let extras = [
        "[motion]\nmodel = \"side-force\"\nmass = 1.0\nf_ymax = 5.0\n",
        "[[uav.fleet]]\ncount = 1\nspeed = 0.1\nr_sensor = 0.1\nmotion = { model = \"side-force\", mass = 1.0, f_ymax = 5.0 }\n[[uav.fleet]]\ncount = 1\n",
        "[uav2]\n",
        "[[priorities.areas]]\nrect = [0.0, 0.0, 0.5, 0.5]\nweight = 3.0\n",
        "[comms]\nloss = { model = \"iid\", rate = 0.3 }\n",
        "[comms]\nloss = { model = \"burst\", p_enter = 0.05, p_exit = 0.2, rate_bad = 1.0 }\n",
        "[comms]\nloss = { model = \"range\", range = 0.3 }\n",
        "[ages]\ninitial = \"random\"\nmax = 50\n",
    ];
    for (i, e) in extras.iter().enumerate() {
        if e.starts_with("[uav2]") {
            // Explicit positions: floats inside a list of lists.
            let text = BASE.replace(
                "speed = 0.2\n",
                "speed = 0.2\nstart = \"explicit\"\npositions = [[0.1, 0.1], [0.5, 0.5]]\n",
            );
            out.push((format!("extra {i}"), format!("{text}{target}")));
        } else {
            out.push((format!("extra {i}"), format!("{BASE}{target}{e}")));
        }
    }
    // Every shipped experiment (point-mass motion, ISIS-tuned weights ...).
    for (name, _) in catalog::EXPERIMENTS {
        let sc = shipped::scenario(name).expect("a shipped experiment loads");
        // Its weights are already applied; the file names are relative to
        // the experiments folder, which this test does not read.
        let mut v = toml::Value::try_from(&sc).unwrap();
        if let Some(vs) = v.get_mut("variants").and_then(|v| v.as_array_mut()) {
            for x in vs {
                x.as_table_mut().unwrap().remove("weights");
            }
        }
        out.push((name.to_string(), toml::to_string(&v).unwrap()));
    }
    out
}

/// Dotted-path lists of every float leaf of `v`.
fn floats(v: &toml::Value, at: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    match v {
        toml::Value::Float(_) => out.push(at.clone()),
        toml::Value::Table(t) => {
            for (k, x) in t {
                at.push(PathStep::Key(k.clone()));
                floats(x, at, out);
                at.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(PathStep::Index(i));
                floats(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn at_mut<'a>(v: &'a mut toml::Value, path: &[PathStep]) -> &'a mut toml::Value {
    path.iter().fold(v, |v, s| match s {
        PathStep::Key(k) => v.get_mut(k.as_str()).unwrap(),
        PathStep::Index(i) => v.get_mut(*i).unwrap(),
    })
}

fn shown(path: &[PathStep]) -> String {
    path.iter()
        .map(|s| match s {
            PathStep::Key(k) => format!(".{k}"),
            PathStep::Index(i) => format!("[{i}]"),
        })
        .collect::<String>()
        .trim_start_matches('.')
        .to_owned()
}

#[test]
fn every_float_field_refuses_nan_and_the_infinities() {
    let file = Path::new("nan.toml");
    let mut accepted = vec![];
    let mut fields = 0;
    for (seed, text) in seeds() {
        let sc = Scenario::parse(&text, file)
            .unwrap_or_else(|e| panic!("seed {seed} does not load: {e}\n{text}"));
        // Written back out whole: every field, defaults included.
        let whole: toml::Value = toml::from_str(&toml::to_string(&sc).unwrap()).unwrap();
        let back = toml::to_string(&whole).unwrap();
        if let Err(e) = Scenario::parse(&back, file) {
            panic!("seed {seed} does not survive being written out: {e}\n{back}");
        }
        let mut paths = vec![];
        floats(&whole, &mut vec![], &mut paths);
        for path in paths {
            fields += 1;
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut v = whole.clone();
                *at_mut(&mut v, &path) = toml::Value::Float(bad);
                let text = toml::to_string(&v).unwrap();
                match Scenario::parse(&text, file) {
                    Err(ScenarioLoadError::Invalid { .. } | ScenarioLoadError::Parse { .. }) => {}
                    Err(e) => accepted.push(format!("{seed}: {} = {bad}: {e}", shown(&path))),
                    Ok(_) => accepted.push(format!("{seed}: {} = {bad} accepted", shown(&path))),
                }
            }
        }
    }
    assert!(fields > 100, "only {fields} float fields seen");
    assert!(accepted.is_empty(), "\n{}", accepted.join("\n"));
}
