//! DOP853 over several independent problems at once, one per lane of a [`Real`] such as
//! [`F64x4`](super::F64x4): the stages and the error estimate are computed for all lanes
//! together, every decision (accept, reject, the next step, the end) is taken per lane by the
//! scalar integrator's own [`Progress`], and a lane whose problem has ended takes the next one
//! at once. No step size is shared, so a
//! lane takes exactly the steps the scalar [`dop853`](super::dop853) takes on its problem,
//! and its numbers are the scalar ones bit for bit whatever runs beside it.
//!
//! The caller's problems are a [`Lanes`]: the right-hand side of whichever problems the lanes
//! hold, and what to do with each accepted step and each ended problem (events, dense
//! output and root finding stay scalar, for the lanes that need them).

use std::ops::ControlFlow;

use super::real::Real;
use super::{OdeError, Progress, Rhs, Stats, Step, Tolerance, eighth_root, stages, trial};

/// The most lanes a vector type may have.
const MAX_LANES: usize = 8;

/// The problems a batched integration works through, numbered from 0.
pub trait Lanes<V, const N: usize> {
    /// How many problems.
    fn count(&self) -> usize;
    /// Put problem `job` into lane `lane` (its parameters are what [`Lanes::rhs`] reads in
    /// that lane from now on), and give its start: t0, y0, t_end, the first trial step and the
    /// tolerance.
    fn load(&mut self, lane: usize, job: usize) -> (f64, [f64; N], f64, f64, Tolerance<N>);
    /// The right-hand side of the lanes' problems (a lane with no problem holds the last one
    /// it had; its values are not read).
    fn rhs(&self, t: V, y: &[V; N]) -> [V; N];
    /// The right-hand side of the problem in `lane` alone: the same function, one lane.
    fn rhs_lane(&self, lane: usize, t: f64, y: &[f64; N]) -> [f64; N];
    /// An accepted step of the problem in `lane`, with its end state; `Break` ends it.
    fn step(&mut self, lane: usize, step: &Step<N>, y: &[f64; N]) -> ControlFlow<()>;
    /// The problem in `lane` has ended: how, and with what effort.
    fn done(&mut self, lane: usize, result: Result<Stats, OdeError>);
}

/// Integrate every problem of `problems` with DOP853, as many at a time as `V` has lanes.
/// Problem `j`'s steps, events and end are exactly those of `dop853` on it.
#[inline(always)]
pub fn dop853_lanes<V: Real, const N: usize>(problems: &mut impl Lanes<V, N>) {
    const { assert!(V::LANES <= MAX_LANES) };
    const W: usize = MAX_LANES;
    let lanes_in = V::LANES;
    let mut next = 0;
    let mut lanes: [Option<Progress<N>>; W] = [None; W];
    // The tolerance per lane, as vectors.
    let zero = V::splat(0.0);
    let mut rtol = zero;
    let mut atol = [zero; N];
    loop {
        // Every lane gets a planned step, or a problem that has one, or nothing is left: a
        // lane holds a problem exactly when it has a step planned.
        let mut plan = [(0.0, 0.0); W];
        for lane in 0..lanes_in {
            loop {
                if lanes[lane].is_none() {
                    if next == problems.count() {
                        break;
                    }
                    let (t0, y0, t_end, h0, tol) = problems.load(lane, next);
                    next += 1;
                    let k1 = problems.rhs_lane(lane, t0, &y0);
                    match Progress::new(t0, y0, k1, t_end, h0, &tol) {
                        Ok(p) => lanes[lane] = Some(p),
                        Err(e) => {
                            problems.done(lane, Err(e));
                            continue;
                        }
                    }
                    rtol.set(lane, tol.rtol);
                    for (a, v) in atol.iter_mut().zip(tol.atol) {
                        a.set(lane, v);
                    }
                }
                let p = lanes[lane].as_mut().expect("loaded");
                match p.plan() {
                    Ok(Some(hp)) => {
                        plan[lane] = hp;
                        break;
                    }
                    Ok(None) => {
                        let stats = p.stats;
                        lanes[lane] = None;
                        problems.done(lane, Ok(stats));
                    }
                    Err(e) => {
                        lanes[lane] = None;
                        problems.done(lane, Err(e));
                    }
                }
            }
        }
        if lanes.iter().all(Option::is_none) {
            return;
        }
        // Pack the lanes' steps (an empty lane is zeros: its values are not read).
        let (mut t, mut h, mut t1) = (zero, zero, zero);
        let mut y = [zero; N];
        let mut k1 = [zero; N];
        let mut peak = [zero; N];
        for lane in 0..lanes_in {
            let Some(p) = &lanes[lane] else { continue };
            t.set(lane, p.t);
            h.set(lane, plan[lane].0);
            t1.set(lane, plan[lane].1);
            for i in 0..N {
                y[i].set(lane, p.y[i]);
                k1[i].set(lane, p.k1[i]);
                peak[i].set(lane, p.peak[i]);
            }
        }
        let f = Packed(&*problems);
        let k = stages(&f, t, &y, h, t1, &k1);
        let (y1, err) = trial(&y, h, &k1, &k, &peak, rtol, &atol);
        // f at every lane's end: wasted on a lane that rejects, cheaper than a scalar call
        // for each lane that accepts.
        let k13 = f.eval(t1, &y1);
        let fac11 = eighth_root(err);
        for lane in 0..lanes_in {
            let Some(p) = lanes[lane].as_mut() else {
                continue;
            };
            let y1: [f64; N] = std::array::from_fn(|i| y1[i].lane(lane));
            let k = k.lane(lane);
            let Some(fac11) = p.judge(&k.k12, &y1, err.lane(lane), fac11.lane(lane)) else {
                continue;
            };
            let (h, t1) = plan[lane];
            let Some(step) = p.accept(
                h,
                t1,
                y1,
                &k,
                std::array::from_fn(|i| k13[i].lane(lane)),
                fac11,
            ) else {
                continue;
            };
            if problems.step(lane, &step, &p.y).is_break() {
                let stats = p.stats;
                lanes[lane] = None;
                problems.done(lane, Ok(stats));
            }
        }
    }
}

