//! `runs.parquet`: one row per (design point, model), streamed from the runner chunk by chunk.
//!
//! Memory stays flat however many rows a study has: each chunk becomes one arrow batch that is
//! encoded at once and dropped, and the parquet writer holds at most one row group
//! ([`ROW_GROUP_ROWS`] rows) of encoded pages before it flushes them to the file.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::builder::StringBuilder;
use arrow_array::types::Int32Type;
use arrow_array::{
    ArrayRef, DictionaryArray, Float64Array, Int32Array, RecordBatch, StringArray, UInt64Array,
    new_null_array,
};
use arrow_buffer::{BooleanBuffer, NullBuffer};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, Encoding, ZstdLevel};
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;
use splash_core::{Input, N_INPUTS, N_OUTPUTS, Output, Row, RowSink};

use crate::atomic::PartialFile;
use crate::{OutputError, RUNS_FILE};

/// Rows per row group of `runs.parquet`.
///
/// The arrow writer encodes each batch into compressed pages at once but keeps the pages of
/// the current row group in memory until the group is full, so this bounds the writer's
/// memory: measured at 15 MB for 29 columns, whatever the number of rows. Larger groups
/// compress slightly better and cost readers fewer seeks, smaller ones give finer predicate
/// push-down; 2^17 rows is the middle of the usual 64 Ki–1 Mi range, and 10^6 rows make 8
/// groups, so a notebook can still read a slice.
pub const ROW_GROUP_ROWS: usize = 1 << 17;

/// The dictionary page an input column may fill before its values are written plain: 8,192
/// distinct values, enough for any grid or level design; a sampled input (every value
/// distinct) stops hashing its values there instead of at the row group's end.
const DICTIONARY_PAGE_BYTES: usize = 64 * 1024;

/// zstd level of every column: zstd's fastest positive level. Measured on 10^6 distinct
/// rows (the `write_rate_1e6_rows` test): level 3 made the file no smaller (80.1 MB against
/// 80.0 MB; the outputs' low mantissa bytes are noise to any compressor) and the write 15 %
/// slower.
pub const ZSTD_LEVEL: i32 = 1;

/// What a `runs.parquet` holds beside the columns every runs table has: the study's name (the
/// `study` column) and its model names (a row's `Row::model` indexes this list). The columns
/// themselves are the same for every study of a version: every input and every output.
#[derive(Clone, Debug, PartialEq)]
pub struct RunsLayout {
    /// The study's `name`: every row's `study` value, so that the tables of several studies
    /// concatenated still say which row came from which.
    pub study: String,
    /// The study's `models`, in study order: `Row::model` is an index into this.
    pub models: Vec<String>,
}

/// The type of the `study` column: one value per table, so a dictionary of one entry and a
/// key per row (pandas reads it as a categorical, polars as a `Categorical`).
pub fn study_column_type() -> DataType {
    DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8))
}

/// The arrow schema of every `runs.parquet`: `study`, `run_id`, `point_id`, `model`,
/// `status`, `message`, every input (in `Input::ALL` order), every output (in `Output::ALL`
/// order), `elapsed_s`. Nullable exactly where a value can be missing. The same for every
/// study, so that the tables of two studies concatenate.
pub(crate) fn runs_schema() -> Schema {
    let mut fields = vec![
        Field::new("study", study_column_type(), false),
        Field::new("run_id", DataType::UInt64, false),
        Field::new("point_id", DataType::UInt64, false),
        Field::new("model", DataType::Utf8, false),
        Field::new("status", DataType::Utf8, false),
        Field::new("message", DataType::Utf8, true),
    ];
    fields.extend(
        Input::ALL
            .iter()
            .map(|&i| Field::new(i.column(), DataType::Float64, i.spec().nullable)),
    );
    fields.extend(Output::ALL.iter().map(|o| {
        // A categorical output is its level's name, a dictionary like `study`.
        let ty = if o.is_categorical() {
            study_column_type()
        } else {
            DataType::Float64
        };
        Field::new(o.column(), ty, true)
    }));
    fields.push(Field::new("elapsed_s", DataType::Float64, false));
    Schema::new(fields)
}

