//! `summary.parquet`: per model and output, the count, moments, extremes and quantiles of the
//! ok runs with 95 % confidence intervals for the quantiles, and for `peak_g` the probability
//! of exceeding the study's g limit with a 95 % confidence interval.
//!
//! The intervals are computed in `splash-stats`: distribution-free order-statistic intervals
//! for the quantiles (`p05_lo` .. `p99_hi`), Wilson's score interval for the exceedance
//! probability. Column by column, see [`write_summary`]; the statistics of one (model, output)
//! are in `stats`, the table they make in `table`.
//!
//! The runs file is read one column at a time (a projection mask), so a summary of 10^8 runs
//! holds one output column in memory (8 bytes per ok run) plus 2 bytes per run for the model
//! and status, never the whole table; up to [`PARALLEL_SUMMARY_MAX_RUNS`] runs the columns are
//! read and reduced in parallel, a few at a time.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use splash_core::{N_OUTPUTS, Output};

use crate::OutputError;
use crate::read::{Columns, Statuses};

mod stats;
mod table;
#[cfg(test)]
mod tests;

use stats::Stats;
use table::SummaryRows;

/// Runs up to which the summary reduces its outputs in parallel (a column of values at 8 bytes
/// a run per pool thread in memory at once, 16 MB each at this size): one at a time above it,
/// and a caller that would read another column beside the summary (the figure) waits too.
pub const PARALLEL_SUMMARY_MAX_RUNS: usize = 2_000_000;

pub use table::status_column;

/// Settings of the summary.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SummaryOptions {
    /// The study's crew g limit, in g0; `peak_g` rows get the probability of exceeding it.
    /// Default: none (the exceedance columns are null).
    pub g_limit: Option<f64>,
}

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
/// - `n_ok`, `n_invalid`, `n_diverged`, `n_failed`, `n_truncated` (UInt64, one per status
///   in `Status::ALL` order): the model's runs of each status. Every statistic, the
///   exceedance included, is over ok runs only; the others are counted here, never turned
///   into numbers;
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
///   no limit. The same on `beta_max` rows against 1 (beta above 1: the crew's dynamic
///   response limits exceeded), whenever the runs have a beta.
///
/// A NaN output (which no model should produce) is a value, not a null: it propagates into the
/// mean, std, min and max, is never counted as an exceedance, and sorts above +inf for the
/// quantile intervals.
///
/// `metadata` goes into the file as given, followed by notes naming the source file and the
/// quantile and interval definitions (`splash.summary.*`) and the units note.
pub fn write_summary(
    runs: &Path,
    opts: &SummaryOptions,
    metadata: Vec<(String, String)>,
) -> Result<PathBuf, OutputError> {
    let dir = match runs.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let runs_table = Columns::open(runs)?;
    let Statuses {
        models,
        codes,
        by_status,
    } = runs_table.models_and_statuses()?;

    // stats[m][j]: model m, output j; None where the model has no value of the output.
    let mut stats: Vec<Vec<Option<Stats>>> = vec![vec![None; N_OUTPUTS]; models.len()];
    // A categorical output (the crew's risk level) has no mean or quantiles.
    let numeric: Vec<(usize, Output)> = Output::ALL
        .into_iter()
        .enumerate()
        .filter(|(_, o)| !o.is_categorical())
        .collect();
    // One output's statistics, per model: each output is read and reduced on its own, so the
    // outputs can go in parallel with the same numbers.
    let of_output = |output: Output| -> Result<Vec<Option<Stats>>, OutputError> {
        let mut values: Vec<Vec<f64>> = vec![Vec::new(); models.len()];
        runs_table.collect_ok_values(output.column(), &codes, &mut values)?;
        // The criteria with a limit: the study's g limit on peak_g, and 1 on the crew's beta
        // (its limits are in it).
        let limit = match output {
            Output::PeakG => opts.g_limit,
            Output::BetaMax => Some(splash_core::BETA_LIMIT),
            _ => None,
        };
        Ok(values
            .iter_mut()
            .map(|v| (!v.is_empty()).then(|| Stats::of(v, limit)))
            .collect())
    };
    // In parallel while a column per thread fits comfortably (8 bytes a run each); one at a
    // time beyond, so that memory stays one column whatever the study's size.
    let by_output: Vec<Vec<Option<Stats>>> = if codes.len() <= PARALLEL_SUMMARY_MAX_RUNS {
        numeric
            .par_iter()
            .map(|&(_, o)| of_output(o))
            .collect::<Result<_, _>>()?
    } else {
        numeric
            .iter()
            .map(|&(_, o)| of_output(o))
            .collect::<Result<_, _>>()?
    };
    for (&(j, _), per_model) in numeric.iter().zip(by_output) {
        for (m, s) in per_model.into_iter().enumerate() {
            stats[m][j] = s;
        }
    }
    drop(codes);

    let mut rows = SummaryRows::default();
    for (m, model) in models.iter().enumerate() {
        for (j, s) in stats[m].iter().enumerate() {
            if let Some(s) = s {
                rows.push(model, Output::ALL[j].column(), by_status[m], s);
            }
        }
    }

    let notes = [
        (
            "quantiles",
            "statrs 0.19 OrderStatistics::quantile: Hyndman & Fan (1996) definition 8".into(),
        ),
        (
            "quantile_intervals",
            "pXX_lo, pXX_hi = 95 % distribution-free order-statistic interval [x_(l), x_(u)] of \
             the true quantile, equal-tailed binomial ranks; null when n is too small"
                .into(),
        ),
        (
            "exceedance",
            "exceed_p = P(peak_g > exceed_limit_g) over the model's ok runs with a peak_g (n of \
             them), and on beta_max rows P(beta_max > 1) over those with a beta; runs of every \
             other status (n_invalid, n_diverged, n_failed, n_truncated) are not counted, \
             neither as exceeding nor as not; [exceed_p_lo, exceed_p_hi] = 95 % Wilson score \
             interval"
                .into(),
        ),
    ];
    rows.write(
        dir,
        &crate::derived_metadata(metadata, "summary", runs, notes),
    )
}
