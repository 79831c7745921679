//! Writes `results/validation/sph.md`, the validation report of the `sph` model: every case of
//! `tests/validation.rs` run again at its own settings (plus the refinement and sensitivity
//! runs the report quotes), with the numbers, errors and convergence orders as markdown. The
//! cases are set up and measured by `splash_sph::validation`; this example only formats them.
//!
//! `cargo run --release -p splash-sph --example validation_report > results/validation/sph.md`
//! (one thread, about five minutes in release). PySPH's front and throughput come from
//! `benches/baselines/pysph_dam_break.py` (its figures are quoted, not recomputed here).

use splash_models::G0;
use splash_sph::Geometry;
use splash_sph::validation::{self, MARTIN_MOYCE, PYSPH_FRONT};
use std::fmt::Write;

fn hydrostatics(out: &mut String) {
    writeln!(out, "## 1. Hydrostatic tank\n").unwrap();
    writeln!(
        out,
        "Still water 0.2 m deep in a 0.4 m tank, H/dx = 40, started on the lattice with \
         hydrostatic density, run 1.5 s (about 40 acoustic periods). Known answer: at rest, \
         p = rho0 g (H - z).\n"
    )
    .unwrap();
    writeln!(out, "| geometry | bottom-row pressure error | mid-depth probe error | rms speed / sqrt(2gH) | max speed / sqrt(2gH) |").unwrap();
    writeln!(out, "|---|---|---|---|---|").unwrap();
    for geometry in [Geometry::Planar, Geometry::Axisymmetric] {
        let m = validation::hydrostatic_tank(geometry);
        writeln!(
            out,
            "| {geometry:?} | {:+.2} % | {:+.2} % | {:.3} % | {:.3} % |",
            100.0 * m.bottom_error,
            100.0 * m.probe_error,
            100.0 * m.rms_speed_m_s / m.free_fall_speed_m_s,
            100.0 * m.max_speed_m_s / m.free_fall_speed_m_s
        )
        .unwrap();
    }
    writeln!(
        out,
        "\nTest bounds: 2 % on both pressures, rms speed 0.25 %, max speed 1 %.\n"
    )
    .unwrap();
}

