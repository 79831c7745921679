//! Whole studies: SPEC.md's example, a study of defaults only, SI throughout, and the studies
//! shipped in studies/.

use std::path::Path;

use splash_core::{Body, Case};
use splash_models::{G0, RigidMethod, ShellOptions, SolverSettings, Water, Window};

use crate::Study;

use super::{GRID, SPHERE, V, close, doc, parse_ok};

/// The example study of SPEC.md ("Study file (TOML), the shape"), verbatim: copied rather
/// than read, so the crate's tests need nothing outside the repository.
const SPEC_EXAMPLE: &str = r#"name = "bingman-drop-tests"
seed = 7
models = ["rigid-vk", "shell-2dof"]
g_limit = 15.0

[body]
shape = "sphere"
radius = "24 in"

[shell]
youngs_modulus = "10.5e6 psi"
poisson = 0.3

[water]
density = "1.9403 slug/ft^3"      # Bingman: rho*g = 62.5 lb/ft^3
sound_speed = "4800 ft/s"

[design]
kind = "lhs"                      # grid | lhs | sobol | mc | saltelli | list
samples = 10000

[parameters]
velocity = { min = "5 ft/s", max = "30 ft/s" }
weight = { levels = ["15 lb", "30 lb", "60 lb"] }
gauge = { dist = "normal", mean = "0.040 in", sd = "0.002 in" }
damping = 0.0375
vm_constant = 1.5707963267948966
pitch = "0 deg"

[solver]
t_end = "15 ms"
"#;

fn spec_example(models: &str) -> String {
    assert!(SPEC_EXAMPLE.contains("models = [\"rigid-vk\", \"shell-2dof\"]"));
    SPEC_EXAMPLE.replace("models = [\"rigid-vk\", \"shell-2dof\"]", models)
}

#[test]
fn spec_example_parses() {
    let study = parse_ok(&spec_example("models = [\"rigid-vk\"]"));
    assert_eq!(study.name(), "bingman-drop-tests");
    assert_eq!(study.seed(), 7);
    assert_eq!(study.models(), ["rigid-vk"]);
    assert_eq!(study.g_limit(), Some(15.0));
    assert_eq!(study.design_kind(), "lhs");
    assert_eq!(study.n_points(), 10000);
    assert!(study.varied_properties().is_empty());
    let masses = [15.0, 30.0, 60.0].map(|w| w * 0.45359237);
    let mut gauges = Vec::new();
    for i in 0..study.n_points() {
        let case = study.point(i);
        assert!(case.velocity_m_s > 5.0 * 0.3048 && case.velocity_m_s < 30.0 * 0.3048);
        assert!(masses.iter().any(|&m| close(case.mass_kg.unwrap(), m)));
        gauges.push(case.gauge_m.unwrap());
    }
    let case = study.point(0);
    assert_eq!(
        case.body,
        Body::Sphere {
            radius_m: 24.0 * 0.0254
        }
    );
    assert!(close(
        case.shell.unwrap().youngs_modulus_pa,
        10.5e6 * 6894.757293168361
    ));
    assert_eq!(case.shell.unwrap().poisson, 0.3);
    // 1.9403 slug/ft^3 = 999.9895 kg/m^3.
    assert!(
        (case.water.density_kg_m3 - 999.9895).abs() < 1e-4,
        "{}",
        case.water.density_kg_m3
    );
    assert!(close(case.water.sound_speed_m_s, 4800.0 * 0.3048));
    assert_eq!(
        (case.damping_ratio, case.vm_constant, case.pitch_deg),
        (0.0375, std::f64::consts::FRAC_PI_2, 0.0)
    );
    assert_eq!(
        study.settings().solver,
        SolverSettings {
            t_end_s: 0.015,
            window: Window::Fixed,
            ..SolverSettings::default()
        }
    );
    // gauge ~ normal(0.040 in, 0.002 in).
    let mean = gauges.iter().sum::<f64>() / gauges.len() as f64;
    let sd = (gauges.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / gauges.len() as f64).sqrt();
    assert!((mean / 0.0254 - 0.040).abs() < 1e-5, "{mean}");
    assert!((sd / 0.0254 - 0.002).abs() < 2e-5, "{sd}");
    let meta: std::collections::HashMap<_, _> = study.metadata().into_iter().collect();
    assert_eq!(
        meta["splash.defaults"],
        "solver.rtol = 1e-10; solver.method = converged"
    );
    assert_eq!(meta["splash.varied"], "velocity_m_s,mass_kg,gauge_m");
    assert_eq!(meta["splash.n_points"], "10000");
    assert_eq!(meta["splash.seed"], "7");
    assert_eq!(meta["splash.design_kind"], "lhs");
    assert_eq!(meta["splash.models"], "rigid-vk");
    assert!(meta["splash.study_toml"].contains("radius = \"24 in\""));
}

