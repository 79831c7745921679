//! `sph-surrogate`: a multi-fidelity correction of a cheap model (`rigid-vk`) fitted to SPH
//! runs, so that a million-point sweep carries the SPH model's fidelity at the rigid model's
//! cost.
//!
//! The correction is multiplicative, fitted on the log scale: for each corrected output y,
//!   ln(y_sph / y_base) = sum_j beta_j phi_j(z),   z_k = 2 (x_k - lo_k) / (hi_k - lo_k) - 1,
//! with phi a total-degree polynomial basis (constant, linear, or quadratic with cross terms)
//! in the inputs that varied over the training runs. The log ratio is what the physics makes
//! smooth: both models scale as V0^2 at first order, so their ratio carries only what SPH adds
//! (splash-up, compressibility, pitch), and a ratio can never turn a peak negative. The degree
//! is chosen by the leave-one-out error (from the hat matrix of the least-squares fit, exact
//! for linear least squares), and that error is kept with the fit as its stated fidelity.
//!
//! A surrogate is only asked inside its training box: an input outside [lo, hi] (or different
//! from a value that was constant in training) makes the run `invalid`, never a silent
//! extrapolation. Fitting and evaluation are here (pure numerics); reading runs.parquet and
//! writing the fit file are the CLI's and the study crate's.

use std::sync::Arc;

use crate::{Case, Model, Output, Record, RunError};

/// The outputs a surrogate corrects: the ones both the SPH model and a rigid model report as
/// finite positive numbers (a rigid body's mean pressure is unbounded at contact, so
/// `peak_pressure_pa` is not among them).
pub const CORRECTED: [Output; 3] = [Output::PeakG, Output::TPeak, Output::PeakForce];

/// One input of the fit: a runs.parquet input column and its training range.
#[derive(Clone, Debug, PartialEq)]
pub struct SurrogateInput {
    /// The column, e.g. `velocity_m_s` (its unit is in its name).
    pub column: String,
    /// Smallest training value.
    pub lo: f64,
    /// Largest training value (equal to `lo` for an input that did not vary).
    pub hi: f64,
}

/// The fitted correction of one output.
#[derive(Clone, Debug, PartialEq)]
pub struct Correction {
    /// The output corrected, one of `CORRECTED`.
    pub output: Output,
    /// Total degree of the polynomial basis (0, 1 or 2).
    pub degree: u8,
    /// Coefficients of the basis, in the order of `basis`.
    pub coef: Vec<f64>,
    /// Root-mean-square leave-one-out error of ln(y_sph / y_base): the fidelity a user can
    /// expect between training points (0.05 is about 5 %).
    pub loo_rms: f64,
    /// Root-mean-square residual of ln(y_sph / y_base) on the training runs.
    pub train_rms: f64,
    /// Training runs used for this output.
    pub n: usize,
}

/// A fitted surrogate: which cheap model it corrects, over which inputs, and the corrections.
#[derive(Clone, Debug, PartialEq)]
pub struct Surrogate {
    /// The model corrected (`rigid-vk`).
    pub base: String,
    /// The model fitted to (`sph`).
    pub target: String,
    /// The body shape of the training runs (`Body::shape_name`); another shape is invalid.
    pub shape: String,
    /// The inputs, in basis order: every input column of the training cases, those that did
    /// not vary included (with lo = hi), so a case that differs from the training in anything
    /// the surrogate cannot see is refused.
    pub inputs: Vec<SurrogateInput>,
    /// One correction per corrected output.
    pub corrections: Vec<Correction>,
}

/// Why a surrogate could not be fitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Too few usable training runs for even a constant correction with an error estimate.
    #[error(
        "{output}: {n} usable training runs (ok in both models, finite and positive); at least 3 are needed"
    )]
    TooFewRuns {
        /// The output.
        output: String,
        /// Usable runs.
        n: usize,
    },
    /// Columns of different lengths.
    #[error("input {column} has {got} values, expected {expected}")]
    Length {
        /// The column.
        column: String,
        /// Its length.
        got: usize,
        /// The training set's length.
        expected: usize,
    },
    /// A non-finite input value.
    #[error("input {column} has a non-finite value in training run {row}")]
    NonFinite {
        /// The column.
        column: String,
        /// The row.
        row: usize,
    },
}

