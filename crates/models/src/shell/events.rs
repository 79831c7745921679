//! Locating the outputs on the dense output: peaks (Brent's maximiser) and zero crossings of
//! the oscillatory acceleration (Brent's root finder), as the steps arrive or on a kept `Trace`.

use crate::numeric;
use crate::ode::{Dense, Step};
use crate::settings::PEAK_PASSED_FRACTION;
use crate::{G0, Record};

use super::rhs::Hot;
use super::{Formulation, ShellPoint, ShellProblem, ShellSolution};

/// The first five and the last five zero crossings of the oscillatory acceleration.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Zeros {
    first: [f64; 5],
    last: [f64; 5],
    n: usize,
}

impl Zeros {
    pub(super) fn push(&mut self, t: f64) {
        if self.n < 5 {
            self.first[self.n] = t;
        }
        self.last[self.n % 5] = t;
        self.n += 1;
    }

    /// 2 / (t_z4 - t_z0): two full cycles over the first five crossings (SPEC).
    pub(super) fn first_frequency(&self) -> Option<f64> {
        (self.n >= 5).then(|| 2.0 / (self.first[4] - self.first[0]))
    }

    /// The same over the last five crossings of the window.
    pub(super) fn last_frequency(&self) -> Option<f64> {
        (self.n >= 5).then(|| {
            let newest = self.last[(self.n - 1) % 5];
            let oldest = self.last[self.n % 5];
            2.0 / (newest - oldest)
        })
    }
}

/// The factor on the oscillation's sampled amplitude (7 to 10 samples a cycle read a
/// sinusoid's amplitude up to 10 % low) when bounding what a later time could reach.
const AMPLITUDE_MARGIN: f64 = 1.25;

/// Which output an event follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Quantity {
    Accel,
    Pressure,
    Deflection,
    ShellAccel,
    /// The oscillatory part of the acceleration, flexible minus rigid (SPEC `f_coupled_hz`).
    Oscillation,
}

/// A located maximum: where (in s), its value, and the state there.
#[derive(Clone, Copy, Debug)]
struct Located {
    s: f64,
    value: f64,
    x: [f64; 4],
}

/// Maxima of one output along the integration: the last two samples (s, value) bracket a local
/// maximum when the next one falls; the first local one and the largest are kept.
#[derive(Clone, Copy, Debug)]
struct Maxima {
    quantity: Quantity,
    samples: [(f64, f64); 2],
    n: usize,
    first: Option<Located>,
    best: Option<Located>,
}

impl Maxima {
    fn new(quantity: Quantity) -> Maxima {
        Maxima {
            quantity,
            samples: [(0.0, 0.0); 2],
            n: 0,
            first: None,
            best: None,
        }
    }

    fn offer(&mut self, at: Located, local: bool) {
        if local && self.first.is_none() {
            self.first = Some(at);
        }
        if self.best.is_none_or(|b| at.value > b.value) {
            self.best = Some(at);
        }
    }
}

/// A step and, once something has asked for it, its dense output (three more evaluations of
/// the right-hand side, so built only for the steps that bracket an event).
#[derive(Clone, Copy, Debug)]
struct LazyDense {
    step: Step<4>,
    dense: Option<Dense<4>>,
}

impl LazyDense {
    fn new(step: Step<4>) -> LazyDense {
        LazyDense { step, dense: None }
    }

    fn get(&mut self, hot: &Hot, evals: &mut u32) -> &Dense<4> {
        self.dense.get_or_insert_with(|| {
            *evals += 3;
            self.step.dense(|s, x| hot.rhs_s(s, x))
        })
    }
}