fn dam_break(out: &mut String) {
    writeln!(out, "## 2. Dam break against Martin & Moyce (1952)\n").unwrap();
    writeln!(
        out,
        "Column a wide and 2a tall (n^2 = 2, a = 1 m) in a 5a tank; Z = x/a of the farthest water \
         particle, measured from the wall face, against T = t sqrt(2g/a). Experiment: Martin & \
         Moyce Fig. 3 (a = 2.25 in and 1.125 in series, as in PySPH's `db_exp_data`). Code-to-code: \
         PySPH 1.0b2 `dam_break_2d` at its own defaults (WCSPH, dx = 0.03 m, h = 1.3 dx, Wendland \
         quintic, alpha = 0.1, no delta-SPH, dynamic boundary particles), its front from its wall \
         face (`benches/baselines/pysph_dam_break.py`).\n"
    )
    .unwrap();
    let f20 = validation::dam_break_fronts(20.0);
    let f40 = validation::dam_break_fronts(40.0);
    let f80 = validation::dam_break_fronts(80.0);
    writeln!(out, "| T | Martin & Moyce Z | Splash a/dx = 40 | error | PySPH | Splash vs PySPH | a/dx = 20 | a/dx = 80 |").unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|").unwrap();
    let mut worst: (f64, f64) = (0.0, 0.0);
    for (k, &(t, z)) in MARTIN_MOYCE.iter().enumerate() {
        let err = f40[k] / z - 1.0;
        if err.abs() > worst.1.abs() {
            worst = (t, err);
        }
        writeln!(
            out,
            "| {t:.3} | {z:.3} | {:.3} | {:+.1} % | {:.3} | {:+.1} % | {:.3} | {:.3} |",
            f40[k],
            100.0 * err,
            PYSPH_FRONT[k],
            100.0 * (f40[k] / PYSPH_FRONT[k] - 1.0),
            f20[k],
            f80[k]
        )
        .unwrap();
    }
    let order = |k: usize| ((f40[k] - f20[k]) / (f80[k] - f40[k])).log2();
    writeln!(
        out,
        "\n**Largest error against the experiment over T <= 3: {:+.1} % (T = {:.3}); the issue's \
         10 % is not met** for T < 2.3. Under refinement the front moves further ahead: at \
         T = 1.212 the change halves faster than dx (observed order {:.1}); at T = 2.95 it does \
         not shrink yet (order {:.1}: the effective viscosity alpha h c0 / 8 falls with h, and the \
         thin late front is where it acts), so finer runs lead the experiment by more, never \
         less. PySPH's independent WCSPH agrees with a/dx = 40 within {:.1} %. What was checked and ruled out: \
         front detection (the farthest particle, as PySPH; the 20th-farthest reads 8-10 % lower \
         but is arbitrary), the wall offset (the column and the front are measured from the wall \
         face x = 0: wall particles at -(k + 1/2) dx, water from dx/2; no dynamic-boundary gap), \
         resolution (above), the initial state (hydrostatic density from the column's own top), \
         delta-SPH and alpha (PySPH has neither delta-SPH nor alpha = 0.05 and gives the same \
         front), and the non-dimensionalisation (a is the width, T = t sqrt(2g/a) = n t sqrt(g/a) \
         with n^2 = 2). What remains is physical: the ideal fluid is released at once on a \
         free-slip floor; Martin & Moyce's column was freed by removing a diaphragm, and their \
         thin surge tip meets floor friction. The lead is built in the first T ~ 1 and the front \
         speed after T = 2 matches the experiment's.\n",
        100.0 * worst.1,
        worst.0,
        order(2),
        order(8),
        100.0
            * f40
                .iter()
                .zip(PYSPH_FRONT)
                .map(|(a, b)| (a / b - 1.0).abs())
                .fold(0.0, f64::max)
    )
    .unwrap();
}

fn constant_velocity(out: &mut String) {
    writeln!(out, "## 3. Constant-velocity entry: wedge and cylinder\n").unwrap();
    writeln!(
        out,
        "Driven down at V = 5 m/s, default settings except the resolution (30 particles per \
         reference half-width). Theory per unit length F = M V^2 mu'(y) from `RigidProblem`: \
         wedge von Karman pi cot^2(b) rho V^2 y, Wagner (pi^3/4) cot^2(b) rho V^2 y; cylinder von \
         Karman pi rho V^2 (R - y), Wagner 2 pi rho V^2 R. Raw force averaged over depth bands.\n"
    )
    .unwrap();
    // Wedge.
    let wedge = validation::constant_velocity_wedge();
    writeln!(
        out,
        "**20 deg wedge** (c0 = {:.0} m/s by the default rule, {} particles, {} steps):\n",
        wedge.info.sound_speed_m_s, wedge.info.fluid_particles, wedge.info.steps
    )
    .unwrap();
    writeln!(out, "| y (mm) | SPH / Wagner | SPH / von Karman |").unwrap();
    writeln!(out, "|---|---|---|").unwrap();
    for b in &wedge.bands {
        writeln!(
            out,
            "| {:.0}-{:.0} | {:.2} | {:.2} |",
            b.lo_m * 1e3,
            b.hi_m * 1e3,
            b.sph_n / b.wagner_n,
            b.sph_n / b.von_karman_n
        )
        .unwrap();
    }
    writeln!(
        out,
        "\nChecked window y in [8, 20] mm (two spacings in, before the first acoustic echo from the \
         tank floor returns at 2D/c0): **{:.2} of Wagner** (von Karman is 0.41: the mid-point is \
         0.70). With the old default c0 = 10 V0 = 50 m/s it was 0.61-0.65 past 12 mm; measured \
         at 20 particles per half-width over [12, 20] mm: 0.63 / 0.78 / 0.85 / 0.93 of Wagner at \
         c0 = 10 / 20 / 43 / 80 V0 (not converged in c0 even at 80 V0; the acoustic echoes of the \
         tank make later bands noisy).\n",
        wedge.window.sph_n / wedge.window.wagner_n
    )
    .unwrap();
    // Cylinder.
    let cyl = validation::constant_velocity_cylinder();
    let e = cyl.early;
    writeln!(
        out,
        "**Cylinder R = 0.1 m** (c0 = {:.0} m/s, dx = {:.1} mm): early force, y/R in [0.015, 0.04]: \
         **{:.2} of Wagner** (von Karman {:.2}). That window is only 0.5-1.4 spacings deep: it \
         checks the first contact, not a resolved flow. Later, against Campbell & Weynberg's \
         (1980) fit Cs = 5.15/(1 + 9.5 y/R) + 0.275 y/R:\n",
        cyl.info.sound_speed_m_s,
        cyl.info.dx_m * 1e3,
        e.sph_n / e.wagner_n,
        e.von_karman_n / e.wagner_n
    )
    .unwrap();
    writeln!(out, "| y/R | Cs SPH | Cs Campbell & Weynberg |").unwrap();
    writeln!(out, "|---|---|---|").unwrap();
    for b in &cyl.bands {
        writeln!(
            out,
            "| {:.3}-{:.3} | {:.2} | {:.2} |",
            b.lo, b.hi, b.sph, b.campbell_weynberg
        )
        .unwrap();
    }
    let (a_sum, b_sum) = cyl.band_sums();
    writeln!(
        out,
        "\nMean over [0.05, 0.2]: {:.2} against {:.2} ({:+.0} %; test bound 25 %).\n",
        a_sum / 4.0,
        b_sum / 4.0,
        100.0 * (a_sum / b_sum - 1.0)
    )
    .unwrap();
}