/// Streams rows into `<dir>/runs.parquet.partial` and, on [`finish`](RunsWriter::finish),
/// renames it to `<dir>/runs.parquet` (or another name, for parts and shards).
///
/// Dropping the writer without `finish` (an error upstream, a panic) deletes the partial file:
/// a parquet file without its footer cannot be read, so there is nothing in it to keep, and no
/// `runs.parquet` is ever produced from an incomplete run.
#[derive(Debug)]
pub struct RunsWriter {
    file: PartialFile,
    /// `None` once `finish` has taken it.
    writer: Option<ArrowWriter<File>>,
    schema: SchemaRef,
    layout: RunsLayout,
    /// The key-value metadata the file gets, in order (see [`RunsWriter::metadata`]).
    metadata: Vec<(String, String)>,
    /// A write failed part-way; the row groups on disk may be missing rows.
    poisoned: bool,
    /// The partial file has been renamed to its final name.
    committed: bool,
}

impl RunsWriter {
    /// Creates `<dir>/runs.parquet.partial` (creating `dir`), writes there; nothing named
    /// runs.parquet exists until `finish` (an existing one from an earlier run stays whole until
    /// `finish` atomically replaces it).
    ///
    /// `metadata` goes into the file's key-value metadata as given (study text, seed, version,
    /// …), followed by `splash.columns_units` unless the caller set it.
    pub fn create(
        dir: &Path,
        layout: RunsLayout,
        metadata: Vec<(String, String)>,
    ) -> Result<RunsWriter, OutputError> {
        RunsWriter::create_named(dir, RUNS_FILE, layout, metadata)
    }

    /// As [`create`](RunsWriter::create), for a runs table named `name` (a part or shard file)
    /// rather than runs.parquet.
    pub fn create_named(
        dir: &Path,
        name: &str,
        layout: RunsLayout,
        metadata: Vec<(String, String)>,
    ) -> Result<RunsWriter, OutputError> {
        let metadata = crate::with_units_note(metadata);
        let schema = Arc::new(runs_schema().with_metadata(crate::schema_metadata(&metadata)));
        let props = writer_properties(&schema, &metadata);
        let (file, handle) = PartialFile::create(dir, name)?;
        let writer = match ArrowWriter::try_new(handle, schema.clone(), Some(props)) {
            Ok(w) => w,
            Err(e) => {
                file.discard();
                return Err(OutputError::parquet(&file.partial, e));
            }
        };
        Ok(RunsWriter {
            file,
            writer: Some(writer),
            schema,
            layout,
            metadata,
            poisoned: false,
            committed: false,
        })
    }

    /// The arrow schema the file is written with.
    pub fn schema(&self) -> &SchemaRef {
        &self.schema
    }

    /// Adds a key-value pair to the file's metadata (not to the arrow schema's, which was
    /// written when the file was created): for facts known only once the rows are in, such
    /// as the status counts of a part.
    pub fn append_metadata(&mut self, key: &str, value: &str) {
        if let Some(w) = self.writer.as_mut() {
            w.append_key_value_metadata(parquet::file::metadata::KeyValue::new(
                key.to_string(),
                value.to_string(),
            ));
            self.metadata.push((key.to_string(), value.to_string()));
        }
    }

    /// The file's key-value metadata as a reader will find it (without arrow's
    /// `ARROW:schema`): the caller's pairs, the units note unless the caller gave one, and
    /// what was appended since.
    pub fn metadata(&self) -> &[(String, String)] {
        &self.metadata
    }

    /// Flush, close, fsync, then atomically rename to `<dir>/runs.parquet` (or the name given
    /// to `create_named`); returns the final path.
    pub fn finish(self) -> Result<PathBuf, OutputError> {
        self.close()?.commit()
    }

    /// Writes the last row group and the footer, without the fsync and rename of `finish`:
    /// the returned [`ClosedRuns`] does those when committed, possibly on another thread, so
    /// that a parts writer does not wait for the disk before encoding the next part.
    pub fn close(mut self) -> Result<ClosedRuns, OutputError> {
        if self.poisoned {
            return Err(OutputError::Poisoned {
                path: self.file.partial.clone(),
            });
        }
        let mut writer = self
            .writer
            .take()
            .expect("the writer is present until finish");
        // `finish` writes the last row group and the footer and flushes parquet's buffer into
        // the file; the handle stays open so it can be fsynced before the rename.
        writer
            .finish()
            .map_err(|e| OutputError::parquet(&self.file.partial, e))?;
        // From here the closed file owns the partial file (and deletes it if never committed).
        self.committed = true;
        Ok(ClosedRuns {
            file: PartialFile {
                partial: self.file.partial.clone(),
                target: self.file.target.clone(),
            },
            writer: Some(writer),
            metadata: std::mem::take(&mut self.metadata),
        })
    }

