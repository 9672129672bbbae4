//! `surveil sweep merge OUT DIR…`: the shards of one sweep
//! ([`super::shard`]) put back together into the folder the unsharded
//! sweep would have written, byte for byte: `manifest.json`, every
//! `points/NNN.json`, `sweep.json`, `sweep.csv` and the plots.
//!
//! Each point's results are computed from its trials' saved outcomes by
//! the same code a run uses ([`crate::lab::experiment::assemble`]), in the
//! same (variant, trial) order, so it does not matter which shard ran
//! which trial. Everything is checked, and every result computed, before
//! the first byte is written: shards of another sweep or version, a
//! shard missing, given twice or unfinished are refused with one line.

use super::points::{Manifest, PointFile, point_path, start};
use super::results::{PointResult, SweepResults, write_all};
use super::shard::{ShardManifest, Unit, read_manifest, read_trial, trial_path, units};
use super::{SweepError, fnv1a};
use crate::files::write_atomic;
use crate::lab::scenario::Scenario;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// What a merge wrote.
pub struct Merged {
    pub results: SweepResults,
    pub shards: usize,
    pub trials: usize,
}

fn refuse(reason: String) -> anyhow::Error {
    SweepError::Merge(reason).into()
}

/// Merges the shards in `dirs` into `out`.
pub fn merge(out: &Path, dirs: &[PathBuf]) -> anyhow::Result<Merged> {
    crate::lab::output::check_out_dir(out)?;
    if dirs.is_empty() {
        return Err(refuse("give the folder of every shard".into()));
    }
    let mut shards: Vec<(&PathBuf, ShardManifest)> = vec![];
    for d in dirs {
        let m = read_manifest(d).map_err(|r| refuse(format!("{}: {r}", d.display())))?;
        shards.push((d, m));
    }
    let (first, m0) = &shards[0];
    for (d, m) in &shards[1..] {
        let other = |what: String| {
            refuse(format!(
                "{} is a shard of another sweep than {}: {what}",
                d.display(),
                first.display()
            ))
        };
        if m.version != m0.version || m.format != m0.format {
            return Err(other(format!(
                "written by surveil {}, not {}",
                m.version, m0.version
            )));
        }
        if m.sweep != m0.sweep {
            return Err(other(m.sweep.differs(&m0.sweep)));
        }
        if m.shard.count != m0.shard.count || m.total_units != m0.total_units {
            return Err(other(format!(
                "it is shard {} of a sweep in {} shards, {} of {}",
                m.shard, m.shard.count, m0.shard, m0.shard.count
            )));
        }
    }
    let count = m0.shard.count;
    let mut by_index: Vec<Option<&(&PathBuf, ShardManifest)>> = vec![None; count];
    for s in &shards {
        let k = s.1.shard.index;
        if let Some(twice) = by_index[k] {
            return Err(refuse(format!(
                "shard {} given twice: {} and {}",
                s.1.shard,
                twice.0.display(),
                s.0.display()
            )));
        }
        by_index[k] = Some(s);
    }
    let missing: Vec<String> = (0..count)
        .filter(|&k| by_index[k].is_none())
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(refuse(format!(
            "shard(s) {} missing: give the folder of every shard of the sweep",
            missing.join(", ")
        )));
    }
    let by_index: Vec<&(&PathBuf, ShardManifest)> = by_index.into_iter().flatten().collect();
    let sweep = &m0.sweep;
    let scenarios = point_scenarios(sweep, &by_index)?;
    let points: Vec<(usize, &Scenario)> = scenarios.iter().enumerate().collect();
    let all = units(&points);
    // Whose slice each unit is in: the slices must tile the sweep's units.
    let mut owner: Vec<&Path> = Vec::with_capacity(all.len());
    for (d, m) in &by_index {
        if m.units.0 != owner.len() || m.units.1 < m.units.0 || m.total_units != all.len() {
            return Err(refuse(format!(
                "{}: its trials do not follow the shard before it (a damaged shard.json?)",
                d.display()
            )));
        }
        owner.extend(std::iter::repeat_n(d.as_path(), m.units.1 - m.units.0));
    }
    if owner.len() != all.len() {
        return Err(refuse(format!(
            "the shards hold {} trial(s), the sweep has {} (a damaged shard.json?)",
            owner.len(),
            all.len()
        )));
    }
    let names: Vec<Vec<String>> = scenarios
        .iter()
        .map(|sc| sc.variants().into_iter().map(|v| v.name).collect())
        .collect();
    check_finished(&names, &all, &owner, &by_index)?;
    // Every point, as `run_sweep` computes and saves it (one point's
    // outcomes in memory at a time).
    let paths: Vec<String> = sweep.parameters.iter().map(|p| p.path.clone()).collect();
    let mut files = vec![];
    let mut results = vec![];
    let mut at = 0;
    for (i, sc) in scenarios.iter().enumerate() {
        let n = all[at..].iter().take_while(|u| u.0.point == i).count();
        let outs = read_point(sweep, &names, &all[at..at + n], &owner[at..at + n])?;
        at += n;
        let run = crate::lab::experiment::assemble(sc, &sweep.scenario, sc.seed, sc.trials, outs);
        let file = PointFile {
            index: i,
            fingerprint: sweep.points[i].clone(),
            result: PointResult::of(&paths, &values(sweep, i), &run),
        };
        let mut bytes = serde_json::to_vec_pretty(&file).expect("a point serialises");
        bytes.push(b'\n');
        let back: PointFile = serde_json::from_slice(&bytes).expect("a point reads back");
        results.push(back.result);
        files.push(bytes);
    }
    let results = SweepResults {
        scenario: sweep.scenario.clone(),
        parameters: sweep.parameters.clone(),
        points: results,
        resumed: 0,
    };
    start(out, sweep)?;
    for (i, bytes) in files.iter().enumerate() {
        write_atomic(&point_path(out, i, files.len()), bytes)?;
    }
    write_all(&results, out)?;
    Ok(Merged {
        results,
        shards: count,
        trials: all.len(),
    })
}