/// The table of a sphere's levels.
fn sphere_levels(out: &mut String, m: &validation::SphereDrop) {
    writeln!(
        out,
        "| k | dx (mm) | peak (g) | t_peak (ms) | first peak (g) | c0 (m/s) | particles | steps |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|").unwrap();
    for l in &m.levels {
        writeln!(
            out,
            "| {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.0} | {} | {} |",
            l.resolution / 10.0,
            l.info.dx_m * 1e3,
            l.peak_g,
            1e3 * l.t_peak_s,
            l.first_peak_g,
            l.info.sound_speed_m_s,
            l.info.fluid_particles,
            l.info.steps
        )
        .unwrap();
    }
}

fn sphere(out: &mut String) {
    writeln!(out, "## 4. Free drop of a sphere (axisymmetric)\n").unwrap();
    writeln!(
        out,
        "Default settings but the spacing: level k has 10 k particles per reference radius and \
         k per von Karman peak depth, so dx halves from level to level. \"first peak\" is the \
         first local maximum of at least half the peak.\n"
    )
    .unwrap();
    writeln!(
        out,
        "### 4a. Bingman's drop-test sphere, against the experiment\n"
    )
    .unwrap();
    let path = validation::published_data_path("bingman_section_v_peaks.csv");
    let csv = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let x = validation::BingmanRigidPeak::from_csv(&csv).expect("row `rigid`");
    let m = validation::sphere_free_drop(&validation::bingman_sphere(), &[1.0, 2.0, 4.0]);
    writeln!(
        out,
        "R = {} in, {} lb, {} ft/s (Bingman 1967, *Water Impact Loads on Structures*, \
         Section V): the rigid-body-type peak of drops 4-6 averaged **{} g** (single drops \
         {}-{} g), estimated at {}-{} ms after contact (`bingman_section_v_peaks.csv`, row \
         `rigid`); Bingman's rigid theory {} g (Table VIII). Here rigid-vk {:.2} g, rigid-wagner \
         {:.2} g. The peak comes at y/R ~ 0.016, where both rigid models' flat disc stands for \
         the sphere. The test `bingman_sphere_against_the_drop_tests` runs these three levels.\n",
        x.radius_in,
        x.weight_lb,
        x.v0_fps,
        x.experiment_g,
        x.range_g.0,
        x.range_g.1,
        1e3 * x.t_peak_s.0,
        1e3 * x.t_peak_s.1,
        x.theory_g,
        m.rigid_vk_g,
        m.rigid_wagner_g
    )
    .unwrap();
    sphere_levels(out, &m);
    let finest = m.levels[m.levels.len() - 1];
    writeln!(
        out,
        "\n**Finest level: {:.2} g at {:.2} ms, {:+.1} % from the measured {} g**, between the \
         rigid models. The sequence is monotone but not yet a clean convergence study: at k = 1 \
         and 2 the largest value comes within a spacing of first contact (the transient of a \
         keel that looks flat to the kernel; at k = 2 on a plateau that holds to about \
         1.75 ms), while at k = 4 that transient has fallen to {:.2} g and the peak is the \
         slam's own; the formal observed order ({:.1}) only says that the last step changed \
         the value little. Measured once at k = 8 (dx 1.07 mm, 657688 particles, 22 min on one \
         core; not rerun here): 18.06 g at 3.58 ms, its first maximum 17.26 g at 2.0 ms and the \
         contact transient gone (11 g at 0.25 ms); the largest value is now a second hump on \
         the oscillation of section 5. From k = 4 to 8 the peak moves by 2 % and stays within \
         the measured spread: **17.3-18.1 g against the experiment's 18.1 g**, not a clean \
         asymptotic sequence.\n",
        finest.peak_g,
        1e3 * finest.t_peak_s,
        100.0 * (finest.peak_g / x.experiment_g - 1.0),
        x.experiment_g,
        finest.first_peak_g,
        m.observed_order()
    )
    .unwrap();
    writeln!(out, "### 4b. A light sphere\n").unwrap();
    let m = validation::sphere_free_drop(&validation::light_sphere(), &[1.0, 2.0, 4.0, 8.0]);
    writeln!(
        out,
        "R = 0.1 m, 2 kg, 5 m/s; rigid-vk {:.2} g, rigid-wagner {:.2} g. The rigid models' peak \
         comes late here (y/R ~ 0.2, where a flat disc no longer stands for a sphere), and at the \
         test's levels the SPH's largest value comes within about a spacing of first contact. The test \
         `sphere_free_drop_between_rigid_models_and_converging` runs the first three levels.\n",
        m.rigid_vk_g, m.rigid_wagner_g
    )
    .unwrap();
    sphere_levels(out, &m);
    let three = validation::SphereDrop {
        levels: m.levels[..3].to_vec(),
        ..m.clone()
    };
    let g: Vec<f64> = three.levels.iter().map(|l| l.peak_g).collect();
    let inside = |x: f64| x > m.rigid_vk_g && x < m.rigid_wagner_g;
    let finest = m.levels[3];
    writeln!(
        out,
        "\nLevels 1-4: {}, {}, observed order {:.2}. Level 8: {:.2} g at {:.2} ms, {}: the \
         contact transient shrinks with the spacing, and at this depth the flat-disc theories \
         are no bounds to hold the rest to. **This sphere checks the bounds at \
         the test's levels; its peak is not converged** (section 4a is the convergence case).\n",
        if g.windows(2).all(|w| w[1] < w[0]) {
            "monotone"
        } else {
            "not monotone"
        },
        if g.iter().all(|&x| inside(x)) {
            "every level between the rigid models"
        } else {
            "not every level between the rigid models"
        },
        three.observed_order(),
        finest.peak_g,
        1e3 * finest.t_peak_s,
        if inside(finest.peak_g) {
            "between the rigid models"
        } else if finest.peak_g <= m.rigid_vk_g {
            "below rigid-vk"
        } else {
            "above rigid-wagner"
        },
    )
    .unwrap();
}

