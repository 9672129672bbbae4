//! The trace's tables as Parquet files through the Arrow crates: one
//! record batch per (table, variant, trial), snappy-compressed, each file
//! carrying the schema version in its metadata, and read back into the
//! values they were written from (for `surveil replay` and the tests).
//!
//! Schemas come from [`TABLES`], so every file of a table has the same
//! columns and nullability whatever its rows, and a folder of them reads
//! as one data set (the variant and trial are in the folder names, see
//! [`super::layout`]).

use super::layout::{TABLES, TRACE_VERSION, TraceFile, VERSION_KEY};
use super::{TraceError, TrialTrace};
use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray, UInt32Array,
    UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::{Compression, Encoding};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::schema::types::ColumnPath;
use std::path::Path;
use std::sync::Arc;
use surveil_world::Tick;
use surveil_world::metrics::Series;
use surveil_world::trace::{
    BeliefMaxAge, EventKind, Learned, SightingColumns, Trace, TraceEvent, UavColumns,
};

fn schema(table: &str) -> Arc<Schema> {
    let cols = TABLES
        .iter()
        .find(|(t, _)| *t == table)
        .map(|(_, c)| *c)
        .unwrap_or_else(|| panic!("no trace table {table}"));
    let mut fields = vec![];
    for (name, ty, _) in cols {
        let nullable = ty.ends_with('?');
        let dt = match ty.trim_end_matches('?') {
            "int64" => DataType::Int64,
            "uint32" => DataType::UInt32,
            "uint64" => DataType::UInt64,
            "float64" => DataType::Float64,
            "bool" => DataType::Boolean,
            "string" => DataType::Utf8,
            other => panic!("no Arrow type for {other}"),
        };
        fields.push(Field::new(*name, dt, nullable));
    }
    Arc::new(Schema::new(fields))
}

fn file_error(path: &Path) -> impl Fn(String) -> TraceError + '_ {
    move |reason| TraceError::File {
        path: path.to_path_buf(),
        reason,
    }
}

/// Writes one table of one (variant, trial): `columns` in [`TABLES`]
/// order. Atomic: a temporary file renamed into place.
///
/// A table without rows is written for trial 0 only (so that every
/// table's folder holds its schema); a missing file reads as no rows.
fn write_table(dir: &Path, file: &TraceFile, columns: Vec<ArrayRef>) -> Result<(), TraceError> {
    let path = file.path(dir);
    let fail = file_error(&path);
    let rows = columns.first().map_or(0, |c| c.len());
    if rows == 0 && file.trial > 0 {
        return Ok(());
    }
    let batch =
        RecordBatch::try_new(schema(file.table), columns).map_err(|e| fail(e.to_string()))?;
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| fail(e.to_string()))?;
    }
    let tmp = path.with_extension("parquet.partial");
    let out = std::fs::File::create(&tmp).map_err(|e| fail(e.to_string()))?;
    let props = properties(&batch.schema());
    let mut w =
        ArrowWriter::try_new(out, batch.schema(), Some(props)).map_err(|e| fail(e.to_string()))?;
    w.write(&batch).map_err(|e| fail(e.to_string()))?;
    w.close().map_err(|e| fail(e.to_string()))?;
    std::fs::rename(&tmp, &path).map_err(|e| fail(e.to_string()))
}

/// Snappy, the version in the metadata, and encodings chosen for speed
/// (a traced run must stay within a fifth of the untraced one's time): no
/// dictionary (interning every row's variant name or id cost more than
/// the rest of the writing; snappy packs the repeats), statistics per
/// column chunk only, delta-packed integers (ticks run in order and pack
/// to a few bits; plain ones made larger files that took longer to
/// compress).
fn properties(schema: &Schema) -> WriterProperties {
    let mut b = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_dictionary_enabled(false)
        .set_statistics_enabled(EnabledStatistics::Chunk)
        .set_key_value_metadata(Some(vec![KeyValue::new(
            VERSION_KEY.to_owned(),
            TRACE_VERSION.to_string(),
        )]));
    for f in schema.fields() {
        if matches!(
            f.data_type(),
            DataType::Int64 | DataType::UInt32 | DataType::UInt64
        ) {
            let col = ColumnPath::from(f.name().as_str());
            b = b.set_column_encoding(col, Encoding::DELTA_BINARY_PACKED);
        }
    }
    b.build()
}

