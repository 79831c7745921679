//! `summary.parquet`: per model and output, the count, moments, extremes and quantiles of the
//! ok runs with 95 % confidence intervals for the quantiles, and for `peak_g` the probability
//! of exceeding the study's g limit with a 95 % confidence interval.
//!
//! The intervals are computed in `splash-stats`: distribution-free order-statistic intervals
//! for the quantiles (`p05_lo` .. `p99_hi`), Wilson's score interval for the exceedance
//! probability. Column by column, see [`write_summary`].
//!
//! The runs file is read one column at a time (a projection mask), so a summary of 10^8 runs
//! holds one output column in memory (8 bytes per ok run) plus 2 bytes per run for the model
//! and status, never the whole table.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ProjectionMask;
use parquet::arrow::arrow_reader::{ParquetRecordBatchReader, ParquetRecordBatchReaderBuilder};
use splash_core::{N_OUTPUTS, Output};
use splash_stats::{order_statistic_ranks, wilson_interval};
use statrs::statistics::{Data, OrderStatistics, Statistics};

use crate::{OutputError, SUMMARY_FILE};

/// Settings of the summary.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SummaryOptions {
    /// The study's crew g limit, in g0; `peak_g` rows get the probability of exceeding it.
    /// Default: none (the exceedance columns are null).
    pub g_limit: Option<f64>,
}

/// Confidence level of every interval of the summary.
const LEVEL: f64 = 0.95;

/// The quantiles reported, in column order (`p05`, `p50`, `p95`, `p99`).
const TAUS: [f64; 4] = [0.05, 0.50, 0.95, 0.99];

/// Rows per batch when reading the runs file: large enough that per-batch overhead vanishes,
/// small enough that a batch of one column is half a megabyte.
const READ_BATCH: usize = 1 << 16;

/// Model code of a run whose status is not ok, in the per-run code vector.
pub(crate) const NOT_OK: u16 = u16::MAX;

