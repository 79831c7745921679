//! Rigid sphere against Bingman's Appendix A (Tables VII and VIII of
//! Bingman 1967, *Water Impact Loads on Structures*, transcribed in data/published) and
//! against the closed form of eq. 2.8 / 2.16.

mod common;
use common::{cells, data};

use splash_models::rigid::{
    RigidProblem, SphereClosedForm, Theory, bingman_fd_history, general_record, run_rigid,
};
use splash_models::units::{FT, LB_MASS, LBF, PSI};
use splash_models::{Body, Case, G0, RigidMethod, SolverSettings};

/// Decimals printed: the CSVs drop trailing zeros (".00500" became "0.005"), so the column's
/// precision is the most decimals any of its cells shows.
fn decimals(s: &str) -> usize {
    s.split('.').nth(1).map_or(0, str::len)
}

/// Bingman's sphere: R ft, W lb, V0 ft/s, water of specific weight 62.5 lb/ft^3 (rho g), with
/// the solver settings of its run.
fn thesis_case(r_ft: f64, v_fps: f64, w_lb: f64, method: RigidMethod) -> (Case, SolverSettings) {
    let mut case = Case::new(
        Body::Sphere {
            radius_m: r_ft * FT,
        },
        v_fps * FT,
    );
    case.mass_kg = Some(w_lb * LB_MASS);
    case.water.density_kg_m3 = 62.5 * LB_MASS / (FT * FT * FT);
    let solver = SolverSettings {
        rigid_method: method,
        t_end_s: 0.0375, // the 40 increments of Appendix A
        ..SolverSettings::DEFAULT
    };
    (case, solver)
}

/// Acceleration and force come from dydot, which the IBM 1620 formed as the difference of two
/// velocities of about 8 significant digits: dydot carries an absolute roundoff of a few
/// 1e-6 ft/s, scattered in sign (no constant in C or g removes it), which divided by
/// dt x 32.2 reaches the last printed digit of these columns in 10 of their 40 Table VII cells
/// and two Table VIII forces. They are held to half a unit of their last digit plus the effect
/// of 4e-6 ft/s in dydot; every other column to half a unit, i.e. exactly the printed digits.
fn derived_tolerance(unit: f64, w_lb: f64, dt: f64, is_force: bool) -> f64 {
    let dv = 4e-6; // ft/s
    let dacc = dv / (dt * 32.2);
    0.5 * unit + if is_force { w_lb * dacc } else { dacc }
}

/// The step that ends at time t in Appendix A's schedule.
fn step_at(t: f64) -> f64 {
    splash_models::rigid::bingman_fd_steps()
        .scan(0.0, |end, dt| {
            *end += dt;
            Some((*end, dt))
        })
        .find(|(end, _)| (end - t).abs() < 1e-9)
        .map(|(_, dt)| dt)
        .unwrap()
}

