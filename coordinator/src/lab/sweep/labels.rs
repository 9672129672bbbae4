//! How a swept parameter reads on a plot's x axis: as numbers where its
//! values say one number each, else as short category labels.

use serde_json::Value;
use std::collections::BTreeMap;

/// A value as a CSV cell or a label: strings bare, `null` empty, the rest
/// as compact JSON.
pub fn cell(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => String::new(),
        other => other.to_string(),
    }
}

/// The x axis of a sweep's plot for its first parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Axis {
    /// One number per value, under this axis title: the values
    /// themselves, the one field of a table that varies between them
    /// (`comms.loss.p_enter` for Gilbert–Elliott channels differing only
    /// there), or the number of entries of lists of different lengths
    /// (`failures (entries)`).
    Numbers { title: String, xs: Vec<f64> },
    /// One label per value, in `--set` order ([`short_labels`]).
    Categories(Vec<String>),
}

/// The axis for the values `values` of the parameter `path`.
pub fn axis(path: &str, values: &[Value]) -> Axis {
    if let Some(xs) = values
        .iter()
        .map(Value::as_f64)
        .collect::<Option<Vec<f64>>>()
    {
        return Axis::Numbers {
            title: path.to_owned(),
            xs,
        };
    }
    if values.iter().all(Value::is_object) {
        let leaves: Vec<BTreeMap<String, Value>> = values.iter().map(flatten).collect();
        if let [key] = differing(&leaves)[..]
            && let Some(xs) = leaves
                .iter()
                .map(|l| l.get(key).and_then(Value::as_f64))
                .collect::<Option<Vec<f64>>>()
        {
            return Axis::Numbers {
                title: format!("{path}.{key}"),
                xs,
            };
        }
    }
    if values.iter().all(Value::is_array) {
        let xs: Vec<f64> = values
            .iter()
            .map(|v| v.as_array().map_or(0, Vec::len) as f64)
            .collect();
        let distinct = (0..xs.len()).all(|i| !xs[..i].contains(&xs[i]));
        if distinct {
            return Axis::Numbers {
                title: format!("{path} (entries)"),
                xs,
            };
        }
    }
    Axis::Categories(short_labels(values))
}

