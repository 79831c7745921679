//! The shell's spring and buckling limits against Bingman Section II (eq. 2.21-2.35, Tables II
//! and III of Bingman 1967, *Water Impact Loads on Structures*, Table III in data/published).

mod common;
use common::data;

use splash_models::ShellStiffness;
use splash_models::shell::stiffness::{
    self, StiffnessLaw, bracket, psi4_prime, psi4_prime_asymptotic, psi4_prime_series,
};

/// Bingman's shells in inches and psi: R = 24 in, E = 10.5e6 psi, nu = 0.3.
const R_IN: f64 = 24.0;
const E_PSI: f64 = 10.5e6;

#[test]
fn psi4_prime_has_the_zero_and_minimum_the_text_quotes() {
    // Section II: "psi4' decreases from plus infinity (mu = 0) to zero (mu = 2.67). Then psi4'
    // reaches a maximum negative value of -0.0213 (mu = 3.60)". Timoshenko's Table 84 steps
    // mu by 0.1; the minimum itself is at 3.648, -0.02130, and the table's 3.6 reads -0.0213.
    let zero = splash_models::numeric::root(psi4_prime_series, 2.0, 3.0, 1e-12).unwrap();
    assert!((zero - 2.67).abs() < 0.005, "zero at {zero}");
    let (at, min) = splash_models::numeric::maximize(|m| -psi4_prime_series(m), 3.0, 4.5, 1e-10);
    assert!((-min + 0.0213).abs() < 0.00005, "minimum {}", -min);
    assert!((at - 3.60).abs() < 0.05, "minimum at {at}");
    assert!((psi4_prime_series(3.6) + 0.0213).abs() < 0.00005);
    assert!(
        psi4_prime_series(1e-3) > 600.0,
        "+infinity at 0 (2 / (pi mu))"
    );
    // "The function psi4' does not exceed +-0.0213 for values of mu above approximately 2.40."
    for i in 0..400 {
        let mu = 2.45 + i as f64 * 0.05;
        assert!(psi4_prime(mu).abs() < 0.0214, "mu = {mu}");
    }
}

#[test]
fn psi4_prime_matches_table_ii() {
    // Table II, h = 0.04 in, the rigid sphere's first penetrations (Table VII): c, mu (eq. 2.24,
    // 1.818 c / sqrt(a h)), psi4' and E % = 100 (pi mu / 2) psi4' (the second term of eq. 2.22's
    // bracket over the first). psi4' is printed to 4 decimals from Timoshenko's 4-decimal table:
    // the rows below mu = 6 agree to 1e-4; E agrees to 0.15 (row 3's -6.4 is what the table's
    // psi4'(5.4) = -0.0075 gives, not its printed -0.0074).
    let rows = [
        (1.696, 3.15, -0.0171, -8.5),
        (2.392, 4.44, -0.0163, -11.4),
        (2.917, 5.41, -0.0074, -6.4),
    ];
    let sqrt_ah = (R_IN * 0.04).sqrt();
    for (c, mu_printed, psi_printed, e_printed) in rows {
        let mu = 1.818 * c / sqrt_ah;
        assert!((mu - mu_printed).abs() < 0.005, "c = {c}: mu {mu}");
        let psi = psi4_prime(mu);
        assert!(
            (psi - psi_printed).abs() <= 1e-4,
            "mu = {mu}: psi4' {psi} vs {psi_printed}"
        );
        let e = 100.0 * std::f64::consts::FRAC_PI_2 * mu * psi;
        assert!(
            (e - e_printed).abs() <= 0.15,
            "mu = {mu}: E {e} vs {e_printed}"
        );
    }
    // Row 4 (mu = 6.22 > 6, from eq. 2.23) prints psi4' -.0030 and E -2.0, which disagree with
    // each other (-.0030 gives E -2.9); eq. 2.23 and the series both give -.00255 (E -2.5).
    let mu = 1.818 * 3.352 / sqrt_ah;
    assert!((psi4_prime(mu) + 0.00255).abs() < 0.00001);
    assert!((psi4_prime_series(mu) - psi4_prime_asymptotic(mu)).abs() < 0.00002);
    // Rows 5 on print zeros: "psi4' was less than .0005", "E was less than 0.5 %". Eq. 2.23
    // agrees at mu = 6.92 and 7.53 but not beyond: it gives 5.3e-4 and 5.2e-4 (E 0.67 and
    // 0.70 %) at mu = 8.09 and 8.59, and E 0.60 and 0.47 % after. Not reproduced: the text does
    // not say how those zeros were computed; ours stay within 5.4e-4 and 0.71 %.
    for (c, below) in [
        (3.728, true),
        (4.060, true),
        (4.359, false),
        (4.631, false),
        (4.881, true),
        (5.112, true),
    ] {
        let mu = 1.818 * c / sqrt_ah;
        let psi = psi4_prime(mu);
        assert_eq!(psi.abs() < 0.0005, below, "c = {c}: {psi}");
        assert!(
            psi.abs() < 0.00054 && (100.0 * std::f64::consts::FRAC_PI_2 * mu * psi).abs() < 0.71
        );
    }
}