/// The training set: input columns and, per corrected output, the target and base model
/// values of the same runs (`None` where a run was not ok or the output is null).
pub struct TrainingSet<'a> {
    /// (column, values), one value per training run.
    pub inputs: Vec<(String, &'a [f64])>,
    /// One entry per corrected output.
    pub outputs: Vec<OutputColumns>,
}

/// (output, target values, base values) of one corrected output over the training runs.
pub type OutputColumns = (Output, Vec<Option<f64>>, Vec<Option<f64>>);

/// Fit a surrogate of `target` as a correction of `base`.
pub fn fit(
    base: &str,
    target: &str,
    shape: &str,
    data: &TrainingSet<'_>,
) -> Result<Surrogate, FitError> {
    let n = data.inputs.first().map_or(0, |c| c.1.len());
    let mut inputs = Vec::new();
    for (column, values) in &data.inputs {
        if values.len() != n {
            return Err(FitError::Length {
                column: column.clone(),
                got: values.len(),
                expected: n,
            });
        }
        if let Some(row) = values.iter().position(|v| !v.is_finite()) {
            return Err(FitError::NonFinite {
                column: column.clone(),
                row,
            });
        }
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        inputs.push(SurrogateInput {
            column: column.clone(),
            lo,
            hi,
        });
    }
    let mut corrections = Vec::new();
    for (output, target_values, base_values) in &data.outputs {
        let rows: Vec<usize> = (0..n)
            .filter(|&i| {
                matches!((target_values.get(i), base_values.get(i)),
                    (Some(Some(t)), Some(Some(b))) if *t > 0.0 && *b > 0.0 && t.is_finite() && b.is_finite())
            })
            .collect();
        if rows.len() < 3 {
            return Err(FitError::TooFewRuns {
                output: output.column().to_string(),
                n: rows.len(),
            });
        }
        let z: Vec<Vec<f64>> = rows
            .iter()
            .map(|&i| {
                let x: Vec<f64> = data.inputs.iter().map(|c| c.1[i]).collect();
                scaled(&inputs, &x)
            })
            .collect();
        let y: Vec<f64> = rows
            .iter()
            .map(|&i| (target_values[i].unwrap() / base_values[i].unwrap()).ln())
            .collect();
        // The degree with the smallest leave-one-out error among those the data determine
        // with room to spare (at least two runs per coefficient).
        let mut best: Option<Correction> = None;
        for degree in 0..=2u8 {
            let p = basis_len(inputs.len(), degree);
            if rows.len() < 2 * p.max(2) {
                break;
            }
            let phi: Vec<Vec<f64>> = z.iter().map(|z| basis(z, degree)).collect();
            let Some(ls) = least_squares(&phi, &y) else {
                continue;
            };
            let c = Correction {
                output: *output,
                degree,
                coef: ls.coef,
                loo_rms: ls.loo_rms,
                train_rms: ls.train_rms,
                n: rows.len(),
            };
            if best.as_ref().is_none_or(|b| c.loo_rms < b.loo_rms) {
                best = Some(c);
            }
        }
        corrections.push(best.ok_or_else(|| FitError::TooFewRuns {
            output: output.column().to_string(),
            n: rows.len(),
        })?);
    }
    Ok(Surrogate {
        base: base.to_string(),
        target: target.to_string(),
        shape: shape.to_string(),
        inputs,
        corrections,
    })
}

/// Inputs scaled to [-1, 1] over their training range (0 for one that did not vary).
fn scaled(inputs: &[SurrogateInput], x: &[f64]) -> Vec<f64> {
    inputs
        .iter()
        .zip(x)
        .map(|(inp, &v)| {
            if inp.hi > inp.lo {
                2.0 * (v - inp.lo) / (inp.hi - inp.lo) - 1.0
            } else {
                0.0
            }
        })
        .collect()
}

/// Number of basis functions of total degree <= `degree` in d variables (constant ones
/// included: a constant input only repeats a column, which the fit drops as rank-deficient).
fn basis_len(d: usize, degree: u8) -> usize {
    match degree {
        0 => 1,
        1 => 1 + d,
        _ => 1 + d + d * (d + 1) / 2,
    }
}