/// A table's leaves by dotted key (`loss.model`); a non-table is one leaf
/// under the empty key.
fn flatten(v: &Value) -> BTreeMap<String, Value> {
    fn walk(v: &Value, at: &str, out: &mut BTreeMap<String, Value>) {
        match v.as_object() {
            Some(o) => {
                for (k, x) in o {
                    let key = if at.is_empty() {
                        k.clone()
                    } else {
                        format!("{at}.{k}")
                    };
                    walk(x, &key, out);
                }
            }
            None => {
                out.insert(at.to_owned(), v.clone());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(v, "", &mut out);
    out
}

/// The keys whose leaves are not the same in every table (missing counts
/// as different), sorted.
fn differing(leaves: &[BTreeMap<String, Value>]) -> Vec<&String> {
    let mut keys: Vec<&String> = leaves.iter().flat_map(|l| l.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.retain(|k| leaves.windows(2).any(|w| w[0].get(*k) != w[1].get(*k)));
    keys
}

/// Axis labels for the categories `values`, short enough to read side by
/// side: tables (inline TOML tables) by the fields that differ among them
/// (`p_enter=0.05`), a nested table's fields without its key and its
/// `model` tag first (`iid rate=0.3` for `loss = {model="iid", rate=0.3}`),
/// lists whose entries name a UAV (failures) by those UAVs (`UAVs 3, 7`),
/// other lists by their length (`2 entries`),
/// anything else as [`cell`] writes it.
pub fn short_labels(values: &[Value]) -> Vec<String> {
    if values.iter().all(Value::is_object) {
        let leaves: Vec<BTreeMap<String, Value>> = values.iter().map(flatten).collect();
        let keys = differing(&leaves);
        if !keys.is_empty() {
            return leaves.iter().map(|l| label(l, &keys)).collect();
        }
    }
    if values.iter().all(Value::is_array) {
        if let Some(named) = failed_uavs(values) {
            return named
                .into_iter()
                .map(|u| match u.len() {
                    0 => "none".to_owned(),
                    1 => format!("UAV {}", u[0]),
                    _ => format!("UAVs {}", u.join(", ")),
                })
                .collect();
        }
        return values.iter().map(entries).collect();
    }
    values.iter().map(cell).collect()
}

/// One table's label from its leaves `l` at the differing `keys`: grouped
/// by their first part, a group's `model` first and bare, the others
/// `field=value` without the group's name.
fn label(l: &BTreeMap<String, Value>, keys: &[&String]) -> String {
    let mut words: Vec<String> = vec![];
    let mut groups: Vec<&str> = keys
        .iter()
        .map(|k| k.split('.').next().unwrap_or(k))
        .collect();
    groups.dedup();
    for g in groups {
        let prefix = format!("{g}.");
        let inner: Vec<&String> = keys
            .iter()
            .copied()
            .filter(|k| k.starts_with(&prefix))
            .collect();
        if inner.is_empty() {
            if let Some(v) = l.get(g) {
                words.push(format!("{g}={}", entries(v)));
            }
            continue;
        }
        let model = format!("{g}.model");
        if let Some(m) = l.get(&model) {
            words.push(cell(m));
        }
        for k in inner.into_iter().filter(|k| **k != model) {
            if let Some(v) = l.get(k) {
                words.push(format!("{}={}", &k[prefix.len()..], entries(v)));
            }
        }
    }
    words.join(" ")
}

/// A list by its length (`1 entry`, `2 entries`), anything else as
/// [`cell`] writes it.
/// When every list's entries each name a UAV (`uav = K`, as failures
/// do), the UAVs of each list.
fn failed_uavs(values: &[Value]) -> Option<Vec<Vec<String>>> {
    let uavs = |v: &Value| -> Option<Vec<String>> {
        (v.as_array()?.iter())
            .map(|e| e.get("uav").filter(|u| u.is_u64()).map(cell))
            .collect()
    };
    let named: Vec<Vec<String>> = values.iter().map(uavs).collect::<Option<_>>()?;
    // Lists that are all empty name nobody: their lengths say as much.
    named.iter().any(|u| !u.is_empty()).then_some(named)
}

fn entries(v: &Value) -> String {
    match v.as_array().map(Vec::len) {
        Some(1) => "1 entry".to_owned(),
        Some(n) => format!("{n} entries"),
        None => cell(v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// The burst study's channels differ in `p_enter` only: a numeric axis
    /// of it. Failure lists of different lengths: their lengths. Channels
    /// of different models: categories by the fields that differ.
    #[test]
    fn a_table_that_varies_in_one_number_reads_as_that_number() {
        let burst = [0.0, 0.05].map(|p| json!({"model": "burst", "p_enter": p, "p_exit": 0.2}));
        assert_eq!(
            axis("comms.loss", &burst),
            Axis::Numbers {
                title: "comms.loss.p_enter".into(),
                xs: vec![0.0, 0.05]
            }
        );
        let failures = [
            json!([]),
            json!([{"uav": 3}]),
            json!([{"uav": 3}, {"uav": 7}]),
        ];
        assert_eq!(
            axis("failures", &failures),
            Axis::Numbers {
                title: "failures (entries)".into(),
                xs: vec![0.0, 1.0, 2.0]
            }
        );
        let links = [
            json!({"loss": {"model": "iid", "rate": 0.3}}),
            json!({"partitions": [{"from": 1}]}),
        ];
        assert_eq!(
            axis("comms", &links),
            Axis::Categories(vec!["iid rate=0.3".into(), "partitions=1 entry".into()])
        );
        assert_eq!(
            axis("ticks", &[json!(10), json!(20)]),
            Axis::Numbers {
                title: "ticks".into(),
                xs: vec![10.0, 20.0]
            }
        );
    }
}
