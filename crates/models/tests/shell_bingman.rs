//! The flexible shell against Bingman's Appendix B (Tables IX and X), Section V, Table VI and
//! Fig. 30 (Bingman 1967, *Water Impact Loads on Structures*, tables in data/published).
//!
//! The thesis case: sphere R = 2 ft, W = 30 lb, aluminium shell h = 0.04 in, E = 10.5e6 psi,
//! nu = 0.3, water rho g = 62.5 lb/ft^3, V0 = 20 ft/s, k = pi/2.

mod common;
use common::data;

use std::ops::ControlFlow;

use splash_models::ode::{Tolerance, dop853};
use splash_models::rigid::THESIS_G;
use splash_models::shell::{Formulation, ReplicaRow, ShellProblem, THESIS_STEP, Wetted};
use splash_models::units::{FT, LBF, PSI};
use splash_models::{Case, G0, Record, ShellOptions, SolverSettings};

/// The CSV's data rows, split on commas (the published tables quote nothing).
fn rows(text: &str) -> Vec<Vec<&str>> {
    text.lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect()
}

/// Bingman's model: R = 2 ft, W = 30 lb, rho g = 62.5 lb/ft^3, E = 10.5e6 psi, nu = 0.3.
fn thesis_case(h_in: f64, v_fps: f64) -> Case {
    common::thesis_shell(h_in, v_fps)
}

/// The solver settings of the replica of the 1967 program.
const REPLICA: SolverSettings = SolverSettings {
    thesis_replica: true,
    ..SolverSettings::DEFAULT
};

/// The problem of `case` with the default shell options.
fn problem(case: &Case, formulation: Formulation, solver: &SolverSettings) -> ShellProblem {
    ShellProblem::new(case, formulation, solver, &ShellOptions::DEFAULT).unwrap()
}

fn replica(case: &Case, formulation: Formulation) -> Vec<ReplicaRow> {
    problem(case, formulation, &REPLICA).replica_history()
}