/// Reads `runs` (a finished runs.parquet) and writes `<same dir>/summary.parquet` (temp name +
/// rename). Returns the summary's path.
///
/// One row per (model, output) for every `Record::COLUMNS` output that has at least one
/// non-null value among that model's ok runs; ordered by model (in order of first appearance
/// in the runs file), then output (in `Record::COLUMNS` order). A model none of whose runs
/// produced a value therefore has no rows. Columns:
/// - `model`, `output` (Utf8);
/// - `n` (UInt64): ok runs of the model with a non-null value of the output — every statistic
///   is over these values;
/// - `n_failed` (UInt64): runs of the model whose status is not `ok` (invalid, diverged,
///   failed); they are counted here and excluded from everything else, never turned into
///   numbers;
/// - `mean`, `std` (sample standard deviation, divisor n - 1; null when n < 2), `min`, `max`;
/// - `p05`, `p50`, `p95`, `p99`: statrs' `OrderStatistics::quantile`, which is Hyndman & Fan's
///   (1996) definition 8 (R's `type = 8`, "approximately median-unbiased"): with sorted values
///   x_1..x_n and h = (n + 1/3) tau + 1/3, the quantile is x_floor(h) + (h - floor(h))
///   (x_floor(h)+1 - x_floor(h)), clamped to x_1 and x_n at the ends. For 1..=100 the median is
///   50.5 and p05 is 5.35;
/// - `p05_lo`, `p05_hi`, `p50_lo`, `p50_hi`, `p95_lo`, `p95_hi`, `p99_lo`, `p99_hi` (nullable):
///   95 % confidence intervals for the true 5, 50, 95 and 99 % quantiles of the output, the
///   distribution-free order-statistic interval [x_(l), x_(u)] of
///   `splash_stats::order_statistic_ranks`: the number of values below the true p-quantile is
///   Binomial(n, p) whatever the output's distribution, and l, u are the equal-tailed ranks
///   with P(l <= K < u) >= 0.95 (for 1..=100 the median's interval is [40, 61]). Null when n
///   is too small for the ranks to exist: n < 6 for p50, n < 72 for p05 and p95, n < 368 for
///   p99 (a 99 % quantile of 100 runs has no upper confidence bound inside the sample);
/// - on `peak_g` rows when `opts.g_limit` is set: `exceed_limit_g` (the limit, g0), `exceed_p`
///   = k / n, the fraction of the n values strictly above the limit, and `exceed_p_lo`,
///   `exceed_p_hi`, the 95 % Wilson score interval for that binomial proportion
///   ((p + z^2/2n) ± z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n) with z = 1.959964
///   (`splash_stats::wilson_interval`), which unlike the normal approximation stays inside
///   [0, 1] and is not degenerate at k = 0 or k = n. Null on the other rows and when there is
///   no limit.
///
/// A NaN output (which no model should produce) is a value, not a null: it propagates into the
/// mean, std, min and max, is never counted as an exceedance, and sorts above +inf for the
/// quantile intervals.
///
/// `metadata` goes into the file as given, followed by the units note and notes naming the
/// source file and the quantile and interval definitions.
pub fn write_summary(
    runs: &Path,
    opts: &SummaryOptions,
    metadata: Vec<(String, String)>,
) -> Result<PathBuf, OutputError> {
    let dir = match runs.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let runs_table = RunsColumns::open(runs)?;
    let Statuses {
        models,
        codes,
        n_failed,
    } = runs_table.models_and_statuses()?;

    // stats[m][j]: model m, output j; None where the model has no value of the output.
    let mut stats: Vec<Vec<Option<Stats>>> = vec![vec![None; N_OUTPUTS]; models.len()];
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); models.len()];
    for (j, output) in Output::ALL.into_iter().enumerate() {
        runs_table.collect_ok_values(output.column(), &codes, &mut values)?;
        let limit = if output == Output::PeakG {
            opts.g_limit
        } else {
            None
        };
        for (m, v) in values.iter_mut().enumerate() {
            if !v.is_empty() {
                stats[m][j] = Some(Stats::of(v, limit));
            }
            v.clear();
        }
    }
    drop((codes, values));

    let mut rows = SummaryRows::default();
    for (m, model) in models.iter().enumerate() {
        for (j, s) in stats[m].iter().enumerate() {
            if let Some(s) = s {
                rows.push(model, Output::ALL[j].column(), n_failed[m], s);
            }
        }
    }

    let mut metadata = metadata;
    let source = runs.file_name().map_or_else(
        || runs.display().to_string(),
        |f| f.to_string_lossy().into_owned(),
    );
    metadata.push(("splash.summary.source".into(), source));
    metadata.push((
        "splash.summary.quantiles".into(),
        "statrs 0.19 OrderStatistics::quantile: Hyndman & Fan (1996) definition 8".into(),
    ));
    metadata.push((
        "splash.summary.quantile_intervals".into(),
        "pXX_lo, pXX_hi = 95 % distribution-free order-statistic interval [x_(l), x_(u)] of the \
         true quantile, equal-tailed binomial ranks; null when n is too small"
            .into(),
    ));
    metadata.push((
        "splash.summary.exceedance".into(),
        "exceed_p = P(peak_g > exceed_limit_g) over ok runs; \
         [exceed_p_lo, exceed_p_hi] = 95 % Wilson score interval"
            .into(),
    ));
    write_table(dir, rows, crate::with_units_note(metadata))
}

/// The runs file, opened for reading one projection at a time (shared with `sobol`).
pub(crate) struct RunsColumns<'a> {
    path: &'a Path,
    schema: arrow_schema::SchemaRef,
}

impl<'a> RunsColumns<'a> {
    pub(crate) fn open(path: &'a Path) -> Result<Self, OutputError> {
        let schema = Self::builder(path)?.schema().clone();
        Ok(RunsColumns { path, schema })
    }

