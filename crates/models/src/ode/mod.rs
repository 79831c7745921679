//! Explicit Runge-Kutta integration of the small ODE systems of the flexible-shell models:
//! Dormand & Prince's 8(5,3) pair (Hairer's DOP853) with error control and its seventh-order
//! dense output, and the classic fixed-step fourth-order step that Bingman's 1967 program used
//! (kept to replicate it).
//!
//! Why DOP853 rather than a 5(4) pair: the shell's solution is an oscillation of 4 to 12 cycles
//! in the window, whose late peaks carry the phase error of all the cycles before. To converge
//! them to 1e-6, DOPRI5 needed about 1,600 evaluations per run (48 steps a cycle), DOP853 about
//! 900 (9 steps a cycle, 16 evaluations a step with the dense output): measured on the thesis
//! case, the cost of a run is its evaluation count.
//!
//! Written here rather than pulled in: the maintained Rust crates (ode_solvers, russell_ode,
//! differential-equations) bring nalgebra or their own vector types, store the solution in
//! vectors, and would add dependencies to a crate that has only thiserror. A 4-state system
//! needs none of that: the state is a `[f64; N]` on the stack, each accepted step is handed to
//! the caller as a `Dense` interpolant (where the caller locates peaks and zero crossings), and
//! nothing is allocated per step.

use std::ops::ControlFlow;

mod dense;
mod lanes;
mod real;
mod stages;
mod tableau;

use stages::{Stages, eighth_root, stages, trial};

pub use dense::{Dense, Step};
pub use lanes::{Lanes, dop853_lanes};
pub use real::{F64x4, Real};

/// Why an integration stopped short of its end.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// The right-hand side returned a non-finite value (or the solution blew up) at `t`.
    #[error("non-finite state or derivative at t = {t:e}")]
    NonFinite {
        /// Where.
        t: f64,
    },
    /// The step size fell below the roundoff of t: the error test cannot be met there.
    #[error("step size collapsed to {h:e} at t = {t:e}")]
    StepSizeTooSmall {
        /// Where.
        t: f64,
        /// The step that was rejected.
        h: f64,
    },
    /// More than `max_steps` steps (accepted and rejected) were needed.
    #[error("more than {max_steps} steps needed, stopped at t = {t:e}")]
    TooManySteps {
        /// Where.
        t: f64,
        /// The limit.
        max_steps: u32,
    },
}

/// Error control of the adaptive integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance<const N: usize> {
    /// Relative tolerance. The local error of component i must stay below
    /// `atol[i] + rtol * m_i`, where m_i is the largest |y_i| the solution has had so far
    /// (this step's ends included): an error relative to the component's size, which stays
    /// meaningful where a component crosses zero (a deflection oscillating about zero).
    pub rtol: f64,
    /// Absolute floor of the error per component, in its unit; it only matters while a
    /// component has been no larger than `atol / rtol` (the first instants of a start from rest).
    pub atol: [f64; N],
    /// Largest step. Default: the whole interval.
    pub h_max: f64,
    /// Most steps (accepted plus rejected) before `TooManySteps`.
    pub max_steps: u32,
}

impl<const N: usize> Tolerance<N> {
    /// A tolerance with `rtol`, an absolute floor `atol` (same for every component), no step
    /// limit but the interval, and at most 100,000 steps.
    pub fn new(rtol: f64, atol: [f64; N]) -> Self {
        Tolerance {
            rtol,
            atol,
            h_max: f64::INFINITY,
            max_steps: 100_000,
        }
    }
}

/// How hard an integration worked: snapshot these in tests so a regression in effort shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected steps.
    pub rejected: u32,
    /// Right-hand-side evaluations.
    pub rhs_evals: u32,
}

/// A right-hand side f(t, y), for the stages: a closure, or a type whose evaluation must be
/// inlined into them (`#[inline(always)]` on its `eval`; a closure's call is inlined only where
/// the optimiser finds it small, and the lanes' is not).
pub(crate) trait Rhs<R, const N: usize> {
    fn eval(&self, t: R, y: &[R; N]) -> [R; N];
}

impl<R, const N: usize, F: Fn(R, &[R; N]) -> [R; N]> Rhs<R, N> for F {
    #[inline(always)]
    fn eval(&self, t: R, y: &[R; N]) -> [R; N] {
        self(t, y)
    }
}

/// y + h * sum(a_j k_j), component-wise: term by term, so that each is one vector operation.
#[inline(always)]
fn axpy<R: Real, const N: usize, const M: usize>(
    y: &[R; N],
    h: R,
    terms: [(f64, &[R; N]); M],
) -> [R; N] {
    let mut out = *y;
    for (a, k) in terms {
        let ha = h * a;
        for i in 0..N {
            out[i] += ha * k[i];
        }
    }
    out
}