fn row_at(rows: &[ReplicaRow], t: f64) -> ReplicaRow {
    *rows
        .iter()
        .find(|r| (r.point.t - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no row at {t}"))
}

/// The converged solution of the thesis' own model: footprint r^2 = 2Ry and masses W / 32.2
/// ft/s^2 (SPEC "Definitions"), integrated to convergence.
fn thesis_model(case: &Case) -> ShellProblem {
    let mut p = problem(case, Formulation::CentreOfGravity, &SolverSettings::DEFAULT);
    p.wetted = Wetted::Paraboloid { radius: 2.0 * FT };
    p.mass *= G0 / THESIS_G;
    p.rho *= G0 / THESIS_G;
    p
}

fn record(case: &Case, solver: &SolverSettings) -> Record {
    problem(case, Formulation::CentreOfGravity, solver)
        .record()
        .unwrap()
}

/// The residuals of the replica's y1 and delta against Tables IX and X, ft.
const Y1_RESIDUAL: f64 = 0.6e-7;
const DELTA_RESIDUAL: f64 = 3.5e-7;

/// How closely the replica meets Table IX's printed cells, per column, and why not closer.
///
/// With the program as SPEC "Definitions" and Appendix B describe it (classic RK4, dt =
/// 0.00025 s, r^2 = 2Ry, M = W/32.2 ft/s^2, rho = 62.5/32.2, y1(0) = 1e-6 ft, first stage
/// delta' = V0/2), every readable cell agrees to a few units of its last printed digit but not
/// all to the digit itself. The residual is systematic, not the IBM 1620's 8-digit rounding
/// (an emulation of 8-digit decimal arithmetic leaves it unchanged): it is what a K/M larger
/// by 2.5e-5 gives, which no constant the text states explains. So y1 is held to 0.6 units of
/// its 7th decimal, y1' to 3 units of its 5th, delta to 3.5 units of its 7th; acceleration,
/// force and pressure (K delta, over W or over pi 2 R y1) to what those residuals make of them,
/// plus half their last printed digit.
fn table_ix_tolerance(quantity: &str, printed: f64, row: &ReplicaRow) -> f64 {
    let p = row.point;
    let (y, delta) = (p.depth / FT, p.deflection / FT);
    // dF = K d(delta) + F dy/y, with K = F / delta.
    let force_lb = p.force / LBF;
    let d_force = (force_lb / delta).abs() * DELTA_RESIDUAL + force_lb.abs() * Y1_RESIDUAL / y;
    let half_digit = |s: f64| 0.5 * s;
    match quantity {
        "y1_ft" => Y1_RESIDUAL,
        "v1_fps" => 3e-5,
        "delta_ft" => DELTA_RESIDUAL,
        "acc_g" => d_force / 30.0 + half_digit(1e-4),
        "force_lb" => d_force + half_digit(1e-3),
        "pressure_psi" => {
            let area_in2 = std::f64::consts::PI * 4.0 * y * 144.0;
            d_force / area_in2 + printed.abs() * Y1_RESIDUAL / y + half_digit(1e-3)
        }
        q => panic!("unknown quantity {q}"),
    }
}

#[test]
fn replica_reproduces_table_ix_within_its_systematic_residual() {
    let rows_ix = data("bingman_table_ix.csv");
    let history = replica(&thesis_case(0.04, 20.0), Formulation::CentreOfGravity);
    let mut checked = 0;
    for cells in rows(&rows_ix) {
        let (t, quantity, printed, note) = (
            cells[0].parse::<f64>().unwrap(),
            cells[1],
            cells[2],
            cells[3],
        );
        let printed: f64 = printed.parse().unwrap();
        let r = row_at(&history, t);
        let ours = match quantity {
            "y1_ft" => r.point.depth / FT,
            "v1_fps" => r.point.velocity / FT,
            "delta_ft" => r.point.deflection / FT,
            "acc_g" => r.accel_g,
            "force_lb" => r.point.force / LBF,
            "pressure_psi" => r.point.pressure / PSI,
            q => panic!("unknown quantity {q}"),
        };
        let tol = if note.contains("doubtful") {
            // Table IX row 0.002 s: the pressure column is garbled there (the note); the row's
            // own force 1302.194 lb over pi 2 R y1 gives 19.74 psi, as ours does, not 19.779.
            assert!(
                (ours - 1302.194 * LBF / (std::f64::consts::PI * 4.0 * 0.0364505 * FT * FT) / PSI)
                    .abs()
                    < 0.01
            );
            continue;
        } else if note.contains("Section V") {
            // Table IX row 0.001 s: 87.9 psi is the peak pressure as Section V quotes it.
            0.05
        } else {
            table_ix_tolerance(quantity, printed, &r)
        };
        assert!(
            (ours - printed).abs() <= tol,
            "Table IX t = {t} s, {quantity}: ours {ours:.7}, printed {printed} (tolerance {tol:e})"
        );
        checked += 1;
    }
    assert_eq!(
        checked, 37,
        "every readable Table IX cell but the doubtful one"
    );
}

#[test]
fn replica_reproduces_table_x_both_columns() {
    let text = data("bingman_table_x.csv");
    let case = thesis_case(0.04, 20.0);
    let cg = replica(&case, Formulation::CentreOfGravity);
    let wet = replica(&case, Formulation::LowerSurface);
    // The same two programs with an effective g of 32.172 ft/s^2 for the second: its masses
    // W/g and rho g/g, i.e. K/m* 0.087 % lower than with 32.2.
    let mut case_g = case.clone();
    let g_ratio = 32.2 / 32.172;
    case_g.mass_kg = case.mass_kg.map(|m| m * g_ratio);
    case_g.water.density_kg_m3 *= g_ratio;
    let wet_g = replica(&case_g, Formulation::LowerSurface);
    let (mut worst_cg, mut worst_wet) = (0.0f64, 0.0f64);
    for cells in rows(&text) {
        let t: f64 = cells[0].parse().unwrap();
        let (col1, col2): (f64, f64) = (cells[1].parse().unwrap(), cells[2].parse().unwrap());
        // Table X column (1), eq. 2.42-2.43: within the residual of Table IX's delta.
        let ours = row_at(&cg, t).point.deflection / FT;
        worst_cg = worst_cg.max((ours - col1).abs());
        // Column (2), eq. 2.44-2.45 (B.5-B.8, started at y1 = y2 = 1e-6 ft, y2' = 0): with the
        // stated constants within 1.2e-5 ft (0.12 % of the 0.01 ft peak), except the 0.003 s
        // cell, which is 1.0e-4 off.
        let ours = row_at(&wet, t).point.deflection / FT;
        let ours_g = row_at(&wet_g, t).point.deflection / FT;
        if t == 0.003 {
            // Table X row 0.003 s, column (2): printed -.0011491, ours -.0010492 with g =
            // 32.172: exactly one digit apart, the OCR reading a 0 as a 1 (-.0010491).
            assert!((ours_g - col2 - 1.0e-4).abs() <= 1e-7, "{ours_g} vs {col2}");
            assert!((ours - col2 - 1.07e-4).abs() <= 1e-6, "{ours} vs {col2}");
            continue;
        }
        worst_wet = worst_wet.max((ours - col2).abs());
        // With g = 32.172 ft/s^2 every other cell to its printed digit (half a unit) plus the
        // program's 8-digit rounding (half a unit).
        assert!(
            (ours_g - col2).abs() <= 1e-7,
            "Table X t = {t} s, column (2): ours {ours_g:.7} (g = 32.172) vs printed {col2}"
        );
    }
    assert!(
        worst_cg <= DELTA_RESIDUAL,
        "column (1) off by up to {worst_cg:e} ft"
    );
    assert!(
        worst_wet <= 1.2e-5 && worst_wet > 1e-5,
        "column (2) off by up to {worst_wet:e} ft"
    );
}

/// The converged solution of the thesis' own model (r^2 = 2Ry, M = W/32.2 ft/s^2) at the
/// printed times: the replica differs from it by the thesis' step error, and the printed values
/// differ from it by that and Table IX's residual only.
#[test]
fn converged_beside_tables_ix_and_x_differs_by_the_thesis_step_error() {
    let case = thesis_case(0.04, 20.0);
    let trace = thesis_model(&case).trace().unwrap();
    let history = replica(&case, Formulation::CentreOfGravity);
    let mut worst_step_error = 0.0f64;
    for cells in rows(&data("bingman_table_x.csv")) {
        let t: f64 = cells[0].parse().unwrap();
        let printed: f64 = cells[1].parse::<f64>().unwrap() * FT;
        let converged = trace.at(t).deflection;
        let step_error = (row_at(&history, t).point.deflection - converged).abs();
        worst_step_error = worst_step_error.max(step_error);
        assert!(
            (printed - converged).abs() <= step_error + DELTA_RESIDUAL * FT,
            "Table X t = {t} s: printed {printed}, converged {converged}, replica off by {step_error}"
        );
    }
    // The first step's delta is low by 3.3e-4 ft (the V0/2 first stage): 3.3 % of the peak
    // deflection, the thesis' largest step error in delta.
    let first =
        (row_at(&history, THESIS_STEP).point.deflection - trace.at(THESIS_STEP).deflection) / FT;
    assert!((-3.4e-4..-3.2e-4).contains(&first), "{first}");
    assert!(worst_step_error / FT < 3.45e-4, "{worst_step_error}");
    // The impact peak: the thesis' grid shows 115.70 g at 0.00125 s (Table IX: force 3470.956
    // lb / 30 lb); the converged peak of its model is 114.52 g, 1.0 % lower.
    let peak = trace.solution.record.first_peak_g.unwrap() * G0 / THESIS_G;
    let printed = 3470.956 / 30.0;
    assert!(
        (printed / peak - 1.0 - 0.0103).abs() < 0.001,
        "{peak} vs {printed}"
    );
}

#[test]
fn section_v_peak_pressure_and_time_above_the_buckling_pressure() {
    // Section V: "the peak pressure on the model with the 0.040 inch thick shell was predicted
    // to be 87.9 psi at a contact velocity of 20 ft/sec (Table IX) ... would exceed the
    // calculated critical buckling pressure (35.3 psi) for a short time of about 1.5 ms".
    let case = thesis_case(0.04, 20.0);
    let history = replica(&case, Formulation::CentreOfGravity);
    let p_cr = 35.29 * PSI;
    let grid_peak = history.iter().map(|r| r.point.pressure).fold(0.0, f64::max) / PSI;
    assert!((grid_peak - 87.9).abs() < 0.05, "replica {grid_peak} psi");
    let above: Vec<f64> = history
        .iter()
        .filter(|r| r.point.pressure > p_cr)
        .map(|r| r.point.t)
        .collect();
    let grid_span = above.last().unwrap() - above[0];
    assert!(
        (grid_span - 0.0015).abs() < 1e-9,
        "replica above p_cr over {grid_span} s"
    );
    // Converged: the peak is 0.6 % above the thesis' (its step error), and p > p_cr for 1.6 ms.
    let p = problem(
        &case,
        Formulation::CentreOfGravity,
        &SolverSettings::DEFAULT,
    );
    let trace = p.trace().unwrap();
    let rec = trace.solution.record;
    let peak = rec.peak_pressure_pa.unwrap() / PSI;
    assert!((peak / 87.9 - 1.0).abs() < 0.01, "converged {peak} psi");
    assert!((rec.p_cr_pa.unwrap() / PSI - 35.29).abs() < 0.005);
    assert!(
        rec.buckling_margin.unwrap() < -0.55,
        "the 0.04 in shell buckles at 20 ft/s"
    );
    let crossings = trace.crossings(p_cr, |q| q.pressure);
    let span = crossings[1] - crossings[0];
    assert!(
        (0.00125..0.00175).contains(&span),
        "above p_cr for {span} s"
    );
}

#[test]
fn section_v_peaks_in_the_2_to_4_ms_window_at_10_ft_s() {
    // Section V, "Comparison of Acceleration Levels": the theoretical peaks in 0.002-0.004 s
    // (read off Figs. 24-25, drawn from the 0.00025 s output) were 29 g (0.050 in) and 26.5 g
    // (0.080 in). The thesis' model converged is within the half-g those plots can be read to
    // (28.64 and 26.27 g), its replica's grid within its step error of that (under 0.3 g); our
    // default model (r^2 = 2Ry - y^2, M = W/g0) is 1 % lower still at 0.050 in.
    for cells in rows(&data("bingman_section_v_peaks.csv")) {
        let Ok(h_in) = cells[0].parse::<f64>() else {
            continue; // the rigid row is Table VIII's, tested with the rigid models
        };
        let printed: f64 = cells[4].parse().unwrap();
        let case = thesis_case(h_in, 10.0);
        let window_peak = |p: &ShellProblem| {
            let (_, a) = p.trace().unwrap().max_over(0.002, 0.004, |q| q.accel);
            a / THESIS_G
        };
        let peak = window_peak(&thesis_model(&case));
        let ours = window_peak(&problem(
            &case,
            Formulation::CentreOfGravity,
            &SolverSettings::DEFAULT,
        ));
        let grid = replica(&case, Formulation::CentreOfGravity)
            .iter()
            .filter(|r| r.point.t >= 0.002 - 1e-9 && r.point.t <= 0.004 + 1e-9)
            .map(|r| r.accel_g)
            .fold(f64::MIN, f64::max);
        assert!(
            (peak - printed).abs() <= 0.5,
            "Section V h = {h_in} in: converged {peak:.2} g vs printed {printed} g"
        );
        assert!(
            (grid - peak).abs() <= 0.3,
            "h = {h_in} in: replica {grid:.2} g vs {peak:.2} g"
        );
        assert!(
            (ours / peak - 1.0).abs() < 0.015,
            "h = {h_in} in: default model {ours:.2} g"
        );
    }
}

#[test]
fn table_vi_coupled_frequencies() {
    // Table VI: 308, 400, 500 Hz at 10 ft/s for 0.032, 0.050, 0.080 in, "the average frequency
    // which occurs during the first few cycles", read off plots sampled every 0.25 ms (eight
    // samples a cycle at 500 Hz). Ours (the first two cycles, SPEC) is within 6 %: -1.3, -1.2,
    // +5.2 %.
    for cells in rows(&data("bingman_table_vi.csv")) {
        let (h_in, v): (f64, f64) = (cells[0].parse().unwrap(), cells[1].parse().unwrap());
        let printed: f64 = cells[2].parse().unwrap();
        let f = record(&thesis_case(h_in, v), &SolverSettings::DEFAULT)
            .f_coupled_hz
            .unwrap();
        assert!(
            (f / printed - 1.0).abs() < 0.06,
            "Table VI h = {h_in} in: {f:.1} Hz vs {printed} Hz"
        );
    }
}

#[test]
fn a_quarter_inch_shell_rings_at_800_cps_on_the_thesis_grid_and_converges_to_the_rigid_body() {
    // Appendix B, Fig. 30: a shell 0.25 in thick, "an average frequency of oscillation of 800
    // cps ... only an average of 5 data points per cycle which was not adequate". On the
    // replica's grid 810 Hz; converged it is 904 Hz.
    let case = thesis_case(0.25, 20.0);
    let grid = record(&case, &REPLICA).f_coupled_hz.unwrap();
    assert!((grid / 800.0 - 1.0).abs() < 0.03, "replica {grid} Hz");
    let converged = record(&case, &SolverSettings::DEFAULT)
        .f_coupled_hz
        .unwrap();
    assert!((converged / 904.0 - 1.0).abs() < 0.01, "{converged} Hz");
    // "whether the equations for a flexible structure would converge to the rigid body results
    // when the spring became very stiff": they do, in the motion. The c.g. velocity leaves the
    // rigid body's by 18.6 % of V0 at 0.04 in, and by a quarter of that for each tenfold E.
    // (The undamped ringing of the acceleration decays much more slowly.)
    let mut last = f64::INFINITY;
    for (scale, bound) in [(1.0, 0.19), (100.0, 0.013), (1e4, 0.0009)] {
        let mut stiff = thesis_case(0.04, 20.0);
        stiff.shell.as_mut().unwrap().youngs_modulus_pa *= scale;
        let trace = problem(
            &stiff,
            Formulation::CentreOfGravity,
            &SolverSettings::DEFAULT,
        )
        .trace()
        .unwrap();
        let (_, dv) = trace.max_over(0.0, 0.015, |q| (q.velocity - q.rigid_velocity).abs());
        let dv = dv / (20.0 * FT);
        assert!(
            dv < bound && dv < last / 10.0,
            "E x {scale}: |v - v_rigid| / V0 = {dv}"
        );
        last = dv;
    }
}

#[test]
fn damping_makes_the_oscillation_decay() {
    // Fig. 15: "a damping ratio of approximately .0375 ... produced the changes in the
    // deflection time-history". The peak-to-peak deflection over successive 3 ms windows from
    // 6 ms (after the impact's) falls by at least 15 % a window with damping and stays within
    // 5 % without.
    let swing = |zeta: f64| -> Vec<f64> {
        let mut case = thesis_case(0.04, 20.0);
        case.damping_ratio = zeta;
        let trace = problem(
            &case,
            Formulation::CentreOfGravity,
            &SolverSettings::DEFAULT,
        )
        .trace()
        .unwrap();
        (2..5)
            .map(|k| {
                let (a, b) = (k as f64 * 3e-3, (k + 1) as f64 * 3e-3);
                trace.max_over(a, b, |q| q.deflection).1 + trace.max_over(a, b, |q| -q.deflection).1
            })
            .collect()
    };
    let (free, damped) = (swing(0.0), swing(0.0375));
    for w in free.windows(2) {
        assert!((w[1] / w[0] - 1.0).abs() < 0.05, "undamped {free:?}");
    }
    for w in damped.windows(2) {
        assert!(w[1] < 0.85 * w[0], "damped {damped:?}");
    }
    assert!(damped.iter().zip(&free).all(|(d, f)| d < f));
}

#[test]
fn default_tolerance_converges_peak_and_frequency_to_1e_6() {
    // The default ode_rtol against half of it and against a far tighter solution, for the
    // thesis case and Table VI's three shells (whose late peaks carry the most phase error).
    for (h, v) in [(0.04, 20.0), (0.032, 10.0), (0.05, 10.0), (0.08, 10.0)] {
        let at = |rtol: f64| {
            let case = thesis_case(h, v);
            let solver = SolverSettings {
                ode_rtol: rtol,
                ..SolverSettings::DEFAULT
            };
            problem(&case, Formulation::CentreOfGravity, &solver)
                .solve()
                .unwrap()
        };
        let default = SolverSettings::default().ode_rtol;
        let (a, b, reference) = (at(default), at(default / 2.0), at(1e-13));
        for (name, get) in [
            (
                "peak_g",
                (|r: &Record| r.peak_g) as fn(&Record) -> Option<f64>,
            ),
            ("first_peak_g", |r| r.first_peak_g),
            ("f_coupled_hz", |r| r.f_coupled_hz),
            ("f_late_hz", |r| r.f_late_hz),
            ("peak_pressure_pa", |r| r.peak_pressure_pa),
            ("max_deflection_m", |r| r.max_deflection_m),
        ] {
            let (x, y, z) = (
                get(&a.record).unwrap(),
                get(&b.record).unwrap(),
                get(&reference.record).unwrap(),
            );
            let halved = (x / y - 1.0).abs();
            let error = (x / z - 1.0).abs();
            assert!(
                error < 1e-6,
                "h {h} V0 {v} {name}: {x} vs reference {z} ({error:e})"
            );
            assert!(
                halved < 1e-6 && halved > 0.0,
                "h {h} V0 {v} {name}: halving changes it by {halved:e}"
            );
        }
        // The effort, so that a regression shows: steps and evaluations of the thesis case.
        if (h, v) == (0.04, 20.0) {
            let s = a.stats;
            assert!((40..90).contains(&s.accepted) && s.rejected < 10, "{s:?}");
            assert!(
                s.rhs_evals < 1400 && a.event_evals < 250,
                "{s:?}, {} event evaluations",
                a.event_evals
            );
        }
    }
}

#[test]
fn both_formulations_describe_the_same_motion() {
    // Section II: eq. 2.44-2.45 "were also programmed ... to verify that the same shell
    // deflection time-history would be obtained from either set". Converged, B.5-B.8 itself,
    // integrated from the c.g. solution's state at 0.1 ms (its -(3/2)/t term forbids a start at
    // contact), gives the c.g. solution's deflection to 1e-9 of the peak at Table X's times
    // (both integrated to 1e-12).
    let case = thesis_case(0.04, 20.0);
    let solver = SolverSettings {
        ode_rtol: 1e-12,
        ..SolverSettings::DEFAULT
    };
    let problem = problem(&case, Formulation::LowerSurface, &solver);
    let trace = problem.trace().unwrap();
    let t0 = 1e-4;
    let p0 = trace.at(t0);
    let x0 = [
        p0.depth,
        p0.depth - p0.deflection,
        p0.velocity - p0.deflection_rate,
        0.0,
    ];
    let times: Vec<f64> = (1..=12).map(|i| i as f64 * THESIS_STEP).collect();
    let mut out = vec![];
    let f = |_, x: &[f64; 4]| problem.lower_surface_derivative(x);
    dop853(
        f,
        t0,
        x0,
        0.003,
        1e-6,
        &Tolerance::new(1e-12, [1e-15, 1e-15, 1e-12, 1e-15]),
        |d, _| {
            for &t in &times {
                if t > d.t0() && t <= d.t1() {
                    let x = d.dense(f).at(t);
                    out.push((t, x[0] - x[1]));
                }
            }
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert_eq!(out.len(), 12);
    let peak = trace.solution.record.max_deflection_m.unwrap();
    for (t, delta) in out {
        let cg = trace.at(t).deflection;
        assert!((delta - cg).abs() < 1e-9 * peak, "t = {t}: {delta} vs {cg}");
    }
    // And the wet model's own record is the c.g. model's, plus the shell's acceleration:
    // several times the c.g.'s (Section V: "the shell accelerations could be several times
    // higher than the c.g. accelerations"; measured above 200 g).
    let cg = record(&case, &solver);
    let wet = trace.solution.record;
    assert_eq!(wet.peak_g, cg.peak_g);
    assert!(cg.peak_shell_g.is_none());
    let shell = wet.peak_shell_g.unwrap();
    assert!(
        shell > 5.0 * cg.first_peak_g.unwrap() && shell > 200.0,
        "{shell} g"
    );
}