/// Every point's scenario, from the shards that touch it, each checked
/// against the sweep's fingerprint of it.
fn point_scenarios(
    sweep: &Manifest,
    shards: &[&(&PathBuf, ShardManifest)],
) -> anyhow::Result<Vec<Scenario>> {
    let mut found: Vec<Option<Scenario>> = vec![None; sweep.points.len()];
    for (d, m) in shards {
        for p in &m.scenarios {
            let json = serde_json::to_vec(&p.scenario).expect("a scenario serialises");
            let fp = format!("{:016x}", fnv1a(&json));
            if sweep.points.get(p.index) != Some(&fp) {
                return Err(refuse(format!(
                    "{}: the scenario of point {} is not the sweep's (a damaged shard.json?)",
                    d.display(),
                    p.index
                )));
            }
            found[p.index] = Some(p.scenario.clone());
        }
    }
    found
        .into_iter()
        .enumerate()
        .map(|(i, s)| s.ok_or_else(|| refuse(format!("no shard holds point {i}"))))
        .collect()
}

/// Refuses, naming the first missing trial, when a shard is unfinished.
fn check_finished(
    names: &[Vec<String>],
    all: &[(Unit, u64)],
    owner: &[&Path],
    shards: &[&(&PathBuf, ShardManifest)],
) -> anyhow::Result<()> {
    let missing: Vec<(usize, Unit)> = all
        .iter()
        .zip(owner)
        .filter(|((u, _), dir)| !trial_path(dir, u).is_file())
        .map(|((u, _), dir)| (shards.iter().position(|s| s.0 == dir).unwrap_or(0), *u))
        .collect();
    let Some((k, u)) = missing.first() else {
        return Ok(());
    };
    let (dir, m) = shards[*k];
    let of_it = missing.iter().filter(|(j, _)| j == k).count();
    Err(refuse(format!(
        "{} (shard {}) is unfinished: {of_it} of its {} trial(s) missing, the first point {} variant {} trial {}; finish it with --resume",
        dir.display(),
        m.shard,
        m.units.1 - m.units.0,
        u.point,
        names[u.point][u.variant],
        u.trial
    )))
}

/// Point `point`'s outcomes in (variant, trial) order, from the shards
/// that ran them.
fn read_point(
    sweep: &Manifest,
    names: &[Vec<String>],
    units: &[(Unit, u64)],
    owner: &[&Path],
) -> anyhow::Result<Vec<crate::runtime::TrialOutcome>> {
    units
        .iter()
        .zip(owner)
        .map(|((u, _), dir)| {
            let name = &names[u.point][u.variant];
            match read_trial(dir, u, name, &sweep.points[u.point]) {
                Some(f) => Ok(f.outcome),
                None => Err(refuse(format!(
                    "{}: {} is damaged or of another sweep; run its shard again with --resume",
                    dir.display(),
                    trial_path(Path::new(""), u).display()
                ))),
            }
        })
        .collect()
}

/// Point `index`'s values (grid order, the first parameter slowest), as
/// [`super::prepare`] numbers the points.
fn values(sweep: &Manifest, index: usize) -> Vec<Value> {
    let mut rest = index;
    let mut out = vec![Value::Null; sweep.parameters.len()];
    for (k, p) in sweep.parameters.iter().enumerate().rev() {
        out[k] = p.values[rest % p.values.len()].clone();
        rest /= p.values.len();
    }
    out
}
