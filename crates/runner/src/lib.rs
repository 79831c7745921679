//! The runner: fans design points x models across rayon workers and streams the rows, in
//! run_id order, to a sink.
//!
//! A run that errors or panics becomes a row with a status and a message; the batch goes on.
//! Rows reach the sink in chunks in a fixed order, so the data are identical for any thread
//! count and memory stays flat however large the study.
//!
//! The runner can be given any increasing list of run_id ranges instead of the whole study:
//! a shard is one contiguous range, a resumed run is the ranges whose parts are missing. A
//! row depends only on (study, run_id), so a run_id computed in any session, on any node,
//! has the same data.
#![deny(missing_docs)]

mod batched;
pub mod envelope;

use rayon::prelude::*;
use splash_core::{Case, InputValues, Model, Record, Row, RowSink, RunError, Status, Tally};
use std::ops::Range;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What the runner was asked to do: `n_points` design points, each through every model.
pub struct Plan<'a, P> {
    /// The models, in the study's order (the `model` index of a row).
    pub models: &'a [&'a dyn Model],
    /// Number of design points.
    pub n_points: u64,
    /// The case of a design point: a pure function of its index.
    pub point: P,
    /// When set and non-zero (a signal's number, set by its handler), no further chunk is
    /// started: the rows of the chunks already computed reach the sink, and the run returns
    /// early with their tally.
    pub stop: Option<&'a AtomicUsize>,
}

/// Why a batch stopped (a failed run never stops it).
#[derive(Debug, thiserror::Error)]
pub enum RunnerError<E: std::error::Error + 'static> {
    /// The sink failed; rows already given to it stay written.
    #[error("writing rows failed after {written} runs: {source}")]
    Sink {
        /// Rows accepted before the failure.
        written: u64,
        /// The sink's error.
        #[source]
        source: E,
    },
    /// The sink panicked while writing a chunk.
    #[error("the row writer panicked")]
    WriterPanicked,
}

/// Chunk size in runs: about a quarter second of work for the whole pool, from the models'
/// cost hints for `case` (a study's first point), so that progress moves and the writer
/// overlaps the compute. It depends on the plan alone, never on timing or thread count, so the
/// sink sees the same sequence of chunks on every machine.
pub fn chunk_runs(models: &[&dyn Model], case: &Case) -> u64 {
    let per_point: f64 = models.iter().map(|m| m.cost_hint_s(case).max(1e-9)).sum();
    let points = (0.25 / per_point).clamp(1.0, 32_768.0) as u64;
    points * models.len().max(1) as u64
}

/// Run every point of the plan through every model on the current rayon pool, streaming rows
/// in run_id order to `sink` (a chunk is written while the next is computed, on the same
/// pool). `progress` is called on the calling thread with the number of runs done after each
/// chunk.
pub fn run<P, S>(
    plan: &Plan<'_, P>,
    sink: S,
    progress: &mut dyn FnMut(u64),
) -> Result<(S, Tally), RunnerError<S::Error>>
where
    P: Fn(u64) -> Case + Sync,
    S: RowSink,
{
    let all = 0..plan.n_points * plan.models.len() as u64;
    run_ranges(plan, std::slice::from_ref(&all), sink, progress)
}