fn hull_section(out: &mut String) {
    writeln!(out, "## 5. Free drop of a hull section (2-D wedge)\n").unwrap();
    writeln!(
        out,
        "The body of `studies/sph-wedge-pitch.toml`: a 25 deg wedge, 60 kg per metre, zero \
         pitch, at 3 and 5 m/s; default settings but the resolution and the filter cut-off. \
         A slam this heavy and slow peaks 5-15 ms after contact (Wagner 9.2 and 5.5 ms), so the \
         tank is sized for its first acoustic echo to return after 1.5 x von Karman's peak \
         time and the loads are read up to that echo.\n"
    )
    .unwrap();
    writeln!(
        out,
        "| V0 (m/s) | resolution | cut-off (Hz) | dx (mm) | peak (g) | / Wagner | t_peak (ms) | echo (ms) | rigid-vk (g) | rigid-wagner (g) | particles | steps |"
    )
    .unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|").unwrap();
    for v0 in [3.0, 5.0] {
        for res in [20.0, 40.0] {
            for fc in [1000.0, 200.0] {
                let r = validation::wedge_free_drop(v0, res, fc);
                writeln!(
                    out,
                    "| {v0} | {res} | {fc} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.2} | {:.2} | {} | {} |",
                    r.run.info.dx_m * 1e3,
                    r.run.peak_g,
                    r.run.peak_g / r.rigid_wagner_g,
                    1e3 * r.run.t_peak_s,
                    1e3 * r.run.echo_s,
                    r.rigid_vk_g,
                    r.rigid_wagner_g,
                    r.run.info.fluid_particles,
                    r.run.info.steps
                )
                .unwrap();
            }
        }
    }
    writeln!(
        out,
        "\nWhat the table shows, and what was measured to explain it:\n\n\
         - *At 20 particles per half-width (the default)* the peak is above Wagner: Wagner's \
         peak depth (20-27 mm) is under two spacings (15 mm), where the keel looks flat to the \
         kernel. A study of a heavy, blunt section needs 40.\n\
         - *At 40, through Challa's 1 kHz*, the peak lies between the theories, nearer Wagner. \
         Past about three spacings of penetration the raw force carries an irregular \
         oscillation of a few g, a mode of the particles, not of the flow: the centroid of its \
         spectrum rises with the resolution (measured at alpha = 0.02 and 5 m/s: about 570, 620 \
         and 960 Hz at 30, 40 and 60 particles), it stays with a doubled sound speed, and it is not the tank (the loads \
         are read before the first echo), the body's rotation (zero), lattice aliasing (a \
         0.1-0.2 dx jitter of the initial particles keeps it) or the tension cut-off (a floor \
         of -20 or -100 kPa keeps it). In particle snapshots the water stands off the flank by \
         up to 1.5-1.7 spacings in places (1 in still water) and each burst is that gap \
         closing near the spray root. It is damped by the dissipation (ripple, the rms of the \
         1 kHz history about its 100 Hz trend from 2 ms to the echo, at 5 m/s and 40 \
         particles): 4.3 g at alpha = 0.02 (the default until this report), 1.5 g at 0.05 (the \
         default now), 7.0 g without delta-SPH, 2.6 g at delta = 0.2, 2.1 g at h/dx = 2. At \
         alpha = 0.02 the 1 kHz peak was the top of that oscillation, 1.1-1.2 x Wagner at 40 \
         particles (27.3 g at 5 m/s).\n\
         - *Through 200 Hz* the SPH peaks fall by 5-10 % and the rigid models' by less \
         than 0.1 %: the filter is harmless to this slam's physics. \
         `studies/sph-wedge-pitch.toml` sets `[sph] resolution = 40` and keeps Challa's \
         1 kHz; the test `hull_section_free_drop_between_rigid_models` checks the 5 m/s row at \
         40 and 1 kHz.\n"
    )
    .unwrap();
}

