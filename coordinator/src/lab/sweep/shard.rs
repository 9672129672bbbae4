//! Sharding: `surveil sweep … --shard K/N` runs one slice of a sweep's
//! work into a folder of its own, for a cluster's job array (one shard a
//! task); [`super::merge`] puts the slices back together.
//!
//! The work is every (point, variant, trial) of the sweep, in grid order,
//! then variant order, then trial order. Each costs an estimate of
//! cells × UAVs × ticks (the world's work per trial; the policies differ
//! in their cost per decision, which the estimate leaves out, so the
//! shards are balanced in world work, not in wall time). The slices are
//! contiguous runs of that order, shard `k` taking the trials whose cost
//! midpoint falls in the `k`-th `N`-th of the total, so every shard's
//! estimate is within one trial's cost of the total over `N`, and a slice
//! splits a point only where it must. The slicing is a function of the
//! sweep and `N` alone: every task of an array computes the same plan.
//!
//! ```text
//! DIR/shard.json                 which sweep, which slice, the scenario of
//!                                every point the slice touches
//! DIR/trials/P-V-T.json          each finished trial (point P, variant V,
//!                                trial T), written atomically as it ends
//! ```
//!
//! `--resume` keeps the trials of a matching `shard.json` and runs the rest.

use super::points::{Manifest, SweepOptions, check_memory, hold_for_test};
use super::{Sweep, SweepError};
use crate::files::write_atomic;
use crate::lab::scenario::Scenario;
use crate::runtime::TrialOutcome;
use anyhow::Context;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Version of a shard folder's layout.
const SHARD_FORMAT: u32 = 1;

/// The surveil version that wrote a shard: shards of two versions are
/// not merged, as their trials may differ.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// `--shard K/N`: slice `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardSpec {
    pub index: usize,
    pub count: usize,
}

impl ShardSpec {
    /// Reads `K/N` with `0 <= K < N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?} is not K/N with 0 <= K < N (e.g. 0/4)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count || count > super::MAX_POINTS * 100 {
            return Err(bad());
        }
        Ok(ShardSpec { index, count })
    }
}

impl std::fmt::Display for ShardSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// One trial of one variant at one point: the unit of a shard's work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    pub point: usize,
    pub variant: usize,
    pub trial: u64,
}

/// The estimated cost of one trial of `sc`: cells × UAVs × ticks.
pub fn trial_cost(sc: &Scenario) -> u64 {
    let ticks = u64::try_from(sc.ticks).unwrap_or(0);
    (sc.grid().len() as u64 * u64::from(sc.uav.count) * ticks).max(1)
}

/// Every unit of a sweep in order, with its cost.
pub fn units(points: &[(usize, &Scenario)]) -> Vec<(Unit, u64)> {
    let mut out = vec![];
    for &(point, sc) in points {
        let cost = trial_cost(sc);
        for variant in 0..sc.variants().len() {
            for trial in 0..u64::from(sc.trials) {
                let unit = Unit {
                    point,
                    variant,
                    trial,
                };
                out.push((unit, cost));
            }
        }
    }
    out
}

/// The slices of a sweep's units into `count` shards.
pub struct Plan {
    pub units: Vec<(Unit, u64)>,
    /// Shard `k` is `units[bounds[k]..bounds[k + 1]]`.
    bounds: Vec<usize>,
}

impl Plan {
    /// Slices `units` by the midpoint rule (see the module's doc).
    pub fn new(units: Vec<(Unit, u64)>, count: usize) -> Self {
        let total: u128 = units.iter().map(|u| u128::from(u.1)).sum();
        let n = count as u128;
        let mut bounds = vec![0; count + 1];
        let mut before: u128 = 0;
        let mut shard = 0;
        for (i, (_, c)) in units.iter().enumerate() {
            let c = u128::from(*c);
            // The shard whose share of the total holds this unit's midpoint.
            let k = (((2 * before + c) * n) / (2 * total.max(1))).min(n - 1) as usize;
            while shard < k {
                shard += 1;
                bounds[shard] = i;
            }
            before += c;
        }
        while shard < count {
            shard += 1;
            bounds[shard] = units.len();
        }
        Plan { units, bounds }
    }

    /// The plan of `sweep` in `count` shards.
    pub fn of(sweep: &Sweep, count: usize) -> Self {
        let points: Vec<(usize, &Scenario)> = sweep
            .points
            .iter()
            .map(|p| (p.index, &p.scenario))
            .collect();
        Self::new(units(&points), count)
    }

    pub fn range(&self, k: usize) -> Range<usize> {
        self.bounds[k]..self.bounds[k + 1]
    }

    /// Shard `k`'s estimated cost.
    pub fn estimate(&self, k: usize) -> u64 {
        self.units[self.range(k)].iter().map(|u| u.1).sum()
    }

