//! A sweep's results: `sweep.json` (every point's values and per-variant
//! figures), `sweep.csv` (one row per point and variant), the worst-age
//! picture and the table `surveil sweep` prints.
//!
//! A point's figures per variant are those of its `summary.json` (what
//! `surveil run` would write for that point) without the policy and
//! motion settings, which the swept values already say, plus the point's
//! lower bound, which moves with the swarm, the speed or the area.

use super::Sweep;
use super::labels::cell;
use crate::files::write_atomic;
use crate::lab::experiment::summary::RunResults;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// A swept parameter: its path (as scenario errors name fields) and its
/// values, as JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParameterSpec {
    pub path: String,
    pub values: Vec<Value>,
}

impl ParameterSpec {
    /// The parameters of `sweep`, in `--set` order.
    pub fn of(sweep: &Sweep) -> Vec<Self> {
        sweep
            .parameters
            .iter()
            .map(|p| ParameterSpec {
                path: p.path.to_string(),
                values: p.values.iter().map(super::set::to_json).collect(),
            })
            .collect()
    }

    /// `PATH=V1,V2,...`, as `--set` takes it.
    pub fn arg(&self) -> String {
        let v: Vec<String> = self.values.iter().map(Value::to_string).collect();
        format!("{}={}", self.path, v.join(","))
    }
}

/// A point's values, parameter path to value, in `--set` order (a JSON
/// object whose keys keep that order).
#[derive(Clone, Debug, PartialEq)]
pub struct Values(pub Vec<(String, Value)>);

impl Serialize for Values {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Values {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = Values;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of parameter values")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut a: A) -> Result<Values, A::Error> {
                let mut out = vec![];
                while let Some(kv) = a.next_entry()? {
                    out.push(kv);
                }
                Ok(Values(out))
            }
        }
        d.deserialize_map(Visit)
    }
}

/// One variant at one point.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PointVariant {
    pub name: String,
    pub trials: u32,
    pub worst_age_mean: f64,
    pub worst_age_std: f64,
    pub worst_age_min: i64,
    pub worst_age_max: i64,
    /// The point's lower bound on the worst age (the full fleet's).
    pub lower_bound: f64,
    /// With planned failures: the bound of the UAVs alive over the
    /// measured window, which `ratio` is of.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alive_lower_bound: Option<f64>,
    /// The point's cyclic bound, when it has one
    /// (`Scenario::cyclic_bound`); its ratio is the figure `cyclic_ratio`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyclic_bound: Option<f64>,
    /// With an energy model: the long-run bound with recharging
    /// (`Scenario::recharge_bound`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recharge_bound: Option<f64>,
    pub ratio: f64,
    /// Every other figure of the variant's summary (mean ages, plan
    /// agreement, failures, recovery, ...), by name.
    #[serde(flatten)]
    pub figures: BTreeMap<String, Value>,
}

/// One point's results.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PointResult {
    pub values: Values,
    pub variants: Vec<PointVariant>,
}

/// Summary fields that are settings, or that [`PointVariant`] holds by name.
const NOT_FIGURES: [&str; 8] = [
    "name",
    "policy",
    "motion",
    "worst_age_mean",
    "worst_age_std",
    "worst_age_min",
    "worst_age_max",
    "ratio",
];

