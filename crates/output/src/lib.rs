//! Parquet output of a Splash study: `runs.parquet` (one row per run) and `summary.parquet`
//! (one row per model and output), with provenance in the files' key-value metadata.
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
//! use splash_core::{Body, Case, Input, InputValues, Record, Row, RowSink, Status};
//! use splash_output::{read_metadata, RunsLayout, RunsWriter};
//!
//! let dir = std::env::temp_dir().join(format!("splash-output-doctest-{}", std::process::id()));
//! // The design variables and a varied radius.
//! let inputs = Input::columns(&[Input::Radius]);
//! let layout = RunsLayout { models: vec!["rigid-vk".into()], inputs: inputs.clone() };
//! let mut w = RunsWriter::create(&dir, layout, vec![("splash.seed".into(), "7".into())])?;
//! let row = Row {
//!     run_id: 0,
//!     point_id: 0,
//!     model: 0,
//!     status: Status::Ok,
//!     message: None,
//!     inputs: InputValues::of(&Case::new(Body::Sphere { radius_m: 0.61 }, 6.1), &inputs),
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
mod batches;
mod concat;
mod digest;
mod error;
mod parts;
mod piece;
mod runs;
mod shards;
mod sobol;
mod summary;
mod sweep_error;
mod table;
#[cfg(test)]
mod testutil;

pub use batches::for_each_batch;
pub use concat::{concat_pieces, row_group_rows};
pub use digest::data_digest;
pub use error::OutputError;
pub use parts::{PART_WORK_S, PartsDir, PartsWriter, Scan, part_ranges, part_runs};
pub use piece::{
    END_RUN_KEY, FIRST_RUN_KEY, Piece, PieceProblem, PieceSpec, STATUS_COUNTS_KEY, STUDY_HASH_KEY,
    check_piece, format_status_counts, parse_status_counts, range_metadata,
};
pub use runs::{ROW_GROUP_ROWS, RunsLayout, RunsWriter, ZSTD_LEVEL};
pub use shards::{
    MANIFEST_FILE, Manifest, SHARD_KEY, SHARDS_DIR, Shard, ShardParseError, format_index_list,
};
pub use sobol::{SOBOL_FILE, SobolLayout, write_sobol};
pub use splash_stats::Bootstrap;
pub use summary::{SummaryOptions, write_summary};
pub use sweep_error::SweepError;
pub use table::{Column, read_columns, write_table};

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
    Ok(kv
        .into_iter()
        .flatten()
        .filter(|kv| kv.key != ARROW_SCHEMA_KEY)
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect())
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
