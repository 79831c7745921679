//! Analytic test functions of sensitivity analysis, `ishigami` and `sobol-g`, run as models so
//! that the uncertainty-quantification layer (exceedance probabilities, quantile intervals,
//! Sobol indices) can be checked end to end against answers known in closed form.
//!
//! They read the case's dimensionless inputs `x1`..`x8` (`Case::x`, the study's
//! `[parameters] x1 = ...`) and ignore every physical input. **The function value is written
//! into the record's `peak_g` field** and every other output is left null: the summary's
//! exceedance probability and the Sobol table then take exactly the code path a physical study's
//! `peak_g` takes, so what these models verify is what physical studies use. `peak_g` of an
//! analytic model is therefore a dimensionless number, not a deceleration.
//!
//! Each model carries its solution (mean, variance, first-order and total Sobol indices) as
//! functions of its own coefficients, computed from the closed forms, so a change of
//! coefficients cannot leave a stale typed-in answer behind.

use std::f64::consts::PI;

use crate::{Case, Model, N_X, Record, RunError};

/// The Ishigami function (Ishigami & Homma 1990), `ishigami`:
/// f = sin x1 + a sin^2 x2 + b x3^4 sin x1, with x1, x2, x3 independent and uniform on
/// (-pi, pi). Needs `x1`, `x2`, `x3`; `x4`..`x8` are ignored.
///
/// A standard test of sensitivity estimators because its indices are uneven and include a pure
/// interaction: x3 has no first-order effect (S3 = 0) but a total effect through its
/// interaction with x1 (ST3 = 0.2437 at the standard a = 7, b = 0.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ishigami {
    /// Coefficient a of sin^2 x2. Standard (registered model): 7.
    pub a: f64,
    /// Coefficient b of x3^4 sin x1. Standard (registered model): 0.1.
    pub b: f64,
}

impl Ishigami {
    /// The coefficients of the registered `ishigami` model, a = 7 and b = 0.1 (Ishigami &
    /// Homma's and most of the literature's choice, e.g. Saltelli et al. 2010).
    pub const STANDARD: Ishigami = Ishigami { a: 7.0, b: 0.1 };

    /// The function at (x1, x2, x3).
    pub fn eval(&self, x1: f64, x2: f64, x3: f64) -> f64 {
        let s2 = x2.sin();
        x1.sin() * (1.0 + self.b * x3.powi(4)) + self.a * s2 * s2
    }

    /// Mean of f over the input distribution: a / 2 (E sin x1 = 0, E sin^2 x2 = 1/2).
    pub fn mean(&self) -> f64 {
        self.a / 2.0
    }

    /// The variance decomposition's nonzero terms (V1, V2, V13): with E x3^4 = pi^4/5 and
    /// E x3^8 = pi^8/9 on (-pi, pi), V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8 and
    /// V13 = b^2 pi^8 (1/18 - 1/50) = 8 b^2 pi^8 / 225; every other V_i and V_ij is zero.
    pub fn partial_variances(&self) -> (f64, f64, f64) {
        let pi4 = PI.powi(4);
        let v1 = (1.0 + self.b * pi4 / 5.0).powi(2) / 2.0;
        let v2 = self.a * self.a / 8.0;
        let v13 = 8.0 * self.b * self.b * pi4 * pi4 / 225.0;
        (v1, v2, v13)
    }

    /// Variance of f: a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2 (= V1 + V2 + V13).
    pub fn variance(&self) -> f64 {
        let (v1, v2, v13) = self.partial_variances();
        v1 + v2 + v13
    }

    /// First-order indices (S1, S2, S3) = (V1, V2, 0) / V.
    pub fn first_order(&self) -> [f64; 3] {
        let (v1, v2, _) = self.partial_variances();
        let v = self.variance();
        [v1 / v, v2 / v, 0.0]
    }

    /// Total indices (ST1, ST2, ST3) = (V1 + V13, V2, V13) / V.
    pub fn total_order(&self) -> [f64; 3] {
        let (v1, v2, v13) = self.partial_variances();
        let v = self.variance();
        [(v1 + v13) / v, v2 / v, v13 / v]
    }
}