/// Locates the outputs on the dense output as the steps arrive, without storing them: each
/// maximum is bracketed by three step-end samples and refined by Brent's maximiser on the two
/// steps' interpolants; each zero crossing of the oscillatory acceleration is bracketed by one
/// step and refined by Brent's root finder on its interpolant.
pub(super) struct Events<'a> {
    hot: &'a Hot,
    /// The latest step (`steps[latest]`) and the one before it (the other), each written once
    /// where it stays: a step with its dense output is most of a kilobyte, and moving the
    /// latest into the other slot at every step was a tenth of a batched run.
    steps: [Option<LazyDense>; 2],
    latest: usize,
    maxima: [Maxima; 4],
    n_maxima: usize,
    zeros: Zeros,
    z_prev: f64,
    /// The rigid body's deceleration (the load the shell oscillates about) at the latest
    /// sample, and its largest sample so far, m/s^2.
    rigid: (f64, f64),
    /// The largest |flexible - rigid| deceleration over the previous half-cycle of the
    /// oscillation and over the current one, m/s^2: its recent amplitude.
    swing: (f64, f64),
    pub(super) evals: u32,
    /// The state at the latest sample (the window end once the integration is done).
    last: (f64, [f64; 4]),
    /// The steps of crossings after the fifth, by crossing index mod 5.
    pending: [Option<LazyDense>; 5],
}

