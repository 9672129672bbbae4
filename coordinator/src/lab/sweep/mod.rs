//! `surveil sweep`: a scenario run over the grid (cartesian product) of
//! parameter values. There are five parts, one file each:
//! - [`set`]: `--set PATH=V1,V2,...` and writing a value into the text;
//! - this file: every point of the grid resolved and checked up front,
//!   so a bad path or value stops the sweep before anything is written;
//! - [`points`]: running the points, each finished point saved as it
//!   completes, `--resume` after an interruption;
//! - [`results`]: `sweep.json`, `sweep.csv`, the worst-age plot, the table;
//! - [`study`]: studies, a scenario plus its parameters in a
//!   `*.sweep.toml` file, and the ones shipped under `experiments/studies`;
//! - [`shard`], [`merge`], [`slurm`]: a sweep split into slices run
//!   apart (`--shard K/N`, a SLURM job array) and put back together.
//!
//! Points are numbered in grid order, the first parameter varying
//! slowest; each is a scenario of its own, run and summarised exactly as
//! `surveil run` would, so every figure is a function of the scenario and
//! the point's values alone, whatever the thread count or run mode.

pub mod labels;
pub mod merge;
mod plots;
pub mod points;
pub mod results;
pub mod set;
pub mod shard;
pub mod slurm;
pub mod study;

pub use crate::lab::scenario::Source;
use crate::lab::scenario::{Scenario, ScenarioLoadError};
use set::{Parameter, SetError};
use std::path::PathBuf;

pub use points::{SweepOptions, run_sweep};
pub use results::SweepResults;

/// Most points one sweep may have: beyond this a typo (a parameter given
/// a hundred values too many) is likelier than a study.
pub const MAX_POINTS: usize = 10_000;

/// Why a sweep cannot start or resume: all of them are the user's input.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A `--set` argument is malformed or names no field of the scenario.
    #[error(transparent)]
    Set(#[from] SetError),
    /// No `--set` was given.
    #[error("nothing to sweep: give at least one --set PATH=V1,V2,...")]
    NoParameters,
    /// Two `--set` arguments name the same field.
    #[error("--set {second}: the same field as --set {first}")]
    SameField { first: String, second: String },
    /// The grid is larger than [`MAX_POINTS`].
    #[error("the --set values make {points} points, more than the limit of {MAX_POINTS}")]
    TooManyPoints { points: String },
    /// The scenario itself (before any value is set) cannot be read.
    /// (Boxed, as in `Point`: the error is large and the `Ok` side small.)
    #[error(transparent)]
    Scenario(Box<ScenarioLoadError>),
    /// A point's scenario is invalid; `at` names the `--set` argument
    /// and value responsible, or the whole point when no one is. (Not a
    /// `source`: the message already holds it, once.)
    #[error("{at}: {error}")]
    Point {
        at: String,
        error: Box<ScenarioLoadError>,
    },
    /// `--resume` found results of another sweep in the output folder.
    #[error("--resume: {}: {reason}", dir.display())]
    Resume { dir: PathBuf, reason: String },
    /// `--shard` or `--slurm` does not fit this sweep.
    #[error("{0}")]
    Shard(String),
    /// `surveil sweep merge` refuses the shards it was given.
    #[error("sweep merge: {0}")]
    Merge(String),
    /// A study file is not usable.
    #[error("{}: {reason}", path.display())]
    Study { path: PathBuf, reason: String },
}

impl From<ScenarioLoadError> for SweepError {
    fn from(e: ScenarioLoadError) -> Self {
        SweepError::Scenario(Box::new(e))
    }
}

/// One point of the grid: its values and its checked scenario.
#[derive(Clone, Debug)]
pub struct Point {
    /// Its place in grid order.
    pub index: usize,
    /// One value per parameter, in parameter order, as JSON.
    pub values: Vec<serde_json::Value>,
    /// The scenario with the values written in (and the trial override).
    pub scenario: Scenario,
    /// A digest of the resolved scenario: a resumed sweep reuses a saved
    /// point only if its scenario is still the same.
    pub fingerprint: String,
}

/// A sweep ready to run: every point resolved and checked.
pub struct Sweep {
    pub name: String,
    /// The scenario file, for messages.
    pub origin: String,
    pub parameters: Vec<Parameter>,
    /// `--trials`, which replaces every point's trial count.
    pub trials: Option<u32>,
    pub points: Vec<Point>,
}

