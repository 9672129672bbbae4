//! Axes for swept values that are not numbers: a table whose one
//! differing field is a number is that number ([`numeric_field`]), on a
//! numeric axis named after the field; anything else gets short category
//! labels ([`short_labels`]).

use super::output::cell;
use serde_json::Value;

/// When `values` are all tables (inline TOML tables) that differ in
/// exactly one field, and that field is a number in every one of them:
/// its name and values (`p_enter`, `[0.0, 0.05, ...]`), so that a plot
/// can put the swept field itself on its axis.
pub fn numeric_field(values: &[Value]) -> Option<(String, Vec<f64>)> {
    let objects: Vec<&serde_json::Map<String, Value>> =
        values.iter().map(Value::as_object).collect::<Option<_>>()?;
    let mut keys: Vec<&String> = objects.iter().flat_map(|o| o.keys()).collect();
    keys.sort();
    keys.dedup();
    let differ: Vec<&String> = keys
        .into_iter()
        .filter(|k| objects.windows(2).any(|w| w[0].get(*k) != w[1].get(*k)))
        .collect();
    let [key] = differ[..] else { return None };
    let xs = objects
        .iter()
        .map(|o| o.get(key).and_then(Value::as_f64))
        .collect::<Option<Vec<f64>>>()?;
    Some((key.clone(), xs))
}

/// Axis labels for the categories `values`, short enough to read side by
/// side: tables (inline TOML tables) by the fields that differ among them
/// (`p_enter=0.05`), lists whose entries name a UAV (failures) by those
/// UAVs (`UAVs 3, 7`), other lists by their length (`2 entries`), anything
/// else as [`cell`] writes it.
pub fn short_labels(values: &[Value]) -> Vec<String> {
    if values.iter().all(Value::is_object) {
        let mut keys: Vec<&String> = values
            .iter()
            .filter_map(Value::as_object)
            .flat_map(|o| o.keys())
            .collect();
        keys.sort();
        keys.dedup();
        keys.retain(|k| {
            values
                .windows(2)
                .any(|w| w[0].get(k.as_str()) != w[1].get(k.as_str()))
        });
        if !keys.is_empty() {
            return values
                .iter()
                .map(|v| {
                    keys.iter()
                        .map(|k| format!("{k}={}", v.get(k.as_str()).map(cell).unwrap_or_default()))
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .collect();
        }
    }
    if values.iter().all(Value::is_array) {
        // Lists of entries naming a UAV (failures): the UAVs they name.
        let uavs = |v: &Value| -> Option<Vec<String>> {
            (v.as_array()?.iter())
                .map(|e| e.get("uav").filter(|u| u.is_u64()).map(cell))
                .collect()
        };
        if let Some(named) = values.iter().map(uavs).collect::<Option<Vec<_>>>() {
            return named
                .into_iter()
                .map(|u| match u.len() {
                    0 => "none".to_owned(),
                    1 => format!("UAV {}", u[0]),
                    _ => format!("UAVs {}", u.join(", ")),
                })
                .collect();
        }
        return values
            .iter()
            .map(|v| match v.as_array().map_or(0, Vec::len) {
                1 => "1 entry".to_owned(),
                n => format!("{n} entries"),
            })
            .collect();
    }
    values.iter().map(cell).collect()
}