impl<'a> Events<'a> {
    pub(super) fn new(hot: &'a Hot) -> Events<'a> {
        let wet = hot.formulation == Formulation::LowerSurface;
        let mut ev = Events {
            hot,
            steps: [None; 2],
            latest: 1,
            maxima: [
                Maxima::new(Quantity::Accel),
                Maxima::new(Quantity::Pressure),
                Maxima::new(Quantity::Deflection),
                Maxima::new(Quantity::ShellAccel),
            ],
            n_maxima: if wet { 4 } else { 3 },
            zeros: Zeros::default(),
            z_prev: 0.0,
            rigid: (0.0, 0.0),
            swing: (0.0, 0.0),
            evals: 0,
            last: (0.0, [0.0; 4]),
            pending: [None; 5],
        };
        // The sample at contact: s = 0, every state zero.
        for m in ev.maxima[..ev.n_maxima].iter_mut() {
            m.samples[1] = (0.0, hot.quantity(m.quantity, &[0.0; 4]));
            m.n = 1;
        }
        ev
    }

    /// The dense output of whichever of the last two steps covers s.
    fn dense_at(&mut self, s: f64) -> &Dense<4> {
        let (cur, prev) = (self.latest, self.latest ^ 1);
        let in_prev =
            matches!(&self.steps[cur], Some(c) if s < c.step.t0()) && self.steps[prev].is_some();
        let k = if in_prev { prev } else { cur };
        self.steps[k]
            .as_mut()
            .expect("a step has arrived")
            .get(self.hot, &mut self.evals)
    }

    /// One output at s from whichever of the last two steps covers it.
    fn eval(&mut self, q: Quantity, s: f64) -> f64 {
        self.evals += 1;
        let hot = self.hot;
        let d = self.dense_at(s);
        if q == Quantity::Deflection {
            d.component(2, s)
        } else {
            hot.quantity(q, &d.at(s))
        }
    }

    fn state_at(&mut self, s: f64) -> [f64; 4] {
        self.dense_at(s).at(s)
    }

    pub(super) fn step(&mut self, d: &Step<4>, x: &[f64; 4]) {
        self.latest ^= 1;
        self.steps[self.latest] = Some(LazyDense::new(*d));
        let s1 = d.t1();
        let hot = self.hot;
        let c = hot.core(x);
        let accel = c.force * hot.inv_m_r;
        let samples = [
            accel,
            hot.pressure(&c),
            x[2],
            if self.n_maxima == 4 {
                hot.shell_accel(x[0], &c).abs()
            } else {
                0.0
            },
        ];
        for (i, &g) in samples.iter().enumerate().take(self.n_maxima) {
            let m = self.maxima[i];
            let q = m.quantity;
            let [(s_a, g_a), (s_b, g_b)] = m.samples;
            if m.n == 1 && g_b > g {
                // Falling from contact: the left end is a maximum (the point-load stiffness
                // gives a finite pressure at t = 0+).
                let at = Located {
                    s: 0.0,
                    value: g_b,
                    x: [0.0; 4],
                };
                self.maxima[i].offer(at, true);
            }
            // Refine a bracketed maximum that can matter: the first (first_peak_g) or one whose
            // sample reaches half the largest so far. With the 7 to 10 steps a cycle the
            // tolerance gives, a sample is within a few percent of the maximum it brackets.
            let wanted = (q == Quantity::Accel && m.first.is_none())
                || m.best.is_none_or(|b| g_b >= 0.5 * b.value);
            if m.n >= 2 && g_a < g_b && g_b >= g && wanted {
                // Brent on the interpolants: a maximum is flat, so placing it to 1e-4 of the
                // bracket (about 1e-4 radian of the oscillation) gives its value to about 1e-8.
                let (s, v) = numeric::maximize(|s| self.eval(q, s), s_a, s1, 1e-4 * (s1 - s_a));
                let (s, v) = if v >= g_b { (s, v) } else { (s_b, g_b) };
                let x = self.state_at(s);
                self.maxima[i].offer(Located { s, value: v, x }, true);
            }
            let m = &mut self.maxima[i];
            m.samples = [(s_b, g_b), (s1, g)];
            m.n += 1;
        }
        let rigid = hot.rigid_decel(x[3]);
        self.rigid = (rigid, self.rigid.1.max(rigid));
        let z = accel - rigid;
        let crossed = self.z_prev != 0.0 && (self.z_prev < 0.0) != (z < 0.0);
        self.swing = if crossed {
            (self.swing.1, z.abs())
        } else {
            (self.swing.0, self.swing.1.max(z.abs()))
        };
        if crossed {
            // The first five crossings are located now; later ones are kept as their step, and
            // only the last five of the window are located at the end.
            if self.zeros.n < 5 {
                let mut step = self.steps[self.latest].take().expect("set above");
                let t = self.crossing(&mut step);
                self.steps[self.latest] = Some(step);
                self.zeros.push(t);
            } else {
                self.pending[self.zeros.n % 5] = self.steps[self.latest];
                self.zeros.push(f64::NAN);
            }
        }
        if z != 0.0 {
            self.z_prev = z;
        }
        self.last = (s1, *x);
    }

    /// The zero crossing of the oscillatory acceleration inside step d, as t.
    fn crossing(&mut self, d: &mut LazyDense) -> f64 {
        self.evals += 1;
        let hot = self.hot;
        let mut evals = 0;
        let (t0, t1) = (d.step.t0(), d.step.t1());
        let d = d.get(hot, &mut self.evals);
        let root = numeric::root(
            |s| {
                evals += 1;
                hot.quantity(Quantity::Oscillation, &d.at(s))
            },
            t0,
            t1,
            // 1e-9 of a step is about 1e-12 s: crossing times to 1e-9 of a cycle.
            1e-9 * (t1 - t0),
        )
        .unwrap_or(t1);
        self.evals += evals;
        root * root
    }

    /// Locate the last five crossings left pending.
    fn finish_zeros(&mut self) {
        for k in self.zeros.n.saturating_sub(5).max(5)..self.zeros.n {
            if let Some(mut d) = self.pending[k % 5] {
                self.zeros.last[k % 5] = self.crossing(&mut d);
            }
        }
    }

    /// Rising into the window end, an output may still peak inside the last two steps (up,
    /// then a little down): they are searched too, and the end itself is a candidate for the
    /// largest value (not a local maximum).
    fn finish_maxima(&mut self) {
        if self.steps[self.latest].is_none() {
            return;
        }
        for i in 0..self.n_maxima {
            let m = self.maxima[i];
            let [(s_a, g_a), (s_b, g_b)] = m.samples;
            let end = Located {
                s: s_b,
                value: g_b,
                x: self.last.1,
            };
            if m.n >= 2 && g_a < g_b {
                let q = m.quantity;
                let (s, v) = numeric::maximize(|s| self.eval(q, s), s_a, s_b, 1e-4 * (s_b - s_a));
                if v > g_b && s < s_b {
                    let x = self.state_at(s);
                    self.maxima[i].offer(Located { s, value: v, x }, true);
                }
            }
            self.maxima[i].offer(end, false);
        }
    }

    /// After [`Events::record`]: the c.g. deceleration at the window's end, g, when its peak
    /// may still be to come; `None` when the answer is complete. The shell oscillates about
    /// the load that drives it, the rigid body's deceleration. The answer is complete when the
    /// largest deceleration is not the window's end and either that load has passed its peak
    /// and fallen to [`PEAK_PASSED_FRACTION`] of it, or no later time can beat the peak found:
    /// it exceeds the rigid load's own maximum plus the oscillation's recent amplitude
    /// (with [`AMPLITUDE_MARGIN`] for the amplitude's sampling).
    pub(super) fn unpassed_g(&self) -> Option<f64> {
        let accel = &self.maxima[0];
        let peak = accel.best?;
        let (s_end, at_end) = accel.samples[1];
        let (rigid_end, rigid_max) = self.rigid;
        let passed = peak.s < s_end
            && (rigid_end <= PEAK_PASSED_FRACTION * rigid_max
                || peak.value
                    > self.hot.rigid_peak() + AMPLITUDE_MARGIN * self.swing.0.max(self.swing.1));
        (!passed).then_some(at_end / G0)
    }

    pub(super) fn record(&mut self, p: &ShellProblem) -> Record {
        self.finish_zeros();
        self.finish_maxima();
        let mut rec = p.common_record();
        let largest = |m: &Maxima| m.best.expect("every output has its end sample");
        let accel = &self.maxima[0];
        let peak = largest(accel);
        let at_peak = self.hot.point(peak.s * peak.s, &peak.x);
        rec.peak_g = Some(peak.value / G0);
        rec.t_peak_s = Some(peak.s * peak.s);
        rec.peak_force_n = Some(peak.value * self.hot.m_r);
        rec.pressure_at_peak_pa = Some(at_peak.pressure);
        rec.first_peak_g = accel.first.map(|f| f.value / G0);
        rec.peak_pressure_pa = Some(largest(&self.maxima[1]).value);
        rec.max_deflection_m = Some(largest(&self.maxima[2]).value);
        if self.n_maxima == 4 {
            rec.peak_shell_g = Some(largest(&self.maxima[3]).value / G0);
        }
        rec.f_coupled_hz = self.zeros.first_frequency();
        rec.f_late_hz = self.zeros.last_frequency();
        p.finish(rec)
    }
}

/// A converged run with every step kept: the solution anywhere in [0, t_end].
pub struct Trace {
    pub(super) hot: Hot,
    pub(super) steps: Vec<Dense<4>>,
    /// The record and effort, as `ShellProblem::solve` gives them.
    pub solution: ShellSolution,
}

impl Trace {
    /// The outputs at time t in [0, t_end].
    pub fn at(&self, t: f64) -> ShellPoint {
        let s = t.max(0.0).sqrt();
        let i = self
            .steps
            .partition_point(|d| d.t1() < s)
            .min(self.steps.len() - 1);
        self.hot.point(t, &self.steps[i].at(s))
    }