/// Run only the runs whose run_id is in `ranges` (increasing, not overlapping, each within
/// the plan's `n_points x n_models` runs), streaming their rows in run_id order to `sink`.
/// `progress` gets the number of runs done in this call.
///
/// Chunks are cut at multiples of [`chunk_runs`] in run_id space (and at the ends of the
/// ranges), so which runs share a chunk depends on the plan and the ranges alone. A chunk may
/// start or end inside a point: that point's case is then computed for each chunk, and only
/// the models whose run_id is in the chunk run.
///
/// # Panics
/// If the ranges are not increasing and disjoint, or reach past the plan's last run.
pub fn run_ranges<P, S>(
    plan: &Plan<'_, P>,
    ranges: &[Range<u64>],
    sink: S,
    progress: &mut dyn FnMut(u64),
) -> Result<(S, Tally), RunnerError<S::Error>>
where
    P: Fn(u64) -> Case + Sync,
    S: RowSink,
{
    let n_models = plan.models.len() as u64;
    let total = plan.n_points * n_models;
    let mut previous_end = 0;
    for r in ranges {
        assert!(
            r.start >= previous_end && r.start <= r.end && r.end <= total,
            "run ranges must be increasing, disjoint and within the {total} runs: {ranges:?}"
        );
        previous_end = r.end;
    }
    let chunk = if plan.n_points == 0 {
        1
    } else {
        chunk_runs(plan.models, &(plan.point)(0)).max(1)
    };
    // Chunk k is written while chunk k + 1 is computed, both on the pool (the writer is a
    // worker's job like any other, so `--threads` counts every core the run keeps busy), and
    // two chunks are in memory at most: memory is bounded by the chunk size, not the study.
    let mut sink = sink;
    let mut written = 0u64;
    let mut tally = Tally::default();
    let mut pending: Option<Vec<Row>> = None;
    let mut failed: Option<RunnerError<S::Error>> = None;
    'ranges: for range in ranges {
        let mut start = range.start;
        while start < range.end {
            if plan.stop.is_some_and(|s| s.load(Ordering::Relaxed) != 0) {
                break 'ranges;
            }
            let end = ((start / chunk + 1) * chunk).min(range.end);
            let previous = pending.take();
            let (rows, wrote) = rayon::join(
                || run_chunk(plan, start..end),
                || write_chunk(&mut sink, previous, &mut written),
            );
            if let Err(e) = wrote {
                failed = Some(e);
                break 'ranges; // the rows computed meanwhile are dropped with the error
            }
            for r in &rows {
                tally.by_status[r.status as usize] += 1;
            }
            tally.runs += rows.len() as u64;
            pending = Some(rows);
            progress(tally.runs);
            start = end;
        }
    }
    if failed.is_none() {
        failed = write_chunk(&mut sink, pending.take(), &mut written).err();
    }
    match failed {
        None => {
            debug_assert!(
                plan.stop.is_some()
                    || tally.runs == ranges.iter().map(|r| r.end - r.start).sum::<u64>()
            );
            debug_assert_eq!(written, tally.runs);
            Ok((sink, tally))
        }
        Some(e) => Err(e),
    }
}

/// Hands `rows` (if any) to the sink and counts them into `written`; the sink's error with
/// the rows written before it, or [`RunnerError::WriterPanicked`] if it panicked.
fn write_chunk<S: RowSink>(
    sink: &mut S,
    rows: Option<Vec<Row>>,
    written: &mut u64,
) -> Result<(), RunnerError<S::Error>> {
    let Some(rows) = rows else { return Ok(()) };
    match catch_unwind(AssertUnwindSafe(|| sink.write_rows(&rows))) {
        Ok(Ok(())) => {
            *written += rows.len() as u64;
            Ok(())
        }
        Ok(Err(source)) => Err(RunnerError::Sink {
            written: *written,
            source,
        }),
        Err(_) => Err(RunnerError::WriterPanicked),
    }
}