fn challa(out: &mut String) {
    writeln!(
        out,
        "## 6. Challa et al. (2014): drop tests of the water-landing object\n"
    )
    .unwrap();
    writeln!(
        out,
        "**Geometry assumed**, from every dimension the paper gives (its Fig. 1 is not in the text): \
         base diameter 338.5 mm (stated as a diameter twice; Table 4 and the discussion say \
         radius, but a 5 mm FRP skin at 1764.5 kg/m^3 over a 338.5 mm-radius body weighs about \
         7.4 kg and over the 338.5 mm-diameter body about 2.7 kg: the 2.03 kg fits the diameter); \
         height 271.6 mm; spherical nose of radius 84.8 mm (Table 4's \"cone radius\", the R it \
         puts into the spherical-bottom formulas eq. 9-13). A flank tangent to that nose reaching \
         the 169.25 mm base radius at 271.6 mm has half-angle 22.52 deg, i.e. deadrise 67.5 deg \
         from the water: a design angle to 0.02 deg, which corroborates the reading. Masses \
         2.03 kg (Table 1) and 3.5 kg (Table 3), vertical entry, default `sph` settings \
         (1 kHz zero-phase Butterworth on the acceleration, as Challa's 1 kHz).\n"
    )
    .unwrap();
    writeln!(out, "| mass (kg) | V0 (m/s) | experiment (m/s^2) | ALE (m/s^2) | SPH (m/s^2) | SPH error | SPH (g) vs experiment read as g | rigid-vk (g) | rigid-wagner (g) |").unwrap();
    writeln!(out, "|---|---|---|---|---|---|---|---|---|").unwrap();
    let (mut e1, mut e2, mut n) = (0.0, 0.0, 0.0);
    let mut ratios = Vec::new();
    for (mass, name) in validation::CHALLA_TABLES {
        let path = validation::published_data_path(name);
        let csv = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        for row in validation::challa_table(mass, &csv) {
            let d = validation::challa_drop(row);
            let (v0, ale, exp) = (row.v0_m_s, row.ale_m_s2, row.experiment_m_s2);
            let g_sph = d.sph_g;
            let a_sph = g_sph * G0;
            let err = a_sph / exp - 1.0;
            let err_g = g_sph / exp - 1.0;
            e1 += err.abs();
            e2 += err_g.abs();
            n += 1.0;
            ratios.push(a_sph / exp);
            writeln!(
                out,
                "| {mass} | {v0:.2} | {exp:.2} | {ale:.2} | {a_sph:.0} | {:+.0} % | {g_sph:.1} vs {exp:.1}: {:+.0} % | {:.1} | {:.1} |",
                100.0 * err,
                100.0 * err_g,
                d.rigid_vk_g,
                d.rigid_wagner_g
            )
            .unwrap();
        }
    }
    let mean = ratios.iter().sum::<f64>() / n;
    writeln!(
        out,
        "\n**Mean |error| against the experiment: {:.0} % as published (m/s^2): the SPH is about \
         {mean:.1} times the measurement at every point** (range {:.1}-{:.1}), and so are von \
         Karman and Wagner on this geometry. Read in g instead, the mean |error| is {:.0} %.\n",
        100.0 * e1 / n,
        ratios.iter().copied().fold(f64::INFINITY, f64::min),
        ratios.iter().copied().fold(0.0, f64::max),
        100.0 * e2 / n
    )
    .unwrap();
    let s = validation::challa_sensitivity();
    writeln!(
        out,
        "Why the order of magnitude, on the 2.03 kg, 9.8 m/s drop (experiment 52.17 m/s^2 = 5.3 g):\n\n\
         - *Where the peak is*: {:.1} g at {:.2} ms after contact, on the nose (the flank phase \
         that follows stays at 15-25 g); rigid-vk gives 59.9 g. Refined to 40 particles per \
         half-width: {:.1} g (converging from above).\n\
         - *Filtering*: the 1 kHz filter already matches Challa's. At 300 Hz the peak is {:.1} g, at \
         100 Hz {:.1} g: a 10x reduction needs a cut-off of a few Hz, nothing like 1 kHz.\n\
         - *Geometry*: without the nose (a sharp 67.5 deg cone of the same base, 40 ms window) the \
         peak is {:.1} g, still nearly 4x the measurement; no nose-first body of these dimensions \
         at 9.8 m/s decelerates at 5 g. Physically: a sphere's slamming coefficient of order 1 \
         gives F ~ 0.5 rho V^2 pi R^2 ~ 1 kN on this nose, 50 g on 2 kg; and once submerged \
         (11.6 L), buoyancy alone exceeds the weight by 94 N, 4.7 g, more than the 1.2 g measured \
         at 4.39 m/s.\n\
         - *Mass*: the nose peak comes while the added mass is small next to the body's, so \
         a ~ F/M; 5 g would need about 24 kg.\n\
         - *Units*: the ratio SPH / experiment is uniform ({mean:.1} on average, g0 = 9.81) across \
         both masses and all velocities; read as g, the experiment columns agree with the SPH \
         within the errors in the last-but-two column. The paper's text does say \"55.10 m/s^2 \
         (5.5 g)\", so this is a finding to take to the data, not a correction the code makes: \
         the validation stands as *not validated* against Challa's published numbers.\n",
        s.base_g,
        1e3 * s.base_t_peak_s,
        s.fine_g,
        s.filter_300_hz_g,
        s.filter_100_hz_g,
        s.sharp_cone_g
    )
    .unwrap();
}

