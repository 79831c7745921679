//! The one way columns of a Parquet file are read here: by name, one projection at a time,
//! a batch of rows at a time. [`read_columns`] holds the columns it is asked for (for small
//! tables, `splash plot` and the surrogate fit); [`for_each_batch`] and the passes over
//! runs.parquet that the summary and the Sobol table make hold one batch, or what the caller
//! keeps of it, so their memory does not grow with the row count.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int32Type, UInt64Type};
use arrow_array::{Array, ArrowPrimitiveType, Float64Array, RecordBatch};
use arrow_schema::{DataType, SchemaRef};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::{
    ArrowReaderMetadata, ArrowReaderOptions, ParquetRecordBatchReader,
    ParquetRecordBatchReaderBuilder,
};

use splash_core::Status;

use crate::{Column, OutputError};

/// Statuses a run can have.
pub(crate) const N_STATUSES: usize = Status::ALL.len();

/// Rows per batch: large enough that per-batch overhead vanishes, small enough that a batch
/// of one column is half a megabyte.
const READ_BATCH: usize = 1 << 16;

/// Model code of a run whose status is not ok, in the per-run code vector of [`Statuses`].
pub(crate) const NOT_OK: u16 = u16::MAX;

/// A Parquet file opened for reading columns by name. Its schema is read once; each read is
/// a projection of the columns it names, so the file is never decoded whole.
pub(crate) struct Columns<'a> {
    path: &'a Path,
    schema: SchemaRef,
    /// The footer, parsed once for every reader of the file.
    footer: ArrowReaderMetadata,
}

impl<'a> Columns<'a> {
    /// Opens `path` and reads its schema (the footer only).
    pub(crate) fn open(path: &'a Path) -> Result<Self, OutputError> {
        let file = Self::file(path)?;
        let footer = ArrowReaderMetadata::load(&file, ArrowReaderOptions::default())
            .map_err(|e| OutputError::parquet(path, e))?;
        let schema = footer.schema().clone();
        Ok(Columns {
            path,
            schema,
            footer,
        })
    }

    fn file(path: &Path) -> Result<File, OutputError> {
        File::open(path).map_err(|e| OutputError::io(path, "cannot open", e))
    }

    /// Whether the footer's statistics say the column `name` is null in every row (an output
    /// no model of the study fills): its pages need not be decoded. False where a row group
    /// has no null count, or the name is not a leaf column.
    fn all_null(&self, name: &str) -> bool {
        let meta = self.footer.metadata();
        let leaves = meta.file_metadata().schema_descr().columns();
        let Some(i) = leaves.iter().position(|c| c.path().string() == name) else {
            return false;
        };
        meta.row_groups().iter().all(|g| {
            let chunk = g.column(i);
            chunk
                .statistics()
                .and_then(|s| s.null_count_opt())
                .is_some_and(|nulls| nulls as i64 == g.num_rows())
        })
    }

    /// The index of column `name`; an unknown name is an error listing the file's columns.
    fn index_of(&self, name: &str) -> Result<usize, OutputError> {
        self.schema.index_of(name).map_err(|_| {
            let have: Vec<&str> = self
                .schema
                .fields()
                .iter()
                .map(|f| f.name().as_str())
                .collect();
            OutputError::schema(
                self.path,
                name,
                format!("no such column (the file has: {})", have.join(", ")),
            )
        })
    }

    /// A reader of the named columns only, in batches of [`READ_BATCH`] rows; each column
    /// checked to have type `ty` when one is given.
    fn reader(
        &self,
        names: &[&str],
        ty: Option<&DataType>,
    ) -> Result<ParquetRecordBatchReader, OutputError> {
        let roots = self.roots(names, ty)?;
        self.projected(self.footer.clone(), roots)
    }

    /// The indices of the named columns, each checked to have type `ty` when one is given.
    fn roots(&self, names: &[&str], ty: Option<&DataType>) -> Result<Vec<usize>, OutputError> {
        let mut roots = Vec::with_capacity(names.len());
        for &name in names {
            let i = self.index_of(name)?;
            let found = self.schema.field(i).data_type();
            if let Some(ty) = ty.filter(|&ty| found != ty) {
                return Err(OutputError::schema(
                    self.path,
                    name,
                    format!("has type {found}, expected {ty}"),
                ));
            }
            roots.push(i);
        }
        Ok(roots)
    }