fn i64s(v: Vec<Tick>) -> ArrayRef {
    Arc::new(Int64Array::from(v))
}
fn u32s(v: Vec<u32>) -> ArrayRef {
    Arc::new(UInt32Array::from(v))
}
fn f64s(v: Vec<f64>) -> ArrayRef {
    Arc::new(Float64Array::from(v))
}
fn bools(v: Vec<bool>) -> ArrayRef {
    Arc::new(BooleanArray::from(v))
}

/// Writes every table of one trial's trace (`series` gives `ticks`),
/// moving its columns into the files' arrays.
pub fn write_trial(
    dir: &Path,
    variant: &str,
    trial: u64,
    grid: &surveil_world::Grid,
    trace: Trace,
    series: &Series,
) -> Result<(), TraceError> {
    let file = |table| TraceFile {
        table,
        variant: variant.to_owned(),
        trial,
    };
    let n = series.max_age.len();
    let weighted: Float64Array = (0..n)
        .map(|i| series.max_weighted_age.get(i).copied())
        .collect();
    write_table(
        dir,
        &file("ticks"),
        vec![
            i64s((1..=n as Tick).collect()),
            i64s(series.max_age.clone()),
            f64s(series.mean_age.clone()),
            Arc::new(weighted),
        ],
    )?;
    let Trace {
        uavs: u,
        sightings: s,
        events: e,
        initial,
        beliefs,
    } = trace;
    write_table(
        dir,
        &file("uavs"),
        vec![
            i64s(u.tick),
            u32s(u.uav),
            f64s(u.x),
            f64s(u.y),
            f64s(u.heading),
            f64s(u.target_x),
            f64s(u.target_y),
            bools(u.alive),
            bools(u.answered),
            Arc::new(UInt64Array::from(u.plan_hash)),
        ],
    )?;
    let (ix, iy): (Vec<u32>, Vec<u32>) = s.cell.iter().map(|&c| grid.coords(c)).unzip();
    write_table(
        dir,
        &file("sightings"),
        vec![i64s(s.tick), u32s(s.uav), u32s(s.cell), u32s(ix), u32s(iy)],
    )?;
    write_table(
        dir,
        &file("events"),
        vec![
            i64s(e.iter().map(|x| x.tick).collect()),
            Arc::new(StringArray::from_iter_values(
                e.iter().map(|x| x.kind.name()),
            )),
            Arc::new(e.iter().map(|x| x.uav).collect::<UInt32Array>()),
            Arc::new(e.iter().map(|x| x.by).collect::<UInt32Array>()),
            u32s(e.iter().map(|x| x.count).collect()),
            Arc::new(StringArray::from_iter_values(
                e.iter().map(|x| x.detail.as_str()),
            )),
        ],
    )?;
    let (cells, seen): (Vec<u32>, Vec<Tick>) = initial.into_iter().unzip();
    write_table(dir, &file("initial"), vec![u32s(cells), i64s(seen)])?;
    let b = beliefs.max_age;
    write_table(
        dir,
        &file("beliefs"),
        vec![i64s(b.tick), u32s(b.uav), i64s(b.max_age)],
    )?;
    let l = beliefs.learned;
    write_table(
        dir,
        &file("learned"),
        vec![i64s(l.tick), u32s(l.uav), u32s(l.cell), i64s(l.seen)],
    )
}

/// Reads one table of one (variant, trial) as its record batches (none
/// for a trial whose table had no rows, see [`write_table`]).
fn read_table(dir: &Path, file: &TraceFile) -> Result<Vec<RecordBatch>, TraceError> {
    let path = file.path(dir);
    let fail = file_error(&path);
    if file.trial > 0 && !path.exists() && file.table != "ticks" && file.table != "uavs" {
        return Ok(vec![]);
    }
    let f = std::fs::File::open(&path).map_err(|e| fail(e.to_string()))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.with_batch_size(1 << 16).build())
        .map_err(|e| fail(e.to_string()))?;
    reader
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| fail(e.to_string()))
}

/// A column of every batch, as `A`, mapped and appended to one `Vec`.
fn column<A: Array + 'static, T>(
    batches: &[RecordBatch],
    name: &str,
    path: &Path,
    mut each: impl FnMut(&A, usize) -> T,
) -> Result<Vec<T>, TraceError> {
    let mut out = vec![];
    for b in batches {
        let a = b
            .column_by_name(name)
            .and_then(|c| c.as_any().downcast_ref::<A>())
            .ok_or_else(|| TraceError::File {
                path: path.to_path_buf(),
                reason: format!("no column `{name}` of the expected type"),
            })?;
        out.extend((0..a.len()).map(|i| each(a, i)));
    }
    Ok(out)
}

