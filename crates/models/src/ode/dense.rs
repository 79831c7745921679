//! The continuous extension of DOP853's accepted steps: `Step` (what the integrator hands
//! over) and `Dense` (the seventh-order interpolant built from it on request).

use super::axpy;
use super::tableau::*;

/// One accepted step [t0, t0 + h] and its seventh-order continuous extension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dense<const N: usize> {
    t0: f64,
    h: f64,
    r: [[f64; N]; 8],
}

impl<const N: usize> Dense<N> {
    /// Start of the step.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }
    /// The state at the start of the step.
    pub fn y0(&self) -> [f64; N] {
        self.r[0]
    }
    /// Component i of the interpolated state at t: a quarter of `at`'s work for N = 4.
    pub fn component(&self, i: usize, t: f64) -> f64 {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        let par = r[4][i] + s * (r[5][i] + s1 * (r[6][i] + s * r[7][i]));
        r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * par)))
    }

    /// The interpolated state at t (meant for t in [t0, t1]; it extrapolates outside).
    pub fn at(&self, t: f64) -> [f64; N] {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        let mut y = [0.0; N];
        for (i, yi) in y.iter_mut().enumerate() {
            let par = r[4][i] + s * (r[5][i] + s1 * (r[6][i] + s * r[7][i]));
            *yi = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * par)));
        }
        y
    }
}

/// One accepted DOP853 step: the stages its seventh-order dense output is built from. Building
/// the interpolant costs three more evaluations of f, so it is built only on request
/// (`dense`): a caller locating peaks and zero crossings needs it only on the steps that
/// bracket one, which are about half of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step<const N: usize> {
    pub(super) t0: f64,
    pub(super) h: f64,
    pub(super) y0: [f64; N],
    pub(super) y1: [f64; N],
    /// k1, k6, ..., k13 (k13 = f at the step's end).
    pub(super) k: [[f64; N]; 9],
}

impl<const N: usize> Step<N> {
    /// Start of the step.
    pub fn t0(&self) -> f64 {
        self.t0
    }
    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }
    /// The state at the end of the step.
    pub fn y1(&self) -> [f64; N] {
        self.y1
    }

    /// The step's dense output: three more evaluations of the same `f` the step was taken with.
    pub fn dense(&self, f: impl Fn(f64, &[f64; N]) -> [f64; N]) -> Dense<N> {
        let mut r = self.stage_coefficients();
        let [k14, k15, k16] = self.extra_stages(&f);
        let (h, k13) = (self.h, self.k[8]);
        for i in 0..N {
            r[4][i] = h * (r[4][i] + D413 * k13[i] + D414 * k14[i] + D415 * k15[i] + D416 * k16[i]);
            r[5][i] = h * (r[5][i] + D513 * k13[i] + D514 * k14[i] + D515 * k15[i] + D516 * k16[i]);
            r[6][i] = h * (r[6][i] + D613 * k13[i] + D614 * k14[i] + D615 * k15[i] + D616 * k16[i]);
            r[7][i] = h * (r[7][i] + D713 * k13[i] + D714 * k14[i] + D715 * k15[i] + D716 * k16[i]);
        }
        Dense { t0: self.t0, h, r }
    }

    /// The interpolant's coefficients from the step's own stages: the first four complete, the
    /// other four still without the extra stages' terms and the factor h.
    #[inline(always)]
    fn stage_coefficients(&self) -> [[f64; N]; 8] {
        let (h, y, y1) = (self.h, self.y0, self.y1);
        let [k1, k6, k7, k8, k9, k10, k11, k12, k13] = self.k;
        let mut r = [[0.0; N]; 8];
        for i in 0..N {
            r[0][i] = y[i];
            let ydiff = y1[i] - y[i];
            r[1][i] = ydiff;
            let bspl = h * k1[i] - ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - h * k13[i] - bspl;
            r[4][i] = D41 * k1[i]
                + D46 * k6[i]
                + D47 * k7[i]
                + D48 * k8[i]
                + D49 * k9[i]
                + D410 * k10[i]
                + D411 * k11[i]
                + D412 * k12[i];
            r[5][i] = D51 * k1[i]
                + D56 * k6[i]
                + D57 * k7[i]
                + D58 * k8[i]
                + D59 * k9[i]
                + D510 * k10[i]
                + D511 * k11[i]
                + D512 * k12[i];
            r[6][i] = D61 * k1[i]
                + D66 * k6[i]
                + D67 * k7[i]
                + D68 * k8[i]
                + D69 * k9[i]
                + D610 * k10[i]
                + D611 * k11[i]
                + D612 * k12[i];
            r[7][i] = D71 * k1[i]
                + D76 * k6[i]
                + D77 * k7[i]
                + D78 * k8[i]
                + D79 * k9[i]
                + D710 * k10[i]
                + D711 * k11[i]
                + D712 * k12[i];
        }
        r
    }

    /// Stages 14 to 16, which only the dense output needs.
    #[inline(always)]
    fn extra_stages(&self, f: &impl Fn(f64, &[f64; N]) -> [f64; N]) -> [[f64; N]; 3] {
        let (t, h, y) = (self.t0, self.h, self.y0);
        let [k1, k6, k7, k8, k9, k10, k11, k12, k13] = self.k;
        let k14 = f(
            t + C14 * h,
            &axpy(
                &y,
                h,
                [
                    (A141, &k1),
                    (A147, &k7),
                    (A148, &k8),
                    (A149, &k9),
                    (A1410, &k10),
                    (A1411, &k11),
                    (A1412, &k12),
                    (A1413, &k13),
                ],
            ),
        );
        let k15 = f(
            t + C15 * h,
            &axpy(
                &y,
                h,
                [
                    (A151, &k1),
                    (A156, &k6),
                    (A157, &k7),
                    (A158, &k8),
                    (A1511, &k11),
                    (A1512, &k12),
                    (A1513, &k13),
                    (A1514, &k14),
                ],
            ),
        );
        let k16 = f(
            t + C16 * h,
            &axpy(
                &y,
                h,
                [
                    (A161, &k1),
                    (A166, &k6),
                    (A167, &k7),
                    (A168, &k8),
                    (A169, &k9),
                    (A1613, &k13),
                    (A1614, &k14),
                    (A1615, &k15),
                ],
            ),
        );
        [k14, k15, k16]
    }
}