    fn builder(path: &Path) -> Result<ParquetRecordBatchReaderBuilder<File>, OutputError> {
        let file = File::open(path).map_err(|e| OutputError::io(path, "cannot open", e))?;
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| OutputError::parquet(path, e))
    }

    /// A reader of the named columns only, each checked to have `ty`.
    fn reader(
        &self,
        columns: &[&str],
        ty: DataType,
    ) -> Result<ParquetRecordBatchReader, OutputError> {
        let builder = Self::builder(self.path)?;
        let mut roots = Vec::with_capacity(columns.len());
        for &c in columns {
            let (i, field) = self
                .schema
                .column_with_name(c)
                .ok_or_else(|| OutputError::schema(self.path, c, "missing from the runs file"))?;
            if *field.data_type() != ty {
                return Err(OutputError::schema(
                    self.path,
                    c,
                    format!("has type {}, expected {ty}", field.data_type()),
                ));
            }
            roots.push(i);
        }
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

    /// Streams one column of type `ty` (Float64 or UInt64), calling `f(run, value)` for every
    /// run in file order with `None` for a null; the column must have `n_runs` rows.
    fn for_each<T: arrow_array::ArrowPrimitiveType>(
        &self,
        column: &str,
        n_runs: usize,
        mut f: impl FnMut(usize, Option<T::Native>) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        let reader = self.reader(&[column], T::DATA_TYPE)?;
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
        self.for_each::<arrow_array::types::UInt64Type>(column, n_runs, f)
    }

    /// Pass 1: models and statuses of every run.
    pub(crate) fn models_and_statuses(&self) -> Result<Statuses, OutputError> {
        let reader = self.reader(&["model", "status"], DataType::Utf8)?;
        let mut models: Vec<String> = Vec::new();
        let mut n_failed: Vec<u64> = Vec::new();
        let mut codes: Vec<u16> = Vec::new();
        for batch in self.batches(reader) {
            let batch = batch?;
            let model: &StringArray = batch.column(0).as_string();
            let status: &StringArray = batch.column(1).as_string();
            for i in 0..batch.num_rows() {
                if model.is_null(i) || status.is_null(i) {
                    let c = if model.is_null(i) { "model" } else { "status" };
                    return Err(OutputError::schema(
                        self.path,
                        c,
                        format!("null in run {}", codes.len()),
                    ));
                }
                let name = model.value(i);
                // Studies have a handful of models: a linear scan beats hashing here.
                let m = match models.iter().position(|s| s == name) {
                    Some(m) => m,
                    None if models.len() < NOT_OK as usize => {
                        models.push(name.to_string());
                        n_failed.push(0);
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
                if status.value(i) == "ok" {
                    codes.push(m as u16);
                } else {
                    n_failed[m] += 1;
                    codes.push(NOT_OK);
                }
            }
        }
        Ok(Statuses {
            models,
            codes,
            n_failed,
        })
    }

    /// Pass 2, once per output: the non-null values of `output` of the ok runs, appended to
    /// `values[model]`.
    fn collect_ok_values(
        &self,
        output: &str,
        codes: &[u16],
        values: &mut [Vec<f64>],
    ) -> Result<(), OutputError> {
        let reader = self.reader(&[output], DataType::Float64)?;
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

/// What pass 1 learns from the `model` and `status` columns.
pub(crate) struct Statuses {
    /// Model names in order of first appearance.
    pub(crate) models: Vec<String>,
    /// Per run: the model's index in `models` if the run is ok, else `NOT_OK`.
    pub(crate) codes: Vec<u16>,
    /// Per model: runs whose status is not ok.
    pub(crate) n_failed: Vec<u64>,
}

/// Statistics of one (model, output).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stats {
    n: u64,
    mean: f64,
    std: Option<f64>,
    min: f64,
    max: f64,
    /// p05, p50, p95, p99.
    quantiles: [f64; 4],
    /// Their 95 % confidence intervals, where n is large enough.
    quantile_cis: [Option<(f64, f64)>; 4],
    exceedance: Option<Exceedance>,
}

/// P(value > limit) with its 95 % Wilson interval.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Exceedance {
    limit: f64,
    p: f64,
    lo: f64,
    hi: f64,
}

impl Stats {
    /// Statistics of `v` (non-empty; sorted in place).
    fn of(v: &mut [f64], limit: Option<f64>) -> Stats {
        let n = v.len();
        let mean = v.iter().mean();
        let std = (n >= 2).then(|| v.iter().std_dev());
        let min = Statistics::min(v.iter());
        let max = Statistics::max(v.iter());
        let exceedance = limit.map(|limit| {
            let k = v.iter().filter(|&&x| x > limit).count();
            let (lo, hi) = wilson_interval(k as u64, n as u64, LEVEL)
                .expect("n > 0, k <= n and a valid level");
            Exceedance {
                limit,
                p: k as f64 / n as f64,
                lo,
                hi,
            }
        });
        // One sort serves the intervals' order statistics (x_(l) is v[l - 1]); n log n, where
        // a selection per rank would be 8 linear passes, and it keeps the code obvious.
        v.sort_unstable_by(f64::total_cmp);
        let quantile_cis = TAUS.map(|tau| {
            order_statistic_ranks(n, tau, LEVEL)
                .expect("quantile and level in (0, 1)")
                .map(|(l, u)| (v[l - 1], v[u - 1]))
        });
        let mut data = Data::new(v);
        let quantiles = TAUS.map(|tau| data.quantile(tau));
        Stats {
            n: n as u64,
            mean,
            std,
            min,
            max,
            quantiles,
            quantile_cis,
            exceedance,
        }
    }
}

/// The summary's columns, accumulated row by row (the table is small: models x 16 rows).
#[derive(Default)]
struct SummaryRows {
    model: Vec<String>,
    output: Vec<&'static str>,
    n: Vec<u64>,
    n_failed: Vec<u64>,
    mean: Vec<f64>,
    std: Vec<Option<f64>>,
    min: Vec<f64>,
    max: Vec<f64>,
    quantiles: [Vec<f64>; 4],
    quantile_cis: [Vec<Option<(f64, f64)>>; 4],
    exceedance: Vec<Option<Exceedance>>,
}

impl SummaryRows {
    fn push(&mut self, model: &str, output: &'static str, n_failed: u64, s: &Stats) {
        self.model.push(model.to_string());
        self.output.push(output);
        self.n.push(s.n);
        self.n_failed.push(n_failed);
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
        let schema = Schema::new(vec![
            Field::new("model", DataType::Utf8, false),
            Field::new("output", DataType::Utf8, false),
            Field::new("n", DataType::UInt64, false),
            Field::new("n_failed", DataType::UInt64, false),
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
        ])
        .with_metadata(metadata);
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
        let columns: Vec<ArrayRef> = vec![
            Arc::new(StringArray::from_iter_values(&self.model)),
            Arc::new(StringArray::from_iter_values(&self.output)),
            Arc::new(UInt64Array::from(self.n.clone())),
            Arc::new(UInt64Array::from(self.n_failed.clone())),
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
        ];
        let target = PathBuf::from(SUMMARY_FILE);
        RecordBatch::try_new(Arc::new(schema), columns).map_err(|e| OutputError::arrow(&target, e))
    }
}

/// Writes the summary as `<dir>/summary.parquet`, through a partial file and a rename.
fn write_table(
    dir: &Path,
    rows: SummaryRows,
    metadata: Vec<(String, String)>,
) -> Result<PathBuf, OutputError> {
    let batch = rows.batch(crate::schema_metadata(&metadata))?;
    crate::table::write_batch(dir, SUMMARY_FILE, batch, &metadata)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{TempDir, sample_rows};
    use crate::{RunsLayout, RunsWriter};
    use splash_core::{Body, Case, Input, InputValues, Record, Row, RowSink, Status};

    /// A summary read back as (model, output) -> one row of columns by name.
    struct Summary(RecordBatch);

    impl Summary {
        fn read(path: &Path) -> Summary {
            let reader = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap())
                .unwrap()
                .build()
                .unwrap();
            let batches: Vec<RecordBatch> = reader.map(|b| b.unwrap()).collect();
            assert_eq!(batches.len(), 1);
            Summary(batches[0].clone())
        }

        fn keys(&self) -> Vec<(String, String)> {
            let m = self.0.column_by_name("model").unwrap().as_string::<i32>();
            let o = self.0.column_by_name("output").unwrap().as_string::<i32>();
            (0..self.0.num_rows())
                .map(|i| (m.value(i).to_string(), o.value(i).to_string()))
                .collect()
        }

        fn row(&self, model: &str, output: &str) -> usize {
            self.keys()
                .iter()
                .position(|(m, o)| m == model && o == output)
                .unwrap()
        }

        fn f(&self, model: &str, output: &str, col: &str) -> Option<f64> {
            let i = self.row(model, output);
            let a = self
                .0
                .column_by_name(col)
                .unwrap()
                .as_primitive::<Float64Type>();
            (!a.is_null(i)).then(|| a.value(i))
        }

        fn u(&self, model: &str, output: &str, col: &str) -> u64 {
            let i = self.row(model, output);
            self.0
                .column_by_name(col)
                .unwrap()
                .as_primitive::<arrow_array::types::UInt64Type>()
                .value(i)
        }
    }

    fn row(run_id: u64, model: u32, status: Status, record: Record) -> Row {
        Row {
            run_id,
            point_id: run_id,
            model,
            status,
            message: (status != Status::Ok).then(|| "why".to_string()),
            inputs: InputValues::of(
                &Case::new(Body::Sphere { radius_m: 0.61 }, 6.0),
                &Input::columns(&[]),
            ),
            record,
            elapsed_s: 1e-6,
        }
    }

    /// Writes `rows` as runs.parquet in chunks of 7 and summarises it.
    fn summarise(dir: &Path, rows: &[Row], models: &[&str], g_limit: Option<f64>) -> PathBuf {
        let layout = RunsLayout {
            models: models.iter().map(|s| s.to_string()).collect(),
            inputs: Input::columns(&[]),
        };
        let mut w = RunsWriter::create(dir, layout, vec![]).unwrap();
        for chunk in rows.chunks(7) {
            w.write_rows(chunk).unwrap();
        }
        let runs = w.finish().unwrap();
        write_summary(
            &runs,
            &SummaryOptions { g_limit },
            vec![("splash.seed".into(), "1".into())],
        )
        .unwrap()
    }

    /// Hyndman & Fan definition 8 by hand, on sorted data, for checking statrs.
    fn type8(sorted: &[f64], tau: f64) -> f64 {
        let n = sorted.len() as f64;
        let h = (n + 1.0 / 3.0) * tau + 1.0 / 3.0;
        let j = h.floor();
        if j < 1.0 {
            return sorted[0];
        }
        if j >= n {
            return sorted[sorted.len() - 1];
        }
        let lo = sorted[j as usize - 1];
        lo + (h - j) * (sorted[j as usize] - lo)
    }

    /// peak_g = 1..=100 for one model (shuffled, in chunks), plus failed and invalid runs that
    /// must be counted in n_failed and kept out of every number: mean 50.5, sample std
    /// sqrt(100*101/12) = 29.011, min 1, max 100, and the type-8 quantiles, p50 = 50.5 and
    /// p05 = 5.35 exactly. With a 90 g limit, 10 of 100 exceed: p = 0.1, and the Wilson
    /// bounds from the formula by hand.
    #[test]
    fn known_data_moments_quantiles_exceedance() {
        let dir = TempDir::new("summary-known");
        let mut rows = Vec::new();
        let mut id = 0;
        for i in 0..100u64 {
            let g = ((i * 37) % 100 + 1) as f64; // a permutation of 1..=100
            rows.push(row(
                id,
                0,
                Status::Ok,
                Record {
                    peak_g: Some(g),
                    t_peak_s: Some(g * 1e-4),
                    ..Record::default()
                },
            ));
            id += 1;
            if i % 20 == 0 {
                // A failed run whose record is garbage must not count (the runner never sends
                // one, but the rule is the status, not the values).
                let bad = Record {
                    peak_g: Some(1e9),
                    ..Record::default()
                };
                rows.push(row(id, 0, Status::Failed, bad));
                rows.push(row(id + 1, 0, Status::Diverged, Record::default()));
                id += 2;
            }
        }
        let path = summarise(dir.path(), &rows, &["rigid-vk"], Some(90.0));
        let s = Summary::read(&path);
        assert_eq!(
            s.keys(),
            [
                ("rigid-vk".to_string(), "peak_g".to_string()),
                ("rigid-vk".to_string(), "t_peak_s".to_string())
            ],
            "only outputs with values, in Record::COLUMNS order"
        );
        let m = "rigid-vk";
        assert_eq!(s.u(m, "peak_g", "n"), 100);
        assert_eq!(s.u(m, "peak_g", "n_failed"), 10);
        assert_eq!(s.u(m, "t_peak_s", "n_failed"), 10);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(s.f(m, "peak_g", "mean").unwrap(), 50.5));
        assert!(close(
            s.f(m, "peak_g", "std").unwrap(),
            (100.0f64 * 101.0 / 12.0).sqrt()
        ));
        assert_eq!(s.f(m, "peak_g", "min"), Some(1.0));
        assert_eq!(s.f(m, "peak_g", "max"), Some(100.0));
        let sorted: Vec<f64> = (1..=100).map(f64::from).collect();
        for (col, tau) in [("p05", 0.05), ("p50", 0.5), ("p95", 0.95), ("p99", 0.99)] {
            assert!(
                close(s.f(m, "peak_g", col).unwrap(), type8(&sorted, tau)),
                "{col}"
            );
        }
        assert!(close(s.f(m, "peak_g", "p50").unwrap(), 50.5));
        assert!(close(s.f(m, "peak_g", "p05").unwrap(), 5.35));

        // Wilson by hand: p = 10/100, z = 1.959964.
        let (n, p, z) = (100.0f64, 0.1f64, 1.959963984540054f64);
        let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
        let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
        assert_eq!(s.f(m, "peak_g", "exceed_limit_g"), Some(90.0));
        assert_eq!(s.f(m, "peak_g", "exceed_p"), Some(0.1));
        assert!(close(
            s.f(m, "peak_g", "exceed_p_lo").unwrap(),
            centre - half
        ));
        assert!(close(
            s.f(m, "peak_g", "exceed_p_hi").unwrap(),
            centre + half
        ));
        // And to four places, worked on paper: 10/100 -> [0.0552, 0.1744].
        assert!((s.f(m, "peak_g", "exceed_p_lo").unwrap() - 0.0552).abs() < 1e-4);
        assert!((s.f(m, "peak_g", "exceed_p_hi").unwrap() - 0.1744).abs() < 1e-4);
        // Quantile intervals, ranks worked from Binomial(100, p) tails on paper:
        // p50: P(K <= 39) = 0.0176 <= 0.025 < P(K <= 40) = 0.0284, and symmetrically, so
        // [x_(40), x_(61)]; p05: P(K = 0) = 0.0059, P(K <= 1) = 0.0371, P(K >= 11) = 0.0115,
        // P(K >= 10) = 0.0282, so [x_(1), x_(11)]; p95 mirrors it, [x_(90), x_(100)]; p99 needs
        // n >= 368: null.
        for (col, lo, hi) in [
            ("p05", 1.0, 11.0),
            ("p50", 40.0, 61.0),
            ("p95", 90.0, 100.0),
        ] {
            assert_eq!(s.f(m, "peak_g", &format!("{col}_lo")), Some(lo), "{col}");
            assert_eq!(s.f(m, "peak_g", &format!("{col}_hi")), Some(hi), "{col}");
        }
        assert_eq!(s.f(m, "peak_g", "p99_lo"), None);
        assert_eq!(s.f(m, "peak_g", "p99_hi"), None);
        // The same ranks on t_peak_s = peak_g * 1e-4.
        assert_eq!(s.f(m, "t_peak_s", "p50_lo"), Some(40.0 * 1e-4));

        // Exceedance only on peak_g.
        assert_eq!(s.f(m, "t_peak_s", "exceed_p"), None);
        assert_eq!(s.f(m, "t_peak_s", "exceed_limit_g"), None);

        let meta = crate::read_metadata(&path).unwrap();
        assert_eq!(meta[0], ("splash.seed".to_string(), "1".to_string()));
        assert!(
            meta.iter()
                .any(|(k, v)| k == "splash.summary.source" && v == "runs.parquet")
        );
        assert!(meta.iter().any(|(k, _)| k == crate::UNITS_KEY));
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            2,
            "runs.parquet and summary.parquet, no partial left"
        );
    }

    /// Without a limit the exceedance columns are null; with one, limits at the ends give
    /// p = 0 and p = 1 with Wilson bounds inside [0, 1].
    #[test]
    fn exceedance_nulls_and_ends() {
        let dir = TempDir::new("summary-ends");
        let rows: Vec<Row> = (0..10)
            .map(|i| {
                row(
                    i,
                    0,
                    Status::Ok,
                    Record {
                        peak_g: Some(5.0 + i as f64),
                        ..Record::default()
                    },
                )
            })
            .collect();
        let s = Summary::read(&summarise(dir.path(), &rows, &["m"], None));
        for c in ["exceed_limit_g", "exceed_p", "exceed_p_lo", "exceed_p_hi"] {
            assert_eq!(s.f("m", "peak_g", c), None, "{c}");
        }
        // Ten values 5..=14: the median's interval is [x_(2), x_(9)] (P(K <= 1) = 11/1024
        // <= 0.025 < P(K <= 2) = 56/1024), the tails' need 72 and 368 values.
        assert_eq!(s.f("m", "peak_g", "p50_lo"), Some(6.0));
        assert_eq!(s.f("m", "peak_g", "p50_hi"), Some(13.0));
        for c in ["p05_lo", "p05_hi", "p95_lo", "p95_hi", "p99_lo", "p99_hi"] {
            assert_eq!(s.f("m", "peak_g", c), None, "{c}");
        }
        let dir = TempDir::new("summary-ends-2");
        let s = Summary::read(&summarise(dir.path(), &rows, &["m"], Some(100.0)));
        assert_eq!(s.f("m", "peak_g", "exceed_p"), Some(0.0));
        assert_eq!(s.f("m", "peak_g", "exceed_p_lo"), Some(0.0));
        let hi = s.f("m", "peak_g", "exceed_p_hi").unwrap();
        let z2 = 1.959_963_984_540_054f64.powi(2);
        assert!((hi - (z2 / 10.0) / (1.0 + z2 / 10.0)).abs() < 1e-12, "{hi}");
        let dir = TempDir::new("summary-ends-3");
        let s = Summary::read(&summarise(dir.path(), &rows, &["m"], Some(1.0)));
        assert_eq!(s.f("m", "peak_g", "exceed_p"), Some(1.0));
        assert_eq!(s.f("m", "peak_g", "exceed_p_hi"), Some(1.0));
    }

    /// n < 2 leaves std null; a model with only failed runs has no rows; models come in
    /// first-appearance order even when that is not the layout order.
    #[test]
    fn single_value_failed_model_and_order() {
        let dir = TempDir::new("summary-order");
        let rows = vec![
            row(
                0,
                1,
                Status::Ok,
                Record {
                    peak_g: Some(3.0),
                    ..Record::default()
                },
            ),
            row(1, 2, Status::Invalid, Record::default()),
            row(
                2,
                0,
                Status::Ok,
                Record {
                    f_dry_hz: Some(110.0),
                    peak_g: Some(4.0),
                    ..Record::default()
                },
            ),
            row(
                3,
                0,
                Status::Ok,
                Record {
                    peak_g: Some(6.0),
                    ..Record::default()
                },
            ),
        ];
        let s = Summary::read(&summarise(dir.path(), &rows, &["a", "b", "c"], Some(5.0)));
        let k: Vec<(String, String)> = s.keys();
        let k: Vec<(&str, &str)> = k.iter().map(|(m, o)| (m.as_str(), o.as_str())).collect();
        assert_eq!(k, [("b", "peak_g"), ("a", "peak_g"), ("a", "f_dry_hz")]);
        assert_eq!(s.f("b", "peak_g", "std"), None);
        assert_eq!(s.f("b", "peak_g", "p99"), Some(3.0));
        assert_eq!(s.f("a", "f_dry_hz", "std"), None);
        assert_eq!(s.f("a", "peak_g", "std"), Some(2f64.sqrt()));
        assert_eq!(s.f("a", "peak_g", "exceed_p"), Some(0.5));
    }

    /// The summary over the shared sample agrees with a direct computation from the rows
    /// (the slow, obvious version): counts and means per model and output.
    #[test]
    fn agrees_with_direct_computation() {
        let dir = TempDir::new("summary-direct");
        let rows = sample_rows(1000);
        let layout = RunsLayout {
            models: vec!["a".into(), "b".into()],
            inputs: Input::columns(&[Input::Radius]),
        };
        let mut w = RunsWriter::create(dir.path(), layout, vec![]).unwrap();
        for chunk in rows.chunks(333) {
            w.write_rows(chunk).unwrap();
        }
        let runs = w.finish().unwrap();
        let s = Summary::read(&write_summary(&runs, &SummaryOptions::default(), vec![]).unwrap());
        let mut expected_keys = Vec::new();
        for (m, name) in ["a", "b"].iter().enumerate() {
            let n_failed = rows
                .iter()
                .filter(|r| r.model == m as u32 && r.status != Status::Ok)
                .count() as u64;
            for (j, out) in Output::ALL.map(Output::column).iter().enumerate() {
                let v: Vec<f64> = rows
                    .iter()
                    .filter(|r| r.model == m as u32 && r.status == Status::Ok)
                    .filter_map(|r| r.record.values()[j])
                    .collect();
                if v.is_empty() {
                    continue;
                }
                expected_keys.push((name.to_string(), out.to_string()));
                assert_eq!(s.u(name, out, "n"), v.len() as u64);
                assert_eq!(s.u(name, out, "n_failed"), n_failed);
                let mean = v.iter().sum::<f64>() / v.len() as f64;
                assert!((s.f(name, out, "mean").unwrap() - mean).abs() <= 1e-9 * mean.abs());
                let max = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(s.f(name, out, "max"), Some(max));
                let mut sorted = v.clone();
                sorted.sort_by(f64::total_cmp);
                for (col, tau) in [("p05", 0.05), ("p50", 0.5), ("p95", 0.95), ("p99", 0.99)] {
                    let ci = splash_stats::quantile_ci(&sorted, tau, 0.95).unwrap();
                    assert_eq!(
                        s.f(name, out, &format!("{col}_lo")),
                        ci.map(|c| c.0),
                        "{col}"
                    );
                    assert_eq!(
                        s.f(name, out, &format!("{col}_hi")),
                        ci.map(|c| c.1),
                        "{col}"
                    );
                }
            }
        }
        assert_eq!(s.keys(), expected_keys);
    }

    /// Every column of the documented schema, in order: the existing ones unchanged, the
    /// quantile intervals right after `p99`, then the exceedance columns.
    #[test]
    fn column_order() {
        let dir = TempDir::new("summary-columns");
        let rows: Vec<Row> = (0..3)
            .map(|i| {
                let record = Record {
                    peak_g: Some(i as f64),
                    ..Record::default()
                };
                row(i, 0, Status::Ok, record)
            })
            .collect();
        let s = Summary::read(&summarise(dir.path(), &rows, &["m"], None));
        let names: Vec<String> =
            s.0.schema()
                .fields()
                .iter()
                .map(|f| f.name().clone())
                .collect();
        let expected = [
            "model",
            "output",
            "n",
            "n_failed",
            "mean",
            "std",
            "min",
            "max",
            "p05",
            "p50",
            "p95",
            "p99",
            "p05_lo",
            "p05_hi",
            "p50_lo",
            "p50_hi",
            "p95_lo",
            "p95_hi",
            "p99_lo",
            "p99_hi",
            "exceed_limit_g",
            "exceed_p",
            "exceed_p_lo",
            "exceed_p_hi",
        ];
        assert_eq!(names, expected);
    }

    /// On 1000 values of a unit-sd logistic distribution (its quantiles at a shuffled uniform
    /// grid) the median's interval straddles the point estimate and is as wide as the
    /// median's asymptotic standard error says: the intervals have the right scale.
    #[test]
    fn median_interval_width_on_a_large_sample() {
        let dir = TempDir::new("summary-median");
        let n = 1000u64;
        let rows: Vec<Row> = (0..n)
            .map(|i| {
                // A permutation of the uniform grid (i + 0.5)/n, through a normal-like map.
                let u = (((i * 617) % n) as f64 + 0.5) / n as f64;
                let x = (u / (1.0 - u)).ln() * (3f64.sqrt() / std::f64::consts::PI);
                let record = Record {
                    peak_g: Some(x),
                    ..Record::default()
                };
                row(i, 0, Status::Ok, record)
            })
            .collect();
        let s = Summary::read(&summarise(dir.path(), &rows, &["m"], None));
        let (lo, med, hi) = (
            s.f("m", "peak_g", "p50_lo").unwrap(),
            s.f("m", "peak_g", "p50").unwrap(),
            s.f("m", "peak_g", "p50_hi").unwrap(),
        );
        assert!(lo < med && med < hi, "{lo} {med} {hi}");
        // A logistic of unit sd has density pi / (4 sqrt 3) = 0.453 at the median: the
        // median's standard error is 1 / (2 f sqrt(n)) = 0.0349, the half-width ~0.068.
        let half = (hi - lo) / 2.0;
        assert!((half - 0.068).abs() < 0.01, "{half}");
    }

    #[test]
    fn missing_runs_file_names_it() {
        let dir = TempDir::new("summary-missing");
        let p = dir.path().join("runs.parquet");
        let err = write_summary(&p, &SummaryOptions::default(), vec![]).unwrap_err();
        assert!(err.to_string().contains(&p.display().to_string()), "{err}");
    }
}
