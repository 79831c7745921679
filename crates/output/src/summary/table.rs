//! The summary as a table: its rows accumulated one (model, output) at a time, its schema,
//! and the file written through the partial-file-and-rename path.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};

use splash_core::Status;

use super::stats::{Exceedance, Stats};
use crate::read::N_STATUSES;
use crate::{OutputError, SUMMARY_FILE};

/// The summary's count of a model's runs of status `st`: `n_ok`, `n_invalid`, ...
pub fn status_column(st: Status) -> String {
    format!("n_{}", st.as_str())
}

/// The summary's columns, accumulated row by row (the table is small: models x 16 rows).
#[derive(Default)]
pub(super) struct SummaryRows {
    model: Vec<String>,
    output: Vec<&'static str>,
    n: Vec<u64>,
    by_status: Vec<[u64; N_STATUSES]>,
    mean: Vec<f64>,
    std: Vec<Option<f64>>,
    min: Vec<f64>,
    max: Vec<f64>,
    quantiles: [Vec<f64>; 4],
    quantile_cis: [Vec<Option<(f64, f64)>>; 4],
    exceedance: Vec<Option<Exceedance>>,
}

impl SummaryRows {
    pub(super) fn push(
        &mut self,
        model: &str,
        output: &'static str,
        by_status: [u64; N_STATUSES],
        s: &Stats,
    ) {
        self.model.push(model.to_string());
        self.output.push(output);
        self.n.push(s.n);
        self.by_status.push(by_status);
        self.mean.push(s.mean);
        self.std.push(s.std);
        self.min.push(s.min);
        self.max.push(s.max);
        for (col, q) in self.quantiles.iter_mut().zip(s.quantiles) {
            col.push(q);
        }
        for (col, ci) in self.quantile_cis.iter_mut().zip(s.quantile_cis) {
            col.push(ci);
        }
        self.exceedance.push(s.exceedance);
    }

    fn batch(self, metadata: arrow_schema::Metadata) -> Result<RecordBatch, OutputError> {
        let f = |name: &str, nullable| Field::new(name, DataType::Float64, nullable);
        let mut fields = vec![
            Field::new("model", DataType::Utf8, false),
            Field::new("output", DataType::Utf8, false),
            Field::new("n", DataType::UInt64, false),
        ];
        fields.extend(Status::ALL.map(|st| Field::new(status_column(st), DataType::UInt64, false)));
        fields.extend([
            f("mean", false),
            f("std", true),
            f("min", false),
            f("max", false),
            f("p05", false),
            f("p50", false),
            f("p95", false),
            f("p99", false),
            f("p05_lo", true),
            f("p05_hi", true),
            f("p50_lo", true),
            f("p50_hi", true),
            f("p95_lo", true),
            f("p95_hi", true),
            f("p99_lo", true),
            f("p99_hi", true),
            f("exceed_limit_g", true),
            f("exceed_p", true),
            f("exceed_p_lo", true),
            f("exceed_p_hi", true),
        ]);
        let schema = Schema::new(fields).with_metadata(metadata);
        let exc = |g: fn(&Exceedance) -> f64| -> ArrayRef {
            Arc::new(
                self.exceedance
                    .iter()
                    .map(|e| e.as_ref().map(g))
                    .collect::<Float64Array>(),
            )
        };
        let f64s = |v: Vec<f64>| -> ArrayRef { Arc::new(Float64Array::from(v)) };
        let [p05, p50, p95, p99] = self.quantiles.clone();
        let ci = |q: usize, hi: bool| -> ArrayRef {
            Arc::new(
                self.quantile_cis[q]
                    .iter()
                    .map(|c| c.map(|(l, h)| if hi { h } else { l }))
                    .collect::<Float64Array>(),
            )
        };
        let mut columns: Vec<ArrayRef> = vec![
            Arc::new(StringArray::from_iter_values(&self.model)),
            Arc::new(StringArray::from_iter_values(&self.output)),
            Arc::new(UInt64Array::from(self.n.clone())),
        ];
        for k in 0..N_STATUSES {
            let counts: Vec<u64> = self.by_status.iter().map(|c| c[k]).collect();
            columns.push(Arc::new(UInt64Array::from(counts)));
        }
        columns.extend([
            f64s(self.mean.clone()),
            Arc::new(Float64Array::from(self.std.clone())),
            f64s(self.min.clone()),
            f64s(self.max.clone()),
            f64s(p05),
            f64s(p50),
            f64s(p95),
            f64s(p99),
            ci(0, false),
            ci(0, true),
            ci(1, false),
            ci(1, true),
            ci(2, false),
            ci(2, true),
            ci(3, false),
            ci(3, true),
            exc(|e| e.limit),
            exc(|e| e.p),
            exc(|e| e.lo),
            exc(|e| e.hi),
        ]);
        let target = PathBuf::from(SUMMARY_FILE);
        RecordBatch::try_new(Arc::new(schema), columns).map_err(|e| OutputError::arrow(&target, e))
    }

    /// Writes the rows as `<dir>/summary.parquet`, through a partial file and a rename, with
    /// `metadata` as its key-value and arrow schema metadata.
    pub(super) fn write(
        self,
        dir: &Path,
        metadata: &[(String, String)],
    ) -> Result<PathBuf, OutputError> {
        let batch = self.batch(crate::schema_metadata(metadata))?;
        crate::table::write_batch(dir, SUMMARY_FILE, batch, metadata)
    }
}
