//! Correlated inputs through a Gaussian copula (`[design.correlation]`): a design's uniforms
//! u of the correlated inputs become normal scores z = Φ⁻¹(u), are mixed by the Cholesky
//! factor L of the correlation matrix R (z' = L z, so z' has correlation R), and each input
//! takes the value of its own distribution at z' (its quantile at Φ(z'); a normal or
//! lognormal input directly from z', which keeps its tails to the last digit).
//!
//! R is the Pearson correlation of the normal scores. Each input keeps its marginal
//! distribution; the rank (Spearman) correlation of two inputs is (6/π) asin(ρ/2), whatever
//! their marginals.

use statrs::distribution::{ContinuousCDF, Normal};

use crate::error::{KeyPath, StudyError};
use splash_core::{Input, N_INPUTS};

use crate::params::Varied;
use crate::reader::{Field, Table};

/// Cholesky pivots (the ratio of successive leading minors) at or below this are taken as
/// zero: such a matrix is singular to within rounding, and its factor would turn rounding
/// noise into large scores.
const SINGULAR: f64 = 1e-10;

/// The correlated inputs and the factor that correlates them.
#[derive(Clone, Debug)]
pub(crate) struct Copula {
    /// Design-dimension positions of the inputs, in the matrix's order.
    members: Vec<usize>,
    /// Whether each design dimension is one of `members`.
    member: [bool; N_INPUTS],
    /// L, lower triangular, row after row (k x k).
    factor: Vec<f64>,
}

impl Copula {
    /// Parse `[design.correlation]` against the study's varied inputs (in design-dimension
    /// order, with where each was given).
    pub fn parse(table: &Table, varied: &[(Input, Varied, KeyPath)]) -> Result<Copula, StudyError> {
        table.only(&["inputs", "matrix"], " in [design.correlation]")?;
        let inputs_field = table.get("inputs").ok_or_else(|| {
            table.missing(
                "inputs",
                "name the correlated inputs, e.g. inputs = [\"velocity\", \"weight\"]",
            )
        })?;
        let items = inputs_field.array()?;
        if items.len() < 2 {
            return Err(inputs_field.err(format!(
                "names {} input(s); a correlation needs at least two",
                items.len()
            )));
        }
        let mut members: Vec<usize> = Vec::with_capacity(items.len());
        let mut names: Vec<&str> = Vec::with_capacity(items.len());
        for item in &items {
            let name = item.str()?;
            let pos = resolve(item, name, varied)?;
            if let Some(first) = members.iter().position(|&m| m == pos) {
                return Err(item.err(format!(
                    "\"{name}\" is already inputs[{first}]; name each input once"
                )));
            }
            members.push(pos);
            names.push(name);
        }

        let k = members.len();
        let matrix_field = table.get("matrix").ok_or_else(|| {
            table.missing(
                "matrix",
                &format!(
                    "the {k} x {k} correlation matrix of the inputs, e.g. matrix = [[1.0, 0.6], [0.6, 1.0]]"
                ),
            )
        })?;
        let rows = matrix_field.array()?;
        if rows.len() != k {
            return Err(matrix_field.err(format!(
                "has {} rows; inputs names {k}, so it must be {k} x {k}",
                rows.len()
            )));
        }
        let mut r = vec![0.0; k * k];
        for (i, row) in rows.iter().enumerate() {
            let cells = row.array()?;
            if cells.len() != k {
                return Err(row.err(format!(
                    "has {} entries; the matrix must be {k} x {k} (one row and column per input)",
                    cells.len()
                )));
            }
            for (j, cell) in cells.iter().enumerate() {
                r[i * k + j] = entry(cell, i == j)?;
            }
        }
        for i in 0..k {
            for j in 0..i {
                if r[i * k + j] != r[j * k + i] {
                    return Err(matrix_field.err(format!(
                        "is not symmetric: matrix[{i}][{j}] = {} but matrix[{j}][{i}] = {}",
                        r[i * k + j],
                        r[j * k + i]
                    )));
                }
            }
        }
        let factor = cholesky(&r, k).map_err(|(minor, det)| {
            matrix_field.err(format!(
                "is not positive definite: its leading {minor} x {minor} minor (inputs {}) has determinant {det:.3e}, not > 0, so no normal scores have these correlations",
                names[..minor].join(", ")
            ))
        })?;
        let mut member = [false; N_INPUTS];
        for &m in &members {
            member[m] = true;
        }
        Ok(Copula {
            members,
            member,
            factor,
        })
    }

    /// Whether design dimension `pos` is correlated (and so takes its value from a score).
    pub fn is_member(&self, pos: usize) -> bool {
        self.member[pos]
    }