    /// One arrow batch for `rows`, in the schema's column order.
    ///
    /// One walk over the rows fills every column, each a plain `Vec` allocated with its final
    /// size (one allocation per column per chunk, none per cell) and handed to arrow without a
    /// copy. One walk rather than a pass per column because a `Row` is ~660 bytes, so a chunk
    /// is megabytes and every extra pass reads it again from L3 or memory. Measured per 10^6
    /// rows: 0.19 s with arrow's builders and a pass per column, 0.07–0.11 s like this.
    fn batch(&self, rows: &[Row]) -> Result<RecordBatch, OutputError> {
        let n = rows.len();
        let models = &self.layout.models;
        if let Some(r) = rows.iter().find(|r| r.model as usize >= models.len()) {
            return Err(OutputError::UnknownModel {
                path: self.file.partial.clone(),
                run_id: r.run_id,
                model: r.model,
                n_models: models.len(),
            });
        }

        let model_bytes: usize = rows.iter().map(|r| models[r.model as usize].len()).sum();
        let status_bytes: usize = rows.iter().map(|r| r.status.as_str().len()).sum();
        let message_bytes: usize = rows
            .iter()
            .map(|r| r.message.as_ref().map_or(0, String::len))
            .sum();
        let mut model = StringBuilder::with_capacity(n, model_bytes);
        let mut status = StringBuilder::with_capacity(n, status_bytes);
        let mut message = StringBuilder::with_capacity(n, message_bytes);
        // The Float64 columns are allocated at full length and written by index rather than
        // pushed: a push reads and writes the Vec's length in memory, and with thirty columns
        // per row those loop-carried loads and stores, not the data, were the cost. A null's
        // slot keeps the 0.0 filler: it is masked by the validity bitmap and never reaches the
        // file. Validity is gathered as one bit mask per row and packed into bitmaps at the
        // end, cheaper than one bitmap builder per column per cell. A column null in every row
        // of the chunk (most of them: a model fills a few outputs, a body has a few inputs) is
        // never allocated. The rows go in blocks that stay in the core's cache between the
        // block's two steps: the masks, which say which columns it fills (a column is
        // allocated at the first block that has a value in it), then the values.
        const BLOCK: usize = 1024;
        let mut run_id = Vec::with_capacity(n);
        let mut point_id = Vec::with_capacity(n);
        let mut elapsed = vec![0.0f64; n];
        let mut inputs_valid: Vec<u32> = Vec::with_capacity(n);
        let mut outputs_valid: Vec<u32> = Vec::with_capacity(n);
        const { assert!(N_INPUTS <= 32 && N_OUTPUTS <= 32) };
        let (mut any_in, mut any_out) = (0u32, 0u32);
        let mut inputs: [Option<Vec<f64>>; N_INPUTS] = std::array::from_fn(|_| None);
        let mut outputs: [Option<Vec<f64>>; N_OUTPUTS] = std::array::from_fn(|_| None);
        let (mut filled_in, mut filled_out) = (Vec::new(), Vec::new());
        for (b, block) in rows.chunks(BLOCK).enumerate() {
            let start = b * BLOCK;
            let (mut block_in, mut block_out) = (0u32, 0u32);
            for (i, r) in block.iter().enumerate() {
                run_id.push(r.run_id);
                point_id.push(r.point_id);
                model.append_value(&models[r.model as usize]);
                status.append_value(r.status.as_str());
                message.append_option(r.message.as_deref());
                elapsed[start + i] = r.elapsed_s;
                let mask =
                    (0..N_INPUTS).fold(0u32, |m, c| m | u32::from(r.inputs.get(c).is_some()) << c);
                inputs_valid.push(mask);
                block_in |= mask;
                let mask = Output::ALL
                    .iter()
                    .enumerate()
                    .fold(0u32, |m, (c, &o)| m | u32::from(r.record[o].is_some()) << c);
                outputs_valid.push(mask);
                block_out |= mask;
            }
            if block_in & !any_in != 0 {
                any_in |= block_in;
                filled_in = (0..N_INPUTS).filter(|&c| any_in >> c & 1 != 0).collect();
                for &c in &filled_in {
                    inputs[c].get_or_insert_with(|| vec![0.0f64; n]);
                }
            }
            if block_out & !any_out != 0 {
                any_out |= block_out;
                filled_out = (0..N_OUTPUTS).filter(|&c| any_out >> c & 1 != 0).collect();
                for &c in &filled_out {
                    outputs[c].get_or_insert_with(|| vec![0.0f64; n]);
                }
            }
            for (i, r) in block.iter().enumerate() {
                for &c in &filled_in {
                    if let (Some(col), Some(v)) = (inputs[c].as_mut(), r.inputs.get(c)) {
                        col[start + i] = v;
                    }
                }
                for &c in &filled_out {
                    if let (Some(col), Some(v)) = (outputs[c].as_mut(), r.record[Output::ALL[c]]) {
                        col[start + i] = v;
                    }
                }
            }
        }

        let mut columns: Vec<ArrayRef> = Vec::with_capacity(self.schema.fields().len());
        columns.push(Arc::new(DictionaryArray::<Int32Type>::new(
            Int32Array::from(vec![0; n]),
            Arc::new(StringArray::from(vec![self.layout.study.as_str()])),
        )));
        columns.push(Arc::new(UInt64Array::from(run_id)));
        columns.push(Arc::new(UInt64Array::from(point_id)));
        columns.push(Arc::new(model.finish()));
        columns.push(Arc::new(status.finish()));
        columns.push(Arc::new(message.finish()));
        let all_null = || new_null_array(&DataType::Float64, n);
        columns.extend(inputs.into_iter().enumerate().map(|(c, v)| match v {
            Some(v) => nullable_f64s(v, &inputs_valid, c),
            None => all_null(),
        }));
        columns.extend(outputs.into_iter().enumerate().map(|(c, v)| {
            let levels = Output::ALL[c].spec().levels;
            match v {
                Some(v) if levels.is_empty() => nullable_f64s(v, &outputs_valid, c),
                None if levels.is_empty() => all_null(),
                v => nullable_levels(
                    &v.unwrap_or_else(|| vec![0.0; n]),
                    levels,
                    &outputs_valid,
                    c,
                ),
            }
        }));
        columns.push(Arc::new(Float64Array::from(elapsed)));

        RecordBatch::try_new(self.schema.clone(), columns)
            .map_err(|e| OutputError::arrow(&self.file.partial, e))
    }
}