/// The basis at z: 1; z_k; z_j z_k (j <= k).
fn basis(z: &[f64], degree: u8) -> Vec<f64> {
    let mut out = vec![1.0];
    if degree >= 1 {
        out.extend_from_slice(z);
    }
    if degree >= 2 {
        for j in 0..z.len() {
            for k in j..z.len() {
                out.push(z[j] * z[k]);
            }
        }
    }
    out
}

struct LeastSquares {
    coef: Vec<f64>,
    loo_rms: f64,
    train_rms: f64,
}

/// Least squares by Householder QR, with leave-one-out residuals e_i / (1 - h_ii) from the
/// hat matrix H = Q Q^T. Columns that are (numerically) dependent on earlier ones — an input
/// that never varied — get a zero coefficient. `None` if a training run has h_ii = 1 (it alone
/// determines a coefficient, so its leave-one-out error is undefined).
fn least_squares(phi: &[Vec<f64>], y: &[f64]) -> Option<LeastSquares> {
    let (n, p) = (phi.len(), phi[0].len());
    // Column-major copy of the design matrix.
    let mut a: Vec<Vec<f64>> = (0..p).map(|j| phi.iter().map(|r| r[j]).collect()).collect();
    let mut b = y.to_vec();
    let mut vs: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut kept: Vec<usize> = Vec::new();
    let scale: Vec<f64> = a
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    let mut row = 0;
    for j in 0..p {
        if row == n {
            break;
        }
        let norm = a[j][row..].iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm <= 1e-10 * scale[j].max(f64::MIN_POSITIVE) {
            continue;
        }
        let alpha = if a[j][row] > 0.0 { -norm } else { norm };
        let mut v = a[j][row..].to_vec();
        v[0] -= alpha;
        let vnorm2: f64 = v.iter().map(|x| x * x).sum();
        for col in a.iter_mut().skip(j).chain(std::iter::once(&mut b)) {
            let d: f64 = v.iter().zip(&col[row..]).map(|(a, b)| a * b).sum();
            let f = 2.0 * d / vnorm2;
            for (c, vi) in col[row..].iter_mut().zip(&v) {
                *c -= f * vi;
            }
        }
        vs.push((row, v));
        kept.push(j);
        row += 1;
    }
    let r = kept.len();
    // Back substitution on the kept columns: R[0..r, kept] coef = b[0..r].
    let mut coef_kept = vec![0.0; r];
    for i in (0..r).rev() {
        let s: f64 = (i + 1..r).map(|k| a[kept[k]][i] * coef_kept[k]).sum();
        coef_kept[i] = (b[i] - s) / a[kept[i]][i];
    }
    let mut coef = vec![0.0; p];
    for (i, &j) in kept.iter().enumerate() {
        coef[j] = coef_kept[i];
    }
    // h_ii = sum over the first r columns of Q of Q_ik^2: apply the reflections to e_k.
    let mut h = vec![0.0; n];
    for k in 0..r {
        let mut q = vec![0.0; n];
        q[k] = 1.0;
        for (row, v) in vs.iter().rev() {
            let vnorm2: f64 = v.iter().map(|x| x * x).sum();
            let d: f64 = v.iter().zip(&q[*row..]).map(|(a, b)| a * b).sum();
            let f = 2.0 * d / vnorm2;
            for (c, vi) in q[*row..].iter_mut().zip(v) {
                *c -= f * vi;
            }
        }
        for (hi, qi) in h.iter_mut().zip(&q) {
            *hi += qi * qi;
        }
    }
    let (mut loo, mut train) = (0.0, 0.0);
    for i in 0..n {
        let fitted: f64 = phi[i].iter().zip(&coef).map(|(a, b)| a * b).sum();
        let e = y[i] - fitted;
        if 1.0 - h[i] < 1e-9 {
            return None;
        }
        train += e * e;
        loo += (e / (1.0 - h[i])).powi(2);
    }
    Some(LeastSquares {
        coef,
        loo_rms: (loo / n as f64).sqrt(),
        train_rms: (train / n as f64).sqrt(),
    })
}