/// The rows of the runs `runs` (non-empty, within the plan), in run_id order, computed on the
/// current rayon pool.
///
/// Indexed by run_id, so rayon writes each row straight into its place in the chunk's `Vec`
/// (a row is about a kilobyte: a per-point `Vec` and the joining of the workers' pieces moved
/// every row twice more). A worker keeps the last point's case, so a point's models share one
/// `point(i)` whenever they fall to one worker, as consecutive run_ids mostly do; the case is a
/// pure function of the index, so what is shared changes no number.
fn run_chunk<P>(plan: &Plan<'_, P>, runs: Range<u64>) -> Vec<Row>
where
    P: Fn(u64) -> Case + Sync,
{
    let n_models = plan.models.len() as u64;
    let batch = plan.models.iter().map(|m| m.batch()).max().unwrap_or(1);
    if batch > 1 {
        return batched::run_chunk_batched(plan, runs, batch as u64);
    }
    runs.into_par_iter()
        .map_init(
            || None::<(u64, Case, InputValues)>,
            |last, run_id| {
                let point_id = run_id / n_models;
                let m = (run_id % n_models) as usize;
                let (_, case, inputs) = match last {
                    Some(l) if l.0 == point_id => l,
                    _ => {
                        let case = (plan.point)(point_id);
                        let inputs = InputValues::of(&case);
                        last.insert((point_id, case, inputs))
                    }
                };
                run_one(plan.models[m], case, *inputs, point_id, m as u32, n_models)
            },
        )
        .collect()
}

/// One run of `model` on `case`, guarded: a panic inside the model becomes
/// `RunError::Failed` with its message, and an ok record with a non-finite output is a
/// divergence, not a number.
pub fn run_guarded(model: &dyn Model, case: &Case) -> Result<Record, RunError> {
    let outcome = match catch_unwind(AssertUnwindSafe(|| model.run(case))) {
        Ok(r) => r,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic with no message".into());
            Err(RunError::Failed(format!(
                "model {} panicked: {what}",
                model.name()
            )))
        }
    };
    outcome.and_then(finite)
}

/// An ok record with a non-finite output is a divergence, not a number.
pub(crate) fn finite(rec: Record) -> Result<Record, RunError> {
    match rec.first_non_finite() {
        Some((output, v)) => Err(RunError::Diverged(format!("{output} came out {v}"))),
        None => Ok(rec),
    }
}

/// One run as a row ([`run_guarded`]): the model's error becomes the row's status and
/// message. `inputs` are the point's column values.
pub fn run_one(
    model: &dyn Model,
    case: &Case,
    inputs: InputValues,
    point_id: u64,
    model_index: u32,
    n_models: u64,
) -> Row {
    let started = Instant::now();
    let outcome = run_guarded(model, case);
    let elapsed_s = started.elapsed().as_secs_f64();
    Row {
        elapsed_s,
        ..as_row(
            model,
            case,
            inputs,
            outcome,
            point_id,
            model_index,
            n_models,
        )
    }
}

