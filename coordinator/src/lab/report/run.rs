//! The report of one run's output folder (`summary.json`, the plots, the
//! replays and the trace beside them).

use super::{cell, esc, plots_and_scenario, read_json, shell, table};
use serde_json::Value;
use std::path::Path;

/// The report page of the run in `dir`.
pub fn page(dir: &Path) -> anyhow::Result<String> {
    let s = read_json(dir, "summary.json")?;
    let name = s["scenario"].as_str().unwrap_or("run").to_owned();
    let mut body = String::new();
    body.push_str(&overview(&s));
    body.push_str(&links(dir));
    let variants = s["variants"].as_array().cloned().unwrap_or_default();
    body.push_str("<h2>Variants</h2>\n");
    body.push_str(&variant_table(&variants));
    body.push_str(&trial_table(&variants));
    body.push_str(&recovery(&variants));
    body.push_str(&failures(&variants));
    body.push_str(&plots_and_scenario(dir, &name)?);
    Ok(shell(&format!("{name}: report"), &body))
}

fn overview(s: &Value) -> String {
    let keys = [
        "seed",
        "trials",
        "ticks",
        "warmup",
        "cells",
        "uavs",
        "sensing",
        "lower_bound",
        "alive_lower_bound",
        "alive_uavs",
        "cyclic_bound",
    ];
    let head: Vec<String> = keys
        .iter()
        .filter(|k| !s[**k].is_null())
        .map(|k| k.replace('_', " "))
        .collect();
    let row: Vec<String> = keys
        .iter()
        .filter(|k| !s[**k].is_null())
        .map(|k| cell(&s[*k]))
        .collect();
    table(&head, &[row], 0)
}

/// Links to the replay pages of the folder, and to its data files.
fn links(dir: &Path) -> String {
    let mut replays: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("replay") && n.ends_with(".html"))
        .collect();
    replays.sort();
    let mut out = String::from("<p class=\"links\">");
    for r in &replays {
        out.push_str(&format!(
            "<a class=\"replay\" href=\"{r}\">{r}</a>",
            r = esc(r)
        ));
    }
    let traced = dir
        .join(crate::lab::trace::TRACE_DIR)
        .join(crate::lab::trace::MANIFEST);
    if replays.is_empty() && traced.exists() {
        out.push_str("No replay yet: <code>surveil replay DIR</code> writes one. ");
    }
    for f in ["summary.json", "max_age.csv", "timing.json"] {
        if dir.join(f).exists() {
            out.push_str(&format!("<a href=\"{f}\">{f}</a>"));
        }
    }
    if traced.exists() {
        out.push_str("<a href=\"trace/manifest.json\">trace/manifest.json</a>");
    }
    out.push_str("</p>\n");
    out
}

/// The leading figures, in the order `surveil run` prints them; every
/// other field of a variant's summary follows in name order.
const FIRST: [&str; 9] = [
    "worst_age_mean",
    "worst_age_std",
    "worst_age_min",
    "worst_age_max",
    "ratio",
    "cyclic_ratio",
    "mean_max_age",
    "mean_age",
    "plan_disagreeing_ticks",
];

