//! Cost and accuracy of `shell-2dof` against its tolerance, over the benchmark's cases
//! (Bingman's drop-test shells): mean steps and evaluations per run, and the largest relative
//! error of peak_g and f_coupled_hz against a run at rtol 1e-13. Used to choose the default
//! `ode_rtol` (SPEC: both converged to 1e-6 relative) and to see where a run's work goes.
//!
//! `cargo run --release -p splash-models --example shell_cost [rtol ...]`

use splash_models::shell::cases::drop_test_shells;
use splash_models::shell::{Formulation, ShellProblem};
use splash_models::{Case, Model, Shell, ShellOptions, SolverSettings};

fn main() {
    if std::env::args().nth(1).as_deref() == Some("--time") {
        // Best of 7 passes over the cases at the default tolerance, one thread: one run at a
        // time, then batches of the model's size (in SIMD lanes).
        let cases = drop_test_shells(240);
        let model = Shell::CENTRE_OF_GRAVITY;
        let time = |batched: bool| {
            let mut best = f64::INFINITY;
            for _ in 0..7 {
                let t = std::time::Instant::now();
                for _ in 0..20 {
                    if batched {
                        for b in cases.chunks(model.batch()) {
                            std::hint::black_box(model.run_batch(std::hint::black_box(b)));
                        }
                    } else {
                        for c in &cases {
                            std::hint::black_box(model.run(std::hint::black_box(c)).ok());
                        }
                    }
                }
                best = best.min(t.elapsed().as_secs_f64());
            }
            20.0 * cases.len() as f64 / best / 1e3
        };
        let only = std::env::args().nth(2);
        if only.as_deref() != Some("batched") {
            println!("shell-2dof: {:.1} k runs/s one by one", time(false));
        }
        if only.as_deref() != Some("alone") {
            println!("shell-2dof: {:.1} k runs/s batched", time(true));
        }
        return;
    }
    let rtols: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("rtol"))
        .collect();
    let rtols = if rtols.is_empty() {
        vec![1e-6, 3e-7, 1e-7, 3e-8, 1e-8]
    } else {
        rtols
    };
    for formulation in [Formulation::CentreOfGravity, Formulation::LowerSurface] {
        let solve = |c: &Case, rtol: f64| {
            let solver = SolverSettings {
                ode_rtol: rtol,
                ..SolverSettings::DEFAULT
            };
            ShellProblem::new(c, formulation, &solver, &ShellOptions::DEFAULT)
                .unwrap()
                .solve()
                .unwrap()
        };
        let cases = drop_test_shells(240);
        let reference: Vec<_> = cases.iter().map(|c| solve(c, 1e-13).record).collect();
        println!("{formulation:?}");
        println!("  rtol     steps  rejected  rhs   events  err peak_g  err f_coupled  err f_late");
        for &rtol in &rtols {
            let (mut acc, mut rej, mut rhs, mut ev) = (0u64, 0u64, 0u64, 0u64);
            let (mut e_peak, mut e_f, mut e_late) = (0f64, 0f64, 0f64);
            for (c, r) in cases.iter().zip(&reference) {
                let s = solve(c, rtol);
                acc += s.stats.accepted as u64;
                rej += s.stats.rejected as u64;
                rhs += s.stats.rhs_evals as u64;
                ev += s.event_evals as u64;
                let rel = |a: Option<f64>, b: Option<f64>| match (a, b) {
                    (Some(a), Some(b)) => ((a - b) / b).abs(),
                    (None, None) => 0.0,
                    _ => f64::INFINITY,
                };
                e_peak = e_peak.max(rel(s.record.peak_g, r.peak_g));
                e_f = e_f.max(rel(s.record.f_coupled_hz, r.f_coupled_hz));
                e_late = e_late.max(rel(s.record.f_late_hz, r.f_late_hz));
            }
            let n = cases.len() as f64;
            println!(
                "  {rtol:7.0e}  {:5.1}  {:8.1}  {:5.0}  {:5.0}  {e_peak:10.2e}  {e_f:12.2e}  {e_late:10.2e}",
                acc as f64 / n,
                rej as f64 / n,
                rhs as f64 / n,
                ev as f64 / n
            );
        }
    }
}