    /// A reader of the columns `roots` of the file read as `footer` says.
    fn projected(
        &self,
        footer: ArrowReaderMetadata,
        roots: Vec<usize>,
    ) -> Result<ParquetRecordBatchReader, OutputError> {
        let builder =
            ParquetRecordBatchReaderBuilder::new_with_metadata(Self::file(self.path)?, footer);
        let mask = ProjectionMask::roots(builder.parquet_schema(), roots);
        builder
            .with_projection(mask)
            .with_batch_size(READ_BATCH)
            .build()
            .map_err(|e| OutputError::parquet(self.path, e))
    }

    fn batches(
        &self,
        reader: ParquetRecordBatchReader,
    ) -> impl Iterator<Item = Result<RecordBatch, OutputError>> + '_ {
        reader.map(|b| b.map_err(|e| OutputError::arrow(self.path, e)))
    }

    /// Calls `f` with the columns `names` (in that order, a name may repeat) of each batch of
    /// rows, in file order.
    pub(crate) fn for_each_batch(
        &self,
        names: &[&str],
        mut f: impl FnMut(Vec<Column>),
    ) -> Result<(), OutputError> {
        let reader = self.reader(names, None)?;
        for batch in self.batches(reader) {
            let batch = batch?;
            let cols = names
                .iter()
                .map(|name| self.column(&batch, name))
                .collect::<Result<Vec<_>, _>>()?;
            f(cols);
        }
        Ok(())
    }

    /// Column `name` of `batch` as a [`Column`].
    fn column(&self, batch: &RecordBatch, name: &str) -> Result<Column, OutputError> {
        let col = batch.column_by_name(name).expect("projected column");
        Ok(match col.data_type() {
            DataType::Float64 => Column::F64(col.as_primitive::<Float64Type>().iter().collect()),
            DataType::UInt64 => Column::U64(col.as_primitive::<UInt64Type>().values().to_vec()),
            other => match text_at(col.as_ref()) {
                Some(text) => Column::Text(
                    (0..col.len())
                        .map(|i| text(i).map(str::to_string))
                        .collect(),
                ),
                None => {
                    return Err(OutputError::schema(
                        self.path,
                        name,
                        format!("type {other} is not read here"),
                    ));
                }
            },
        })
    }

    /// Streams one column of primitive type `T` (Float64 or UInt64), calling `f(run, value)`
    /// for every run in file order with `None` for a null; the column must have `n_runs` rows.
    fn for_each<T: ArrowPrimitiveType>(
        &self,
        column: &str,
        n_runs: usize,
        mut f: impl FnMut(usize, Option<T::Native>) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        let reader = self.reader(&[column], Some(&T::DATA_TYPE))?;
        let mut row = 0usize;
        for batch in self.batches(reader) {
            let batch = batch?;
            let col = batch.column(0).as_primitive::<T>();
            if row + col.len() > n_runs {
                return Err(OutputError::schema(
                    self.path,
                    column,
                    "has more rows than the model column",
                ));
            }
            for (i, v) in col.iter().enumerate() {
                f(row + i, v)?;
            }
            row += col.len();
        }
        if row != n_runs {
            return Err(OutputError::schema(
                self.path,
                column,
                "has fewer rows than the model column",
            ));
        }
        Ok(())
    }

    /// `for_each` on a Float64 column.
    pub(crate) fn for_each_f64(
        &self,
        column: &str,
        n_runs: usize,
        f: impl FnMut(usize, Option<f64>) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        self.for_each::<Float64Type>(column, n_runs, f)
    }

    /// `for_each` on a UInt64 column.
    pub(crate) fn for_each_u64(
        &self,
        column: &str,
        n_runs: usize,
        f: impl FnMut(usize, Option<u64>) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        self.for_each::<UInt64Type>(column, n_runs, f)
    }

    /// The first pass over a runs table: the models and statuses of every run.
    ///
    /// Both columns are dictionary-encoded in the file and read as arrow dictionaries: a
    /// batch's few names are looked up once and each run is its key, no string per run.
    pub(crate) fn models_and_statuses(&self) -> Result<Statuses, OutputError> {
        let names = ["model", "status"];
        let reader = self.dictionary_reader(&names)?;
        let mut models: Vec<String> = Vec::new();
        let mut by_status: Vec<[u64; N_STATUSES]> = Vec::new();
        let mut codes: Vec<u16> = Vec::new();
        for batch in self.batches(reader) {
            let batch = batch?;
            let model = batch.column(0).as_dictionary::<Int32Type>();
            let status = batch.column(1).as_dictionary::<Int32Type>();
            for (c, col) in names.iter().zip([model, status]) {
                if let Some(i) = (0..col.len()).find(|&i| col.is_null(i)) {
                    return Err(OutputError::schema(
                        self.path,
                        c,
                        format!("null in run {}", codes.len() + i),
                    ));
                }
            }
            // This batch's dictionary entries as model indices and statuses.
            let mut model_of = Vec::new();
            for name in model.values().as_string::<i32>().iter() {
                let name = name.unwrap_or_default();
                let m = match models.iter().position(|s| s == name) {
                    Some(m) => m,
                    None if models.len() < NOT_OK as usize => {
                        models.push(name.to_string());
                        by_status.push([0; N_STATUSES]);
                        models.len() - 1
                    }
                    None => {
                        return Err(OutputError::schema(
                            self.path,
                            "model",
                            "more than 65534 distinct models",
                        ));
                    }
                };
                model_of.push(m);
            }
            let status_of: Vec<Option<Status>> = status
                .values()
                .as_string::<i32>()
                .iter()
                .map(|s| Status::from_name(s.unwrap_or_default()))
                .collect();
            for (m, s) in model.keys().values().iter().zip(status.keys().values()) {
                let m = model_of[*m as usize];
                let Some(st) = status_of[*s as usize] else {
                    let name = status.values().as_string::<i32>().value(*s as usize);
                    return Err(OutputError::schema(
                        self.path,
                        "status",
                        format!("unknown status {name:?} in run {}", codes.len()),
                    ));
                };
                by_status[m][st as usize] += 1;
                codes.push(if st == Status::Ok { m as u16 } else { NOT_OK });
            }
        }
        Ok(Statuses {
            models,
            codes,
            by_status,
        })
    }

    /// A reader of the named text columns (Utf8 in the file) as dictionaries of Int32 keys.
    fn dictionary_reader(&self, names: &[&str]) -> Result<ParquetRecordBatchReader, OutputError> {
        let roots = self.roots(names, Some(&DataType::Utf8))?;
        let mut fields: Vec<arrow_schema::FieldRef> =
            self.schema.fields().iter().cloned().collect();
        for &i in &roots {
            let ty = DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8));
            fields[i] = Arc::new(fields[i].as_ref().clone().with_data_type(ty));
        }
        let schema = Arc::new(arrow_schema::Schema::new_with_metadata(
            fields,
            self.schema.metadata().clone(),
        ));
        let footer = ArrowReaderMetadata::try_new(
            self.footer.metadata().clone(),
            ArrowReaderOptions::new().with_schema(schema),
        )
        .map_err(|e| OutputError::parquet(self.path, e))?;
        self.projected(footer, roots)
    }

    /// A pass over one output of a runs table: the non-null values of `output` of the ok runs
    /// (by `codes`, from [`models_and_statuses`](Self::models_and_statuses)), appended to
    /// `values[model]`.
    pub(crate) fn collect_ok_values(
        &self,
        output: &str,
        codes: &[u16],
        values: &mut [Vec<f64>],
    ) -> Result<(), OutputError> {
        if self.all_null(output) {
            // Nothing to collect. The type and the row count are checked as a read would.
            self.roots(&[output], Some(&DataType::Float64))?;
            let rows = self.footer.metadata().file_metadata().num_rows();
            if usize::try_from(rows).ok() != Some(codes.len()) {
                return Err(OutputError::schema(
                    self.path,
                    output,
                    "has a row count other than the model column's",
                ));
            }
            return Ok(());
        }
        let reader = self.reader(&[output], Some(&DataType::Float64))?;
        let mut row = 0usize;
        for batch in self.batches(reader) {
            let batch = batch?;
            let col: &Float64Array = batch.column(0).as_primitive::<Float64Type>();
            let codes = codes.get(row..row + col.len()).ok_or_else(|| {
                OutputError::schema(self.path, output, "has more rows than the model column")
            })?;
            for (i, (&code, &v)) in codes.iter().zip(col.values()).enumerate() {
                if code != NOT_OK && col.is_valid(i) {
                    values[code as usize].push(v);
                }
            }
            row += col.len();
        }
        if row != codes.len() {
            return Err(OutputError::schema(
                self.path,
                output,
                "has fewer rows than the model column",
            ));
        }
        Ok(())
    }
}