/// Reads one trial's trace back; `mapped` are the agents whose maps the
/// manifest says `learned` follows, `beliefs` whether max ages were kept.
pub fn read_trial(
    dir: &Path,
    variant: &str,
    trial: u64,
    beliefs: bool,
    mapped: &[u32],
) -> Result<TrialTrace, TraceError> {
    let file = |table| TraceFile {
        table,
        variant: variant.to_owned(),
        trial,
    };
    let i64c =
        |b: &[RecordBatch], n: &str, p: &Path| column(b, n, p, |a: &Int64Array, i| a.value(i));
    let u32c =
        |b: &[RecordBatch], n: &str, p: &Path| column(b, n, p, |a: &UInt32Array, i| a.value(i));
    let f64c =
        |b: &[RecordBatch], n: &str, p: &Path| column(b, n, p, |a: &Float64Array, i| a.value(i));
    let boolc =
        |b: &[RecordBatch], n: &str, p: &Path| column(b, n, p, |a: &BooleanArray, i| a.value(i));

    let f = file("ticks");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let max_age = i64c(&b, "max_age", &p)?;
    let mean_age = f64c(&b, "mean_age", &p)?;

    let f = file("uavs");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let uavs = UavColumns {
        tick: i64c(&b, "tick", &p)?,
        uav: u32c(&b, "uav", &p)?,
        x: f64c(&b, "x", &p)?,
        y: f64c(&b, "y", &p)?,
        heading: f64c(&b, "heading", &p)?,
        target_x: f64c(&b, "target_x", &p)?,
        target_y: f64c(&b, "target_y", &p)?,
        alive: boolc(&b, "alive", &p)?,
        answered: boolc(&b, "answered", &p)?,
        plan_hash: column(&b, "plan_hash", &p, |a: &UInt64Array, i| a.value(i))?,
    };

    let f = file("sightings");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let sightings = SightingColumns {
        tick: i64c(&b, "tick", &p)?,
        uav: u32c(&b, "uav", &p)?,
        cell: u32c(&b, "cell", &p)?,
    };

    let f = file("events");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let opt = |a: &UInt32Array, i: usize| a.is_valid(i).then(|| a.value(i));
    let kinds = column(&b, "kind", &p, |a: &StringArray, i| {
        EventKind::from_name(a.value(i))
    })?;
    let kinds = kinds
        .into_iter()
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| TraceError::File {
            path: p.clone(),
            reason: "an event of an unknown kind".into(),
        })?;
    let ticks = i64c(&b, "tick", &p)?;
    let us = column(&b, "uav", &p, opt)?;
    let bys = column(&b, "by", &p, opt)?;
    let counts = u32c(&b, "count", &p)?;
    let details = column(&b, "detail", &p, |a: &StringArray, i| a.value(i).to_owned())?;
    let events = (0..ticks.len())
        .map(|i| TraceEvent {
            tick: ticks[i],
            kind: kinds[i],
            uav: us[i],
            by: bys[i],
            count: counts[i],
            detail: details[i].clone(),
        })
        .collect();

    let f = file("initial");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let initial = u32c(&b, "cell", &p)?
        .into_iter()
        .zip(i64c(&b, "last_seen", &p)?)
        .collect();

    let f = file("beliefs");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let max_ages = BeliefMaxAge {
        tick: i64c(&b, "tick", &p)?,
        uav: u32c(&b, "uav", &p)?,
        max_age: i64c(&b, "max_age", &p)?,
    };
    let f = file("learned");
    let (b, p) = (read_table(dir, &f)?, f.path(dir));
    let learned = Learned {
        tick: i64c(&b, "tick", &p)?,
        uav: u32c(&b, "uav", &p)?,
        cell: u32c(&b, "cell", &p)?,
        seen: i64c(&b, "seen", &p)?,
    };
    Ok(TrialTrace {
        trace: Trace {
            uavs,
            sightings,
            events,
            initial,
            beliefs: surveil_world::trace::Beliefs {
                recorded: beliefs,
                max_age: max_ages,
                learned,
                mapped: mapped.to_vec(),
            },
        },
        max_age,
        mean_age,
    })
}