fn finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

// Hairer's step-size control: safety factor, and the most a step may shrink or grow.
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.333;
const FAC_MAX: f64 = 6.0;

/// Integrate y' = f(t, y) from (t0, y0) to t_end with DOP853: Hairer's error estimate (the
/// fifth-order estimate damped by the third-order one) and step control (safety 0.9, the step
/// may shrink to 1/3 or grow sixfold, no growth right after a rejection). Every accepted step
/// is passed to `on_step` as a `Step` (whose dense output its `dense` builds on request) with
/// its end state; `ControlFlow::Break` stops the integration there (not an error). The last
/// step ends exactly at t_end. `h0` is the first trial step; the controller corrects a poor
/// guess within a few rejections. An accepted step costs 12 evaluations of f (12 stages, the
/// last reused as the next step's first; its dense output 3 more, counted by the caller), a
/// rejected one 11. [`dop853_lanes`] takes the same steps for four problems at once.
///
/// ```
/// use splash_models::ode::{dop853, Tolerance};
/// use std::ops::ControlFlow;
/// // y'' = -y from (1, 0): cos t.
/// let mut end = [0.0; 2];
/// let stats = dop853(|_, y: &[f64; 2]| [y[1], -y[0]], 0.0, [1.0, 0.0], 1.0, 1e-3,
///     &Tolerance::new(1e-10, [1e-12; 2]), |_, y| { end = *y; ControlFlow::Continue(()) })
///     .unwrap();
/// assert!((end[0] - 1f64.cos()).abs() < 1e-9);
/// assert_eq!(stats.rhs_evals, 1 + 12 * stats.accepted + 11 * stats.rejected);
/// ```
pub fn dop853<const N: usize>(
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    h0: f64,
    tol: &Tolerance<N>,
    mut on_step: impl FnMut(&Step<N>, &[f64; N]) -> ControlFlow<()>,
) -> Result<Stats, OdeError> {
    let k1 = f(t0, &y0);
    let mut p = Progress::new(t0, y0, k1, t_end, h0, tol)?;
    while let Some((h, t1)) = p.plan()? {
        let k = stages(&f, p.t, &p.y, h, t1, &p.k1);
        let (y1, err) = trial(&p.y, h, &p.k1, &k, &p.peak, tol.rtol, &tol.atol);
        let Some(fac11) = p.judge(&k.k12, &y1, err, eighth_root(err)) else {
            continue;
        };
        let k13 = f(t1, &y1);
        let Some(step) = p.accept(h, t1, y1, &k, k13, fac11) else {
            continue;
        };
        if on_step(&step, &p.y).is_break() {
            break;
        }
    }
    Ok(p.stats)
}

/// One integration between its steps: where it is, its controller and its effort. The scalar
/// loop and each lane of [`dop853_lanes`] carry one, and take every decision through it, so
/// that a lane steps exactly as the scalar loop would.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Progress<const N: usize> {
    pub(crate) t: f64,
    pub(crate) y: [f64; N],
    /// f(t, y): the first stage of the next step.
    pub(crate) k1: [f64; N],
    /// The largest |y_i| so far.
    pub(crate) peak: [f64; N],
    t_end: f64,
    span: f64,
    ctl: Controller,
    pub(crate) stats: Stats,
    h_max: f64,
    max_steps: u32,
}

impl<const N: usize> Progress<N> {
    /// At (t0, y0) with k1 = f(t0, y0) (one evaluation, counted here), to integrate to t_end
    /// from a first trial step h0.
    pub(crate) fn new(
        t0: f64,
        y0: [f64; N],
        k1: [f64; N],
        t_end: f64,
        h0: f64,
        tol: &Tolerance<N>,
    ) -> Result<Progress<N>, OdeError> {
        if !finite(&k1) || !finite(&y0) {
            return Err(OdeError::NonFinite { t: t0 });
        }
        let span = t_end - t0;
        Ok(Progress {
            t: t0,
            y: y0,
            k1,
            peak: y0.map(f64::abs),
            t_end,
            span,
            ctl: Controller {
                h: h0.min(tol.h_max).min(span),
                last_rejected: false,
                non_finite: false,
            },
            stats: Stats {
                rhs_evals: 1,
                ..Stats::default()
            },
            h_max: tol.h_max,
            max_steps: tol.max_steps,
        })
    }