impl Model for Ishigami {
    fn name(&self) -> &'static str {
        "ishigami"
    }

    /// Writes f into `peak_g` (see the module docs); a missing x1, x2 or x3 is `Invalid`.
    fn run(&self, case: &Case) -> Result<Record, RunError> {
        let x = |k: usize| required_x(case, k, self.name());
        let f = self.eval(x(0)?, x(1)?, x(2)?);
        Ok(Record {
            peak_g: Some(f),
            ..Record::default()
        })
    }

    fn cost_hint_s(&self, _case: &Case) -> f64 {
        // A few transcendental calls: far below the default for closed-form models.
        1e-7
    }
}

/// Sobol's g function (Sobol' 1993; Saltelli & Sobol' 1995), `sobol-g`:
/// f = prod_i (|4 x_i - 2| + a_i) / (1 + a_i) over the inputs `x1`..`x8` that the case sets,
/// each x_i independent and uniform on (0, 1).
///
/// Each factor has mean 1 and variance V_i = (1/3) / (1 + a_i)^2, so small a_i means an
/// important input: a_i = 0 makes x_i dominant, a_i = 99 makes it all but irrelevant. The
/// answers below are for a given set of active inputs, because the function is the product over
/// whichever inputs the study sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SobolG {
    /// a_i of `x1`..`x8`, each >= 0. Registered model: `SobolG::SALTELLI_A`.
    pub a: [f64; N_X],
}

impl SobolG {
    /// a = [0, 1, 4.5, 9, 99, 99, 99, 99], Saltelli & Sobol's (1995) choice, also used in
    /// Saltelli et al. (2010): two important inputs, two moderate, four negligible.
    pub const SALTELLI_A: [f64; N_X] = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];

    /// The registered `sobol-g` model.
    pub const SALTELLI: SobolG = SobolG {
        a: Self::SALTELLI_A,
    };

    /// The factor of input `i` (0-based) at value `x`.
    pub fn factor(&self, i: usize, x: f64) -> f64 {
        ((4.0 * x - 2.0).abs() + self.a[i]) / (1.0 + self.a[i])
    }

    /// The function over the set inputs: the product of `factor(i, x_i)` for each `Some`.
    pub fn eval(&self, x: &[Option<f64>; N_X]) -> f64 {
        x.iter()
            .enumerate()
            .filter_map(|(i, xi)| xi.map(|v| self.factor(i, v)))
            .product()
    }

    /// Mean of f: 1 whatever the active inputs (each factor has mean 1 on (0, 1)).
    pub fn mean(&self) -> f64 {
        1.0
    }

    /// First-order partial variance of input `i` (0-based): V_i = (1/3) / (1 + a_i)^2.
    pub fn partial_variance(&self, i: usize) -> f64 {
        (1.0 / 3.0) / (1.0 + self.a[i]).powi(2)
    }

    /// Variance of f over the `active` inputs (0-based indices):
    /// V = prod_i (1 + V_i) - 1, because f is a product of independent factors of mean 1.
    pub fn variance(&self, active: &[usize]) -> f64 {
        active
            .iter()
            .map(|&i| 1.0 + self.partial_variance(i))
            .product::<f64>()
            - 1.0
    }

    /// First-order indices S_i = V_i / V, in the order of `active`.
    pub fn first_order(&self, active: &[usize]) -> Vec<f64> {
        let v = self.variance(active);
        active
            .iter()
            .map(|&i| self.partial_variance(i) / v)
            .collect()
    }

    /// Total indices ST_i = V_i prod_{j != i} (1 + V_j) / V, in the order of `active`: every
    /// interaction term containing i is V_i times a product of the others' V_j.
    pub fn total_order(&self, active: &[usize]) -> Vec<f64> {
        let v = self.variance(active);
        let all: f64 = active
            .iter()
            .map(|&i| 1.0 + self.partial_variance(i))
            .product();
        active
            .iter()
            .map(|&i| {
                let vi = self.partial_variance(i);
                vi * all / (1.0 + vi) / v
            })
            .collect()
    }
}

