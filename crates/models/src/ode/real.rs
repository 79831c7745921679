//! The number type the integrators and the shell's right-hand side are written over: `f64`
//! for one run, [`F64x4`] for four runs in the lanes of one register.
//!
//! Every operation of `F64x4` is the `f64` operation applied lane by lane (the same IEEE
//! addition, multiplication, division and square root; `max`, `min` and comparisons with
//! `f64`'s NaN rules; no fused multiply-add), so a lane's result is bit-identical to the
//! scalar code's on the same inputs: which runs share a register cannot change a number. A
//! branch becomes [`Real::pick`]: the scalar type takes one side, the lanes compute one side
//! where all lanes agree and both (then blend) where they do not, so what the side not taken
//! gives (garbage, NaN) is discarded, never kept.
//! Functions with no lane form (the Kelvin function's series) go lane by lane through
//! [`Real::map`].

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A real number, or four of them in lanes.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + std::fmt::Debug
{
    /// A comparison's outcome, per lane.
    type Mask: Copy;
    /// Lanes in one value.
    const LANES: usize;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Square root (correctly rounded, as `f64::sqrt`).
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `f64::max` lane by lane (a NaN loses to a number).
    fn max(self, other: Self) -> Self;
    /// `f64::min` lane by lane.
    fn min(self, other: Self) -> Self;
    /// `f64::clamp` lane by lane (a NaN stays NaN).
    fn clamp(self, lo: Self, hi: Self) -> Self;
    /// `self < other`.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self > other`.
    fn gt(self, other: Self) -> Self::Mask;
    /// `self <= other`.
    fn le(self, other: Self) -> Self::Mask;
    /// `self == other`.
    fn eq(self, other: Self) -> Self::Mask;
    /// Both masks.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Whether the mask holds in any lane.
    fn any(m: Self::Mask) -> bool;
    /// `yes()` where `m` holds, `no()` elsewhere: the scalar evaluates one, lanes both.
    fn pick(m: Self::Mask, yes: impl FnOnce() -> Self, no: impl FnOnce() -> Self) -> Self;
    /// `f` lane by lane.
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f64;
    /// Set lane `i`.
    fn set(&mut self, i: usize, x: f64);
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        f64::min(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> f64 {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn gt(self, other: f64) -> bool {
        self > other
    }
    #[inline(always)]
    fn le(self, other: f64) -> bool {
        self <= other
    }
    #[inline(always)]
    fn eq(self, other: f64) -> bool {
        self == other
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn pick(m: bool, yes: impl FnOnce() -> f64, no: impl FnOnce() -> f64) -> f64 {
        if m { yes() } else { no() }
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> f64 {
        f(self)
    }
    #[inline(always)]
    fn lane(self, _: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set(&mut self, _: usize, x: f64) {
        *self = x;
    }
}

/// `$name op $name` and `$name op f64` (the scalar in every lane), lane by lane.
macro_rules! lane_ops {
    ($name:ident: $($trait:ident $method:ident $op:tt),*) => {$(
        impl $trait for $name {
            type Output = $name;
            #[inline(always)]
            fn $method(self, o: $name) -> $name {
                $name(self.0 $op o.0)
            }
        }
        impl $trait<f64> for $name {
            type Output = $name;
            #[inline(always)]
            fn $method(self, o: f64) -> $name {
                self $op $name::splat(o)
            }
        }
    )*};
}

macro_rules! lanes_type {
    ($name:ident, $wide:ident, $n:literal, $doc:literal) => {
        #[doc = $doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #[repr(transparent)]
        pub struct $name(wide::$wide);

        impl $name {
            /// The lanes.
            #[inline(always)]
            pub fn new(lanes: [f64; $n]) -> $name {
                $name(wide::$wide::new(lanes))
            }
        }

        lane_ops!($name: Add add +, Sub sub -, Mul mul *, Div div /);

        impl Neg for $name {
            type Output = $name;
            /// The sign bit flipped, as `f64`'s negation (not 0 - x, which differs at zero).
            #[inline(always)]
            fn neg(self) -> $name {
                $name(-self.0)
            }
        }

        impl AddAssign for $name {
            #[inline(always)]
            fn add_assign(&mut self, o: $name) {
                *self = *self + o;
            }
        }

        impl Real for $name {
            /// All ones in a lane where the comparison holds.
            type Mask = wide::$wide;
            const LANES: usize = $n;
            #[inline(always)]
            fn splat(x: f64) -> $name {
                $name(wide::$wide::splat(x))
            }
            #[inline(always)]
            fn sqrt(self) -> $name {
                $name(self.0.sqrt())
            }
            #[inline(always)]
            fn abs(self) -> $name {
                $name(self.0.abs())
            }
            /// `wide`'s max is `f64::max` for NaN (a NaN loses); the two may differ only on
            /// the sign of the larger of two zeros, which the lane code never asks.
            #[inline(always)]
            fn max(self, o: $name) -> $name {
                $name(self.0.max(o.0))
            }
            #[inline(always)]
            fn min(self, o: $name) -> $name {
                $name(self.0.min(o.0))
            }
            /// As `f64::clamp`: below lo gives lo, above hi gives hi, NaN stays.
            #[inline(always)]
            fn clamp(self, lo: $name, hi: $name) -> $name {
                let a = self.0.simd_lt(lo.0).select(lo.0, self.0);
                $name(a.simd_gt(hi.0).select(hi.0, a))
            }
            #[inline(always)]
            fn lt(self, o: $name) -> wide::$wide {
                self.0.simd_lt(o.0)
            }
            #[inline(always)]
            fn gt(self, o: $name) -> wide::$wide {
                self.0.simd_gt(o.0)
            }
            #[inline(always)]
            fn le(self, o: $name) -> wide::$wide {
                self.0.simd_le(o.0)
            }
            #[inline(always)]
            fn eq(self, o: $name) -> wide::$wide {
                self.0.simd_eq(o.0)
            }
            #[inline(always)]
            fn and(a: wide::$wide, b: wide::$wide) -> wide::$wide {
                a & b
            }
            #[inline(always)]
            fn any(m: wide::$wide) -> bool {
                m.any()
            }
            /// Where every lane agrees, only that side is computed (the same lanes as the
            /// blend, for less work: a shell's damper, say, where no lane has one).
            #[inline(always)]
            fn pick(
                m: wide::$wide,
                yes: impl FnOnce() -> $name,
                no: impl FnOnce() -> $name,
            ) -> $name {
                match m.to_bitmask() {
                    0 => no(),
                    b if b == (1 << $n) - 1 => yes(),
                    _ => $name(m.select(yes().0, no().0)),
                }
            }
            #[inline(always)]
            fn map(self, f: impl Fn(f64) -> f64) -> $name {
                $name::new(self.0.to_array().map(f))
            }
            #[inline(always)]
            fn lane(self, i: usize) -> f64 {
                self.0.as_array()[i]
            }
            #[inline(always)]
            fn set(&mut self, i: usize, x: f64) {
                self.0.as_mut_array()[i] = x;
            }
        }
    };
}

lanes_type!(
    F64x4,
    f64x4,
    4,
    "Four `f64` lanes: one AVX register where the build targets AVX (`.cargo/config.toml`), \
     two SSE2 ones elsewhere (`wide`'s choice at compile time), each operation lane by lane."
);

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of every operation of `V` is the scalar operation's result, NaN and
    /// infinities included, in every lane position (but the sign of the larger of two zeros).
    fn lanes_are_the_scalar_operations<V: Real>() {
        let xs = [
            0.0,
            -0.0,
            1.5,
            -2.25,
            1e-310,
            3e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for &a in &xs {
            for &b in &xs {
                for lane in 0..V::LANES {
                    let mut va = V::splat(0.7);
                    let mut vb = V::splat(1.3);
                    va.set(lane, a);
                    vb.set(lane, b);
                    let same = |v: V, s: f64| v.lane(lane).to_bits() == s.to_bits();
                    assert!(same(va + vb, a + b) && same(va - vb, a - b));
                    assert!(same(va * vb, a * b) && same(va / vb, a / b));
                    // The sign of max(0, -0) is left open (documented on `max`).
                    let zeros = a == 0.0 && b == 0.0;
                    assert!(zeros || same(va.max(vb), a.max(b)) && same(va.min(vb), a.min(b)));
                    assert!(same(va.sqrt(), a.sqrt()) && same(-va, -a) && same(va.abs(), a.abs()));
                    if !b.is_nan() {
                        let hi = V::splat(b.abs());
                        assert!(same(va.clamp(V::splat(0.0), hi), a.clamp(0.0, b.abs())));
                    }
                    let holds = |m: V::Mask| {
                        V::pick(m, || V::splat(1.0), || V::splat(0.0)).lane(lane) == 1.0
                    };
                    assert_eq!(holds(va.lt(vb)), a < b);
                    assert_eq!(holds(va.gt(vb)), a > b);
                    assert_eq!(holds(va.eq(vb)), a == b);
                    assert_eq!(holds(va.le(vb)), a <= b);
                    assert_eq!(holds(V::and(va.le(vb), va.eq(vb))), a == b);
                    assert!(V::any(va.eq(va)) || a.is_nan());
                    assert!(same(va.map(f64::ln), a.ln()));
                }
            }
        }
    }

    #[test]
    fn every_lane_type_is_the_scalar_operations() {
        lanes_are_the_scalar_operations::<f64>();
        lanes_are_the_scalar_operations::<F64x4>();
    }
}