impl PointResult {
    /// The results of the point with `values` of the parameters at `paths`.
    pub fn of(paths: &[String], values: &[Value], results: &RunResults) -> Self {
        let values = paths
            .iter()
            .zip(values)
            .map(|(p, v)| (p.clone(), v.clone()))
            .collect();
        let bound = results.summary.lower_bound;
        let alive = results.summary.alive_lower_bound;
        let cyclic = results.summary.cyclic_bound;
        let recharge = results.summary.recharge_bound;
        let variants = results
            .summary
            .variants
            .iter()
            .map(|v| {
                let Ok(Value::Object(all)) = serde_json::to_value(v) else {
                    unreachable!("a variant summary is an object")
                };
                let figures = all
                    .into_iter()
                    .filter(|(k, _)| !NOT_FIGURES.contains(&k.as_str()))
                    .collect();
                PointVariant {
                    name: v.name.clone(),
                    trials: v.worst_ages.len() as u32,
                    worst_age_mean: v.worst_age_mean,
                    worst_age_std: v.worst_age_std,
                    worst_age_min: v.worst_age_min,
                    worst_age_max: v.worst_age_max,
                    lower_bound: bound,
                    alive_lower_bound: alive,
                    cyclic_bound: cyclic,
                    recharge_bound: recharge,
                    ratio: v.ratio,
                    figures,
                }
            })
            .collect();
        PointResult {
            values: Values(values),
            variants,
        }
    }
}

/// A finished sweep: what `sweep.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct SweepResults {
    pub scenario: String,
    pub parameters: Vec<ParameterSpec>,
    pub points: Vec<PointResult>,
    /// How many points `--resume` took from an earlier run (not part of
    /// `sweep.json`, which is the same either way).
    #[serde(skip)]
    pub resumed: usize,
}

/// The exact bytes of `sweep.json`.
pub fn sweep_json(r: &SweepResults) -> String {
    let mut s = serde_json::to_string_pretty(r).expect("results serialise");
    s.push('\n');
    s
}

/// The CSV cells of a variant beyond its name: the named figures, every
/// other scalar figure, and each recovery event's scalar figures as
/// `recovery[i].FIELD`. Per-trial lists stay in `sweep.json`.
fn cells(v: &PointVariant) -> Vec<(String, String)> {
    let mut out = vec![
        ("trials".into(), v.trials.to_string()),
        ("worst_age_mean".into(), v.worst_age_mean.to_string()),
        ("worst_age_std".into(), v.worst_age_std.to_string()),
        ("worst_age_min".into(), v.worst_age_min.to_string()),
        ("worst_age_max".into(), v.worst_age_max.to_string()),
        ("lower_bound".into(), v.lower_bound.to_string()),
        ("ratio".into(), v.ratio.to_string()),
    ];
    if let Some(b) = v.alive_lower_bound {
        out.push(("alive_lower_bound".into(), b.to_string()));
    }
    if let Some(b) = v.cyclic_bound {
        out.push(("cyclic_bound".into(), b.to_string()));
    }
    if let Some(b) = v.recharge_bound {
        out.push(("recharge_bound".into(), b.to_string()));
        let r = v.worst_age_mean / b;
        out.push(("recharge_ratio".into(), r.to_string()));
    }
    let scalar = |x: &Value| !matches!(x, Value::Array(_) | Value::Object(_));
    for (k, x) in &v.figures {
        match x {
            Value::Array(events) if k == "recovery" => {
                for (i, e) in events.iter().enumerate() {
                    for (f, y) in e.as_object().into_iter().flatten() {
                        if scalar(y) {
                            out.push((format!("recovery[{i}].{f}"), cell(y)));
                        }
                    }
                }
            }
            x if scalar(x) => out.push((k.clone(), cell(x))),
            _ => {}
        }
    }
    out
}