    /// The next trial step (h, t1), the last one ending on t_end exactly; `None` at t_end.
    #[inline(always)]
    pub(crate) fn plan(&mut self) -> Result<Option<(f64, f64)>, OdeError> {
        let t = self.t;
        if t >= self.t_end {
            return Ok(None);
        }
        if self.stats.accepted + self.stats.rejected >= self.max_steps {
            return Err(OdeError::TooManySteps {
                t,
                max_steps: self.max_steps,
            });
        }
        let last = t + 1.01 * self.ctl.h >= self.t_end;
        if last {
            self.ctl.h = self.t_end - t;
        }
        let h = self.ctl.h;
        if h <= 8.0 * f64::EPSILON * t.abs().max(self.span) {
            return Err(if self.ctl.non_finite {
                OdeError::NonFinite { t }
            } else {
                OdeError::StepSizeTooSmall { t, h }
            });
        }
        Ok(Some((h, if last { self.t_end } else { t + h })))
    }

    /// The error test of a trial step (eleven evaluations, counted here), given its error
    /// and [`eighth_root`] of it: that root where it passes, `None` where the step is
    /// rejected (and shrunk).
    #[inline(always)]
    pub(crate) fn judge(
        &mut self,
        k12: &[f64; N],
        y1: &[f64; N],
        err: f64,
        fac11: f64,
    ) -> Option<f64> {
        self.stats.rhs_evals += 11;
        let ok = finite(k12) && finite(y1);
        if !ok || !err.is_finite() {
            self.ctl.reject_non_finite(&mut self.stats);
            return None;
        }
        if err > 1.0 {
            self.ctl.reject(fac11, &mut self.stats);
            return None;
        }
        Some(fac11)
    }

    /// Take a step that passed its error test, given f at its end (one evaluation, counted
    /// here): the accepted step, or `None` where that evaluation was not finite (rejected).
    #[inline(always)]
    pub(crate) fn accept(
        &mut self,
        h: f64,
        t1: f64,
        y1: [f64; N],
        k: &Stages<f64, N>,
        k13: [f64; N],
        fac11: f64,
    ) -> Option<Step<N>> {
        self.stats.rhs_evals += 1;
        if !finite(&k13) {
            self.ctl.reject_non_finite(&mut self.stats);
            return None;
        }
        for (p, y) in self.peak.iter_mut().zip(&y1) {
            *p = p.max(y.abs());
        }
        let fac = self.ctl.accepted_divisor(fac11);
        self.stats.accepted += 1;
        let step = Step {
            t0: self.t,
            h,
            y0: self.y,
            y1,
            k: [self.k1, k.k6, k.k7, k.k8, k.k9, k.k10, k.k11, k.k12, k13],
        };
        self.t = t1;
        self.y = y1;
        self.k1 = k13;
        self.ctl.last_rejected = false;
        self.ctl.h = (h / fac).min(self.h_max);
        Some(step)
    }
}

/// The step size between steps, and why the last trial failed.
#[derive(Clone, Copy, Debug)]
struct Controller {
    h: f64,
    last_rejected: bool,
    /// The last rejection was for a non-finite value: a step that then collapses reports that
    /// rather than a step size too small.
    non_finite: bool,
}

impl Controller {
    /// A non-finite stage or state: retry at a third of the step.
    #[inline(always)]
    fn reject_non_finite(&mut self, stats: &mut Stats) {
        stats.rejected += 1;
        self.h *= FAC_MIN;
        self.last_rejected = true;
        self.non_finite = true;
    }

    /// An error test failed by err = fac11^8: shrink by at most FAC_MIN.
    #[inline(always)]
    fn reject(&mut self, fac11: f64, stats: &mut Stats) {
        stats.rejected += 1;
        self.h /= (fac11 / SAFE).min(1.0 / FAC_MIN);
        self.last_rejected = true;
        self.non_finite = false;
    }

