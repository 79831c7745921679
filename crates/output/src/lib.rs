//! Rows to Parquet and back: `runs.parquet` (one row per run, streamed by [`RunsWriter`] and
//! joined from pieces by [`concat_runs`]), the tables derived from it (`summary.parquet`,
//! `sobol.parquet`), small whole tables, and columns, footers and digests read back, with
//! provenance in the files' key-value metadata. When and where a sweep writes them (its parts,
//! shards and their checks) is splash-sweep's.
//!
//! This is the only crate that links arrow and parquet, so that the physics and the runner
//! build and test in seconds.
//!
//! Two promises hold for every file written here:
//! - **Never half-written.** A file is written under `<name>.partial`, flushed, closed and
//!   fsynced, then renamed over `<name>` in one step. A reader (a notebook, `splash merge`,
//!   a resumed run) sees either no file, the previous complete file, or the new complete file.
//! - **Tidy and typed.** One row per observation, one column per variable, SI units in the
//!   column names, `null` (never zero) where a value was not computed.
//!
//! ```
//! use splash_core::{Body, Case, InputValues, Record, Row, RowSink, Status};
//! use splash_output::{read_metadata, RunsLayout, RunsWriter};
//!
//! let dir = std::env::temp_dir().join(format!("splash-output-doctest-{}", std::process::id()));
//! // Every runs table has every input and output as a column; the layout names the study
//! // and its models.
//! let layout = RunsLayout { study: "drop".into(), models: vec!["rigid-vk".into()] };
//! let mut w = RunsWriter::create(&dir, layout, vec![("splash.seed".into(), "7".into())])?;
//! let row = Row {
//!     run_id: 0,
//!     point_id: 0,
//!     model: 0,
//!     status: Status::Ok,
//!     message: None,
//!     inputs: InputValues::of(&Case::new(Body::Sphere { radius_m: 0.61 }, 6.1)),
//!     record: Record { peak_g: Some(21.5), ..Record::default() },
//!     elapsed_s: 1e-5,
//! };
//! w.write_rows(&[row])?;
//! let path = w.finish()?;
//! assert!(read_metadata(&path)?.contains(&("splash.seed".to_string(), "7".to_string())));
//! # std::fs::remove_dir_all(&dir).unwrap();
//! # Ok::<(), splash_output::OutputError>(())
//! ```
#![deny(missing_docs)]

mod atomic;
mod concat;
mod digest;
mod error;
mod footer;
mod read;
mod runs;
mod sobol;
mod summary;
mod table;
#[cfg(any(test, feature = "testutil"))]
pub mod testutil;

pub use atomic::{create_dir_durably, sync_dir};
pub use concat::{adopt_runs, concat_runs, row_group_rows};
pub use digest::data_digest;
pub use error::OutputError;
pub use footer::{RowsProblem, RunsFooter};
pub use read::{for_each_batch, read_columns};
pub use runs::{ClosedRuns, ROW_GROUP_ROWS, RunsLayout, RunsWriter, ZSTD_LEVEL, study_column_type};
pub use sobol::{SOBOL_FILE, write_sobol};
pub use splash_stats::Bootstrap;
pub use summary::{PARALLEL_SUMMARY_MAX_RUNS, SummaryOptions, status_column, write_summary};
pub use table::{Column, write_table};

use std::fs::File;
use std::path::Path;

use parquet::file::reader::{FileReader, SerializedFileReader};

/// File name of the per-run table.
pub const RUNS_FILE: &str = "runs.parquet";
/// File name of the per-model summary table.
pub const SUMMARY_FILE: &str = "summary.parquet";

/// Metadata key of the note on units, written into every file.
pub const UNITS_KEY: &str = "splash.columns_units";
/// The note itself: a notebook reader should not have to guess how to read a column name.
pub const UNITS_NOTE: &str = "SI units; each column's unit is the suffix of its name \
    (_m metres, _m_s m/s, _kg kilograms, _kg_m3 kg/m^3, _s seconds, _n newtons, _pa pascals, \
    _hz hertz, _deg degrees, _g multiples of g0 = 9.80665 m/s^2, _pct percent); names without \
    a unit suffix are dimensionless or text";

/// Key under which the arrow writer stores its serialized schema; an implementation detail of
/// arrow-rs, not provenance, so `read_metadata` leaves it out.
const ARROW_SCHEMA_KEY: &str = "ARROW:schema";

/// The key-value metadata of a Parquet file, in file order, without arrow's internal
/// `ARROW:schema` entry. A key stored without a value reads back as an empty string.
pub fn read_metadata(path: &Path) -> Result<Vec<(String, String)>, OutputError> {
    let file = File::open(path).map_err(|e| OutputError::io(path, "cannot open", e))?;
    // The footer only: no column data is read.
    let reader = SerializedFileReader::new(file).map_err(|e| OutputError::parquet(path, e))?;
    let kv = reader.metadata().file_metadata().key_value_metadata();
    Ok(pairs(kv.into_iter().flatten()))
}

/// Parquet's key-value metadata as pairs, in file order, without `ARROW:schema`, a key
/// without a value as an empty string.
fn pairs<'a>(
    kv: impl Iterator<Item = &'a parquet::file::metadata::KeyValue>,
) -> Vec<(String, String)> {
    kv.filter(|kv| kv.key != ARROW_SCHEMA_KEY)
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect()
}

/// The metadata of a table derived from a runs table (the summary, the Sobol indices): the
/// caller's `metadata` (the runs' provenance), then `splash.<table>.source` (the runs file's
/// name) and the table's notes on its methods, each as `splash.<table>.<key>`, then the units
/// note.
fn derived_metadata(
    mut metadata: Vec<(String, String)>,
    table: &str,
    runs: &Path,
    notes: impl IntoIterator<Item = (&'static str, String)>,
) -> Vec<(String, String)> {
    let source = runs.file_name().map_or_else(
        || runs.display().to_string(),
        |f| f.to_string_lossy().into_owned(),
    );
    metadata.push((format!("splash.{table}.source"), source));
    metadata.extend(
        notes
            .into_iter()
            .map(|(key, note)| (format!("splash.{table}.{key}"), note)),
    );
    with_units_note(metadata)
}

/// The caller's pairs plus the units note (unless the caller already gave one).
fn with_units_note(mut metadata: Vec<(String, String)>) -> Vec<(String, String)> {
    if !metadata.iter().any(|(k, _)| k == UNITS_KEY) {
        metadata.push((UNITS_KEY.to_string(), UNITS_NOTE.to_string()));
    }
    metadata
}

/// The pairs as parquet's file key-value metadata (what `read_metadata`, polars'
/// `read_parquet_metadata` and pyarrow's `ParquetFile(..).metadata.metadata` show).
fn file_key_values(pairs: &[(String, String)]) -> Vec<parquet::file::metadata::KeyValue> {
    pairs
        .iter()
        .map(|(k, v)| parquet::file::metadata::KeyValue::new(k.clone(), v.clone()))
        .collect()
}

/// The pairs as arrow schema metadata. The arrow writer stores the schema (with this metadata)
/// in `ARROW:schema`, and pyarrow, finding that, takes `Table.schema.metadata` from it alone:
/// without this copy, `pq.read_table(path).schema.metadata` is `None`.
fn schema_metadata(pairs: &[(String, String)]) -> arrow_schema::Metadata {
    pairs.iter().cloned().collect()
}