/// A Float64 column whose row i is valid where bit `c` of `valid[i]` is set; no bitmap at all
/// when every row is valid.
fn nullable_f64s(values: Vec<f64>, valid: &[u32], c: usize) -> ArrayRef {
    let bit = 1u32 << c;
    let nulls = if valid.iter().all(|m| m & bit != 0) {
        None
    } else {
        Some(NullBuffer::new(BooleanBuffer::collect_bool(
            values.len(),
            |i| valid[i] & bit != 0,
        )))
    };
    Arc::new(Float64Array::new(values.into(), nulls))
}

/// A categorical column: row i is `levels[values[i]]` where bit `c` of `valid[i]` is set, as a
/// dictionary holding every level (so that every part's dictionary is the same).
fn nullable_levels(values: &[f64], levels: &[&str], valid: &[u32], c: usize) -> ArrayRef {
    let bit = 1u32 << c;
    let keys: Int32Array = values
        .iter()
        .zip(valid)
        .map(|(&v, &m)| {
            (m & bit != 0).then(|| {
                assert!(
                    v >= 0.0 && (v as usize) < levels.len() && v.fract() == 0.0,
                    "a categorical output holds the index of one of its levels, not {v}"
                );
                v as i32
            })
        })
        .collect();
    Arc::new(DictionaryArray::<Int32Type>::new(
        keys,
        Arc::new(StringArray::from(levels.to_vec())),
    ))
}

impl RowSink for RunsWriter {
    type Error = OutputError;

    /// Encodes one chunk. After an error the writer is poisoned: the file may be missing rows,
    /// so every later `write_rows` and `finish` fails and dropping the writer deletes it.
    fn write_rows(&mut self, rows: &[Row]) -> Result<(), OutputError> {
        if self.poisoned {
            return Err(OutputError::Poisoned {
                path: self.file.partial.clone(),
            });
        }
        if rows.is_empty() {
            return Ok(());
        }
        let result = self.write_on_grid(rows);
        // An unknown model index is caught before anything is written, but treating every
        // error alike keeps the rule simple: a failed chunk means an incomplete file.
        self.poisoned = result.is_err();
        result
    }
}

