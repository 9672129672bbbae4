//! The report of a sweep's output folder (`sweep.json`, `worst_age.png`):
//! one row per point, its values as the plot's axis names them, each
//! variant's worst age, and a small plot of the point.

use super::{cell, esc, plots_and_scenario, read_json, shell, table};
use serde_json::Value;
use std::path::Path;

/// The report page of the sweep in `dir`.
pub fn page(dir: &Path) -> anyhow::Result<String> {
    let s = read_json(dir, "sweep.json")?;
    let name = s["scenario"].as_str().unwrap_or("sweep").to_owned();
    let params = s["parameters"].as_array().cloned().unwrap_or_default();
    let points = s["points"].as_array().cloned().unwrap_or_default();
    // Each parameter's values as short labels, by value.
    let labels: Vec<(Vec<Value>, Vec<String>)> = params
        .iter()
        .map(|p| {
            let values = p["values"].as_array().cloned().unwrap_or_default();
            let short = crate::lab::sweep::labels::short_labels(&values);
            (values, short)
        })
        .collect();
    let label = |k: usize, v: &Value| {
        let (values, short) = &labels[k];
        (values.iter().position(|x| x == v)).map_or_else(|| cell(v), |i| esc(&short[i]))
    };
    let variants: Vec<String> = (points.iter())
        .flat_map(|p| p["variants"].as_array().cloned().unwrap_or_default())
        .filter_map(|v| v["name"].as_str().map(str::to_owned))
        .fold(vec![], |mut acc, n| {
            if !acc.contains(&n) {
                acc.push(n);
            }
            acc
        });
    let top = (points.iter())
        .flat_map(|p| p["variants"].as_array().cloned().unwrap_or_default())
        .map(|v| {
            let m = v["worst_age_mean"].as_f64().unwrap_or(0.0);
            let sd = v["worst_age_std"].as_f64().unwrap_or(0.0);
            (m + sd).max(v["lower_bound"].as_f64().unwrap_or(0.0))
        })
        .fold(1.0, f64::max);
    let mut head: Vec<String> = params.iter().map(|p| cell(&p["path"])).collect();
    for v in &variants {
        head.push(format!("{v} worst age"));
        head.push(format!("{v} ratio"));
    }
    head.extend(["lower bound".into(), "plot".into()]);
    let mut rows = vec![];
    for p in &points {
        let values = p["values"].as_object().cloned().unwrap_or_default();
        let mut r: Vec<String> = (params.iter().enumerate())
            .map(|(k, q)| {
                let path = q["path"].as_str().unwrap_or_default();
                label(k, values.get(path).unwrap_or(&Value::Null))
            })
            .collect();
        let vs = p["variants"].as_array().cloned().unwrap_or_default();
        for n in &variants {
            match vs.iter().find(|v| v["name"].as_str() == Some(n)) {
                Some(v) => {
                    r.push(format!(
                        "{} ± {}",
                        cell(&v["worst_age_mean"]),
                        cell(&v["worst_age_std"])
                    ));
                    r.push(cell(&v["ratio"]));
                }
                None => r.extend([String::new(), String::new()]),
            }
        }
        let bound = vs.first().map_or(Value::Null, |v| v["lower_bound"].clone());
        r.push(cell(&bound));
        r.push(point_plot(&vs, &variants, top));
        rows.push(r);
    }
    let mut body = format!(
        "<p>{} point(s) of {}.</p>\n<h2>Points</h2>\n{}",
        points.len(),
        esc(&params
            .iter()
            .map(|p| cell(&p["path"]))
            .collect::<Vec<_>>()
            .join(" × ")),
        table(&head, &rows, params.len())
    );
    body.push_str(&plots_and_scenario(dir, &name)?);
    Ok(shell(&format!("{name}: sweep report"), &body))
}

/// A point's own plot: one bar per variant (its mean worst age, the
/// standard deviation as a whisker), the lower bound dashed, all on the
/// sweep's common scale `top`.
fn point_plot(vs: &[Value], variants: &[String], top: f64) -> String {
    let (w, h, bar) = (24.0 * variants.len() as f64 + 8.0, 60.0, 16.0);
    let y = |a: f64| h - 2.0 - (a / top) * (h - 4.0);
    let mut svg = format!(
        "<svg class=\"point-plot\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" role=\"img\"><rect width=\"{w}\" height=\"{h}\" fill=\"#fff\"/>"
    );
    for (i, n) in variants.iter().enumerate() {
        let Some(v) = vs.iter().find(|v| v["name"].as_str() == Some(n)) else {
            continue;
        };
        let m = v["worst_age_mean"].as_f64().unwrap_or(0.0);
        let sd = v["worst_age_std"].as_f64().unwrap_or(0.0);
        let x = 4.0 + 24.0 * i as f64;
        let colour = crate::lab::plot::uav_colour_hex(i, variants.len());
        svg.push_str(&format!(
            "<rect x=\"{x}\" y=\"{:.1}\" width=\"{bar}\" height=\"{:.1}\" fill=\"{colour}\"><title>{}: {m:.1} ± {sd:.1}</title></rect>",
            y(m),
            (h - 2.0 - y(m)).max(0.0),
            esc(n)
        ));
        let cx = x + bar / 2.0;
        svg.push_str(&format!(
            "<line x1=\"{cx}\" x2=\"{cx}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"#000\"/>",
            y(m + sd),
            y((m - sd).max(0.0))
        ));
    }
    if let Some(b) = vs.first().and_then(|v| v["lower_bound"].as_f64()) {
        svg.push_str(&format!(
            "<line x1=\"0\" x2=\"{w}\" y1=\"{0:.1}\" y2=\"{0:.1}\" stroke=\"#000\" stroke-dasharray=\"4 3\"/>",
            y(b)
        ));
    }
    svg.push_str("</svg>");
    svg
}