    /// The largest value of `f` over [t0, t1] and where: sampled at the step ends inside,
    /// refined by Brent's maximiser around the largest sample.
    pub fn max_over(&self, t0: f64, t1: f64, f: impl Fn(&ShellPoint) -> f64) -> (f64, f64) {
        let mut ts: Vec<f64> = vec![t0];
        ts.extend(
            self.steps
                .iter()
                .map(|d| d.t1() * d.t1())
                .filter(|&t| t > t0 && t < t1),
        );
        ts.push(t1);
        let vals: Vec<f64> = ts.iter().map(|&t| f(&self.at(t))).collect();
        let i = (0..vals.len())
            .max_by(|&a, &b| vals[a].total_cmp(&vals[b]))
            .unwrap_or(0);
        let (lo, hi) = (ts[i.saturating_sub(1)], ts[(i + 1).min(ts.len() - 1)]);
        let (t, v) = numeric::maximize(|t| f(&self.at(t)), lo, hi, 1e-12 * t1);
        if v >= vals[i] {
            (t, v)
        } else {
            (ts[i], vals[i])
        }
    }

    /// Times in (0, t_end] where `f` crosses `level`, located on the dense output.
    pub fn crossings(&self, level: f64, f: impl Fn(&ShellPoint) -> f64) -> Vec<f64> {
        let g = |t: f64| f(&self.at(t)) - level;
        let mut out = vec![];
        let mut prev: Option<(f64, f64)> = None;
        for d in &self.steps {
            let t = d.t1() * d.t1();
            let v = g(t);
            if let Some((t0, v0)) = prev
                && (v0 < 0.0) != (v < 0.0)
            {
                out.push(numeric::root(g, t0, t, 1e-15).unwrap_or(t));
            }
            prev = Some((t, v));
        }
        out
    }
}
