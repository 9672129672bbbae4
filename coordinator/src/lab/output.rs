//! Writing a run's results: `summary.json`, `max_age.csv` and the plots.
//!
//! Files are written to a temporary name and renamed into place, so an
//! interrupted run never leaves a half-written result behind. Only
//! deterministic figures go into `summary.json`; anything that depends on
//! the wall clock belongs in a file of its own.

use crate::files::write_atomic;
use crate::lab::experiment::summary::RunResults;
use anyhow::Context;
use std::path::Path;

/// The copy of the scenario file `surveil run --out` writes beside the
/// summary, for `surveil report`.
pub const SCENARIO_COPY: &str = "scenario.toml";

/// The summary as the exact bytes written to `summary.json`.
pub fn summary_json(results: &RunResults) -> String {
    let mut s = serde_json::to_string_pretty(&results.summary).expect("summary serialises");
    s.push('\n');
    s
}

/// Wall-clock figures (`timing.json`): per variant, per trial, the run
/// mode, loop time, tick latency and failure-detection delays. They vary
/// from run to run, so they live apart from `summary.json`.
pub fn timing_json(results: &RunResults) -> String {
    let per_variant: Vec<serde_json::Value> = results
        .summary
        .variants
        .iter()
        .zip(&results.timing)
        .map(|(v, t)| serde_json::json!({ "name": v.name, "trials": t }))
        .collect();
    let mut s = serde_json::to_string_pretty(&serde_json::json!({ "variants": per_variant }))
        .expect("timing serialises");
    s.push('\n');
    s
}

/// The per-tick curves as CSV: `tick`, then for each variant its
/// trial-averaged max age and mean age. Written by the `csv` crate, so any
/// field that needs quoting gets it.
pub fn max_age_csv(results: &RunResults) -> String {
    let mut w = csv::Writer::from_writer(vec![]);
    let mut header = vec!["tick".to_owned()];
    for v in &results.summary.variants {
        header.push(format!("{}_max_age", v.name));
        header.push(format!("{}_mean_age", v.name));
    }
    // With priorities only: the max weighted age of every variant.
    let weighted: Vec<(&str, &Vec<f64>)> = (results.summary.variants.iter())
        .zip(&results.weighted)
        .filter(|(_, w)| !w.is_empty())
        .map(|(v, w)| (v.name.as_str(), w))
        .collect();
    for (name, _) in &weighted {
        header.push(format!("{name}_max_weighted_age"));
    }
    w.write_record(&header).expect("in-memory CSV");
    let len = results.curves.first().map_or(0, |c| c.0.len());
    let mut row = Vec::with_capacity(header.len());
    for i in 0..len {
        row.clear();
        row.push((i + 1).to_string());
        for (max, mean) in &results.curves {
            row.push(max[i].to_string());
            row.push(mean[i].to_string());
        }
        for (_, w) in &weighted {
            row.push(w[i].to_string());
        }
        w.write_record(&row).expect("in-memory CSV");
    }
    String::from_utf8(w.into_inner().expect("in-memory CSV")).expect("CSV of UTF-8 fields")
}

/// The summary as the table `surveil run` prints.
pub fn table(results: &RunResults) -> String {
    let s = &results.summary;
    let cyclic = s
        .cyclic_bound
        .map_or(String::new(), |b| format!(", cyclic bound {b:.1}"));
    let alive = s.alive_lower_bound.map_or(String::new(), |b| {
        let n = s.alive_uavs.unwrap_or(0);
        format!(" ({b:.1} for the {n} alive, which the ratio is of)")
    });
    let mut out = format!(
        "{}: {} cells, {} UAV(s), {} trial(s) of {} ticks (warm-up {}), {} rule, lower bound {:.1}{alive}{cyclic}\n",
        s.scenario, s.cells, s.uavs, s.trials, s.ticks, s.warmup, s.sensing, s.lower_bound
    );
    let head = s.cyclic_bound.map_or("", |_| " cyclic*");
    out.push_str(&format!(
        "  {:24} {:>10} {:>8} {:>7} {:>7} {:>7}{head}\n",
        "variant", "worst age", "std", "min", "max", "ratio"
    ));
    for v in &s.variants {
        let c = v
            .cyclic_ratio
            .map_or(String::new(), |r| format!(" {r:>7.3}"));
        out.push_str(&format!(
            "  {:24} {:>10.1} {:>8.1} {:>7} {:>7} {:>7.3}{c}\n",
            v.name, v.worst_age_mean, v.worst_age_std, v.worst_age_min, v.worst_age_max, v.ratio
        ));
        if let Some(w) = &v.max_weighted_age {
            out.push_str(&format!(
                "  {:24} {:>10.1} {:>8.1} {:>7.0} {:>7.0} {:>7.3}\n",
                "  weighted", w.worst_mean, w.worst_std, w.worst_min, w.worst_max, w.ratio
            ));
        }
    }
    if s.ratio_not_a_result {
        out.push_str(&format!(
            "  ratios not a result: the run's {} ticks are fewer than the bound, which no age can reach in them\n",
            s.ticks
        ));
    }
    out
}