#[test]
fn bingman_fd_reproduces_table_vii_to_the_printed_digits() {
    let (case, solver) = thesis_case(2.0, 20.0, 30.0, RigidMethod::BingmanFd);
    let p = RigidProblem::new(&case, Theory::VonKarman, &solver).unwrap();
    let rows = bingman_fd_history(&p);
    let text = data("bingman_table_vii.csv");
    let lines: Vec<Vec<&str>> = text.lines().skip(1).map(cells).collect();
    let mut checked = 0;
    let mut misses = vec![];
    for l in &lines {
        let (t, quantity, thesis, note) = (l[0].parse::<f64>().unwrap(), l[1], l[3], l[4]);
        // Cells the OCR garbled (the note shows the intended value from the other columns)
        // are asserted one by one below, with the corrected value.
        if note.contains("garble") {
            continue;
        }
        let d = lines
            .iter()
            .filter(|m| m[1] == quantity)
            .map(|m| decimals(m[3]))
            .max()
            .unwrap();
        let row = rows
            .iter()
            .find(|r| (r.t - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no row at {t}"));
        let ours = match quantity {
            "dy_ft" => row.dy / FT,
            "y_ft" => row.y / FT,
            "sin_phi" => row.r / (2.0 * FT),
            "ydot_fps" => row.ydot / FT,
            "dydot_fps" => row.dydot / FT,
            "acc_g" => row.acc_g,
            "force_lb" => row.force_n / LBF,
            "pressure_psi" => row.pressure_pa / PSI,
            q => panic!("unknown quantity {q}"),
        };
        let thesis: f64 = thesis.parse().unwrap();
        let unit = 10f64.powi(-(d as i32));
        let tol = if matches!(quantity, "acc_g" | "force_lb") {
            derived_tolerance(unit, 30.0, step_at(t), quantity == "force_lb")
        } else {
            0.5 * unit
        };
        if (ours - thesis).abs() > tol * (1.0 + 1e-9) {
            misses.push(format!(
                "t = {t} s, {quantity}: ours {ours:.7}, printed {thesis}"
            ));
        }
        checked += 1;
    }
    assert!(checked >= 150, "only {checked} cells checked");
    assert!(
        misses.is_empty(),
        "Table VII cells off the printed digits:\n{}",
        misses.join("\n")
    );
    // The garbled cells, with the values the rest of their rows imply.
    let at = |t: f64| rows.iter().find(|r| (r.t - t).abs() < 1e-9).unwrap();
    // Table VII row t = 0.00025: printed 32.743 g; force 682.29 lb / 30 lb = 22.743 g.
    assert!((at(0.00025).acc_g - 22.743).abs() <= 5e-4);
    // Table VII row t = 0.00100: printed 53.670 g; force 1616.11 lb / 30 lb = 53.870 g.
    assert!((at(0.001).acc_g - 53.870).abs() <= 5e-4);
    // Table VII row t = 0.00225: printed dydot .449 ft/s; ydot 16.834 - 16.391 = .443 ft/s.
    assert!((at(0.00225).dydot / FT - 0.443).abs() <= 5e-4);
}

#[test]
fn bingman_fd_reproduces_every_row_of_table_viii() {
    let text = data("bingman_table_viii.csv");
    let mut checked = 0;
    for l in text.lines().skip(1).map(cells) {
        let (r, v, w): (f64, f64, f64) = (
            l[0].parse().unwrap(),
            l[1].parse().unwrap(),
            l[2].parse().unwrap(),
        );
        let (quantity, thesis, note) = (l[3], l[5].parse::<f64>().unwrap(), l[6]);
        let (case, solver) = thesis_case(r, v, w, RigidMethod::BingmanFd);
        let p = RigidProblem::new(&case, Theory::VonKarman, &solver).unwrap();
        let rows = bingman_fd_history(&p);
        let peak = rows
            .iter()
            .copied()
            .max_by(|a, b| a.acc_g.total_cmp(&b.acc_g))
            .unwrap();
        let rec = run_rigid(&case, Theory::VonKarman, &solver).unwrap();
        let (ours, tol) = match quantity {
            "peak_acc_g" => (
                rec.peak_g.unwrap(),
                derived_tolerance(0.01, w, step_at(peak.t), false),
            ),
            "t_peak_s" => (rec.t_peak_s.unwrap(), 1e-9),
            // Table VIII row R 2, V0 20, W 15: printed 1385.11 lb, but 92.41 g x 15 lb = 1386.15:
            // the OCR swapped digits, so the row is checked against W x peak.
            "max_force_lb" if note.contains("garble") => {
                let tol = derived_tolerance(0.01, w, step_at(peak.t), true);
                (peak.force_n / LBF, tol + (1386.15 - thesis))
            }
            "max_force_lb" => (
                rec.peak_force_n.unwrap() / LBF,
                derived_tolerance(0.01, w, step_at(peak.t), true),
            ),
            // "Pressure at 0.00025 sec": the first finite-difference step.
            "pressure_at_0.00025s_psi" => (rows[0].pressure_pa / PSI, 0.005),
            q => panic!("unknown quantity {q}"),
        };
        assert!(
            (ours - thesis).abs() <= tol * (1.0 + 1e-9),
            "Table VIII, R {r} ft, V0 {v} ft/s, W {w} lb, {quantity}: ours {ours}, printed {thesis}"
        );
        checked += 1;
    }
    assert_eq!(checked, 32, "8 rows x 4 quantities");
}

#[test]
fn converged_sphere_sits_about_one_percent_below_the_printed_peaks() {
    // Table VIII: each row's peak from the thesis' coarse step, against the converged eq. 2.8.
    let text = data("bingman_table_viii.csv");
    for l in text
        .lines()
        .skip(1)
        .map(cells)
        .filter(|l| l[3] == "peak_acc_g")
    {
        let (r, v, w) = (
            l[0].parse().unwrap(),
            l[1].parse().unwrap(),
            l[2].parse().unwrap(),
        );
        let thesis: f64 = l[5].parse().unwrap();
        let (case, solver) = thesis_case(r, v, w, RigidMethod::Converged);
        let rec = run_rigid(&case, Theory::VonKarman, &solver).unwrap();
        // Same g as the thesis (32.2 ft/s^2) so only the step error remains.
        let ours = rec.peak_g.unwrap() * G0 / (32.2 * FT);
        let rel = ours / thesis - 1.0;
        assert!(
            (-0.02..-0.002).contains(&rel),
            "Table VIII R {r} V0 {v} W {w}: converged {ours:.3} g vs printed {thesis}: {:.2} %",
            rel * 100.0
        );
    }
}

#[test]
fn general_quadrature_agrees_with_the_closed_form_of_eq_2_16() {
    for (r, v, w) in [
        (2.0, 20.0, 30.0),
        (1.0, 20.0, 30.0),
        (2.0, 20.0, 60.0),
        (2.5, 20.0, 30.0),
        (2.0, 10.0, 15.0),
    ] {
        let (case, solver) = thesis_case(r, v, w, RigidMethod::Converged);
        let closed = run_rigid(&case, Theory::VonKarman, &solver).unwrap();
        let p = RigidProblem::new(&case, Theory::VonKarman, &solver).unwrap();
        let general = general_record(&p, &case).unwrap().0;
        for (name, a, b) in [
            ("peak_g", closed.peak_g, general.peak_g),
            ("t_peak_s", closed.t_peak_s, general.t_peak_s),
            ("peak_force_n", closed.peak_force_n, general.peak_force_n),
        ] {
            let (a, b) = (a.unwrap(), b.unwrap());
            // The peak's value is found to 1e-9 and better, but its depth (so its time) only to
            // about sqrt(eps): the maximum is flat.
            let tol = if name == "t_peak_s" { 1e-7 } else { 1e-9 };
            assert!(
                (a / b - 1.0).abs() < tol,
                "R {r} V0 {v} W {w} {name}: closed {a} general {b}"
            );
        }
    }
}

#[test]
fn closed_form_root_satisfies_eq_2_16_and_maximises_the_force() {
    for c in [0.05, 1.0, 3.27, 26.18, 500.0] {
        let cf = SphereClosedForm {
            c,
            radius: 1.0,
            v0: 1.0,
        };
        let s = cf.peak_sin_phi();
        let phi = s.asin();
        // Eq. 2.16: 1/(C sin^3 phi) + 1 = 9/(1 - tan^2 phi).
        let lhs = 1.0 / (c * s.powi(3)) + 1.0;
        let rhs = 9.0 / (1.0 - phi.tan().powi(2));
        assert!((lhs / rhs - 1.0).abs() < 1e-12, "C = {c}: {lhs} vs {rhs}");
        for ds in [-1e-4, 1e-4] {
            assert!(cf.decel(s + ds) < cf.decel(s));
        }
    }
}

#[test]
fn appendix_a_virtual_mass_constant_4_3_lowers_the_peak_by_10_5_percent() {
    // Appendix A, "Effects of Changing the Virtual Mass": C = 26.18 -> C1 = 22.22 (k = pi/2 ->
    // 4/3) at R = 2 ft, W = 30 lb, V0 = 20 ft/s lowered the peak by 10.5 percent.
    for method in [RigidMethod::BingmanFd, RigidMethod::Converged] {
        let (base, solver) = thesis_case(2.0, 20.0, 30.0, method);
        let mut lamb = base.clone();
        lamb.vm_constant = 4.0 / 3.0;
        let a = run_rigid(&base, Theory::VonKarman, &solver)
            .unwrap()
            .peak_g
            .unwrap();
        let b = run_rigid(&lamb, Theory::VonKarman, &solver)
            .unwrap()
            .peak_g
            .unwrap();
        let drop = (1.0 - b / a) * 100.0;
        assert!(
            (drop - 10.5).abs() < 0.3,
            "{method:?}: peak lowered by {drop:.2} %"
        );
    }
}