/// The lanes' right-hand side, inlined into the stages.
struct Packed<'a, L>(&'a L);

impl<V, const N: usize, L: Lanes<V, N>> Rhs<V, N> for Packed<'_, L> {
    #[inline(always)]
    fn eval(&self, t: V, y: &[V; N]) -> [V; N] {
        self.0.rhs(t, y)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{F64x4, dop853};
    use super::*;

    /// A damped oscillator per problem, y'' = -w^2 y - c y' + sqrt(|y|) (a square root and a
    /// branch, like the shell's), with its own frequency, end and tolerance.
    struct Oscillators<V> {
        params: Vec<(f64, f64, f64, f64)>,
        held: [usize; MAX_LANES],
        w: V,
        c: V,
        steps: Vec<Vec<Step<2>>>,
        ends: Vec<Option<Result<Stats, OdeError>>>,
    }

    fn rhs<R: Real>(w: R, c: R, y: &[R; 2]) -> [R; 2] {
        let pull = R::pick(y[0].gt(R::splat(0.0)), || y[0].sqrt(), || -(-y[0]).sqrt());
        [y[1], -(w * w * y[0]) - c * y[1] + pull * 0.1]
    }

    impl<V: Real> Lanes<V, 2> for Oscillators<V> {
        fn count(&self) -> usize {
            self.params.len()
        }
        fn load(&mut self, lane: usize, job: usize) -> (f64, [f64; 2], f64, f64, Tolerance<2>) {
            let (w, c, t_end, rtol) = self.params[job];
            self.held[lane] = job;
            self.w.set(lane, w);
            self.c.set(lane, c);
            (
                0.0,
                [1.0, 0.0],
                t_end,
                0.01,
                Tolerance::new(rtol, [1e-12; 2]),
            )
        }
        fn rhs(&self, _: V, y: &[V; 2]) -> [V; 2] {
            rhs(self.w, self.c, y)
        }
        fn rhs_lane(&self, lane: usize, _: f64, y: &[f64; 2]) -> [f64; 2] {
            rhs(self.w.lane(lane), self.c.lane(lane), y)
        }
        fn step(&mut self, lane: usize, step: &Step<2>, _: &[f64; 2]) -> ControlFlow<()> {
            let job = self.held[lane];
            self.steps[job].push(*step);
            // One problem stops itself early.
            if job == 5 && self.steps[job].len() == 7 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        }
        fn done(&mut self, lane: usize, result: Result<Stats, OdeError>) {
            self.ends[self.held[lane]] = Some(result);
        }
    }

    /// Eleven problems of different lengths through the lanes of `V`: each has the scalar
    /// integrator's steps, bit for bit, and its end.
    fn every_lane_steps_as_the_scalar_integrator<V: Real>() {
        let params: Vec<_> = (0..11)
            .map(|j| {
                let j = j as f64;
                (
                    1.0 + 0.7 * j,
                    0.05 * j,
                    2.0 + 1.3 * (j % 4.0),
                    [1e-6, 1e-9, 1e-11][j as usize % 3],
                )
            })
            .collect();
        let n = params.len();
        let mut lanes = Oscillators {
            params: params.clone(),
            held: [0; MAX_LANES],
            w: V::splat(0.0),
            c: V::splat(0.0),
            steps: vec![Vec::new(); n],
            ends: vec![None; n],
        };
        dop853_lanes(&mut lanes);
        for (j, &(w, c, t_end, rtol)) in params.iter().enumerate() {
            let mut steps = Vec::new();
            let stats = dop853(
                |_, y| rhs(w, c, y),
                0.0,
                [1.0, 0.0],
                t_end,
                0.01,
                &Tolerance::new(rtol, [1e-12; 2]),
                |s, _| {
                    steps.push(*s);
                    if j == 5 && steps.len() == 7 {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                },
            );
            assert_eq!(lanes.ends[j], Some(stats), "problem {j}");
            assert_eq!(lanes.steps[j].len(), steps.len(), "problem {j}");
            for (a, b) in lanes.steps[j].iter().zip(&steps) {
                // PartialEq on f64 would let -0.0 == 0.0 pass: compare the bits.
                assert_eq!(format!("{a:?}"), format!("{b:?}"));
                assert_eq!(a.y1().map(f64::to_bits), b.y1().map(f64::to_bits));
            }
        }
    }

    #[test]
    fn lanes_step_as_the_scalar_integrator() {
        every_lane_steps_as_the_scalar_integrator::<F64x4>();
        // One lane, the scalar type through the lane driver.
        every_lane_steps_as_the_scalar_integrator::<f64>();
    }
}
