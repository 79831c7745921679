//! `[design.correlation]`: a Gaussian copula gives the rank correlation asked for, and a
//! matrix that is not a correlation matrix is refused naming the entry.

use splash_core::Case;

use super::{SPHERE, V, assert_err, continuous_doc, continuous_study, doc};

/// Spearman's rank correlation (no ties: the inputs are continuous).
fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let ranks = |v: &[f64]| {
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut rank = vec![0.0; v.len()];
        for (r, &i) in order.iter().enumerate() {
            rank[i] = r as f64;
        }
        rank
    };
    let (rx, ry) = (ranks(x), ranks(y));
    let n = x.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let sxy: f64 = rx
        .iter()
        .zip(&ry)
        .map(|(a, b)| (a - mean) * (b - mean))
        .sum();
    let sxx: f64 = rx.iter().map(|a| (a - mean).powi(2)).sum();
    sxy / sxx
}

const CORRELATION: &str = "[design.correlation]\ninputs = [\"velocity\", \"weight\", \"parameters.vm_constant\"]\n\
                           matrix = [[1, 0.6, -0.4], [0.6, 1.0, 0.25], [-0.4, 0.25, 1]]";

/// A Gaussian copula with normal-score correlation ρ gives rank correlation
/// (6/π) asin(ρ/2) whatever the marginals (here uniform, lognormal and normal). With
/// n = 20000 points the sample Spearman coefficient has a standard error of at most
/// ~1/sqrt(n); each pair must be within 4 of them, in lhs, mc and sobol designs alike. The
/// input left out of the correlation (pitch) stays uncorrelated, and every input keeps its
/// marginal: velocity inside its range, weight's lognormal mean.
#[test]
fn copula_gives_the_rank_correlation_asked_for() {
    let n = 20_000;
    let tolerance = 4.0 / (n as f64).sqrt();
    for kind in ["mc", "lhs", "sobol"] {
        let study = continuous_study(
            &format!("kind = \"{kind}\"\nsamples = {n}\n{CORRELATION}"),
            "",
        );
        let cases: Vec<Case> = (0..n).map(|i| study.point(i)).collect();
        let col = |f: fn(&Case) -> f64| cases.iter().map(f).collect::<Vec<f64>>();
        let v = col(|c| c.velocity_m_s);
        let w = col(|c| c.mass_kg.unwrap());
        let k = col(|c| c.vm_constant);
        let p = col(|c| c.pitch_deg);
        let expect = |rho: f64| 6.0 / std::f64::consts::PI * (rho / 2.0).asin();
        for (a, b, rho) in [(&v, &w, 0.6), (&v, &k, -0.4), (&w, &k, 0.25), (&v, &p, 0.0)] {
            let rs = spearman(a, b);
            assert!(
                (rs - expect(rho)).abs() < tolerance,
                "{kind}: ρ = {rho}: Spearman {rs}, expected {}",
                expect(rho)
            );
        }
        let (lo, hi) = (5.0 * 0.3048, 30.0 * 0.3048);
        assert!(v.iter().all(|&x| lo < x && x < hi));
        let mean_lb = w.iter().sum::<f64>() / n as f64 / 0.45359237;
        assert!(
            (mean_lb - 30.0).abs() < 4.0 * 6.0 / (n as f64).sqrt(),
            "{kind}: mean weight {mean_lb} lb"
        );
        assert!(
            study
                .notes()
                .iter()
                .any(|m| m.contains("design.correlation"))
                == (kind == "lhs")
        );
    }
}

