//! Smoothing kernels in two dimensions (the planar plane, or the meridian plane of an
//! axisymmetric run): W(r, h) and the gradient factor (dW/dr)/r, so that
//! grad_i W_ij = (x_i - x_j) * grad_factor(r).
//!
//! Both kernels have compact support 2h. The hot loops are generic over [`KernelFn`] so that
//! the choice of kernel is made once per pass, not once per particle pair.

use std::f64::consts::PI;

use splash_models::ode::Real;

/// Which smoothing kernel the solver uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Kernel {
    /// Wendland C2 (Wendland 1995): W = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1), q = r/h <= 2.
    /// Default: positive Fourier transform, so no pairing instability at any neighbour count,
    /// and a smoother pressure field than the spline at the same cost.
    #[default]
    WendlandC2,
    /// The cubic B-spline of Challa eq. 16 (Monaghan & Lattanzio 1985), normalisation
    /// C = 10/(7 pi) in 2-D: theta(u) = 1 - 3/2 u^2 + 3/4 u^3 (u <= 1), 1/4 (2 - u)^3 (u <= 2).
    CubicSpline,
}

/// A kernel with its smoothing length folded into its constants.
pub trait KernelFn: Copy + Send + Sync {
    /// W(r), 1/m^2 (of one distance, or of several in lanes).
    fn w<R: Real>(&self, r: R) -> R;
    /// (dW/dr) / r, 1/m^4; zero outside the support.
    fn grad_factor<R: Real>(&self, r: R) -> R;
}

/// Wendland C2 with constants for one smoothing length.
#[derive(Clone, Copy, Debug)]
pub struct Wendland {
    inv_h: f64,
    norm: f64,
    grad_norm: f64,
}

impl Wendland {
    /// The kernel for smoothing length `h` (m).
    pub fn new(h: f64) -> Wendland {
        let norm = 7.0 / (4.0 * PI * h * h);
        Wendland {
            inv_h: 1.0 / h,
            norm,
            // d/dq [(1 - q/2)^4 (2q + 1)] = -5 q (1 - q/2)^3, and (dW/dr)/r = norm/h^2 * (-5)(1-q/2)^3.
            grad_norm: -5.0 * norm / (h * h),
        }
    }
}

impl KernelFn for Wendland {
    #[inline(always)]
    fn w<R: Real>(&self, r: R) -> R {
        let q = r * self.inv_h;
        R::pick(
            q.lt(R::splat(2.0)),
            || {
                let s = R::splat(1.0) - q * 0.5;
                let s2 = s * s;
                s2 * self.norm * s2 * (q * 2.0 + 1.0)
            },
            || R::splat(0.0),
        )
    }

    #[inline(always)]
    fn grad_factor<R: Real>(&self, r: R) -> R {
        // max() instead of a branch: zero outside the support without a misprediction.
        let s = (R::splat(1.0) - r * 0.5 * self.inv_h).max(R::splat(0.0));
        s * self.grad_norm * s * s
    }
}

/// The cubic B-spline of Challa eq. 16 with constants for one smoothing length.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    inv_h: f64,
    norm: f64,
    grad_norm: f64,
}

impl CubicSpline {
    /// The kernel for smoothing length `h` (m).
    pub fn new(h: f64) -> CubicSpline {
        let norm = 10.0 / (7.0 * PI * h * h);
        CubicSpline {
            inv_h: 1.0 / h,
            norm,
            grad_norm: norm / (h * h),
        }
    }
}

impl KernelFn for CubicSpline {
    #[inline(always)]
    fn w<R: Real>(&self, r: R) -> R {
        let q = r * self.inv_h;
        let one = R::splat(1.0);
        let two = R::splat(2.0);
        R::pick(
            q.lt(one),
            || (one - q * 1.5 * q + q * 0.75 * q * q) * self.norm,
            || {
                R::pick(
                    q.lt(two),
                    || {
                        let s = two - q;
                        s * (self.norm * 0.25) * s * s
                    },
                    || R::splat(0.0),
                )
            },
        )
    }

    #[inline(always)]
    fn grad_factor<R: Real>(&self, r: R) -> R {
        let q = r * self.inv_h;
        let two = R::splat(2.0);
        R::pick(
            q.lt(R::splat(1.0)),
            // theta'(q)/q = -3 + 9/4 q: finite at q = 0, so no special case for r -> 0.
            || (q * 2.25 - 3.0) * self.grad_norm,
            || {
                R::pick(
                    q.lt(two),
                    || {
                        let s = two - q;
                        (s * -0.75 * s / q) * self.grad_norm
                    },
                    || R::splat(0.0),
                )
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integral of W over the plane by the midpoint rule on a fine grid.
    fn integral<K: KernelFn>(k: K, h: f64) -> f64 {
        let n = 400;
        let d = 4.0 * h / n as f64;
        let mut s = 0.0;
        for i in 0..n {
            for j in 0..n {
                let x = -2.0 * h + (i as f64 + 0.5) * d;
                let y = -2.0 * h + (j as f64 + 0.5) * d;
                s += k.w((x * x + y * y).sqrt());
            }
        }
        s * d * d
    }

    /// Both kernels are normalised in 2-D: the integral of W over its support is 1.
    #[test]
    fn kernels_integrate_to_one() {
        let h = 0.013;
        assert!((integral(Wendland::new(h), h) - 1.0).abs() < 1e-4);
        assert!((integral(CubicSpline::new(h), h) - 1.0).abs() < 1e-4);
    }

    /// The gradient factor is the derivative of W divided by r (central differences).
    #[test]
    fn gradient_matches_finite_difference() {
        let h = 0.02;
        fn check<K: KernelFn>(k: K, h: f64) {
            for i in 1..40 {
                let r = i as f64 * 0.05 * h;
                if (r - h).abs() < 1e-9 || (r - 2.0 * h).abs() < 1e-9 {
                    continue;
                }
                let e = 1e-7 * h;
                let fd = (k.w(r + e) - k.w(r - e)) / (2.0 * e) / r;
                let an = k.grad_factor(r);
                assert!(
                    (fd - an).abs() <= 1e-5 * an.abs().max(1.0 / h.powi(4) * 1e-3),
                    "r/h = {}: fd {fd}, analytic {an}",
                    r / h
                );
            }
            assert_eq!(k.w(2.0 * h), 0.0);
            assert_eq!(k.grad_factor(2.0 * h + 1e-12), 0.0);
        }
        check(Wendland::new(h), h);
        check(CubicSpline::new(h), h);
    }
}