impl Surrogate {
    /// The correction factor y_target / y_base of each corrected output at `case`, or
    /// `Invalid` naming the input outside the training box.
    pub fn factors(&self, case: &Case) -> Result<Vec<(Output, f64)>, RunError> {
        if case.body.shape_name() != self.shape {
            return Err(RunError::Invalid(format!(
                "the surrogate was trained on a {}, not a {}",
                self.shape,
                case.body.shape_name()
            )));
        }
        let mut x = Vec::with_capacity(self.inputs.len());
        for inp in &self.inputs {
            let v = case.column_value(&inp.column).ok_or_else(|| {
                RunError::Invalid(format!(
                    "the surrogate needs {} but this case has none",
                    inp.column
                ))
            })?;
            // A relative slack of 1e-9 keeps a boundary point of the training design inside.
            let slack = 1e-9 * inp.lo.abs().max(inp.hi.abs()).max(f64::MIN_POSITIVE);
            if !(v >= inp.lo - slack && v <= inp.hi + slack) {
                return Err(RunError::Invalid(if inp.hi > inp.lo {
                    format!(
                        "{} = {v} is outside the surrogate's training range [{}, {}]",
                        inp.column, inp.lo, inp.hi
                    )
                } else {
                    format!(
                        "{} = {v}, but the surrogate was trained at {} only",
                        inp.column, inp.lo
                    )
                }));
            }
            x.push(v);
        }
        let z = scaled(&self.inputs, &x);
        Ok(self
            .corrections
            .iter()
            .map(|c| {
                let phi = basis(&z, c.degree);
                let log: f64 = phi.iter().zip(&c.coef).map(|(a, b)| a * b).sum();
                (c.output, log.exp())
            })
            .collect())
    }
}

/// `sph-surrogate`: the base model's record with its corrected outputs multiplied by the
/// fitted factors; every other output null (they are not the SPH model's).
pub struct Corrected {
    base: Arc<dyn Model>,
    fit: Arc<Surrogate>,
}

impl Corrected {
    /// The correction `fit` of `base`, which must be the model it was fitted on.
    pub fn new(base: Arc<dyn Model>, fit: Arc<Surrogate>) -> Result<Corrected, String> {
        if base.name() != fit.base {
            return Err(format!(
                "the surrogate corrects {}, not {}",
                fit.base,
                base.name()
            ));
        }
        Ok(Corrected { base, fit })
    }

    /// The fitted correction.
    pub fn fit(&self) -> &Surrogate {
        &self.fit
    }
}