impl RunsWriter {
    /// Writes `rows`, ending a row group wherever run_id reaches a multiple of
    /// [`ROW_GROUP_ROWS`]: every runs table's groups are on that grid, whatever run it starts
    /// at (a shard's part starts anywhere), so that a table joined from pieces copies whole
    /// groups, and a part that is a whole table is already the table.
    fn write_on_grid(&mut self, mut rows: &[Row]) -> Result<(), OutputError> {
        let grid = ROW_GROUP_ROWS as u64;
        while let Some(first) = rows.first() {
            let end = (first.run_id / grid + 1) * grid;
            let take = rows
                .iter()
                .position(|r| r.run_id >= end)
                .unwrap_or(rows.len());
            let batch = self.batch(&rows[..take])?;
            let writer = self
                .writer
                .as_mut()
                .expect("the writer is present until finish");
            let path = &self.file.partial;
            writer
                .write(&batch)
                .map_err(|e| OutputError::parquet(path, e))?;
            // The group ends here if the next row is past the line, or this chunk ends on it.
            if take < rows.len() || rows[take - 1].run_id + 1 == end {
                writer.flush().map_err(|e| OutputError::parquet(path, e))?;
            }
            rows = &rows[take..];
        }
        Ok(())
    }
}

/// A runs table whose footer is written, waiting to be fsynced and renamed into place.
/// Dropped without [`commit`](ClosedRuns::commit), it deletes the file.
#[derive(Debug)]
pub struct ClosedRuns {
    file: PartialFile,
    /// The finished writer, holding the open file; `None` once committed.
    writer: Option<ArrowWriter<File>>,
    metadata: Vec<(String, String)>,
}

impl ClosedRuns {
    /// The file's key-value metadata, as [`RunsWriter::metadata`] gave it.
    pub fn metadata(&self) -> &[(String, String)] {
        &self.metadata
    }

    /// fsync, rename to the final name, fsync the directory; returns the final path.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let writer = self.writer.take().expect("present until commit");
        let result = self.file.commit(writer.inner());
        if result.is_err() {
            drop(writer);
            self.file.discard();
        }
        result
    }
}

impl Drop for ClosedRuns {
    fn drop(&mut self) {
        if let Some(w) = self.writer.take() {
            drop(w);
            self.file.discard();
        }
    }
}

impl Drop for RunsWriter {
    fn drop(&mut self) {
        if !self.committed {
            // Close the handle before removing the file (required on Windows, tidy elsewhere).
            drop(self.writer.take());
            self.file.discard();
        }
    }
}