    pub fn total(&self) -> u64 {
        self.units.iter().map(|u| u.1).sum()
    }

    pub fn count(&self) -> usize {
        self.bounds.len() - 1
    }

    /// One line per shard: its trials, points and estimated cost.
    pub fn describe(&self, k: usize) -> String {
        let r = self.range(k);
        let slice = &self.units[r.clone()];
        let points = match (slice.first(), slice.last()) {
            (Some(a), Some(b)) => format!("points {}-{}", a.0.point, b.0.point),
            _ => "no points".into(),
        };
        let e = self.estimate(k);
        let share = e as f64 / (self.total() as f64 / self.count() as f64);
        format!(
            "shard {k}/{}: {} trial(s), {points}, estimated cost {e} cell-UAV-ticks ({share:.3} of an even share)",
            self.count(),
            r.len(),
        )
    }

    /// The largest shard's estimate over the smallest's.
    pub fn imbalance(&self) -> f64 {
        let e: Vec<u64> = (0..self.count()).map(|k| self.estimate(k)).collect();
        let max = e.iter().copied().max().unwrap_or(0) as f64;
        let min = e.iter().copied().min().unwrap_or(0) as f64;
        max / min
    }
}

/// A point's scenario, as a shard keeps it for the merge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct PointScenario {
    pub(super) index: usize,
    pub(super) scenario: Scenario,
}

/// What `DIR/shard.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct ShardManifest {
    pub(super) format: u32,
    pub(super) version: String,
    pub(super) shard: ShardSpec,
    /// The slice: first unit and one past the last, in sweep order.
    pub(super) units: (usize, usize),
    pub(super) total_units: usize,
    /// This shard's estimated cost and the whole sweep's.
    pub(super) estimate: u64,
    pub(super) total_estimate: u64,
    /// The sweep (what an unsharded sweep's `manifest.json` holds).
    pub(super) sweep: Manifest,
    /// The scenario of every point the slice touches, in grid order.
    pub(super) scenarios: Vec<PointScenario>,
}

impl ShardManifest {
    fn of(sweep: &Sweep, plan: &Plan, shard: ShardSpec) -> Self {
        let r = plan.range(shard.index);
        let mut scenarios: Vec<PointScenario> = vec![];
        for (u, _) in &plan.units[r.clone()] {
            if scenarios.last().is_none_or(|s| s.index != u.point) {
                scenarios.push(PointScenario {
                    index: u.point,
                    scenario: sweep.points[u.point].scenario.clone(),
                });
            }
        }
        ShardManifest {
            format: SHARD_FORMAT,
            version: VERSION.into(),
            shard,
            units: (r.start, r.end),
            total_units: plan.units.len(),
            estimate: plan.estimate(shard.index),
            total_estimate: plan.total(),
            sweep: Manifest::of(sweep),
            scenarios,
        }
    }
}

/// What `DIR/trials/P-V-T.json` holds: one trial's outcome, and what it
/// is of, checked again by the merge.
#[derive(Serialize, Deserialize)]
pub(super) struct TrialFile {
    pub(super) point: usize,
    pub(super) variant: String,
    pub(super) trial: u64,
    /// The point's scenario fingerprint.
    pub(super) fingerprint: String,
    pub(super) outcome: TrialOutcome,
}

/// `DIR/trials/P-V-T.json`.
pub(super) fn trial_path(dir: &Path, u: &Unit) -> PathBuf {
    dir.join("trials")
        .join(format!("{:04}-{}-{:04}.json", u.point, u.variant, u.trial))
}

/// The saved trial of `u` in `dir`, if it is there, whole, and of this
/// point's scenario.
pub(super) fn read_trial(dir: &Path, u: &Unit, name: &str, fingerprint: &str) -> Option<TrialFile> {
    let bytes = std::fs::read(trial_path(dir, u)).ok()?;
    let f: TrialFile = serde_json::from_slice(&bytes).ok()?;
    let same = f.point == u.point
        && f.variant == name
        && f.trial == u.trial
        && f.fingerprint == fingerprint;
    same.then_some(f)
}

/// What a shard run did.
pub struct ShardReport {
    pub plan_line: String,
    pub trials: usize,
    pub resumed: usize,
}