#[test]
fn kelvin_stiffness_runs_from_the_point_load_to_the_membrane_law() {
    // Fig. 11: K from eq. 2.21 (c = 0) through eq. 2.22 to the linear extension of eq. 2.34.
    let (h, nu) = (0.04, 0.3);
    let kelvin = StiffnessLaw::new(ShellStiffness::Kelvin, R_IN, h, E_PSI, nu);
    let membrane = StiffnessLaw::new(ShellStiffness::Eq234, R_IN, h, E_PSI, nu);
    let k = |law: &StiffnessLaw, c: f64| law.at(c, c * c);
    // Eq. 2.35 at c = 0, lb/in.
    let kc = 4.0 * E_PSI * h * h / ((3.0f64 * (1.0 - nu * nu)).sqrt() * R_IN);
    assert!((k(&kelvin, 0.0) / kc - 1.0).abs() < 1e-12);
    assert!((kelvin.concentrated() / kc - 1.0).abs() < 1e-14);
    // Increasing, and within the "approximately 12 percent" the text allows for neglecting
    // psi4' (Table II's worst E) of eq. 2.34 from the first 0.00025 s (c = 1.696 in) on.
    let mut last = 0.0;
    for i in 0..200 {
        let c = i as f64 * 0.05;
        let kk = k(&kelvin, c);
        assert!(kk > last, "c = {c}");
        last = kk;
        if c >= 1.696 {
            assert!((kk / k(&membrane, c) - 1.0).abs() < 0.12, "c = {c}");
        }
    }
    // The bracket of eq. 2.22 is positive (a deflection) everywhere.
    for i in 0..2000 {
        assert!(bracket(i as f64 * 0.01) > 0.0);
    }
}

#[test]
fn table_iii_buckling_pressures_and_deflections() {
    // Table III: p_cr = 1.21 E h^2 / R^2 (eq. 2.29) for h = 0.03, 0.04, 0.05 in; and the linear
    // deflection delta = p R^2 / (E h) (eq. 2.26) for each applied pressure, to the printed digit.
    let text = data("bingman_table_iii.csv");
    let mut checked = 0;
    for l in text.lines().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        let (h, p): (f64, f64) = (c[1].parse().unwrap(), c[3].parse().unwrap());
        if let Ok(pcr) = c[4].parse::<f64>() {
            let ours = stiffness::critical_pressure(E_PSI, h, R_IN, 0.3);
            assert!((ours - pcr).abs() <= 0.005, "h = {h}: p_cr {ours} vs {pcr}");
        }
        let printed: f64 = c[6].parse().unwrap();
        // Table III rows y1 = .501 in, h = .04 and .05 in print the applied pressure 26.06 psi
        // where the h = .03 row and Table VII (t = 0.00225 s) print 22.06: an OCR digit swap.
        // Only 22.06 gives the printed deflections (26.06 would give .036 and .029 in).
        let p = if p == 26.06 { 22.06 } else { p };
        let ours = stiffness::deflection_eq_2_26(p, R_IN, E_PSI, h);
        assert!(
            (ours - printed).abs() <= 0.0005 + 1e-12,
            "y1 = {}, h = {h}: delta {ours:.4} vs {printed}",
            c[0]
        );
        checked += 1;
    }
    assert_eq!(checked, 15);
    // Eq. 2.30: the deflection at which eq. 2.26's pressure reaches p_cr is 1.21 h.
    for h in [0.03, 0.04, 0.05] {
        let p_cr = stiffness::critical_pressure(E_PSI, h, R_IN, 0.3);
        let d = stiffness::deflection_eq_2_26(p_cr, R_IN, E_PSI, h);
        assert!((d / stiffness::limiting_deflection(h, 0.3) - 1.0).abs() < 1e-14);
        assert!((d / h - 1.21).abs() < 1e-12);
    }
    // Eq. 2.28's nu-dependence: the exact 2/sqrt(3 (1 - nu^2)) ratio between Poisson ratios.
    let ratio = stiffness::buckling_coefficient(0.0) / stiffness::buckling_coefficient(0.3);
    assert!((ratio - (1.0f64 - 0.09).sqrt()).abs() < 1e-15);
}