/// A correlation matrix must be one: each way it is not gives its own error.
#[test]
fn correlation_errors_name_the_key() {
    let with = |inputs: &str, matrix: &str| {
        continuous_doc(
            &format!(
                "kind = \"mc\"\nsamples = 10\n[design.correlation]\ninputs = {inputs}\nmatrix = {matrix}"
            ),
            "damping = 0.01\ngauge = { levels = [\"0.04 in\", \"0.05 in\"] }",
        )
    };
    let two = "[\"velocity\", \"weight\"]";
    let key = "design.correlation.matrix";
    assert_err(
        &with(
            "[\"velocity\", \"weight\", \"pitch\"]",
            "[[1, -0.6, -0.6], [-0.6, 1, -0.6], [-0.6, -0.6, 1]]",
        ),
        key,
        "is not positive definite: its leading 3 x 3 minor (inputs velocity, weight, pitch) has determinant -5.120e-1",
    );
    assert_err(
        &with(two, "[[1, 1], [1, 1]]"),
        key,
        "is not positive definite: its leading 2 x 2 minor",
    );
    assert_err(
        &with(two, "[[1, 0.6], [0.5, 1]]"),
        key,
        "is not symmetric: matrix[1][0] = 0.5 but matrix[0][1] = 0.6",
    );
    assert_err(
        &with(two, "[[1, 0.6], [0.6, 0.9]]"),
        "design.correlation.matrix[1][1]",
        "0.9 is on the diagonal, which must be 1",
    );
    assert_err(
        &with(two, "[[1, 1.5], [1.5, 1]]"),
        "design.correlation.matrix[0][1]",
        "1.5 is out of range: a correlation is >= -1 and <= 1",
    );
    assert_err(
        &with(two, "[[1, nan], [nan, 1]]"),
        "design.correlation.matrix[0][1]",
        "NaN is not a finite number",
    );
    assert_err(
        &with(two, "[[1, \"0.5\"], [0.5, 1]]"),
        "design.correlation.matrix[0][1]",
        "expected a number",
    );
    assert_err(
        &with(two, "[[1, 0.5]]"),
        key,
        "has 1 rows; inputs names 2, so it must be 2 x 2",
    );
    assert_err(
        &with(two, "[[1, 0.5], [0.5]]"),
        "design.correlation.matrix[1]",
        "has 1 entries",
    );
    assert_err(
        &with("[\"velocity\", \"velocity\"]", "[[1, 0], [0, 1]]"),
        "design.correlation.inputs[1]",
        "\"velocity\" is already inputs[0]",
    );
    assert_err(
        &with("[\"velocity\", \"speed\"]", "[[1, 0], [0, 1]]"),
        "design.correlation.inputs[1]",
        "unknown input \"speed\" (inputs: velocity, pitch,",
    );
    assert_err(
        &with("[\"velocity\", \"damping\"]", "[[1, 0], [0, 1]]"),
        "design.correlation.inputs[1]",
        "\"damping\" is not varied in this study",
    );
    assert_err(
        &with("[\"velocity\", \"gauge\"]", "[[1, 0], [0, 1]]"),
        "design.correlation.inputs[1]",
        "\"gauge\" has levels (parameters.gauge)",
    );
    assert_err(
        &with("[\"velocity\"]", "[[1]]"),
        "design.correlation.inputs",
        "names 1 input(s); a correlation needs at least two",
    );
    assert_err(
        &continuous_doc(
            "kind = \"mc\"\nsamples = 10\n[design.correlation]\ninputs = [\"velocity\", \"weight\"]",
            "",
        ),
        key,
        "missing; the 2 x 2 correlation matrix",
    );
    assert_err(
        &continuous_doc(
            &format!("kind = \"saltelli\"\nsamples = 16\n{CORRELATION}"),
            "",
        ),
        "design.correlation",
        "a saltelli design assumes independent inputs",
    );
    assert_err(
        &doc("", SPHERE, &format!("kind = \"grid\"\n{CORRELATION}"), V),
        "design.correlation",
        "is not used by a grid design",
    );
    // Water density is given in [water] and named by its key or its table.key.
    let water = continuous_study(
        "kind = \"mc\"\nsamples = 10\n[design.correlation]\ninputs = [\"water.density\", \"velocity\"]\nmatrix = [[1, 0.3], [0.3, 1]]",
        "[water]\ndensity = { min = \"990 kg/m^3\", max = \"1030 kg/m^3\" }",
    );
    assert_eq!(water.n_points(), 10);
}
