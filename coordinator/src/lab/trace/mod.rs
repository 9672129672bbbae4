//! The trace of a run (`surveil run --trace --out DIR`): every tick of
//! every trial as Parquet tables that pandas, polars and DuckDB read in
//! one line, beside `summary.json`.
//!
//! The world's referee and the inline loop record what happened as values
//! ([`surveil_world::trace`]); this module only lays them out as files:
//! - [`layout`]: where each table of each (variant, trial) goes, the
//!   manifest, the schema version;
//! - [`size`]: the estimate of a trace's bytes before a run, and the
//!   refusal past the limit;
//! - `parquet` (cargo feature `trace`): the Arrow columns written and read
//!   back.
//!
//! Tracing changes no figure of the run: the trace rides beside the
//! outcome and is written and dropped as each trial ends.

pub mod layout;
#[cfg(feature = "trace")]
pub mod parquet;
pub mod size;

pub use layout::{MANIFEST, Manifest, TABLES, TRACE_DIR, TRACE_VERSION, TraceFile};
pub use size::{TraceLimitError, check_size, estimate_bytes};

use crate::lab::scenario::trace_spec::BeliefMaps;
use crate::runtime::TraceRequest;

/// How a run writes its trace: where, and what the trials record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TraceOptions {
    /// The run's output folder; the trace goes under [`TRACE_DIR`].
    pub out: std::path::PathBuf,
    pub beliefs: BeliefMaps,
}

impl TraceOptions {
    /// What each trial of a swarm of `uavs` is asked to record.
    pub fn request(&self, uavs: u32) -> TraceRequest {
        TraceRequest {
            belief_maps: self.beliefs.uavs(uavs),
        }
    }
}

/// A trace option that cannot be honoured (`--trace-beliefs`).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct TraceRefused(pub String);

/// Why a trace could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum TraceError {
    /// This build has no Parquet support.
    #[error(
        "this surveil was built without the `trace` cargo feature (build with --features trace)"
    )]
    NotBuilt,
    /// A file could not be written or read.
    #[error("{path}: {reason}")]
    File {
        path: std::path::PathBuf,
        reason: String,
    },
}

/// Clears the tables of an earlier trace in `out` (so that no trial of
/// an earlier run lingers in a table's data set).
pub fn clear(out: &std::path::Path) -> Result<(), TraceError> {
    let dir = out.join(TRACE_DIR);
    let fail = |path: std::path::PathBuf, e: std::io::Error| TraceError::File {
        path,
        reason: e.to_string(),
    };
    for (table, _) in TABLES {
        let t = dir.join(table);
        if t.exists() {
            std::fs::remove_dir_all(&t).map_err(|e| fail(t.clone(), e))?;
        }
    }
    let m = dir.join(MANIFEST);
    if m.exists() {
        std::fs::remove_file(&m).map_err(|e| fail(m.clone(), e))?;
    }
    Ok(())
}

/// Whether this build writes traces.
pub const BUILT: bool = cfg!(feature = "trace");

/// Writes one finished trial's trace into `out`'s trace folder.
#[cfg(feature = "trace")]
pub fn write_trial(
    out: &std::path::Path,
    variant: &str,
    trial: u64,
    grid: &surveil_world::Grid,
    trace: surveil_world::trace::Trace,
    series: &surveil_world::metrics::Series,
) -> Result<(), TraceError> {
    parquet::write_trial(out, variant, trial, grid, trace, series)
}

/// Without the `trace` feature there is nothing to write with.
#[cfg(not(feature = "trace"))]
pub fn write_trial(
    _out: &std::path::Path,
    _variant: &str,
    _trial: u64,
    _grid: &surveil_world::Grid,
    _trace: surveil_world::trace::Trace,
    _series: &surveil_world::metrics::Series,
) -> Result<(), TraceError> {
    Err(TraceError::NotBuilt)
}

/// Writes `out/trace/manifest.json` once every trial is written.
pub fn write_manifest(out: &std::path::Path, m: &Manifest) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(m)?;
    text.push('\n');
    crate::files::write_atomic(&out.join(TRACE_DIR).join(MANIFEST), text.as_bytes())
}

/// One trial's trace as read back: the recorded values and the true
/// per-tick series (index `i` = tick `i + 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct TrialTrace {
    pub trace: surveil_world::trace::Trace,
    pub max_age: Vec<surveil_world::Tick>,
    pub mean_age: Vec<f64>,
}

/// Reads one trial's trace back from `out`, as its manifest `m` says.
#[cfg(feature = "trace")]
pub fn read_trial(
    out: &std::path::Path,
    m: &Manifest,
    variant: &str,
    trial: u64,
) -> Result<TrialTrace, TraceError> {
    parquet::read_trial(out, variant, trial, m.beliefs, &m.belief_maps)
}

/// Without the `trace` feature there is nothing to read with.
#[cfg(not(feature = "trace"))]
pub fn read_trial(
    _out: &std::path::Path,
    _m: &Manifest,
    _variant: &str,
    _trial: u64,
) -> Result<TrialTrace, TraceError> {
    Err(TraceError::NotBuilt)
}

#[cfg(all(test, feature = "trace"))]
mod tests;
