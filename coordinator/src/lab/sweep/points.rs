//! Running a prepared sweep into its folder, so that an interrupted sweep
//! loses only the points it was working on:
//!
//! ```text
//! DIR/manifest.json      what the sweep is: scenario, parameters, trials,
//!                        a fingerprint of every point's scenario
//! DIR/points/NNN.json    each finished point, written atomically as it
//!                        completes
//! DIR/sweep.json, sweep.csv, worst_age.png/.svg   when every point is done
//! ```
//!
//! `--resume` reruns only the points without a saved file, after checking
//! that the manifest is the one the new command would write (anything
//! else is refused: mixing two sweeps' points would be silently wrong).
//! The final files are built from the saved form of every point, computed
//! now or before, so a resumed sweep writes the same bytes as one that
//! was never interrupted. Without `--resume` the folder's points are
//! cleared first.
//!
//! Points run in parallel and so do the trials inside each (rayon nests
//! them), so no core idles at the end of a point while others remain.

use super::results::{ParameterSpec, PointResult, SweepResults, write_all};
use super::{Point, Sweep, SweepError};
use crate::files::write_atomic;
use crate::lab::experiment::{RunOptions, run_scenario_with};
use crate::runtime::{RunMode, TrialOutcome, TrialSetup};
use anyhow::Context;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The folder for the points, the manifest and the results.
    pub out: PathBuf,
    /// Keep the points a matching earlier run saved; run only the others.
    pub resume: bool,
    /// How each trial runs; the results do not depend on it.
    pub mode: RunMode,
    pub progress: bool,
    /// Run even if a point's memory estimate exceeds what is available.
    pub force: bool,
}

/// Version of the folder's layout: a manifest of another version is
/// refused by `--resume` instead of misread.
pub(super) const FORMAT: u32 = 1;

/// What `DIR/manifest.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Manifest {
    pub(super) format: u32,
    pub(super) scenario: String,
    pub(super) parameters: Vec<ParameterSpec>,
    /// `--trials`, when given.
    pub(super) trials: Option<u32>,
    /// The fingerprint of each point's resolved scenario, in grid order:
    /// an edit of the scenario or of a weights file it uses shows here.
    pub(super) points: Vec<String>,
}

impl Manifest {
    pub(super) fn of(sweep: &Sweep) -> Self {
        Manifest {
            format: FORMAT,
            scenario: sweep.name.clone(),
            parameters: ParameterSpec::of(sweep),
            trials: sweep.trials,
            points: sweep.points.iter().map(|p| p.fingerprint.clone()).collect(),
        }
    }

    /// Why `self` (found in the folder) is not `new`, for the refusal.
    fn difference(&self, new: &Manifest) -> String {
        let what = self.differs(new);
        format!("{what}; run without --resume to start again, or choose another --out")
    }

    /// How the sweep of `self` differs from that of `new`.
    pub(super) fn differs(&self, new: &Manifest) -> String {
        let sets = |m: &Manifest| {
            m.parameters
                .iter()
                .map(|p| format!("--set {}", p.arg()))
                .collect::<Vec<_>>()
                .join(" ")
        };
        if self.format != new.format {
            "it was written by another version of surveil".to_owned()
        } else if self.scenario != new.scenario {
            format!(
                "it holds a sweep of {:?}, not {:?}",
                self.scenario, new.scenario
            )
        } else if self.parameters != new.parameters {
            format!("it holds a sweep over {}, not {}", sets(self), sets(new))
        } else if self.trials != new.trials {
            let t = |t: Option<u32>| {
                t.map_or("the scenario's trials".into(), |t| format!("--trials {t}"))
            };
            format!("it ran {}, not {}", t(self.trials), t(new.trials))
        } else {
            "the scenario, or a weights file it uses, changed since".to_owned()
        }
    }
}

/// What `DIR/points/NNN.json` holds.
#[derive(Serialize, Deserialize)]
pub(super) struct PointFile {
    pub(super) index: usize,
    pub(super) fingerprint: String,
    pub(super) result: PointResult,
}