fn main() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let text = pool.install(|| {
        let mut out = String::new();
        writeln!(out, "# `sph` model: validation report\n").unwrap();
        writeln!(
            out,
            "Generated by `cargo run --release -p splash-sph --example validation_report > \
             results/validation/sph.md` (do not edit by hand). Solver defaults: Wendland C2, \
             h = 1.5 dx, Tait (gamma 7), c0 = 10 x the fastest flow (body, column free fall, \
             Wagner contact line; capped at the water's sound speed), alpha = 0.05, delta-SPH 0.1, \
             CFL 0.2, no tension, extrapolated-pressure walls (Adami et al. 2012), loads through a \
             1 kHz zero-phase Butterworth. The same checks, with their pass/fail bounds, are the \
             `#[ignore]`d tests of `crates/sph/tests/validation.rs`.\n"
        )
        .unwrap();
        hydrostatics(&mut out);
        dam_break(&mut out);
        constant_velocity(&mut out);
        sphere(&mut out);
        hull_section(&mut out);
        challa(&mut out);
        writeln!(out, "## Not yet good enough\n").unwrap();
        writeln!(
            out,
            "- Dam break: +18 % against Martin & Moyce at T ~ 1.2 (the issue asks 10 %); the model \
             is the ideal fluid on a free-slip floor, released at once, and agrees with PySPH's. \
             Modelling the gate's removal or floor friction would be new physics, not a fix.\n\
             - Sphere: Bingman's drop-test sphere (section 4a) converges onto the measured peak, \
             but the light sphere (4b), whose load peaks at y/R ~ 0.2, is not converged at the \
             finest level run.\n\
             - The particle mode of section 5: damped by alpha = 0.05, not removed; its cause \
             (the water standing off a moving flank) is not understood. A slam read far past its \
             peak can still show it.\n\
             - Constant-velocity forces: the raw force carries the tank's acoustic echoes once \
             2D/c0 has passed; the checks use the window before the first echo. An absorbing \
             (non-reflecting) tank boundary would remove them; the 20 deg wedge is not converged in \
             c0 (0.85 of Wagner at 43 V0, 0.93 at 80 V0).\n\
             - Challa: an order of magnitude above the published accelerations, with the SPH, \
             von Karman and Wagner agreeing with each other; consistent with the published columns \
             being g rather than m/s^2, which only the authors' data can settle.\n"
        )
        .unwrap();
        out
    });
    print!("{text}");
}
