//! Where a trace's files go, and the manifest that describes them.
//!
//! ```text
//! DIR/trace/manifest.json                                  the run: version, grid, ticks, variants, trials, tables
//! DIR/trace/TABLE/variant=VARIANT/trial=K/data.parquet     one file per table, variant and trial
//! ```
//!
//! A table's folder is a hive-partitioned data set: every file of it has
//! the same columns, and the folder names give each row its `variant`
//! and `trial`, so one line reads every trial of every variant:
//! `pandas.read_parquet("DIR/trace/uavs")`,
//! `polars.read_parquet("DIR/trace/uavs/**/*.parquet", hive_partitioning=True)`,
//! DuckDB's `SELECT * FROM read_parquet('DIR/trace/uavs/*/*/*.parquet', hive_partitioning = true)`.
//! (Columns holding the same variant name and trial in every row cost a
//! traced Table 1 run a few per cent more time to write.)

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The trace's folder under a run's output folder.
pub const TRACE_DIR: &str = "trace";
/// The manifest's name in [`TRACE_DIR`].
pub const MANIFEST: &str = "manifest.json";
/// The schema version: the manifest's `version` and every file's
/// `surveil.trace.version` metadata. Raised when a column changes meaning
/// or goes; a new column or event kind keeps it.
pub const TRACE_VERSION: u32 = 1;
/// The key of the version in each Parquet file's metadata.
pub const VERSION_KEY: &str = "surveil.trace.version";

/// A column: name, Arrow type (`?`: nullable), meaning.
pub type Column = (&'static str, &'static str, &'static str);
/// A table: name and columns.
pub type Table = (&'static str, &'static [Column]);

/// The tables, with their columns (name, Arrow type, meaning): the
/// schema the README documents, and what the manifest lists.
pub const TABLES: [Table; 7] = [
    (
        "ticks",
        &[
            ("tick", "int64", "1..=ticks"),
            ("max_age", "int64", "the true max age of the tick"),
            ("mean_age", "float64", "the true mean age"),
            ("max_weighted_age", "float64?", "with priorities, else null"),
        ],
    ),
    (
        "uavs",
        &[
            ("tick", "int64", "0..ticks"),
            ("uav", "uint32", "UAV id, as the plots name it"),
            ("x", "float64", "position as Tick(t) finds it"),
            ("y", "float64", ""),
            ("heading", "float64", "radians"),
            (
                "target_x",
                "float64",
                "the point flown toward during the tick",
            ),
            ("target_y", "float64", ""),
            ("alive", "bool", "flies and sees (false from a crash on)"),
            ("answered", "bool", "its command was accepted"),
            (
                "plan_hash",
                "uint64",
                "the accepted command's plan hash, 0 without",
            ),
        ],
    ),
    (
        "sightings",
        &[
            ("tick", "int64", "the tick the credit counts for"),
            ("uav", "uint32", "who saw it"),
            ("cell", "uint32", "row-major cell id, iy * nx + ix"),
            ("ix", "uint32", "column"),
            ("iy", "uint32", "row"),
        ],
    ),
    (
        "events",
        &[
            ("tick", "int64", ""),
            (
                "kind",
                "string",
                "crash, silent, failed, declared, rejoined, partition, heal, lost",
            ),
            ("uav", "uint32?", "the UAV concerned"),
            ("by", "uint32?", "the agent that declared, rejoined or lost"),
            ("count", "uint32", "lost updates (lost), else 0"),
            ("detail", "string", "a partition's groups, else empty"),
        ],
    ),
    (
        "initial",
        &[
            (
                "cell",
                "uint32",
                "a cell whose last-seen tick at tick 0 is not 0",
            ),
            ("last_seen", "int64", "minus its initial age"),
        ],
    ),
    (
        "beliefs",
        &[
            ("tick", "int64", ""),
            ("uav", "uint32", "the agent"),
            ("max_age", "int64", "the max age of its own map at the tick"),
        ],
    ),
    (
        "learned",
        &[
            ("tick", "int64", "when the agent learned it"),
            ("uav", "uint32", "the agent"),
            ("cell", "uint32", ""),
            ("seen", "int64", "the cell's new last-seen tick in its map"),
        ],
    ),
];

/// `DIR/trace/manifest.json`: what the trace holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always `"surveil-trace"`.
    pub format: String,
    /// [`TRACE_VERSION`] of the writer.
    pub version: u32,
    pub scenario: String,
    pub seed: u64,
    pub ticks: i64,
    pub warmup: i64,
    pub uavs: u32,
    pub lower_bound: f64,
    pub grid: GridInfo,
    /// The run mode; beliefs are recorded in inline mode only.
    pub mode: crate::runtime::RunMode,
    /// Whether `beliefs` holds every agent's believed max age.
    pub beliefs: bool,
    /// The agents whose maps `learned` follows.
    pub belief_maps: Vec<u32>,
    pub variants: Vec<String>,
    pub trials: u32,
    /// Each table's columns: `[name, type, meaning]` (`?`: nullable).
    pub tables: std::collections::BTreeMap<String, Vec<[String; 3]>>,
}

/// The grid as the trace's cell ids use it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridInfo {
    pub nx: u32,
    pub ny: u32,
    /// Cell side; cell `(ix, iy)` spans `[ix·cell, (ix+1)·cell)` in x.
    pub cell: f64,
    pub width: f64,
    pub height: f64,
}

impl GridInfo {
    pub fn of(g: &surveil_world::Grid) -> Self {
        Self {
            nx: g.nx,
            ny: g.ny,
            cell: g.cell,
            width: g.nx as f64 * g.cell,
            height: g.ny as f64 * g.cell,
        }
    }
}

impl Manifest {
    /// The tables' columns as [`TABLES`] lists them.
    pub fn table_list() -> std::collections::BTreeMap<String, Vec<[String; 3]>> {
        TABLES
            .iter()
            .map(|(t, cols)| {
                let cols = cols
                    .iter()
                    .map(|(n, ty, m)| [n.to_string(), ty.to_string(), m.to_string()])
                    .collect();
                (t.to_string(), cols)
            })
            .collect()
    }

    /// Reads `dir/trace/manifest.json`, refusing another format or a
    /// newer version.
    pub fn read(dir: &Path) -> Result<Self, super::TraceError> {
        let path = dir.join(TRACE_DIR).join(MANIFEST);
        let fail = |reason: String| super::TraceError::File {
            path: path.clone(),
            reason,
        };
        let text = std::fs::read_to_string(&path).map_err(|e| {
            fail(format!(
                "{e} (is this the --out folder of `surveil run --trace`?)"
            ))
        })?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| fail(e.to_string()))?;
        if m.format != "surveil-trace" || m.version > TRACE_VERSION {
            return Err(fail(format!(
                "format {} version {}: this surveil reads surveil-trace up to version {TRACE_VERSION}",
                m.format, m.version
            )));
        }
        Ok(m)
    }
}

/// One table's file for one (variant, trial).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TraceFile {
    pub table: &'static str,
    pub variant: String,
    pub trial: u64,
}

impl TraceFile {
    /// `dir/trace/TABLE/variant=VARIANT/trial=K/data.parquet`.
    pub fn path(&self, dir: &Path) -> PathBuf {
        dir.join(TRACE_DIR)
            .join(self.table)
            .join(format!("variant={}", self.variant))
            .join(format!("trial={}", self.trial))
            .join("data.parquet")
    }
}
