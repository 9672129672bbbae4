//! Short axis labels for swept values that are not numbers.

use super::output::cell;
use serde_json::Value;

/// Axis labels for the categories `values`, short enough to read side by
/// side: tables (inline TOML tables) by the fields that differ among them
/// (`p_enter=0.05`), arrays (such as a list of failures) by their length
/// (`2 entries`), anything else as [`cell`] writes it.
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
