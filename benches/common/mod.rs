//! What the model benches share: the cases they time, and how a model is timed on them.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Throughput};
use splash_models::{Body, Case, Model};
use std::hint::black_box;

/// `n` runs of `body`: contact velocities spread over 1.5-9.5 m/s and masses over 5-45 kg
/// (in a scrambled order, so that neighbouring runs differ in both).
#[allow(dead_code)] // each bench binary compiles this module and uses what it needs
pub fn cases(body: Body, n: usize) -> Vec<Case> {
    (0..n)
        .map(|i| {
            let f = i as f64 / n as f64;
            let mut c = Case::new(body.clone(), 1.5 + 8.0 * f);
            c.mass_kg = Some(5.0 + 40.0 * ((i * 7919) % n) as f64 / n as f64);
            c
        })
        .collect()
}

/// Time `model` on every case of `cases` as the bench `name` of `g`, in runs per second.
#[allow(dead_code)] // each bench binary compiles this module and uses what it needs
pub fn time_runs(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    model: &dyn Model,
    cases: &[Case],
) {
    time_pass(g, name.to_owned(), cases, |cases| {
        for case in cases {
            black_box(model.run(black_box(case)).ok());
        }
    });
}

/// As [`time_runs`], with the cases handed to `run_batch` in batches of the model's size, as
/// the runner hands them (named `name`-batched).
#[allow(dead_code)] // each bench binary compiles this module and uses what it needs
pub fn time_batches(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    model: &dyn Model,
    cases: &[Case],
) {
    time_pass(g, format!("{name}-batched"), cases, |cases| {
        for batch in cases.chunks(model.batch().max(1)) {
            black_box(model.run_batch(black_box(batch)));
        }
    });
}

/// One pass of `pass` over `cases` as the bench `id`, in cases per second.
#[allow(dead_code)]
fn time_pass(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: String,
    cases: &[Case],
    pass: impl Fn(&[Case]),
) {
    g.throughput(Throughput::Elements(cases.len() as u64));
    g.bench_with_input(BenchmarkId::from_parameter(id), cases, |b, cases| {
        b.iter(|| pass(cases))
    });
}