/// Runs every point of `sweep` not already saved (with `--resume`),
/// saving each as it finishes, then writes the results into `opts.out`.
pub fn run_sweep(sweep: &Sweep, opts: &SweepOptions) -> anyhow::Result<SweepResults> {
    check_memory(sweep, opts)?;
    let dir = &opts.out;
    let manifest = Manifest::of(sweep);
    let mut done = match opts.resume {
        true => Some(resume(dir, &manifest, &sweep.points)?),
        false => None,
    };
    match done {
        None => start(dir, &manifest)?,
        Some(_) => std::fs::create_dir_all(dir.join("points"))
            .with_context(|| format!("cannot create {}", dir.display()))?,
    }
    let done = done.get_or_insert_with(|| vec![None; sweep.points.len()]);
    let todo: Vec<&Point> = sweep
        .points
        .iter()
        .filter(|p| done[p.index].is_none())
        .collect();
    let resumed = sweep.points.len() - todo.len();
    let jobs: u64 = todo
        .iter()
        .map(|p| p.scenario.variants().len() as u64 * u64::from(p.scenario.trials))
        .sum();
    let bar = crate::progress::bar(opts.progress, jobs, &sweep.name, "trials");
    let mode = opts.mode;
    let runner = |s: &TrialSetup| -> anyhow::Result<TrialOutcome> {
        let out = crate::runtime::run_trial(mode, s)?;
        bar.inc(1);
        Ok(out)
    };
    let hold = crate::env::test_sweep_hold().ok().flatten();
    let saved = std::sync::atomic::AtomicU64::new(0);
    let paths: Vec<String> = sweep
        .parameters
        .iter()
        .map(|p| p.path.to_string())
        .collect();
    let finished: Vec<anyhow::Result<(usize, PointResult)>> = todo
        .par_iter()
        .map(|p| {
            let run = RunOptions {
                progress: false,
                mode,
                force: true,
                origin: Some(sweep.origin.clone()),
                ..RunOptions::default()
            };
            let results = run_scenario_with(&p.scenario, &sweep.name, &run, &runner)?;
            let file = PointFile {
                index: p.index,
                fingerprint: p.fingerprint.clone(),
                result: PointResult::of(&paths, &p.values, &results),
            };
            let mut bytes = serde_json::to_vec_pretty(&file).expect("a point serialises");
            bytes.push(b'\n');
            write_atomic(&point_path(dir, p.index, sweep.points.len()), &bytes)?;
            let n = saved.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            if hold == Some(n) {
                hold_for_test(n, "point(s)");
            }
            // The saved form, which a resumed sweep reads back: both build
            // the final files from the same bytes.
            let back: PointFile = serde_json::from_slice(&bytes).expect("a point reads back");
            Ok((p.index, back.result))
        })
        .collect();
    bar.finish_and_clear();
    for f in finished {
        let (i, r) = f?;
        done[i] = Some(r);
    }
    let results = SweepResults {
        scenario: sweep.name.clone(),
        parameters: ParameterSpec::of(sweep),
        points: done
            .iter_mut()
            .map(|r| r.take().expect("every point ran"))
            .collect(),
        resumed,
    };
    write_all(&results, dir)?;
    Ok(results)
}

/// Refuses a sweep one of whose points would need more memory than the
/// machine has available (unless `--force`).
pub(super) fn check_memory(sweep: &Sweep, opts: &SweepOptions) -> anyhow::Result<()> {
    if opts.force {
        return Ok(());
    }
    let available = crate::lab::limits::available_memory();
    let parallel = rayon::current_num_threads();
    for p in &sweep.points {
        let sc = &p.scenario;
        crate::lab::limits::check_memory(
            sc,
            &sweep.origin,
            sc.trials,
            parallel,
            opts.mode,
            available,
        )?;
    }
    Ok(())
}

/// The test hook [`crate::env::TEST_SWEEP_HOLD`]: after the `n`-th saved
/// point, says so on stderr and holds until the process is interrupted,
/// so that a test interrupts a sweep at a point it chose rather than
/// racing the machine.
pub(super) fn hold_for_test(n: u64, what: &str) -> ! {
    eprintln!(
        "surveil: holding after {n} saved {what} ({})",
        crate::env::TEST_SWEEP_HOLD
    );
    loop {
        std::thread::sleep(std::time::Duration::from_secs(3600));
    }
}

/// A fresh folder: the points of any earlier sweep removed, the manifest
/// written.
pub(super) fn start(dir: &Path, manifest: &Manifest) -> anyhow::Result<()> {
    let points = dir.join("points");
    if points.exists() {
        std::fs::remove_dir_all(&points)
            .with_context(|| format!("cannot clear {}", points.display()))?;
    }
    std::fs::create_dir_all(&points)
        .with_context(|| format!("cannot create {}", points.display()))?;
    let mut bytes = serde_json::to_vec_pretty(manifest).expect("a manifest serialises");
    bytes.push(b'\n');
    write_atomic(&dir.join("manifest.json"), &bytes)
}

/// The saved points of the sweep in `dir`, when its manifest is `new`;
/// refused when there is no manifest or another one. A point file that
/// is missing, unreadable or of another scenario is run again.
fn resume(
    dir: &Path,
    new: &Manifest,
    points: &[Point],
) -> Result<Vec<Option<PointResult>>, SweepError> {
    let refuse = |reason: String| SweepError::Resume {
        dir: dir.to_owned(),
        reason,
    };
    // Only a folder a sweep started: the manifest is written before its
    // first point, so a folder without one holds nothing to resume (and
    // writing into it would mix a sweep into someone else's files).
    let bytes = match std::fs::read(dir.join("manifest.json")) {
        Ok(b) => b,
        Err(_) if !dir.is_dir() => {
            return Err(refuse(
                "no such folder: nothing to resume; run without --resume".into(),
            ));
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(refuse(
                "no sweep was started here (no manifest.json); run without --resume, or choose the folder of the interrupted sweep".into(),
            ));
        }
        Err(e) => return Err(refuse(format!("cannot read manifest.json: {e}"))),
    };
    let old: Manifest = serde_json::from_slice(&bytes)
        .map_err(|e| refuse(format!("manifest.json is not a sweep manifest ({e})")))?;
    if old != *new {
        return Err(refuse(old.difference(new)));
    }
    let saved = points
        .iter()
        .map(|p| {
            let bytes = std::fs::read(point_path(dir, p.index, points.len())).ok()?;
            let f: PointFile = serde_json::from_slice(&bytes).ok()?;
            (f.index == p.index && f.fingerprint == p.fingerprint).then_some(f.result)
        })
        .collect();
    Ok(saved)
}

/// `DIR/points/NNN.json`, numbered with as many digits as the largest
/// index needs (at least three), so the files sort in grid order.
pub(super) fn point_path(dir: &Path, index: usize, count: usize) -> PathBuf {
    let width = count.saturating_sub(1).to_string().len().max(3);
    dir.join("points").join(format!("{index:0width$}.json"))
}