    /// The correlated normal scores: `z[pos]` for every member `pos`, from the uniforms `u`
    /// of all design dimensions.
    pub fn scores(&self, u: &[f64], z: &mut [f64]) {
        let normal = Normal::standard();
        let k = self.members.len();
        let mut white = [0.0; N_INPUTS];
        for (w, &pos) in white.iter_mut().zip(&self.members) {
            *w = normal.inverse_cdf(u[pos]);
        }
        for (m, &pos) in self.members.iter().enumerate() {
            let row = &self.factor[m * k..][..=m];
            z[pos] = row.iter().zip(&white).map(|(l, w)| l * w).sum();
        }
    }
}

/// The design dimension of input `name`: a study-file key (`velocity`, `density`) or a
/// table-qualified one (`water.density`), which must be a range or distribution.
fn resolve(
    item: &Field,
    name: &str,
    varied: &[(Input, Varied, KeyPath)],
) -> Result<usize, StudyError> {
    let slot = Input::ALL
        .into_iter()
        .find(|s| name == s.key() || name == s.spec().path())
        .ok_or_else(|| {
            item.err(format!(
                "unknown input \"{name}\" (inputs: {})",
                Input::ALL.map(|s| s.key()).join(", ")
            ))
        })?;
    let Some(pos) = varied.iter().position(|v| v.0 == slot) else {
        return Err(item.err(format!(
            "\"{name}\" is not varied in this study (it is fixed, left to its default, or not an input of this body); only varied inputs can be correlated"
        )));
    };
    if let Varied::Levels(_) = varied[pos].1 {
        return Err(item.err(format!(
            "\"{name}\" has levels ({}); a correlated input must be a min/max range without steps or a distribution",
            varied[pos].2
        )));
    }
    Ok(pos)
}

/// A matrix entry: a finite number in [-1, 1], and 1 on the diagonal.
fn entry(cell: &Field, diagonal: bool) -> Result<f64, StudyError> {
    let x = match cell.value {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(x) => *x,
        _ => return Err(cell.expected("a number")),
    };
    if !x.is_finite() {
        return Err(cell.err(format!("{x} is not a finite number")));
    }
    if diagonal && x != 1.0 {
        return Err(cell.err(format!(
            "{x} is on the diagonal, which must be 1 (an input's correlation with itself)"
        )));
    }
    if !(-1.0..=1.0).contains(&x) {
        return Err(cell.err(format!(
            "{x} is out of range: a correlation is >= -1 and <= 1"
        )));
    }
    Ok(x)
}

/// The lower Cholesky factor of the k x k matrix `r` (row after row), or the first leading
/// minor that is not positive, with its determinant (the product of the pivots so far).
fn cholesky(r: &[f64], k: usize) -> Result<Vec<f64>, (usize, f64)> {
    let mut l = vec![0.0; k * k];
    let mut det = 1.0;
    for i in 0..k {
        for j in 0..=i {
            let dot: f64 = (0..j).map(|m| l[i * k + m] * l[j * k + m]).sum();
            let value = r[i * k + j] - dot;
            if i == j {
                det *= value;
                if value.is_nan() || value <= SINGULAR {
                    return Err((i + 1, det));
                }
                l[i * k + i] = value.sqrt();
            } else {
                l[i * k + j] = value / l[j * k + j];
            }
        }
    }
    Ok(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_reproduces_the_matrix() {
        let r = [1.0, 0.6, -0.3, 0.6, 1.0, 0.2, -0.3, 0.2, 1.0];
        let l = cholesky(&r, 3).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let llt: f64 = (0..3).map(|m| l[i * 3 + m] * l[j * 3 + m]).sum();
                assert!((llt - r[i * 3 + j]).abs() < 1e-15, "({i}, {j})");
            }
            assert!(l[i * 3 + i + 1..(i + 1) * 3].iter().all(|&x| x == 0.0));
        }
    }

    /// A perfectly correlated pair is singular, and three inputs each pairwise at -0.6 cannot
    /// be: the determinant of their 3 x 3 matrix is 1 - 3(0.36) - 2(0.216) < 0.
    #[test]
    fn cholesky_names_the_first_bad_minor() {
        assert_eq!(cholesky(&[1.0, 1.0, 1.0, 1.0], 2).unwrap_err().0, 2);
        let r = [1.0, -0.6, -0.6, -0.6, 1.0, -0.6, -0.6, -0.6, 1.0];
        let (minor, det) = cholesky(&r, 3).unwrap_err();
        assert_eq!(minor, 3);
        assert!(
            (det - (1.0 - 3.0 * 0.36 - 2.0 * 0.216)).abs() < 1e-12,
            "{det}"
        );
    }
}
