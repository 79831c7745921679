//! Small whole tables (summary, sobol, envelope, scaling): a list of named columns written in one
//! batch through the partial-file-and-rename path, so each caller states its data, not arrow
//! plumbing. The same [`Column`]s come back from [`read_columns`](crate::read_columns).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::properties::WriterProperties;

use crate::atomic::PartialFile;
use crate::{OutputError, ZSTD_LEVEL};

/// One column of a small table.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// Float64, nullable.
    F64(Vec<Option<f64>>),
    /// UInt64, not null.
    U64(Vec<u64>),
    /// Utf8, nullable.
    Text(Vec<Option<String>>),
}

impl Column {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::U64(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values as numbers (null and text as NaN), for plotting.
    pub fn as_f64(&self) -> Vec<f64> {
        match self {
            Column::F64(v) => v.iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
            Column::U64(v) => v.iter().map(|&x| x as f64).collect(),
            Column::Text(v) => vec![f64::NAN; v.len()],
        }
    }

    /// The values as text (numbers formatted, null as "null"), for categories.
    pub fn as_text(&self) -> Vec<String> {
        match self {
            Column::F64(v) => v
                .iter()
                .map(|x| x.map_or("null".into(), |x| format!("{x}")))
                .collect(),
            Column::U64(v) => v.iter().map(|x| x.to_string()).collect(),
            Column::Text(v) => v
                .iter()
                .map(|x| x.clone().unwrap_or_else(|| "null".into()))
                .collect(),
        }
    }

    /// Appends the values of `more`, a column of the same type (a later batch of the same
    /// column).
    pub(crate) fn append(&mut self, more: Column) {
        match (self, more) {
            (Column::F64(v), Column::F64(m)) => v.extend(m),
            (Column::U64(v), Column::U64(m)) => v.extend(m),
            (Column::Text(v), Column::Text(m)) => v.extend(m),
            _ => unreachable!("batches of one column have one type"),
        }
    }

    fn array(&self) -> (DataType, bool, ArrayRef) {
        match self {
            Column::F64(v) => (
                DataType::Float64,
                true,
                Arc::new(v.iter().copied().collect::<Float64Array>()),
            ),
            Column::U64(v) => (
                DataType::UInt64,
                false,
                Arc::new(UInt64Array::from(v.clone())),
            ),
            Column::Text(v) => (
                DataType::Utf8,
                true,
                Arc::new(v.iter().map(|s| s.as_deref()).collect::<StringArray>()),
            ),
        }
    }
}

/// Write `batch` as `<dir>/<name>` through `<name>.partial` and a rename, zstd-compressed,
/// with `metadata` in both the file's and the arrow schema's key-value metadata.
pub(crate) fn write_batch(
    dir: &Path,
    name: &str,
    batch: RecordBatch,
    metadata: &[(String, String)],
) -> Result<PathBuf, OutputError> {
    let schema = Arc::new(
        batch
            .schema()
            .as_ref()
            .clone()
            .with_metadata(crate::schema_metadata(metadata)),
    );
    let batch = batch
        .with_schema(schema)
        .map_err(|e| OutputError::arrow(&dir.join(name), e))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::ZSTD(
            ZstdLevel::try_new(ZSTD_LEVEL).expect("valid zstd level"),
        ))
        .set_key_value_metadata(Some(crate::file_key_values(metadata)))
        .build();
    let (file, handle) = PartialFile::create(dir, name)?;
    let result = (|| {
        let mut w = ArrowWriter::try_new(handle, batch.schema(), Some(props))?;
        w.write(&batch)?;
        w.finish()?;
        Ok(w)
    })();
    match result {
        Ok(w) => {
            let committed = file.commit(w.inner());
            if committed.is_err() {
                drop(w);
                file.discard();
            }
            committed
        }
        Err(e) => {
            file.discard();
            Err(OutputError::parquet(&file.partial, e))
        }
    }
}

/// Write named columns (all of one length) as `<dir>/<name>`.
pub fn write_table(
    dir: &Path,
    name: &str,
    columns: &[(&str, Column)],
    metadata: &[(String, String)],
) -> Result<PathBuf, OutputError> {
    let path = dir.join(name);
    let n = columns.first().map_or(0, |c| c.1.len());
    if let Some((bad, c)) = columns.iter().find(|c| c.1.len() != n) {
        return Err(OutputError::schema(
            &path,
            bad,
            format!("{} values where the first column has {n}", c.len()),
        ));
    }
    let (fields, arrays): (Vec<Field>, Vec<ArrayRef>) = columns
        .iter()
        .map(|(name, c)| {
            let (t, nullable, a) = c.array();
            (Field::new(*name, t, nullable), a)
        })
        .unzip();
    let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays)
        .map_err(|e| OutputError::arrow(&path, e))?;
    write_batch(dir, name, batch, metadata)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::read_columns;
    use crate::testutil::TempDir;

    #[test]
    fn a_table_round_trips_and_unknown_columns_are_named() {
        let dir = TempDir::new("table");
        let cols = [
            ("model", Column::Text(vec![Some("rigid-vk".into()), None])),
            ("n", Column::U64(vec![3, 4])),
            ("v_max_m_s", Column::F64(vec![Some(6.5), None])),
        ];
        let path =
            write_table(dir.path(), "t.parquet", &cols, &[("k".into(), "v".into())]).unwrap();
        let back = read_columns(&path, &["v_max_m_s", "model", "n"]).unwrap();
        assert_eq!(
            back,
            vec![cols[2].1.clone(), cols[0].1.clone(), cols[1].1.clone()]
        );
        assert!(
            crate::read_metadata(&path)
                .unwrap()
                .contains(&("k".into(), "v".into()))
        );
        let err = read_columns(&path, &["peak"]).unwrap_err().to_string();
        assert!(err.contains("peak") && err.contains("v_max_m_s"), "{err}");
        let bad = [("a", Column::U64(vec![1])), ("b", Column::U64(vec![]))];
        assert!(write_table(dir.path(), "bad.parquet", &bad, &[]).is_err());
    }
}