/// The exact bytes of `sweep.csv`: one row per point and variant, a
/// column per parameter, then `variant` and the figures ([`cells`]); a
/// figure one row lacks is left empty, and one named like a parameter
/// (`trials` when `trials` is swept) is that parameter's column already.
/// Quoted by the `csv` crate.
pub fn sweep_csv(r: &SweepResults) -> String {
    type Row<'a> = (&'a PointResult, &'a PointVariant, Vec<(String, String)>);
    let rows: Vec<Row> = r
        .points
        .iter()
        .flat_map(|p| p.variants.iter().map(move |v| (p, v, cells(v))))
        .collect();
    let mut columns: Vec<&str> = vec![];
    let swept = |k: &str| r.parameters.iter().any(|p| p.path == k);
    for (_, _, c) in &rows {
        for (k, _) in c {
            if !columns.contains(&k.as_str()) && !swept(k) {
                columns.push(k);
            }
        }
    }
    let mut w = csv::Writer::from_writer(vec![]);
    let head = r.parameters.iter().map(|p| p.path.as_str());
    let head: Vec<&str> = head
        .chain(["variant"])
        .chain(columns.iter().copied())
        .collect();
    w.write_record(&head).expect("in-memory CSV");
    for (p, v, c) in &rows {
        let mut row: Vec<String> = p.values.0.iter().map(|(_, x)| cell(x)).collect();
        row.push(v.name.clone());
        for col in &columns {
            row.push(
                c.iter()
                    .find(|(k, _)| k == col)
                    .map(|(_, x)| x.clone())
                    .unwrap_or_default(),
            );
        }
        w.write_record(&row).expect("in-memory CSV");
    }
    String::from_utf8(w.into_inner().expect("in-memory CSV")).expect("CSV of UTF-8 fields")
}

/// The table `surveil sweep` prints: a row per point and variant.
pub fn table(r: &SweepResults) -> String {
    let mut rows: Vec<Vec<String>> = vec![];
    let mut head: Vec<String> = r.parameters.iter().map(|p| p.path.clone()).collect();
    head.extend(["variant", "worst age", "std", "bound", "ratio"].map(String::from));
    let alive = r
        .points
        .iter()
        .flat_map(|p| &p.variants)
        .any(|v| v.alive_lower_bound.is_some());
    if alive {
        head.insert(head.len() - 1, "alive bound".into());
    }
    let variants = || r.points.iter().flat_map(|p| &p.variants);
    let cyclic = variants().any(|v| v.cyclic_bound.is_some());
    if cyclic {
        head.extend(["cyclic bound", "cyclic*"].map(String::from));
    }
    for p in &r.points {
        for v in &p.variants {
            let mut row: Vec<String> = p.values.0.iter().map(|(_, x)| cell(x)).collect();
            row.push(v.name.clone());
            row.push(format!("{:.1}", v.worst_age_mean));
            row.push(format!("{:.1}", v.worst_age_std));
            row.push(format!("{:.1}", v.lower_bound));
            if alive {
                let b = v.alive_lower_bound.unwrap_or(v.lower_bound);
                row.push(format!("{b:.1}"));
            }
            row.push(format!("{:.3}", v.ratio));
            if cyclic {
                let b = v.cyclic_bound;
                row.push(b.map_or(String::new(), |b| format!("{b:.1}")));
                row.push(b.map_or(String::new(), |b| format!("{:.3}", v.worst_age_mean / b)));
            }
            rows.push(row);
        }
    }
    let width = |k: usize| {
        rows.iter()
            .chain([&head])
            .map(|r| r[k].chars().count())
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..head.len()).map(width).collect();
    let texts = r.parameters.len() + 1;
    let line = |r: &[String]| {
        let cells: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(k, c)| match k < texts {
                true => format!("{c:<w$}", w = widths[k]),
                false => format!("{c:>w$}", w = widths[k]),
            })
            .collect();
        format!("  {}\n", cells.join("  ").trim_end())
    };
    let mut out = format!("{}: {} point(s)\n", r.scenario, r.points.len());
    out.push_str(&line(&head));
    for row in &rows {
        out.push_str(&line(row));
    }
    out
}

/// Writes `sweep.json`, `sweep.csv` and the worst-age picture into `dir`.
pub fn write_all(r: &SweepResults, dir: &Path) -> anyhow::Result<()> {
    write_atomic(&dir.join("sweep.json"), sweep_json(r).as_bytes())?;
    write_atomic(&dir.join("sweep.csv"), sweep_csv(r).as_bytes())?;
    write_plot(r, dir)?;
    Ok(())
}

pub use super::plots::write_plot;