impl Model for SobolG {
    fn name(&self) -> &'static str {
        "sobol-g"
    }

    /// Writes f into `peak_g` (see the module docs). No `x` set at all, or a non-finite one,
    /// is `Invalid`.
    fn run(&self, case: &Case) -> Result<Record, RunError> {
        if case.x.iter().all(Option::is_none) {
            return Err(RunError::Invalid(
                "sobol-g needs at least one of x1..x8 (set them in [parameters])".into(),
            ));
        }
        if let Some(k) = case
            .x
            .iter()
            .position(|x| x.is_some_and(|v| !v.is_finite()))
        {
            return Err(RunError::Invalid(format!(
                "sobol-g: x{} is not finite",
                k + 1
            )));
        }
        Ok(Record {
            peak_g: Some(self.eval(&case.x)),
            ..Record::default()
        })
    }

    fn cost_hint_s(&self, _case: &Case) -> f64 {
        // At most eight multiply-adds.
        1e-7
    }
}

/// `x{k+1}` of the case, or `Invalid` naming it when it is unset or not finite.
fn required_x(case: &Case, k: usize, model: &str) -> Result<f64, RunError> {
    match case.x[k] {
        Some(v) if v.is_finite() => Ok(v),
        Some(v) => Err(RunError::Invalid(format!(
            "{model}: x{} = {v} is not finite",
            k + 1
        ))),
        None => Err(RunError::Invalid(format!(
            "{model} needs x{} (set it in [parameters])",
            k + 1
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Body;

    fn case(x: &[(usize, f64)]) -> Case {
        let mut c = Case::new(Body::Sphere { radius_m: 1.0 }, 1.0);
        for &(k, v) in x {
            c.x[k] = Some(v);
        }
        c
    }

    fn round4(v: f64) -> f64 {
        (v * 1e4).round() / 1e4
    }

    /// The closed forms give the values widely printed for a = 7, b = 0.1 (e.g. Sudret 2008)
    /// to their four digits: V = 13.8446, S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424,
    /// 0.2437).
    #[test]
    fn ishigami_closed_forms_match_printed_values() {
        let m = Ishigami::STANDARD;
        assert_eq!(m.mean(), 3.5);
        assert_eq!(round4(m.variance()), 13.8446);
        assert_eq!(m.first_order().map(round4), [0.3139, 0.4424, 0.0]);
        assert_eq!(m.total_order().map(round4), [0.5576, 0.4424, 0.2437]);
        // The textbook form of the variance agrees with the sum of the partial variances.
        let (a, b, pi4) = (7.0, 0.1, PI.powi(4));
        let v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi4 * pi4 / 18.0 + 0.5;
        assert!((m.variance() - v).abs() < 1e-12 * v);
    }

    /// Mean and variance by a midpoint rule on a 64^3 grid (error ~1e-3 relative): checks the
    /// closed forms against the function itself, not against their own algebra.
    #[test]
    fn ishigami_moments_by_quadrature() {
        let m = Ishigami::STANDARD;
        let n = 64;
        let h = 2.0 * PI / n as f64;
        let node = |i: usize| -PI + (i as f64 + 0.5) * h;
        let (mut s, mut s2) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let f = m.eval(node(i), node(j), node(k));
                    s += f;
                    s2 += f * f;
                }
            }
        }
        let count = (n * n * n) as f64;
        let mean = s / count;
        let var = s2 / count - mean * mean;
        assert!((mean - m.mean()).abs() < 1e-9, "{mean}");
        assert!((var / m.variance() - 1.0).abs() < 2e-3, "{var}");
    }

    #[test]
    fn ishigami_runs_into_peak_g_and_names_missing_inputs() {
        let m = Ishigami::STANDARD;
        let r = m.run(&case(&[(0, 1.0), (1, 2.0), (2, 3.0)])).unwrap();
        let f = 1f64.sin() + 7.0 * 2f64.sin().powi(2) + 0.1 * 81.0 * 1f64.sin();
        assert!((r.peak_g.unwrap() - f).abs() < 1e-12);
        assert_eq!(
            r,
            Record {
                peak_g: r.peak_g,
                ..Record::default()
            },
            "only peak_g is set"
        );
        let err = m.run(&case(&[(0, 1.0), (2, 3.0)])).unwrap_err();
        assert_eq!(err.status(), splash_core::Status::Invalid);
        assert!(err.to_string().contains("x2"), "{err}");
        let err = m
            .run(&case(&[(0, 1.0), (1, f64::NAN), (2, 3.0)]))
            .unwrap_err();
        assert!(err.to_string().contains("x2"), "{err}");
    }

    /// For a = [0, 1, 4.5, 9, 99, 99, 99, 99] over all eight inputs, worked by hand from
    /// V_i = (1/3)/(1 + a_i)^2 and V = prod(1 + V_i) - 1 = 0.46542:
    /// S = (0.7162, 0.1790, 0.0237, 0.0072, 0.0001 x4), ST = (0.7871, 0.2422, 0.0343, 0.0105,
    /// 0.0001 x4). And V_i against a midpoint-rule variance of the factor itself.
    #[test]
    fn sobol_g_closed_forms() {
        let g = SobolG::SALTELLI;
        let all: Vec<usize> = (0..N_X).collect();
        assert_eq!(round4(g.variance(&all)), 0.4654);
        let n = 10_000;
        for i in 0..N_X {
            let f: Vec<f64> = (0..n)
                .map(|k| g.factor(i, (k as f64 + 0.5) / n as f64))
                .collect();
            let mean = f.iter().sum::<f64>() / n as f64;
            let var = f.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
            assert!((mean - 1.0).abs() < 1e-12, "factor {i} mean {mean}");
            assert!(
                (var / g.partial_variance(i) - 1.0).abs() < 1e-6,
                "V_{i}: {var}"
            );
        }
        let s1: Vec<f64> = g.first_order(&all).into_iter().map(round4).collect();
        assert_eq!(
            s1,
            [
                0.7162, 0.1790, 0.0237, 0.0072, 0.0001, 0.0001, 0.0001, 0.0001
            ]
        );
        let st: Vec<f64> = g.total_order(&all).into_iter().map(round4).collect();
        assert_eq!(
            st,
            [
                0.7871, 0.2422, 0.0343, 0.0105, 0.0001, 0.0001, 0.0001, 0.0001
            ]
        );
        // One input: the whole variance is its own (up to the rounding of (1 + V) - 1).
        assert!((g.first_order(&[2])[0] - 1.0).abs() < 1e-12);
        assert!((g.total_order(&[2])[0] - 1.0).abs() < 1e-12);
    }

    /// Mean and variance of the three-input function by a midpoint rule: |4x - 2| is piecewise
    /// linear with its kink on a cell edge, so the rule integrates each factor exactly and its
    /// square with error (4h)^2 / 12, about 1e-4 of the variance at h = 1/200.
    #[test]
    fn sobol_g_moments_by_quadrature() {
        let g = SobolG::SALTELLI;
        let n = 200;
        let node = |i: usize| (i as f64 + 0.5) / n as f64;
        let (mut s, mut s2) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let mut x = [None; N_X];
                    (x[0], x[1], x[3]) = (Some(node(i)), Some(node(j)), Some(node(k)));
                    let f = g.eval(&x);
                    s += f;
                    s2 += f * f;
                }
            }
        }
        let count = (n * n * n) as f64;
        let mean = s / count;
        let var = s2 / count - mean * mean;
        assert!((mean - 1.0).abs() < 1e-9, "{mean}");
        let v = g.variance(&[0, 1, 3]);
        assert!((var / v - 1.0).abs() < 3e-4, "{var} vs {v}");
    }

    #[test]
    fn sobol_g_runs_over_the_set_inputs() {
        let g = SobolG::SALTELLI;
        let r = g.run(&case(&[(0, 0.1), (4, 0.9)])).unwrap();
        let f = (1.6 / 1.0) * ((1.6 + 99.0) / 100.0);
        assert!((r.peak_g.unwrap() - f).abs() < 1e-12);
        assert_eq!(
            g.run(&case(&[])).unwrap_err().status(),
            splash_core::Status::Invalid
        );
        let err = g.run(&case(&[(0, 0.5), (6, f64::INFINITY)])).unwrap_err();
        assert!(err.to_string().contains("x7"), "{err}");
    }
}