impl Model for Corrected {
    fn name(&self) -> &'static str {
        "sph-surrogate"
    }

    fn run(&self, case: &Case) -> Result<Record, RunError> {
        let factors = self.fit.factors(case)?;
        let from = self.base.run(case)?;
        let mut out = Record::default();
        for (output, f) in factors {
            out[output] = from[output].map(|v| v * f);
        }
        Ok(out)
    }

    fn validity(&self, case: &Case) -> Option<String> {
        self.base.validity(case)
    }

    fn cost_hint_s(&self, _case: &Case) -> f64 {
        // One rigid run and a few dozen multiply-adds.
        2e-6
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Body;
    use crate::rigid::Rigid;

    fn sphere(v: f64, m: f64) -> Case {
        let mut c = Case::new(Body::Sphere { radius_m: 0.6 }, v);
        c.mass_kg = Some(m);
        c
    }

    /// A training grid over velocity and mass, with pitch constant at 0.
    fn grid() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (mut v, mut m, mut p) = (vec![], vec![], vec![]);
        for i in 0..7 {
            for j in 0..6 {
                v.push(3.0 + i as f64);
                m.push(10.0 + 8.0 * j as f64);
                p.push(0.0);
            }
        }
        (v, m, p)
    }

    #[test]
    fn a_quadratic_log_correction_is_recovered_exactly() {
        let (v, m, p) = grid();
        let truth = |v: f64, m: f64| {
            let (zv, zm) = ((v - 6.0) / 3.0, (m - 30.0) / 20.0);
            0.1 + 0.2 * zv - 0.05 * zv * zv + 0.1 * zm + 0.03 * zv * zm
        };
        let base: Vec<Option<f64>> = v.iter().map(|v| Some(v * v)).collect();
        let target: Vec<Option<f64>> = v
            .iter()
            .zip(&m)
            .map(|(&v, &m)| Some(v * v * truth(v, m).exp()))
            .collect();
        let data = TrainingSet {
            inputs: vec![
                ("velocity_m_s".into(), &v),
                ("mass_kg".into(), &m),
                ("pitch_deg".into(), &p),
            ],
            outputs: vec![(Output::PeakG, target, base)],
        };
        let s = fit("rigid-vk", "sph", "sphere", &data).unwrap();
        let c = &s.corrections[0];
        assert_eq!(c.degree, 2);
        assert!(c.loo_rms < 1e-12 && c.train_rms < 1e-12, "{c:?}");
        let case = sphere(4.5, 22.0);
        let f = s.factors(&case).unwrap();
        assert_eq!(f[0].0, Output::PeakG);
        assert!((f[0].1.ln() - truth(4.5, 22.0)).abs() < 1e-12);
    }

    #[test]
    fn outside_the_training_box_is_invalid_and_named() {
        let (v, m, p) = grid();
        let ones: Vec<Option<f64>> = v.iter().map(|_| Some(1.0)).collect();
        let data = TrainingSet {
            inputs: vec![
                ("velocity_m_s".into(), &v),
                ("mass_kg".into(), &m),
                ("pitch_deg".into(), &p),
            ],
            outputs: vec![(Output::PeakG, ones.clone(), ones)],
        };
        let s = fit("rigid-vk", "sph", "sphere", &data).unwrap();
        // Boundary points are inside.
        assert!(s.factors(&sphere(3.0, 50.0)).is_ok());
        let e = s.factors(&sphere(9.5, 20.0)).unwrap_err();
        assert!(e.to_string().contains("velocity_m_s = 9.5") && e.to_string().contains("[3, 9]"));
        let mut pitched = sphere(5.0, 20.0);
        pitched.pitch_deg = 5.0;
        let e = s.factors(&pitched).unwrap_err();
        assert!(e.to_string().contains("trained at 0 only"), "{e}");
        let mut cone = sphere(5.0, 20.0);
        cone.body = Body::Cone {
            deadrise_rad: 0.3,
            nose_radius_m: 0.0,
            base_radius_m: None,
        };
        assert!(
            s.factors(&cone)
                .unwrap_err()
                .to_string()
                .contains("trained on a sphere")
        );
    }

    #[test]
    fn a_surrogate_of_wagner_over_von_karman_predicts_wagner_between_training_points() {
        // The real use with a cheap target: rigid-wagner as the "high-fidelity" model, so the
        // prediction can be checked anywhere in the box.
        let (v, m, p) = grid();
        let run = |model: &dyn Model| -> Vec<Record> {
            v.iter()
                .zip(&m)
                .map(|(&v, &m)| model.run(&sphere(v, m)).unwrap())
                .collect()
        };
        let (vk, wagner) = (run(&Rigid::VON_KARMAN), run(&Rigid::WAGNER));
        let col = |r: &[Record], o: Output| r.iter().map(|r| r[o]).collect::<Vec<_>>();
        let data = TrainingSet {
            inputs: vec![
                ("velocity_m_s".into(), &v),
                ("mass_kg".into(), &m),
                ("pitch_deg".into(), &p),
            ],
            outputs: CORRECTED
                .iter()
                .map(|&o| (o, col(&wagner, o), col(&vk, o)))
                .collect(),
        };
        let fitted = Arc::new(fit("rigid-vk", "rigid-wagner", "sphere", &data).unwrap());
        for c in &fitted.corrections {
            assert!(c.n == 42 && c.loo_rms < 0.01, "{c:?}");
        }
        let corrected = Corrected::new(Arc::new(Rigid::VON_KARMAN), fitted.clone()).unwrap();
        assert!(Corrected::new(Arc::new(Rigid::WAGNER), fitted.clone()).is_err());
        let mut worst = 0.0f64;
        for (v, m) in [(3.7, 13.0), (5.5, 31.0), (8.2, 47.0), (6.1, 19.5)] {
            let case = sphere(v, m);
            let got = corrected.run(&case).unwrap();
            let want = Rigid::WAGNER.run(&case).unwrap();
            for (&o, c) in CORRECTED.iter().zip(&fitted.corrections) {
                let err = (got[o].unwrap() / want[o].unwrap()).ln().abs();
                assert!(
                    err < 4.0 * c.loo_rms.max(1e-6),
                    "{o} at ({v}, {m}): {err} vs {c:?}"
                );
                worst = worst.max(err);
            }
            // Only the corrected outputs are reported.
            assert_eq!(got.pressure_at_peak_pa, None);
        }
        assert!(worst > 0.0);
    }
}
