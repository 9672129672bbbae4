//! `surveil report DIR`: a run's or a sweep's results as one
//! self-contained HTML page (`report.html`), pictures inlined, that opens
//! from `file://` with no network:
//! - [`run`]: the output folder of `surveil run` (its `summary.json`):
//!   the scenario text, every table of the summary (variants, every
//!   trial's worst age, failures and who declared them, recovery after
//!   each failure), every plot, links to the replays;
//! - [`sweep`]: the output folder of `surveil sweep` (its `sweep.json`):
//!   one row per point with its figures and a small plot of its own.
//!
//! Both read the JSON files as values, so a figure added to the summary
//! shows without a change here.

pub mod run;
pub mod sweep;

use anyhow::Context;
use base64::Engine;
use serde_json::Value;
use std::path::Path;

pub use crate::lab::replay::html_escape as esc;

/// Why a folder could not be reported.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Neither a run's nor a sweep's output folder.
    #[error(
        "{0}: neither summary.json (surveil run --out) nor sweep.json (surveil sweep --out) is there"
    )]
    NotResults(std::path::PathBuf),
}

/// Writes the report page of the run or sweep in `dir` to `out`.
pub fn write(dir: &Path, out: &Path) -> anyhow::Result<()> {
    let html = page(dir)?;
    crate::files::write_atomic(out, html.as_bytes())
}

/// The report page of the run or sweep in `dir`.
pub fn page(dir: &Path) -> anyhow::Result<String> {
    if dir.join("summary.json").exists() {
        run::page(dir)
    } else if dir.join("sweep.json").exists() {
        sweep::page(dir)
    } else {
        Err(ReportError::NotResults(dir.to_path_buf()).into())
    }
}

/// A JSON file of `dir` as a value.
pub(crate) fn read_json(dir: &Path, name: &str) -> anyhow::Result<Value> {
    let path = dir.join(name);
    let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
    serde_json::from_str(&text).with_context(|| path.display().to_string())
}

/// The page around `body`.
pub(crate) fn shell(title: &str, body: &str) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n{body}\n</body>\n</html>\n",
        t = esc(title)
    )
}

const STYLE: &str = "body{font:14px/1.45 system-ui,sans-serif;margin:0 auto;max-width:1100px;padding:8px 16px;color:#222}\
h1{font-size:20px}h2{font-size:17px;margin-top:1.6em;border-bottom:1px solid #ddd}h3{font-size:15px}\
table{border-collapse:collapse;margin:6px 0}td,th{border:1px solid #ccc;padding:2px 7px;text-align:right;vertical-align:top}\
th{background:#f3f3f3}code{font-size:11px;word-break:break-all;display:inline-block;max-width:420px;text-align:left}td.l,th.l{text-align:left}pre{background:#f6f6f6;padding:8px;overflow:auto;font-size:12px}\
figure{margin:10px 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:12px;color:#555}\
.links a{margin-right:1em}";

/// A value as a table cell: numbers shortened, strings bare, `null` as a
/// dash, small objects and lists as compact JSON.
pub(crate) fn cell(v: &Value) -> String {
    match v {
        Value::Null => "–".into(),
        Value::String(s) => esc(s),
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => esc(&format!("{}", (x * 1000.0).round() / 1000.0)),
            _ => n.to_string(),
        },
        other => esc(&other.to_string()),
    }
}

/// An HTML table: a header row and rows of ready cells; the first
/// `left` columns are text (left-aligned).
pub(crate) fn table(head: &[String], rows: &[Vec<String>], left: usize) -> String {
    let class = |k: usize| if k < left { " class=\"l\"" } else { "" };
    let mut out = String::from("<table>\n<tr>");
    for (k, h) in head.iter().enumerate() {
        out.push_str(&format!("<th{}>{}</th>", class(k), esc(h)));
    }
    out.push_str("</tr>\n");
    for r in rows {
        out.push_str("<tr>");
        for (k, c) in r.iter().enumerate() {
            out.push_str(&format!("<td{}>{c}</td>", class(k)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
    out
}

/// Every `*.png` of `dir`, sorted by name, each as a figure with the
/// picture inlined (a data URI) and its file name as caption.
pub(crate) fn figures(dir: &Path) -> anyhow::Result<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .with_context(|| dir.display().to_string())?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    names.sort();
    let mut out = String::new();
    for n in &names {
        let bytes = std::fs::read(dir.join(n)).with_context(|| n.clone())?;
        let data = base64::engine::general_purpose::STANDARD.encode(bytes);
        out.push_str(&format!(
            "<figure class=\"plot\" data-file=\"{f}\"><img alt=\"{f}\" src=\"data:image/png;base64,{data}\"><figcaption>{f}</figcaption></figure>\n",
            f = esc(n)
        ));
    }
    Ok(out)
}

/// The closing sections of every report: its plots, then the scenario.
pub(crate) fn plots_and_scenario(dir: &Path, name: &str) -> anyhow::Result<String> {
    let mut out = String::from("<h2>Plots</h2>\n");
    out.push_str(&figures(dir)?);
    out.push_str("<h2>Scenario</h2>\n");
    out.push_str(&match scenario_text(dir, name) {
        Some(t) => format!("<pre id=\"scenario\">{}</pre>\n", esc(&t)),
        None => "<p>The scenario file is not in this folder.</p>\n".into(),
    });
    Ok(out)
}

/// The scenario's text: `dir`'s copy ([`crate::lab::output::SCENARIO_COPY`]),
/// else the shipped experiment or study of that name.
pub(crate) fn scenario_text(dir: &Path, name: &str) -> Option<String> {
    if let Ok(t) = std::fs::read_to_string(dir.join(crate::lab::output::SCENARIO_COPY)) {
        return Some(t);
    }
    if let Some(t) = crate::lab::catalog::find(name) {
        return Some(t.to_owned());
    }
    let study = crate::lab::sweep::study::STUDIES
        .iter()
        .find(|(n, _)| *n == name)?;
    let mut text = study.1.to_owned();
    for (file, t) in crate::lab::sweep::study::STUDY_SCENARIOS {
        let base = file.rsplit('/').next().unwrap_or(file);
        if study.1.contains(&format!("\"{base}\"")) {
            text.push_str(&format!("\n# ---- {file} ----\n{t}"));
        }
    }
    Some(text)
}
