//! The batched shell runs against the scalar ones: every output of every lane bit-identical,
//! whatever the batch's composition.

use crate::shell::cases::drop_test_shells;
use crate::{Case, Model, Record, Shell, ShellOptions, ShellStiffness, SolverSettings};

/// Bit patterns of every output of a record (`None` apart from any number).
fn bits(r: &Result<Record, crate::RunError>) -> String {
    match r {
        Ok(rec) => format!("{:?}", rec.values().map(|v| v.map(f64::to_bits))),
        Err(e) => format!("{e}"),
    }
}

/// A small xorshift, so that the test's compositions are fixed and need no dependency.
fn shuffled(n: usize, mut seed: u64) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        idx.swap(i, (seed % (i as u64 + 1)) as usize);
    }
    idx
}

fn check(model: &Shell, cases: &[Case]) {
    let alone: Vec<String> = cases.iter().map(|c| bits(&model.run(c))).collect();
    for (seed, size) in [
        (1u64, 1usize),
        (2, 3),
        (3, 4),
        (4, 7),
        (5, 32),
        (6, cases.len()),
    ] {
        let order = shuffled(cases.len(), seed);
        for batch in order.chunks(size) {
            let picked: Vec<Case> = batch.iter().map(|&i| cases[i].clone()).collect();
            let got = model.run_batch(&picked);
            assert_eq!(got.len(), picked.len());
            for (&i, r) in batch.iter().zip(&got) {
                assert_eq!(
                    bits(r),
                    alone[i],
                    "case {i} in a batch of {size} (seed {seed})"
                );
            }
        }
    }
}

/// Bingman's drop-test shells under both formulations, and with a failing case and a
/// damped one mixed in.
#[test]
fn batched_runs_are_the_scalar_runs_bit_for_bit() {
    let mut cases = drop_test_shells(60);
    cases[7].gauge_m = None; // invalid: no gauge
    cases[11].damping_ratio = 0.05;
    cases[23].damping_ratio = 0.2;
    for model in [Shell::CENTRE_OF_GRAVITY, Shell::LOWER_SURFACE] {
        check(&model, &cases);
    }
}

/// The other spring laws, a shell mass, and a window short enough that some peaks are
/// unpassed (those cases go on to the later windows alone).
#[test]
fn every_law_and_window_batches_bit_for_bit() {
    let cases = drop_test_shells(24);
    for stiffness in [ShellStiffness::MaxConcentrated, ShellStiffness::Kelvin] {
        let options = ShellOptions {
            stiffness,
            ..ShellOptions::DEFAULT
        };
        check(
            &Shell::new(
                crate::Formulation::CentreOfGravity,
                SolverSettings::DEFAULT,
                options,
            ),
            &cases,
        );
    }
    let validated = ShellOptions::preset("validated").expect("a preset");
    check(
        &Shell::new(
            crate::Formulation::LowerSurface,
            SolverSettings::DEFAULT,
            validated,
        ),
        &cases,
    );
    let short = SolverSettings {
        t_end_s: 2e-3,
        ..SolverSettings::DEFAULT
    };
    check(
        &Shell::new(
            crate::Formulation::CentreOfGravity,
            short,
            ShellOptions::DEFAULT,
        ),
        &cases,
    );
}