/// `--out` names something that cannot be the output folder.
#[derive(Debug, thiserror::Error)]
#[error("--out {}: {reason}", path.display())]
pub struct OutDirError {
    pub path: std::path::PathBuf,
    pub reason: String,
}

/// Checks, before any work, that `dir` can be the output folder: an
/// existing folder, or a path whose nearest existing ancestor is a folder
/// (it is created when the results are written), and that folders can be
/// made there ([`probe_writable`]): a folder of `/proc` or a read-only
/// mount is refused now, not after the run.
pub fn check_out_dir(dir: &Path) -> Result<(), OutDirError> {
    let bad = |reason: String| OutDirError {
        path: dir.to_owned(),
        reason,
    };
    let mut at = dir;
    loop {
        match std::fs::metadata(at) {
            Ok(m) if m.is_dir() => return probe_writable(at).map_err(bad),
            Ok(_) if at == dir => return Err(bad("is a file, not a folder".into())),
            Ok(_) => return Err(bad(format!("{} is a file, not a folder", at.display()))),
            // Missing, or under something that is not a folder: look up.
            Err(e)
                if e.kind() != std::io::ErrorKind::NotFound
                    && e.kind() != std::io::ErrorKind::NotADirectory =>
            {
                return Err(bad(format!("cannot use {}: {e}", at.display())));
            }
            Err(_) => {}
        }
        match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => at = p,
            _ => return Ok(()),
        }
    }
}

/// Checks, before any work, that a file can be written at `file` (the
/// `--out` of `surveil tune`): not a folder, in an existing folder where
/// entries can be made.
pub fn check_out_file(file: &Path) -> Result<(), OutDirError> {
    let bad = |reason: String| OutDirError {
        path: file.to_owned(),
        reason,
    };
    if file.is_dir() {
        return Err(bad("is a folder, not a file".into()));
    }
    let parent = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match std::fs::metadata(parent) {
        Ok(m) if m.is_dir() => probe_writable(parent).map_err(bad),
        Ok(_) => Err(bad(format!("{} is a file, not a folder", parent.display()))),
        Err(e) => Err(bad(format!("cannot use {}: {e}", parent.display()))),
    }
}