/// Writer settings for a runs table.
///
/// - zstd level [`ZSTD_LEVEL`] on every column.
/// - Dictionary encoding (parquet's default) for the text columns and the inputs: model,
///   status and message have a handful of values, and grid and level designs repeat a few
///   input values across millions of rows.
/// - No dictionary for the outputs and `elapsed_s`: every value is distinct, so the dictionary
///   only costs a hash per value (within a row group of 2^17 values it never even falls back
///   to plain encoding). Measured on 10^6 distinct rows: 10 % faster than dictionaries
///   everywhere and a smaller file.
/// - `run_id` and `point_id` are increasing: delta encoding stores them in a few bits a row
///   (3.3 MB less per 10^6 rows than dictionaries). pyarrow, pandas and polars read it.
pub(crate) fn writer_properties(
    schema: &Schema,
    metadata: &[(String, String)],
) -> WriterProperties {
    let mut builder = WriterProperties::builder()
        .set_compression(Compression::ZSTD(
            ZstdLevel::try_new(ZSTD_LEVEL).expect("valid zstd level"),
        ))
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_dictionary_page_size_limit(DICTIONARY_PAGE_BYTES)
        .set_key_value_metadata(Some(crate::file_key_values(metadata)));
    // A categorical output's few names are what a dictionary is for.
    let numbers = Output::ALL.iter().filter(|o| !o.is_categorical());
    for name in numbers.map(|o| o.column()).chain(["elapsed_s"]) {
        debug_assert!(schema.field_with_name(name).is_ok());
        builder = builder.set_column_dictionary_enabled(ColumnPath::from(name), false);
    }
    for name in ["run_id", "point_id"] {
        builder = builder
            .set_column_dictionary_enabled(ColumnPath::from(name), false)
            .set_column_encoding(ColumnPath::from(name), Encoding::DELTA_BINARY_PACKED);
    }
    builder.build()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{TempDir, layout, sample_rows};
    use arrow_array::Array;
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float64Type, UInt64Type};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use splash_core::Status;

    fn read_all(path: &Path) -> (SchemaRef, RecordBatch, usize) {
        let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
        let n_groups = builder.metadata().num_row_groups();
        // The builder's schema carries the file's metadata; the reader's (projected) one not.
        let schema = builder.schema().clone();
        let reader = builder.with_batch_size(1 << 20).build().unwrap();
        let batches: Vec<RecordBatch> = reader.map(|b| b.unwrap()).collect();
        let batch = arrow_select_concat(&schema, &batches);
        (schema, batch, n_groups)
    }

    /// All batches as one (the test files are small enough to come back as one batch).
    fn arrow_select_concat(schema: &SchemaRef, batches: &[RecordBatch]) -> RecordBatch {
        assert_eq!(batches.len(), 1, "test files are read back in one batch");
        assert_eq!(batches[0].schema().fields(), schema.fields());
        batches[0].clone()
    }

    /// Rows written in three chunks of different sizes come back identical: every column
    /// in order with its type and nullability, every value, a null wherever the row had `None`
    /// (never a zero), and the caller's metadata plus the units note.
    #[test]
    fn round_trip_three_chunks() {
        let dir = TempDir::new("round-trip");
        let rows = sample_rows(23);
        let meta = vec![
            ("splash.study".to_string(), "name = \"t\"\n".to_string()),
            ("splash.seed".into(), "7".into()),
        ];
        let mut w = RunsWriter::create(dir.path(), layout(), meta.clone()).unwrap();
        w.write_rows(&rows[..5]).unwrap();
        w.write_rows(&rows[5..6]).unwrap();
        w.write_rows(&[]).unwrap();
        w.write_rows(&rows[6..]).unwrap();
        let path = w.finish().unwrap();
        assert_eq!(path, dir.path().join("runs.parquet"));

        let (schema, b, _) = read_all(&path);
        let mut expected: Vec<(&str, DataType, bool)> = vec![
            ("study", study_column_type(), false),
            ("run_id", DataType::UInt64, false),
            ("point_id", DataType::UInt64, false),
            ("model", DataType::Utf8, false),
            ("status", DataType::Utf8, false),
            ("message", DataType::Utf8, true),
            ("velocity_m_s", DataType::Float64, false),
            ("pitch_deg", DataType::Float64, false),
            ("mass_kg", DataType::Float64, true),
            ("gauge_m", DataType::Float64, true),
            ("damping_ratio", DataType::Float64, false),
            ("vm_constant", DataType::Float64, false),
            ("radius_m", DataType::Float64, true),
            ("base_radius_m", DataType::Float64, true),
            ("deadrise_deg", DataType::Float64, true),
            ("nose_radius_m", DataType::Float64, true),
            ("length_m", DataType::Float64, true),
            ("youngs_modulus_pa", DataType::Float64, true),
            ("poisson", DataType::Float64, true),
            ("water_density_kg_m3", DataType::Float64, false),
            ("sound_speed_m_s", DataType::Float64, false),
        ];
        for x in ["x1", "x2", "x3", "x4", "x5", "x6", "x7", "x8"] {
            expected.push((x, DataType::Float64, true));
        }
        expected.push(("shoulder_radius_m", DataType::Float64, true));
        expected.push(("afterbody_angle_deg", DataType::Float64, true));
        expected.extend(Output::ALL.iter().map(|o| {
            let ty = if o.is_categorical() {
                study_column_type()
            } else {
                DataType::Float64
            };
            (o.column(), ty, true)
        }));
        expected.push(("elapsed_s", DataType::Float64, false));
        let got: Vec<(&str, DataType, bool)> = schema
            .fields()
            .iter()
            .map(|f| (f.name().as_str(), f.data_type().clone(), f.is_nullable()))
            .collect();
        assert_eq!(got, expected);

        assert_eq!(b.num_rows(), rows.len());
        let u64s = |name: &str| {
            b.column_by_name(name)
                .unwrap()
                .as_primitive::<UInt64Type>()
                .clone()
        };
        let f64s = |name: &str| {
            b.column_by_name(name)
                .unwrap()
                .as_primitive::<Float64Type>()
                .clone()
        };
        let strs = |name: &str| b.column_by_name(name).unwrap().as_string::<i32>().clone();
        let opt = |a: &Float64Array, i: usize| if a.is_null(i) { None } else { Some(a.value(i)) };
        let (run_id, point_id) = (u64s("run_id"), u64s("point_id"));
        let (model, status, message) = (strs("model"), strs("status"), strs("message"));
        let study = b
            .column_by_name("study")
            .unwrap()
            .as_dictionary::<Int32Type>();
        let study = study.downcast_dict::<arrow_array::StringArray>().unwrap();
        let models = layout().models;
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(run_id.value(i), r.run_id);
            assert_eq!(point_id.value(i), r.point_id);
            assert_eq!(model.value(i), models[r.model as usize]);
            assert_eq!(status.value(i), r.status.as_str());
            assert_eq!(
                (!message.is_null(i)).then(|| message.value(i)),
                r.message.as_deref()
            );
            assert_eq!(arrow_array::ArrayAccessor::value(&study, i), "sample");
            for (j, input) in Input::ALL.iter().enumerate() {
                assert_eq!(
                    opt(&f64s(input.column()), i),
                    r.inputs.get(j),
                    "{input} of row {i}"
                );
            }
            // The sample's radius: its sphere's, null for the wedge points (testutil).
            let radius = (r.point_id % 5 != 4).then(|| [0.3, 0.61, 1.2][(r.point_id % 3) as usize]);
            assert_eq!(opt(&f64s("radius_m"), i), radius);
            assert_eq!(f64s("damping_ratio").value(i), 0.0375);
            for (o, v) in Output::ALL.iter().zip(r.record.values()) {
                if o.is_categorical() {
                    // The level's name, from its index in the record.
                    let c = b
                        .column_by_name(o.column())
                        .unwrap()
                        .as_dictionary::<Int32Type>();
                    let names = c.downcast_dict::<arrow_array::StringArray>().unwrap();
                    let got = (!c.is_null(i)).then(|| arrow_array::ArrayAccessor::value(&names, i));
                    assert_eq!(
                        got,
                        v.map(|k| o.spec().levels[k as usize]),
                        "{o} of row {i}"
                    );
                } else {
                    assert_eq!(opt(&f64s(o.column()), i), v, "{o} of row {i}");
                }
            }
            assert_eq!(f64s("elapsed_s").value(i), r.elapsed_s);
        }
        // The sample has what the test claims to cover.
        assert!(
            rows.iter().any(|r| r.status != Status::Ok)
                && rows.iter().any(|r| r.status == Status::Ok)
        );
        assert!(
            rows.iter()
                .any(|r| r.record.peak_pressure_pa.is_none() && r.status == Status::Ok)
        );
        assert!(f64s("peak_pressure_pa").null_count() > 0);

        // The same pairs in the arrow schema, where pyarrow's `read_table(..).schema.metadata`
        // looks for them.
        for (k, v) in &meta {
            assert_eq!(
                schema.metadata().get(k),
                Some(v),
                "{k} in the arrow schema metadata"
            );
        }
        assert!(schema.metadata().contains_key(crate::UNITS_KEY));

        let got = crate::read_metadata(&path).unwrap();
        assert_eq!(&got[..2], &meta[..]);
        assert_eq!(
            got[2],
            (crate::UNITS_KEY.to_string(), crate::UNITS_NOTE.to_string())
        );
        assert_eq!(got.len(), 3, "no ARROW:schema, nothing invented: {got:?}");
    }

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        names
    }

    /// A reader never sees a half-written runs.parquet: before `finish` only the `.partial`
    /// file exists, after it only the final one.
    #[test]
    fn only_partial_until_finish() {
        let dir = TempDir::new("partial");
        let out = dir.path().join("nested/out");
        let mut w = RunsWriter::create(&out, layout(), vec![]).unwrap();
        assert_eq!(names_in(&out), ["runs.parquet.partial"]);
        w.write_rows(&sample_rows(10)).unwrap();
        assert_eq!(names_in(&out), ["runs.parquet.partial"]);
        w.finish().unwrap();
        assert_eq!(names_in(&out), ["runs.parquet"]);
    }

    /// An abandoned run (error upstream, panic) leaves no runs.parquet, and no unreadable
    /// partial file either.
    #[test]
    fn drop_without_finish_leaves_nothing() {
        let dir = TempDir::new("drop");
        let mut w = RunsWriter::create(dir.path(), layout(), vec![]).unwrap();
        w.write_rows(&sample_rows(10)).unwrap();
        drop(w);
        assert!(
            names_in(dir.path()).is_empty(),
            "{:?}",
            names_in(dir.path())
        );
    }

    /// A rerun replaces an earlier runs.parquet only at `finish`: until then readers still
    /// see the old complete file.
    #[test]
    fn earlier_file_stays_whole_until_finish() {
        let dir = TempDir::new("replace");
        let mut w = RunsWriter::create(dir.path(), layout(), vec![]).unwrap();
        w.write_rows(&sample_rows(3)).unwrap();
        let path = w.finish().unwrap();
        let mut w = RunsWriter::create(dir.path(), layout(), vec![]).unwrap();
        w.write_rows(&sample_rows(7)).unwrap();
        assert_eq!(read_all(&path).1.num_rows(), 3);
        w.finish().unwrap();
        assert_eq!(read_all(&path).1.num_rows(), 7);
        assert_eq!(names_in(dir.path()), ["runs.parquet"]);
    }

    /// A row whose model index is outside the layout is an error naming the run and file, and
    /// the file is then never completed.
    #[test]
    fn unknown_model_poisons() {
        let dir = TempDir::new("unknown-model");
        let mut w = RunsWriter::create(dir.path(), layout(), vec![]).unwrap();
        let mut rows = sample_rows(4);
        rows[2].model = 9;
        let err = w.write_rows(&rows).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("run 2")
                && msg.contains("model index 9")
                && msg.contains("runs.parquet.partial"),
            "{msg}"
        );
        assert!(matches!(
            w.write_rows(&rows[..1]),
            Err(OutputError::Poisoned { .. })
        ));
        assert!(matches!(w.finish(), Err(OutputError::Poisoned { .. })));
        assert!(names_in(dir.path()).is_empty());
    }

    /// Memory does not grow with the row count: 300k rows sent in chunks of 8192 are cut
    /// into row groups of at most `ROW_GROUP_ROWS`, each flushed to disk when full, and the
    /// writer never buffers more than one group.
    #[test]
    fn streaming_makes_row_groups() {
        let dir = TempDir::new("streaming");
        let mut w = RunsWriter::create(dir.path(), layout(), vec![]).unwrap();
        let mut chunk = sample_rows(8192);
        let total = 300_000u64;
        let mut sent = 0u64;
        let mut max_buffered = 0;
        while sent < total {
            let k = (total - sent).min(chunk.len() as u64) as usize;
            for (i, r) in chunk[..k].iter_mut().enumerate() {
                r.run_id = sent + i as u64;
                r.point_id = r.run_id / 2;
            }
            w.write_rows(&chunk[..k]).unwrap();
            sent += k as u64;
            max_buffered = max_buffered.max(w.writer.as_ref().unwrap().in_progress_rows());
        }
        assert!(max_buffered <= ROW_GROUP_ROWS);
        let path = w.finish().unwrap();
        let meta = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).unwrap())
            .unwrap()
            .metadata()
            .clone();
        let groups: Vec<i64> = meta.row_groups().iter().map(|g| g.num_rows()).collect();
        assert_eq!(groups.iter().sum::<i64>(), total as i64);
        assert_eq!(groups, [131072, 131072, 37856]);
    }

    /// Throughput of the whole writer (arrow batches + parquet encoding + zstd + file, fsync
    /// and rename), one core, 10^6 distinct rows of the sample's shape in chunks of 8192; best
    /// of three, as the machine is shared. Run in release:
    /// `cargo test --release -p splash-output write_rate -- --ignored --nocapture`.
    #[test]
    #[ignore = "timing; run in release"]
    fn write_rate_1e6_rows() {
        // Distinct rows (~0.5 GB): repeating one chunk would flatter dictionary encoding and
        // compression, and keep the rows in cache, which the runner's rows are not.
        let rows = sample_rows(1_000_000);
        let mut best = f64::INFINITY;
        let mut best_batches = f64::INFINITY;
        let mut size = 0;
        for _ in 0..3 {
            let dir = TempDir::new("rate");
            let t0 = std::time::Instant::now();
            let mut w = RunsWriter::create(dir.path(), layout(), vec![]).unwrap();
            let mut peak_buffered = 0;
            for chunk in rows.chunks(8192) {
                w.write_rows(chunk).unwrap();
                peak_buffered = peak_buffered.max(w.writer.as_ref().unwrap().memory_size());
            }
            let path = w.finish().unwrap();
            best = best.min(t0.elapsed().as_secs_f64());
            println!(
                "peak buffered by the parquet writer: {:.1} MB",
                peak_buffered as f64 / 1e6
            );
            size = std::fs::metadata(&path).unwrap().len();

            // The arrow half alone: building the batches without encoding them.
            let w = RunsWriter::create(&dir.path().join("b"), layout(), vec![]).unwrap();
            let t1 = std::time::Instant::now();
            for chunk in rows.chunks(8192) {
                std::hint::black_box(w.batch(chunk).unwrap());
            }
            best_batches = best_batches.min(t1.elapsed().as_secs_f64());
        }
        println!(
            "runs.parquet: {} rows x {} columns in {best:.3} s = {:.0} rows/s \
             (arrow batches alone {best_batches:.3} s), {:.1} MB = {:.1} B/row",
            rows.len(),
            runs_schema().fields().len(),
            rows.len() as f64 / best,
            size as f64 / 1e6,
            size as f64 / rows.len() as f64
        );
    }
}