    /// What the next step's size divides the accepted one by: at most FAC_MAX growth, and none
    /// right after a rejection.
    #[inline(always)]
    fn accepted_divisor(&self, fac11: f64) -> f64 {
        let mut fac = (fac11 / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
        if self.last_rejected {
            fac = fac.max(1.0);
        }
        fac
    }
}

/// One classic fourth-order Runge-Kutta step (the "standard" Runge-Kutta of the AFIT aid
/// program) from (t, y) with step h, given the first stage k1 = f(t, y): the caller supplies it
/// so that a start can be special-cased as the 1967 program's was. Three evaluations of f.
pub fn rk4_step<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
    k1: &[f64; N],
) -> [f64; N] {
    let k2 = f(t + 0.5 * h, &axpy(y, h, [(0.5, k1)]));
    let k3 = f(t + 0.5 * h, &axpy(y, h, [(0.5, &k2)]));
    let k4 = f(t + h, &axpy(y, h, [(1.0, &k3)]));
    axpy(
        y,
        h,
        [
            (1.0 / 6.0, k1),
            (1.0 / 3.0, &k2),
            (1.0 / 3.0, &k3),
            (1.0 / 6.0, &k4),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator(_: f64, y: &[f64; 2]) -> [f64; 2] {
        [y[1], -y[0]]
    }

    /// Integrate cos/sin to t_end and return (end state, stats, every dense step).
    fn run(rtol: f64, t_end: f64) -> ([f64; 2], Stats, Vec<Dense<2>>) {
        let mut steps = vec![];
        let mut end = [0.0; 2];
        let stats = dop853(
            oscillator,
            0.0,
            [1.0, 0.0],
            t_end,
            0.01,
            &Tolerance::new(rtol, [0.0; 2]),
            |d, y| {
                assert_eq!(d.y1(), *y);
                steps.push(d.dense(oscillator));
                end = *y;
                ControlFlow::Continue(())
            },
        )
        .unwrap();
        (end, stats, steps)
    }

    #[test]
    fn global_error_follows_the_tolerance() {
        // Ten periods: the global error is within a small multiple of rtol and falls with it.
        let t_end = 20.0 * std::f64::consts::PI;
        let mut last_err = f64::INFINITY;
        for rtol in [1e-6, 1e-8, 1e-10, 1e-12] {
            let (y, stats, steps) = run(rtol, t_end);
            let err = (y[0] - t_end.cos()).abs().max((y[1] + t_end.sin()).abs());
            assert!(err < 100.0 * rtol, "rtol {rtol}: error {err}");
            assert!(err < last_err);
            last_err = err;
            assert_eq!(steps.last().unwrap().t1(), t_end, "ends exactly at t_end");
            assert_eq!(
                stats.rhs_evals,
                1 + 12 * stats.accepted + 11 * stats.rejected
            );
        }
    }

    #[test]
    fn step_count_scales_as_the_eighth_root_of_the_tolerance() {
        let t_end = 20.0 * std::f64::consts::PI;
        let (_, a, _) = run(1e-5, t_end);
        let (_, b, _) = run(1e-13, t_end);
        // 10^(8/8) = 10 times as many steps for 10^8 times the accuracy, give or take.
        let ratio = b.accepted as f64 / a.accepted as f64;
        assert!((6.0..14.0).contains(&ratio), "{a:?} {b:?}");
    }

    #[test]
    fn dense_output_is_as_accurate_as_the_steps() {
        let (_, _, steps) = run(1e-10, 10.0);
        let mut worst = 0.0f64;
        for d in &steps {
            for s in [0.1, 0.37, 0.5, 0.81] {
                let t = d.t0() + s * (d.t1() - d.t0());
                let y = d.at(t);
                worst = worst
                    .max((y[0] - t.cos()).abs())
                    .max((y[1] + t.sin()).abs());
            }
            assert_eq!(d.at(d.t0()), d.y0());
            let t = 0.3 * d.t0() + 0.7 * d.t1();
            assert_eq!(d.component(1, t), d.at(t)[1]);
        }
        assert!(worst < 1e-9, "interpolation error {worst}");
    }

    #[test]
    fn break_stops_early_and_nan_is_an_error() {
        let mut n = 0;
        let stats = dop853(
            oscillator,
            0.0,
            [1.0, 0.0],
            100.0,
            0.1,
            &Tolerance::new(1e-8, [0.0; 2]),
            |_, _| {
                n += 1;
                if n == 3 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            },
        )
        .unwrap();
        assert_eq!(stats.accepted, 3);
        let e = dop853(
            |t, _: &[f64; 1]| [if t > 0.5 { f64::NAN } else { 1.0 }],
            0.0,
            [0.0],
            1.0,
            0.1,
            &Tolerance::new(1e-8, [1e-8]),
            |_, _| ControlFlow::Continue(()),
        );
        assert!(
            matches!(e, Err(OdeError::NonFinite { t }) if (t - 0.5).abs() < 1e-9),
            "{e:?}"
        );
    }

    #[test]
    fn rk4_is_fourth_order() {
        // y' = y over [0, 1]: halving h cuts the error about 16 times.
        let err = |n: u32| {
            let h = 1.0 / n as f64;
            let mut y = [1.0];
            for i in 0..n {
                let t = i as f64 * h;
                y = rk4_step(|_, y: &[f64; 1]| *y, t, &y, h, &y.clone());
            }
            (y[0] - 1f64.exp()).abs()
        };
        let ratio = err(20) / err(40);
        assert!((15.0..17.0).contains(&ratio), "{ratio}");
    }
}