/// What the first pass over a runs table learns from its `model` and `status` columns.
pub(crate) struct Statuses {
    /// Model names in order of first appearance.
    pub(crate) models: Vec<String>,
    /// Per run: the model's index in `models` if the run is ok, else `NOT_OK`.
    pub(crate) codes: Vec<u16>,
    /// Per model: its runs of each status, in `Status::ALL` order.
    pub(crate) by_status: Vec<[u64; N_STATUSES]>,
}

/// Read the named columns of a Parquet file (any row count, in file order). An unknown name
/// is an error listing the columns the file has.
pub fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Column>, OutputError> {
    let columns = Columns::open(path)?;
    let mut out: Option<Vec<Column>> = None;
    columns.for_each_batch(names, |batch| match out.as_mut() {
        None => out = Some(batch),
        Some(out) => out
            .iter_mut()
            .zip(batch)
            .for_each(|(all, part)| all.append(part)),
    })?;
    match out {
        Some(out) => Ok(out),
        // No rows: empty columns of the file's types.
        None => names
            .iter()
            .map(|name| {
                let i = columns.index_of(name)?;
                Ok(match columns.schema.field(i).data_type() {
                    DataType::UInt64 => Column::U64(vec![]),
                    DataType::Float64 => Column::F64(vec![]),
                    _ => Column::Text(vec![]),
                })
            })
            .collect(),
    }
}

