//! The arithmetic of one DOP853 step, written once over [`Real`] for one problem or several in
//! lanes: the eleven stages after the first, the eighth-order solution and Hairer's error
//! norm, and the controller's err^(1/8).

use super::tableau;
use super::{Real, Rhs, axpy};

/// The stages of a DOP853 step past the first that its solution, its error estimate and its
/// dense output read (k2 to k5 only feed the later stages).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stages<R, const N: usize> {
    pub(super) k6: [R; N],
    pub(super) k7: [R; N],
    pub(super) k8: [R; N],
    pub(super) k9: [R; N],
    pub(super) k10: [R; N],
    pub(super) k11: [R; N],
    pub(super) k12: [R; N],
}

impl<V: Real, const N: usize> Stages<V, N> {
    /// Lane `i` of every stage.
    #[inline(always)]
    pub(super) fn lane(&self, i: usize) -> Stages<f64, N> {
        let l = |k: &[V; N]| -> [f64; N] { std::array::from_fn(|j| k[j].lane(i)) };
        Stages {
            k6: l(&self.k6),
            k7: l(&self.k7),
            k8: l(&self.k8),
            k9: l(&self.k9),
            k10: l(&self.k10),
            k11: l(&self.k11),
            k12: l(&self.k12),
        }
    }
}

/// Stages 2 to 12 of the step h from (t, y) whose first stage is k1; the twelfth is taken at
/// t1, which is t_end itself on the last step so that the step ends there exactly. Eleven
/// evaluations of f.
#[inline(always)]
pub(super) fn stages<R: Real, const N: usize>(
    f: &impl Rhs<R, N>,
    t: R,
    y: &[R; N],
    h: R,
    t1: R,
    k1: &[R; N],
) -> Stages<R, N> {
    use tableau::*;
    let k2 = f.eval(t + h * C2, &axpy(y, h, [(A21, k1)]));
    let k3 = f.eval(t + h * C3, &axpy(y, h, [(A31, k1), (A32, &k2)]));
    let k4 = f.eval(t + h * C4, &axpy(y, h, [(A41, k1), (A43, &k3)]));
    let k5 = f.eval(t + h * C5, &axpy(y, h, [(A51, k1), (A53, &k3), (A54, &k4)]));
    let k6 = f.eval(t + h * C6, &axpy(y, h, [(A61, k1), (A64, &k4), (A65, &k5)]));
    let k7 = f.eval(
        t + h * C7,
        &axpy(y, h, [(A71, k1), (A74, &k4), (A75, &k5), (A76, &k6)]),
    );
    let k8 = f.eval(
        t + h * C8,
        &axpy(
            y,
            h,
            [(A81, k1), (A84, &k4), (A85, &k5), (A86, &k6), (A87, &k7)],
        ),
    );
    let k9 = f.eval(
        t + h * C9,
        &axpy(
            y,
            h,
            [
                (A91, k1),
                (A94, &k4),
                (A95, &k5),
                (A96, &k6),
                (A97, &k7),
                (A98, &k8),
            ],
        ),
    );
    let k10 = f.eval(
        t + h * C10,
        &axpy(
            y,
            h,
            [
                (A101, k1),
                (A104, &k4),
                (A105, &k5),
                (A106, &k6),
                (A107, &k7),
                (A108, &k8),
                (A109, &k9),
            ],
        ),
    );
    let k11 = f.eval(
        t + h * C11,
        &axpy(
            y,
            h,
            [
                (A111, k1),
                (A114, &k4),
                (A115, &k5),
                (A116, &k6),
                (A117, &k7),
                (A118, &k8),
                (A119, &k9),
                (A1110, &k10),
            ],
        ),
    );
    let k12 = f.eval(
        t1,
        &axpy(
            y,
            h,
            [
                (A121, k1),
                (A124, &k4),
                (A125, &k5),
                (A126, &k6),
                (A127, &k7),
                (A128, &k8),
                (A129, &k9),
                (A1210, &k10),
                (A1211, &k11),
            ],
        ),
    );
    Stages {
        k6,
        k7,
        k8,
        k9,
        k10,
        k11,
        k12,
    }
}

/// The eighth-order end state of the trial step h from y, and Hairer's error norm of it (the
/// fifth-order estimate damped by the third-order one, each component against the tolerance
/// `atol[i] + rtol * size`, whose size counts this step's ends); at most 1 passes.
#[inline(always)]
pub(super) fn trial<R: Real, const N: usize>(
    y: &[R; N],
    h: R,
    k1: &[R; N],
    k: &Stages<R, N>,
    peak: &[R; N],
    rtol: R,
    atol: &[R; N],
) -> ([R; N], R) {
    use tableau::*;
    let (k6, k7, k8, k9, k10, k11, k12) = (&k.k6, &k.k7, &k.k8, &k.k9, &k.k10, &k.k11, &k.k12);
    let zero = R::splat(0.0);
    let mut slope = [zero; N];
    let mut y1 = *y;
    let (mut err5, mut err3) = (zero, zero);
    for i in 0..N {
        slope[i] = k1[i] * B1
            + k6[i] * B6
            + k7[i] * B7
            + k8[i] * B8
            + k9[i] * B9
            + k10[i] * B10
            + k11[i] * B11
            + k12[i] * B12;
        y1[i] = y[i] + h * slope[i];
        let size = peak[i].max(y[i].abs()).max(y1[i].abs());
        let sc = atol[i] + rtol * size;
        let e3 = slope[i] - k1[i] * BH1 - k9[i] * BH2 - k12[i] * BH3;
        let e5 = k1[i] * ER1
            + k6[i] * ER6
            + k7[i] * ER7
            + k8[i] * ER8
            + k9[i] * ER9
            + k10[i] * ER10
            + k11[i] * ER11
            + k12[i] * ER12;
        err3 += (e3 / sc) * (e3 / sc);
        err5 += (e5 / sc) * (e5 / sc);
    }
    let deno = err5 + err3 * 0.01;
    let deno = R::pick(deno.le(zero), || R::splat(1.0), || deno);
    let err = h * err5 * (R::splat(1.0) / (deno * N as f64)).sqrt();
    (y1, err)
}

/// err^(1/8), the controller's factor: three square roots (taken in lanes by the batched
/// integrator, where their latency would otherwise be paid lane after lane).
#[inline(always)]
pub(super) fn eighth_root<R: Real>(err: R) -> R {
    err.sqrt().sqrt().sqrt()
}