/// Parses the `--set` arguments and resolves every point of the grid
/// against `source`; the first bad argument, path or value is returned.
pub fn prepare(source: &Source, sets: &[String], trials: Option<u32>) -> Result<Sweep, SweepError> {
    if sets.is_empty() {
        return Err(SweepError::NoParameters);
    }
    let parameters = sets
        .iter()
        .map(|a| Parameter::parse(a))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, p) in parameters.iter().enumerate() {
        if let Some(q) = parameters[..i].iter().find(|q| q.path == p.path) {
            return Err(SweepError::SameField {
                first: q.arg.clone(),
                second: p.arg.clone(),
            });
        }
    }
    let count = parameters
        .iter()
        .try_fold(1usize, |n, p| n.checked_mul(p.values.len()))
        .filter(|&n| n <= MAX_POINTS)
        .ok_or_else(|| SweepError::TooManyPoints {
            points: parameters
                .iter()
                .map(|p| p.values.len().to_string())
                .collect::<Vec<_>>()
                .join(" × "),
        })?;
    let doc: toml_edit::DocumentMut = match source.text.parse() {
        Ok(d) => d,
        // Not TOML at all: the loader says where, as `surveil run` would.
        Err(e) => {
            Scenario::parse_with(&source.text, &source.path, &*source.weights)?;
            return Err(ScenarioLoadError::Parse {
                path: source.path.clone(),
                line: 1,
                column: 1,
                field: "(syntax)".into(),
                message: e.message().to_owned(),
            }
            .into());
        }
    };
    let mut points = Vec::with_capacity(count);
    for index in 0..count {
        points.push(resolve(source, &doc, &parameters, index, trials)?);
    }
    Ok(Sweep {
        name: source.name.clone(),
        origin: source.path.display().to_string(),
        parameters,
        trials,
        points,
    })
}

/// Point `index` (grid order, first parameter slowest), written, parsed
/// and checked.
fn resolve(
    source: &Source,
    doc: &toml_edit::DocumentMut,
    parameters: &[Parameter],
    index: usize,
    trials: Option<u32>,
) -> Result<Point, SweepError> {
    let mut doc = doc.clone();
    let mut rest = index;
    let mut picks = vec![0; parameters.len()];
    for (k, p) in parameters.iter().enumerate().rev() {
        picks[k] = rest % p.values.len();
        rest /= p.values.len();
    }
    for (p, &k) in parameters.iter().zip(&picks) {
        set::apply(&mut doc, &p.path, &p.values[k]).map_err(|reason| SetError {
            arg: p.arg.clone(),
            reason,
        })?;
    }
    let values: Vec<serde_json::Value> = parameters
        .iter()
        .zip(&picks)
        .map(|(p, &k)| set::to_json(&p.values[k]))
        .collect();
    let text = doc.to_string();
    let mut sc = Scenario::parse_with(&text, &source.path, &*source.weights).map_err(|e| {
        SweepError::Point {
            at: blame(parameters, &values, &e),
            error: Box::new(e),
        }
    })?;
    if let Some(t) = trials {
        sc.trials = t;
    }
    let json = serde_json::to_vec(&sc).expect("a scenario serialises");
    Ok(Point {
        index,
        values,
        scenario: sc,
        fingerprint: format!("{:016x}", fnv1a(&json)),
    })
}

/// Names the `--set` argument (and its value) an error is about, or the
/// whole point when the error is about another field.
fn blame(parameters: &[Parameter], values: &[serde_json::Value], e: &ScenarioLoadError) -> String {
    let field = match e {
        ScenarioLoadError::Parse { field, .. } => field.as_str(),
        ScenarioLoadError::Invalid { error, .. } => error.field.as_str(),
        ScenarioLoadError::Read { .. } => "",
    };
    let shown = |v: &serde_json::Value| labels::cell(v);
    for (p, v) in parameters.iter().zip(values) {
        if p.path.relates_to(field) {
            return format!("--set {}, value {}", p.arg, shown(v));
        }
    }
    let at: Vec<String> = parameters
        .iter()
        .zip(values)
        .map(|(p, v)| format!("{} = {}", p.path, shown(v)))
        .collect();
    format!("at {}", at.join(", "))
}

/// FNV-1a, 64 bits: a digest that is the same on every machine and Rust
/// release (std's hasher promises neither), for telling scenarios apart,
/// not for security.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests;