/// One column per variant, one row per figure: every scalar of its
/// summary, the fields of its small objects (messages, weighted ages) as
/// `object.field`, and its settings (policy, motion) last.
fn variant_table(variants: &[Value]) -> String {
    let flat = |v: &Value| -> Vec<(String, String)> {
        let mut out = vec![];
        for (k, x) in v.as_object().into_iter().flatten() {
            match x {
                Value::Array(_) => {}
                _ if k == "name" => {}
                _ if k == "policy" || k == "motion" => {}
                Value::Object(o) => {
                    for (f, y) in o {
                        if !y.is_array() && !y.is_object() {
                            out.push((format!("{k}.{f}"), cell(y)));
                        }
                    }
                }
                x => out.push((k.clone(), cell(x))),
            }
        }
        let rank = |k: &str| FIRST.iter().position(|f| *f == k).unwrap_or(FIRST.len());
        out.sort_by(|a, b| rank(&a.0).cmp(&rank(&b.0)).then(a.0.cmp(&b.0)));
        for k in ["policy", "motion"] {
            out.push((k.into(), format!("<code>{}</code>", cell(&v[k]))));
        }
        out
    };
    let cols: Vec<Vec<(String, String)>> = variants.iter().map(flat).collect();
    let mut keys: Vec<String> = vec![];
    for c in &cols {
        for (k, _) in c {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    let rows: Vec<Vec<String>> = keys
        .iter()
        .map(|k| {
            let mut r = vec![esc(&k.replace('_', " "))];
            r.extend(cols.iter().map(|c| {
                c.iter()
                    .find(|(x, _)| x == k)
                    .map_or(String::new(), |(_, v)| v.clone())
            }));
            r
        })
        .collect();
    let mut head = vec!["figure".to_owned()];
    head.extend(
        variants
            .iter()
            .map(|v| v["name"].as_str().unwrap_or("").to_owned()),
    );
    table(&head, &rows, 1)
}

/// Every trial's worst age per variant (and weighted worst age).
fn trial_table(variants: &[Value]) -> String {
    let trials = variants
        .iter()
        .map(|v| v["worst_ages"].as_array().map_or(0, Vec::len))
        .max()
        .unwrap_or(0);
    if trials == 0 {
        return String::new();
    }
    let mut head = vec!["trial".to_owned()];
    head.extend(variants.iter().map(|v| cell(&v["name"])));
    let rows: Vec<Vec<String>> = (0..trials)
        .map(|t| {
            let mut r = vec![t.to_string()];
            r.extend(variants.iter().map(|v| cell(&v["worst_ages"][t])));
            r
        })
        .collect();
    format!(
        "<h3>Worst age of each trial</h3>\n{}",
        table(&head, &rows, 0)
    )
}

/// Per variant and planned event: the recovery figures of the summary.
fn recovery(variants: &[Value]) -> String {
    let mut rows = vec![];
    for v in variants {
        for r in v["recovery"].as_array().into_iter().flatten() {
            rows.push(vec![
                cell(&v["name"]),
                cell(&r["event"]),
                cell(&r["tick"]),
                format!("{} of {}", cell(&r["recovered"]), cell(&r["trials"])),
                cell(&r["peak_mean"]),
                cell(&r["level_mean"]),
                cell(&r["recovery_ticks_mean"]),
                cell(&r["recovery_ticks"]),
            ]);
        }
    }
    if rows.is_empty() {
        return String::new();
    }
    let head = [
        "variant",
        "event",
        "tick",
        "recovered",
        "peak max age",
        "new level",
        "ticks to recover (mean)",
        "per trial",
    ]
    .map(String::from);
    format!(
        "<h2>Recovery after each failure</h2>\n<p>Ticks until the max age is back within 10 % of its new level.</p>\n{}",
        table(&head, &rows, 2)
    )
}

/// Per variant and trial: each failure the world declared, and who of
/// the agents declared it when; the trial's suspicions and plan
/// agreement.
fn failures(variants: &[Value]) -> String {
    let mut rows = vec![];
    for v in variants {
        for (t, e) in v["events"].as_array().into_iter().flatten().enumerate() {
            let fs = e["failures"].as_array().cloned().unwrap_or_default();
            let quiet = fs.is_empty();
            let agreed: Vec<String> = (e["plan_agreement"]["recoveries"].as_array())
                .into_iter()
                .flatten()
                .map(|r| {
                    format!(
                        "{} at {}: {}",
                        cell(&r["kind"]),
                        cell(&r["tick"]),
                        cell(&r["agreed_at"])
                    )
                })
                .collect();
            let rest = [
                cell(&e["suspicions"]["false_suspicions"]),
                // Left out of a summary when none.
                cell(
                    &e["suspicions"]
                        .get("unreachable")
                        .cloned()
                        .unwrap_or(0.into()),
                ),
                cell(&e["suspicions"]["rejoins"]),
                cell(&e["messages"]["lost"]),
                esc(&agreed.join("; ")),
            ];
            for f in fs.iter().map(Some).chain(quiet.then_some(None)) {
                let mut r = vec![cell(&v["name"]), t.to_string()];
                match f {
                    Some(f) => {
                        let by: Vec<String> = (f["declared_by"].as_array())
                            .into_iter()
                            .flatten()
                            .map(|d| format!("UAV {} at {}", cell(&d["by"]), cell(&d["tick"])))
                            .collect();
                        r.extend([
                            format!("UAV {}", cell(&f["uav"])),
                            cell(&f["kind"]),
                            cell(&f["planned"]),
                            cell(&f["detected"]),
                            esc(&by.join(", ")),
                        ]);
                    }
                    None => r.extend([
                        "none".into(),
                        String::new(),
                        String::new(),
                        String::new(),
                        String::new(),
                    ]),
                }
                r.extend(rest.iter().cloned());
                rows.push(r);
            }
        }
    }
    if rows.is_empty() {
        return String::new();
    }
    let head = [
        "variant",
        "trial",
        "failed",
        "kind",
        "planned",
        "detected",
        "declared by",
        "false suspicions (a path existed)",
        "unreachable (none did)",
        "rejoins",
        "lost updates",
        "plans agreed again (event at tick: tick)",
    ]
    .map(String::from);
    format!(
        "<h2>Failures and beliefs, per trial</h2>\n{}",
        table(&head, &rows, 7)
    )
}