/// The row of a run's outcome (no elapsed time yet).
pub(crate) fn as_row(
    model: &dyn Model,
    case: &Case,
    inputs: InputValues,
    outcome: Result<Record, RunError>,
    point_id: u64,
    model_index: u32,
    n_models: u64,
) -> Row {
    let (status, message, record) = match outcome {
        Ok(rec) => (Status::Ok, model.validity(case), rec),
        Err(e) => (e.status(), Some(e.to_string()), Record::default()),
    };
    Row {
        run_id: point_id * n_models + model_index as u64,
        point_id,
        model: model_index,
        status,
        message,
        inputs,
        record,
        elapsed_s: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use splash_core::Body;
    use splash_models::Rigid;

    const VK: &dyn Model = &Rigid::VON_KARMAN;
    const WAGNER: &dyn Model = &Rigid::WAGNER;

    struct Panics;
    impl Model for Panics {
        fn name(&self) -> &'static str {
            "panics"
        }
        fn run(&self, case: &Case) -> Result<Record, RunError> {
            if case.velocity_m_s > 5.0 {
                panic!("too fast");
            }
            Ok(Record {
                peak_g: Some(if case.velocity_m_s > 4.0 {
                    f64::NAN
                } else {
                    1.0
                }),
                ..Record::default()
            })
        }
    }
    static PANICS: Panics = Panics;

    #[derive(Default)]
    struct Collect(Vec<Row>);
    impl RowSink for Collect {
        type Error = std::io::Error;
        fn write_rows(&mut self, rows: &[Row]) -> Result<(), Self::Error> {
            self.0.extend_from_slice(rows);
            Ok(())
        }
    }

    /// A sink that takes `ok_chunks` chunks, then fails (or panics) on the next.
    struct Fails {
        ok_chunks: usize,
        panics: bool,
    }
    impl RowSink for Fails {
        type Error = std::io::Error;
        fn write_rows(&mut self, _: &[Row]) -> Result<(), Self::Error> {
            if self.ok_chunks == 0 {
                assert!(!self.panics, "the sink panics");
                return Err(std::io::Error::other("disk full"));
            }
            self.ok_chunks -= 1;
            Ok(())
        }
    }

    /// A sink that fails stops the run with its error and the rows it took; one that panics
    /// stops it as `WriterPanicked`; neither takes the process down.
    #[test]
    fn a_failing_or_panicking_sink_stops_the_run_with_its_error() {
        let models = [VK];
        let n_points = 3 * chunk_runs(&models, &point(0)) + 5;
        let plan = Plan {
            models: &models,
            n_points,
            point,
            stop: None,
        };
        let sink = Fails {
            ok_chunks: 2,
            panics: false,
        };
        match run(&plan, sink, &mut |_| {}) {
            Err(RunnerError::Sink { written, source }) => {
                assert_eq!(written, 2 * chunk_runs(&models, &point(0)));
                assert_eq!(source.to_string(), "disk full");
            }
            other => panic!("expected the sink's error, got {:?}", other.map(|r| r.1)),
        }
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let sink = Fails {
            ok_chunks: 1,
            panics: true,
        };
        let out = run(&plan, sink, &mut |_| {});
        std::panic::set_hook(prev);
        assert!(matches!(out, Err(RunnerError::WriterPanicked)));
    }

    fn point(i: u64) -> Case {
        let mut c = Case::new(Body::Sphere { radius_m: 0.6 }, 1.0 + i as f64 * 0.01);
        c.mass_kg = Some(if i.is_multiple_of(97) { -1.0 } else { 13.6 });
        c
    }

    #[test]
    fn a_panic_or_bad_input_is_a_row_and_the_batch_goes_on() {
        let models = [&PANICS as &dyn Model, VK];
        let plan = Plan {
            models: &models,
            n_points: 600,
            point,
            stop: None,
        };
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let (sink, tally) = run(&plan, Collect::default(), &mut |_| {}).unwrap();
        std::panic::set_hook(prev);
        assert_eq!(tally.runs, 1200);
        let rows = sink.0;
        assert!(rows.iter().enumerate().all(|(i, r)| r.run_id == i as u64));
        let row = |p: u64, m: u64| &rows[(p * 2 + m) as usize];
        assert_eq!(row(450, 0).status, Status::Failed);
        assert!(row(450, 0).message.as_deref().unwrap().contains("too fast"));
        assert_eq!(
            row(350, 0).status,
            Status::Diverged,
            "NaN output is a divergence"
        );
        assert_eq!(row(97, 1).status, Status::Invalid);
        assert!(row(97, 1).message.as_deref().unwrap().contains("mass"));
        assert_eq!(row(1, 1).status, Status::Ok);
        assert_eq!(tally.by_status.iter().sum::<u64>(), 1200);
    }

    /// Any increasing set of ranges gives exactly those rows of the whole run, whether a
    /// range starts or ends inside a point (a part boundary) or inside a chunk.
    #[test]
    fn ranges_give_exactly_the_rows_of_the_whole_run() {
        let models = [VK, WAGNER, VK];
        let plan = Plan {
            models: &models,
            n_points: 40_000,
            point,
            stop: None,
        };
        let key = |rows: Vec<Row>| {
            rows.into_iter()
                .map(|r| (r.run_id, r.point_id, r.model, r.status, r.record))
                .collect::<Vec<_>>()
        };
        let whole = key(run(&plan, Collect::default(), &mut |_| {}).unwrap().0.0);
        assert_eq!(whole.len(), 120_000);
        let chunk = chunk_runs(&models, &(plan.point)(0));
        assert!(
            chunk + 1 < 119_998,
            "the ranges below cross a chunk boundary"
        );
        let ranges = [
            0..1,
            5..7,
            100..chunk - 1,
            chunk - 1..chunk + 1,
            119_998..120_000,
        ];
        let (sink, tally) = run_ranges(&plan, &ranges, Collect::default(), &mut |_| {}).unwrap();
        let expected: Vec<_> = ranges
            .iter()
            .flat_map(|r| whole[r.start as usize..r.end as usize].to_vec())
            .collect();
        assert_eq!(tally.runs, expected.len() as u64);
        assert_eq!(key(sink.0), expected);
        let (sink, _) = run_ranges(&plan, &[], Collect::default(), &mut |_| {}).unwrap();
        assert!(sink.0.is_empty());
    }

    #[test]
    #[should_panic(expected = "increasing")]
    fn overlapping_ranges_are_a_bug() {
        let models = [VK];
        let plan = Plan {
            models: &models,
            n_points: 10,
            point,
            stop: None,
        };
        let _ = run_ranges(&plan, &[0..5, 4..6], Collect::default(), &mut |_| {});
    }

    #[test]
    fn rows_are_identical_for_any_thread_count() {
        let models = [VK, WAGNER];
        let plan = Plan {
            models: &models,
            n_points: 3000,
            point,
            stop: None,
        };
        let go = |threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let rows = pool.install(|| run(&plan, Collect::default(), &mut |_| {}).unwrap().0.0);
            rows.into_iter()
                .map(|r| (r.run_id, r.status, r.message, r.record))
                .collect::<Vec<_>>()
        };
        assert_eq!(go(1), go(2));
        assert_eq!(go(1), go(3));
    }

    /// `Panics` that takes its cases in batches of 7 (and panics for the whole batch where
    /// one case would).
    struct Batches;
    impl Model for Batches {
        fn name(&self) -> &'static str {
            "batches"
        }
        fn run(&self, case: &Case) -> Result<Record, RunError> {
            PANICS.run(case)
        }
        fn run_batch(&self, cases: &[Case]) -> Vec<Result<Record, RunError>> {
            cases.iter().map(|c| PANICS.run(c)).collect()
        }
        fn batch(&self) -> usize {
            7
        }
    }
    static BATCHES: Batches = Batches;

    /// A model that batches gives the rows the per-run path gives (the panicking case alone
    /// failed), beside models that do not, over ranges that start and end inside points.
    #[test]
    fn batched_rows_are_the_per_run_rows() {
        let key = |rows: Vec<Row>| {
            rows.into_iter()
                .map(|r| (r.run_id, r.point_id, r.model, r.status, r.message, r.record))
                .collect::<Vec<_>>()
        };
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let go = |models: &[&dyn Model], ranges: &[Range<u64>]| {
            let plan = Plan {
                models,
                n_points: 500,
                point,
                stop: None,
            };
            key(run_ranges(&plan, ranges, Collect::default(), &mut |_| {})
                .unwrap()
                .0
                .0)
        };
        let ranges = [0..1, 4..200, 301..302, 640..1500];
        let batched = go(&[VK, &BATCHES, WAGNER], &ranges);
        let alone = go(&[VK, &PANICS, WAGNER], &ranges);
        std::panic::set_hook(prev);
        assert_eq!(batched.len(), 1 + 196 + 1 + 860);
        let names = |rows: &Vec<_>| {
            rows.iter()
                .map(|r: &(u64, u64, u32, Status, Option<String>, Record)| {
                    r.4.clone().map(|m| m.replace("batches", "panics"))
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(names(&batched), names(&alone));
        let strip = |rows: Vec<(u64, u64, u32, Status, Option<String>, Record)>| {
            rows.into_iter()
                .map(|r| (r.0, r.1, r.2, r.3, r.5))
                .collect::<Vec<_>>()
        };
        assert_eq!(strip(batched), strip(alone));
    }
}