/// Calls `f` with the columns `names` (in that order) of each batch of rows of the Parquet
/// file at `path`, in file order; an unknown name is an error listing the file's columns, as
/// in [`read_columns`]. Memory: one batch of the named columns, where `read_columns` would
/// hold every value of every column asked for (for a pass over runs.parquet, such as a
/// figure's histogram).
///
/// ```
/// # use splash_output::{Column, for_each_batch, write_table};
/// let dir = std::env::temp_dir().join(format!("splash-batches-doctest-{}", std::process::id()));
/// let path = write_table(&dir, "t.parquet", &[("n", Column::U64((0..100_000).collect()))], &[])?;
/// let mut sum = 0;
/// for_each_batch(&path, &["n"], |cols| {
///     if let Column::U64(v) = &cols[0] {
///         sum += v.iter().sum::<u64>();
///     }
/// })?;
/// assert_eq!(sum, 99_999 * 100_000 / 2);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), splash_output::OutputError>(())
/// ```
pub fn for_each_batch(
    path: &Path,
    names: &[&str],
    mut f: impl FnMut(&[Column]),
) -> Result<(), OutputError> {
    Columns::open(path)?.for_each_batch(names, |cols| f(&cols))
}

/// Row i's text of a text column (plain or dictionary-encoded, as the runs table's `study` is),
/// `None` for a null; `None` for a column that is not text.
pub(crate) fn text_at<'a>(col: &'a dyn Array) -> Option<impl Fn(usize) -> Option<&'a str> + 'a> {
    // A plain column is its own dictionary with key i at row i.
    let (keys, values) = match col.data_type() {
        DataType::Utf8 => (None, col.as_string::<i32>()),
        DataType::Dictionary(key, value)
            if **key == DataType::Int32 && **value == DataType::Utf8 =>
        {
            let d = col.as_dictionary::<Int32Type>();
            (Some(d.keys()), d.values().as_string::<i32>())
        }
        _ => return None,
    };
    Some(move |i: usize| {
        if col.is_null(i) {
            return None;
        }
        let k = keys.map_or(i, |k| k.value(i) as usize);
        Some(values.value(k))
    })
}