/// Whether a folder can be made inside `folder`: making (and removing at
/// once) an empty one is the only test that every file system answers
/// truly. Permission bits do not tell (root passes them, and `/proc`
/// refuses new entries whatever its bits say). Nothing is left behind.
fn probe_writable(folder: &Path) -> Result<(), String> {
    let probe = folder.join(format!(".surveil-out-probe-{}", std::process::id()));
    match std::fs::create_dir(&probe) {
        Ok(()) => {
            let _ = std::fs::remove_dir(&probe);
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(format!(
            "cannot create folders in {}: {e}",
            folder.display()
        )),
    }
}

/// Writes summary, curves and plots into `dir` (created if missing).
pub fn write_all(results: &RunResults, dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    write_atomic(&dir.join("summary.json"), summary_json(results).as_bytes())?;
    write_atomic(&dir.join("max_age.csv"), max_age_csv(results).as_bytes())?;
    write_atomic(&dir.join("timing.json"), timing_json(results).as_bytes())?;
    write_plots(results, dir)
}

/// Points per curve in the pictures (the CSV keeps every tick).
const CURVE_POINTS: usize = 1500;

/// Every `step`-th value of a per-tick curve as `(tick, value)` points
/// (the curve's index 0 is tick 1).
fn thinned(curve: &[f64], step: usize) -> Vec<(f64, f64)> {
    (curve.iter().enumerate().step_by(step))
        .map(|(i, &m)| ((i + 1) as f64, m))
        .collect()
}

/// Writes the run's pictures: the trial-averaged max-age curves against the
/// lower bound (with a marker at each planned failure and partition),
/// every trial's worst age, and the first trial's paths.
pub fn write_plots(results: &RunResults, dir: &Path) -> anyhow::Result<()> {
    use crate::lab::plot;
    let s = &results.summary;
    let mut bound = vec![(format!("lower bound ({} rule)", s.sensing), s.lower_bound)];
    if let (Some(b), Some(n)) = (s.alive_lower_bound, s.alive_uavs) {
        bound[0].0 = format!("lower bound ({} rule), full fleet", s.sensing);
        bound.push((format!("lower bound, the {n} alive"), b));
    }
    bound.extend(s.cyclic_bound.map(|b| ("cyclic bound".to_owned(), b)));
    let step = results
        .curves
        .first()
        .map_or(1, |c| c.0.len().div_ceil(CURVE_POINTS).max(1));
    let curves: Vec<(String, Vec<(f64, f64)>)> = s
        .variants
        .iter()
        .zip(&results.curves)
        .map(|(v, (max, _))| (v.name.clone(), thinned(max, step)))
        .collect();
    let title = format!("{}: max age, mean of {} trial(s)", s.scenario, s.trials);
    // Planned failures and partitions, where the curve is expected to move.
    let marks: Vec<plot::VLine> = results
        .events
        .iter()
        .map(|e| (e.label(), e.tick as f64))
        .collect();
    plot::curves_marked(
        dir.join("max_age"),
        &title,
        "tick",
        "max age (ticks)",
        &curves,
        &bound,
        &marks,
    )?;
    let weighted: Vec<(String, Vec<(f64, f64)>)> = s
        .variants
        .iter()
        .zip(&results.weighted)
        .filter(|(_, w)| !w.is_empty())
        .map(|(v, w)| (v.name.clone(), thinned(w, step)))
        .collect();
    if !weighted.is_empty() {
        let weighted_bound: Vec<(String, f64)> = (s.variants.iter())
            .find_map(|v| v.max_weighted_age.as_ref())
            .map(|w| ("weighted lower bound".to_owned(), w.lower_bound))
            .into_iter()
            .collect();
        let title = format!(
            "{}: max weighted age, mean of {} trial(s)",
            s.scenario, s.trials
        );
        plot::curves_marked(
            dir.join("max_weighted_age"),
            &title,
            "tick",
            "max weighted age (ticks)",
            &weighted,
            &weighted_bound,
            &marks,
        )?;
    }
    if s.trials > 1 {
        let per: Vec<(String, Vec<f64>)> = s
            .variants
            .iter()
            .map(|v| {
                (
                    v.name.clone(),
                    v.worst_ages.iter().map(|&w| w as f64).collect(),
                )
            })
            .collect();
        let title = format!(
            "{}: worst age of each trial (after {} warm-up ticks)",
            s.scenario, s.warmup
        );
        plot::per_trial(dir.join("worst_age_per_trial"), &title, &per, &bound)?;
    }
    for (v, paths) in s.variants.iter().zip(&results.paths) {
        let Some(paths) = paths else { continue };
        // The last stretch of the run (the settled pattern), shorter the
        // more UAVs share the picture: what the world kept.
        // A UAV that failed stopped recording: its path is shorter, and
        // one that failed before the window shows where it ended.
        let len = paths.iter().map(|p| p.end()).max().unwrap_or(0);
        let from = len.saturating_sub(plot::positions_drawn(paths.len()));
        let cut: Vec<Vec<surveil_world::Point>> = paths
            .iter()
            .map(|p| match p.from(from) {
                [] => p.last().into_iter().collect(),
                kept => kept.to_vec(),
            })
            .collect();
        let title = format!(
            "{} / {}: paths of trial 0, ticks {from}-{}",
            s.scenario,
            v.name,
            len.saturating_sub(1)
        );
        plot::paths(
            dir.join(format!("paths_{}", v.name)),
            &title,
            &results.grid,
            &cut,
            None,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `/proc` is a folder whose every permission check passes as root,
    /// yet nothing can be made in it: refused before the run, naming it.
    #[test]
    fn out_under_proc_is_refused_before_the_run() {
        let e = check_out_dir(Path::new("/proc/surveil-out/x")).unwrap_err();
        assert_eq!(e.path, Path::new("/proc/surveil-out/x"));
        assert!(
            e.reason.starts_with("cannot create folders in /proc:"),
            "{e}"
        );
    }

    /// A weights file under `/proc`, or in a folder that does not exist,
    /// is refused before the tuning.
    #[test]
    fn out_file_under_proc_or_in_no_folder_is_refused() {
        let e = check_out_file(Path::new("/proc/w.toml")).unwrap_err();
        assert!(
            e.reason.starts_with("cannot create folders in /proc:"),
            "{e}"
        );
        let e = check_out_file(Path::new("/nonexistent-surveil/w.toml")).unwrap_err();
        assert!(
            e.reason.starts_with("cannot use /nonexistent-surveil:"),
            "{e}"
        );
        check_out_file(&std::env::temp_dir().join("w.toml")).unwrap();
    }

    /// A writable place passes, and the probe leaves nothing there.
    #[test]
    fn out_in_a_writable_folder_passes_and_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("surveil-probe-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        check_out_dir(&dir.join("new/out")).unwrap();
        check_out_dir(&dir).unwrap();
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        std::fs::remove_dir(&dir).unwrap();
        assert!(left.is_empty(), "{left:?}");
    }
}
