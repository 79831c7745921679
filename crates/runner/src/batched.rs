//! The runner's path for a model that computes several runs at once ([`Model::batch`] above
//! 1, the shell models' SIMD lanes): blocks of points over the pool, each model's runs of a
//! block in one `run_batch`, the rows in run_id order as the per-run path gives them.

use rayon::prelude::*;
use splash_core::{Case, InputValues, Model, Record, Row, RunError};
use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use crate::{Plan, as_row, finite, run_guarded, run_one};

/// The rows of `runs` when a model batches ([`Model::batch`]): blocks of `batch` points
/// over the pool; in each, every model's runs of the block in one `run_batch` (one by one for
/// a model that does not batch). A batched record is the one `run` gives, so the rows are
/// those of the per-run path; `elapsed_s` is the batch's time shared out evenly.
pub(crate) fn run_chunk_batched<P>(plan: &Plan<'_, P>, runs: Range<u64>, batch: u64) -> Vec<Row>
where
    P: Fn(u64) -> Case + Sync,
{
    let n_models = plan.models.len() as u64;
    let (first, last) = (runs.start / n_models, (runs.end - 1) / n_models);
    let blocks: Vec<Vec<Row>> = (first..=last)
        .step_by(batch as usize)
        .collect::<Vec<u64>>()
        .into_par_iter()
        .map(|p0| {
            let points: Vec<u64> = (p0..(p0 + batch).min(last + 1)).collect();
            let cases: Vec<Case> = points.iter().map(|&p| (plan.point)(p)).collect();
            // A point's input columns, once for all its models.
            let inputs: Vec<InputValues> = cases.iter().map(InputValues::of).collect();
            let mut by_model: Vec<Vec<Option<Row>>> = Vec::with_capacity(plan.models.len());
            for (m, model) in plan.models.iter().enumerate() {
                let wanted: Vec<usize> = (0..points.len())
                    .filter(|&i| runs.contains(&(points[i] * n_models + m as u64)))
                    .collect();
                let mut rows: Vec<Option<Row>> = (0..points.len()).map(|_| None).collect();
                let row = |i: usize, outcome| {
                    as_row(
                        *model, &cases[i], inputs[i], outcome, points[i], m as u32, n_models,
                    )
                };
                if model.batch() > 1 {
                    // The whole block unless a range starts or ends inside it.
                    let picked: Vec<Case>;
                    let batch_cases = if wanted.len() == cases.len() {
                        &cases[..]
                    } else {
                        picked = wanted.iter().map(|&i| cases[i].clone()).collect();
                        &picked[..]
                    };
                    let started = Instant::now();
                    let records = run_batch_guarded(*model, batch_cases);
                    let each = started.elapsed().as_secs_f64() / batch_cases.len().max(1) as f64;
                    for (&i, outcome) in wanted.iter().zip(records) {
                        rows[i] = Some(Row {
                            elapsed_s: each,
                            ..row(i, outcome)
                        });
                    }
                } else {
                    for &i in &wanted {
                        rows[i] = Some(run_one(
                            *model, &cases[i], inputs[i], points[i], m as u32, n_models,
                        ));
                    }
                }
                by_model.push(rows);
            }
            // Run_id order: point by point, model by model.
            let mut out = Vec::with_capacity(points.len() * plan.models.len());
            for i in 0..points.len() {
                for rows in by_model.iter_mut() {
                    out.extend(rows[i].take());
                }
            }
            out
        })
        .collect();
    blocks.into_iter().flatten().collect()
}

/// `run_batch` of `model` on `cases`, each record guarded as [`run_guarded`] guards one: a
/// panic inside the batch runs the cases again one by one, so that only the case that
/// panicked fails.
pub(crate) fn run_batch_guarded(
    model: &dyn Model,
    cases: &[Case],
) -> Vec<Result<Record, RunError>> {
    match catch_unwind(AssertUnwindSafe(|| model.run_batch(cases))) {
        Ok(records) if records.len() == cases.len() => {
            records.into_iter().map(|r| r.and_then(finite)).collect()
        }
        _ => cases.iter().map(|c| run_guarded(model, c)).collect(),
    }
}