/// Runs shard `shard` of `sweep` into `opts.out`: the trials of its slice
/// not already saved (with `--resume`), each saved as it ends.
pub fn run_shard(
    sweep: &Sweep,
    shard: ShardSpec,
    opts: &SweepOptions,
) -> anyhow::Result<ShardReport> {
    check_memory(sweep, opts)?;
    let plan = Plan::of(sweep, shard.count);
    if shard.count > plan.units.len() {
        return Err(SweepError::Shard(format!(
            "--shard {shard}: the sweep has {} trial(s), so at most {} shards",
            plan.units.len(),
            plan.units.len()
        ))
        .into());
    }
    let dir = &opts.out;
    let manifest = ShardManifest::of(sweep, &plan, shard);
    let slice = &plan.units[plan.range(shard.index)];
    let name = |u: &Unit| {
        sweep.points[u.point].scenario.variants()[u.variant]
            .name
            .clone()
    };
    let done: Vec<bool> = match opts.resume {
        true => {
            resume(dir, &manifest)?;
            slice
                .iter()
                .map(|(u, _)| {
                    let fp = &sweep.points[u.point].fingerprint;
                    read_trial(dir, u, &name(u), fp).is_some()
                })
                .collect()
        }
        false => {
            start(dir, &manifest)?;
            vec![false; slice.len()]
        }
    };
    let todo: Vec<&Unit> = slice
        .iter()
        .zip(&done)
        .filter(|(_, d)| !**d)
        .map(|(u, _)| &u.0)
        .collect();
    let label = format!("{} shard {shard}", sweep.name);
    let bar = crate::progress::bar(opts.progress, todo.len() as u64, &label, "trials");
    let hold = crate::env::test_sweep_hold().ok().flatten();
    let saved = std::sync::atomic::AtomicU64::new(0);
    todo.par_iter()
        .map(|u| -> anyhow::Result<()> {
            let p = &sweep.points[u.point];
            let variants = p.scenario.variants();
            // As `run_scenario_with` sets up each (variant, trial).
            let setup = p
                .scenario
                .trial(&variants[u.variant], p.scenario.seed, u.trial);
            let mut outcome = crate::runtime::run_trial(opts.mode, &setup)?;
            // The machine's figures are no part of the results; leaving
            // them out makes a shard folder the same bytes on every run.
            outcome.timing = Default::default();
            let file = TrialFile {
                point: u.point,
                variant: variants[u.variant].name.clone(),
                trial: u.trial,
                fingerprint: p.fingerprint.clone(),
                outcome,
            };
            let bytes = serde_json::to_vec(&file).expect("a trial serialises");
            write_atomic(&trial_path(dir, u), &bytes)?;
            bar.inc(1);
            let n = saved.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            if hold == Some(n) {
                hold_for_test(n, "trial(s)");
            }
            Ok(())
        })
        .collect::<anyhow::Result<Vec<()>>>()?;
    bar.finish_and_clear();
    Ok(ShardReport {
        plan_line: plan.describe(shard.index),
        trials: slice.len(),
        resumed: slice.len() - todo.len(),
    })
}

/// A fresh shard folder: earlier trials removed, the manifest written.
fn start(dir: &Path, manifest: &ShardManifest) -> anyhow::Result<()> {
    let trials = dir.join("trials");
    if trials.exists() {
        std::fs::remove_dir_all(&trials)
            .with_context(|| format!("cannot clear {}", trials.display()))?;
    }
    std::fs::create_dir_all(&trials)
        .with_context(|| format!("cannot create {}", trials.display()))?;
    let mut bytes = serde_json::to_vec_pretty(manifest).expect("a manifest serialises");
    bytes.push(b'\n');
    write_atomic(&dir.join("shard.json"), &bytes)
}

/// Checks that `dir` holds the shard `new` describes, for `--resume`.
fn resume(dir: &Path, new: &ShardManifest) -> Result<(), SweepError> {
    let refuse = |reason: String| SweepError::Resume {
        dir: dir.to_owned(),
        reason,
    };
    let old = read_manifest(dir).map_err(refuse)?;
    let again = "; run without --resume to start again, or choose another --out";
    if old.version != new.version || old.format != new.format {
        return Err(refuse(format!(
            "it was written by surveil {}, this is {}{again}",
            old.version, new.version
        )));
    }
    if old.sweep != new.sweep {
        return Err(refuse(format!("{}{again}", old.sweep.differs(&new.sweep))));
    }
    if old != *new {
        return Err(refuse(format!(
            "it holds shard {}, not {}{again}",
            old.shard, new.shard
        )));
    }
    std::fs::create_dir_all(dir.join("trials"))
        .map_err(|e| refuse(format!("cannot create trials/: {e}")))
}

/// `DIR/shard.json`, or why it cannot be read.
pub(super) fn read_manifest(dir: &Path) -> Result<ShardManifest, String> {
    let bytes = match std::fs::read(dir.join("shard.json")) {
        Ok(b) => b,
        Err(_) if !dir.is_dir() => return Err("no such folder".into()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err("not a shard of a sweep (no shard.json)".into());
        }
        Err(e) => return Err(format!("cannot read shard.json: {e}")),
    };
    serde_json::from_slice(&bytes).map_err(|e| format!("shard.json is not a shard manifest ({e})"))
}

#[cfg(test)]
#[path = "shard_tests.rs"]
mod tests;