/// The SPEC's example with its shell model: the shell options and the shell solver settings
/// take their defaults, and say so.
#[test]
fn spec_example_with_its_shell_model_parses() {
    let study = parse_ok(SPEC_EXAMPLE);
    assert_eq!(study.models(), ["rigid-vk", "shell-2dof"]);
    assert_eq!(study.settings().shell, ShellOptions::default());
    assert!(!study.settings().solver.thesis_replica);
    let meta: std::collections::HashMap<_, _> = study.metadata().into_iter().collect();
    assert_eq!(
        meta["splash.defaults"],
        "solver.rtol = 1e-10; solver.method = converged; solver.ode_rtol = 1e-8; \
         solver.thesis_replica = false; shell.stiffness = eq-2.34; shell.shell_mass = 0 kg; \
         shell.chi = 1; shell.dry_frequency = none"
    );
}

#[test]
fn all_defaults_are_reported() {
    let study = parse_ok(&doc("", SPHERE, GRID, V));
    let meta: std::collections::HashMap<_, _> = study.metadata().into_iter().collect();
    assert_eq!(
        meta["splash.defaults"],
        "seed = 0; solver.t_end = automatic (15 ms, doubled until each peak has passed); solver.t_max = 1000 ms; solver.rtol = 1e-10; solver.method = converged; parameters.pitch = 0 deg; \
         parameters.damping = 0; parameters.vm_constant = pi/2 = 1.5707963267948966; water.density = 1000 kg/m^3; \
         water.sound_speed = 1480 m/s"
    );
    let case = study.point(0);
    assert_eq!(case.mass_kg, None);
    assert_eq!(case.gauge_m, None);
    assert_eq!(case.shell, None);
    assert_eq!(case.water, Water::default());
    assert_eq!(
        case,
        Case {
            velocity_m_s: 5.0,
            ..Case::new(Body::Sphere { radius_m: 1.0 }, 5.0)
        }
    );
    assert!(!meta.contains_key("splash.rng"));
}

#[test]
fn every_case_is_si() {
    let text = doc(
        "",
        SPHERE,
        GRID,
        "velocity = \"36 km/h\"\nweight = \"98.0665 N\"\ngauge = \"1 mm\"\npitch = \"0.5 rad\"\n[solver]\nt_end = \"250 us\"\nmethod = \"bingman-fd\"",
    );
    let study = parse_ok(&text);
    let c = study.point(0);
    assert!(close(c.velocity_m_s, 10.0));
    assert!(close(c.mass_kg.unwrap(), 98.0665 / G0));
    assert_eq!(c.gauge_m, Some(0.001));
    assert!(close(c.pitch_deg, 0.5f64.to_degrees()));
    assert!(close(study.settings().solver.t_end_s, 250e-6));
    assert_eq!(study.settings().solver.rigid_method, RigidMethod::BingmanFd);
}

/// studies/sobol-rigid.toml, the shipped Sobol-index study: what `splash check` reads.
#[test]
fn sobol_rigid_study_is_a_saltelli_design_over_four_inputs() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/sobol-rigid.toml");
    let study = Study::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
    let layout = study.saltelli().unwrap();
    assert_eq!(layout.base, 4096);
    assert_eq!(
        layout.columns,
        ["velocity_m_s", "pitch_deg", "mass_kg", "vm_constant"]
    );
    assert_eq!(study.n_points(), 4096 * 6);
    assert_eq!(study.models(), ["rigid-vk"]);
    assert!(study.notes().is_empty());
    assert_eq!(study.increment(), Some(4096));
}

/// The study files shipped in studies/ are written to this schema.
#[test]
fn repository_studies_parse() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let study =
                Study::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(study.n_points() > 0);
            count += 1;
        }
    }
    assert!(count > 0);
}
