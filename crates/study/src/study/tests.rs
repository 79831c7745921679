//! The study parser end to end: every key, its errors and its defaults.
use super::*;
use splash_core::Body;
use splash_models::{
    DryFrequency, G0, RigidMethod, ShellOptions, ShellStiffness, SolverSettings, SphSettings, Water,
};

const SPHERE: &str = "shape = \"sphere\"\nradius = \"1 m\"";
const GRID: &str = "kind = \"grid\"";
const V: &str = "velocity = \"5 m/s\"";

/// A study file from its parts; `params` may go on with further tables.
fn doc(top: &str, body: &str, design: &str, params: &str) -> String {
    format!(
        "name = \"t\"\nmodels = [\"rigid-vk\"]\n{top}\n[body]\n{body}\n[design]\n{design}\n[parameters]\n{params}\n"
    )
}

fn parse_ok(text: &str) -> Study {
    Study::from_toml_str(text, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n--- in ---\n{text}"))
}

fn parse_err(text: &str) -> StudyError {
    match Study::from_toml_str(text, Path::new(".")) {
        Ok(_) => panic!("expected an error from\n{text}"),
        Err(e) => e,
    }
}

/// Assert the error names `key` and its message contains `needle`.
fn assert_err(text: &str, key: &str, needle: &str) {
    let e = parse_err(text);
    let message = e.to_string();
    assert_eq!(e.key().as_deref(), Some(key), "{message}");
    assert!(message.starts_with(&format!("{key}: ")), "{message}");
    assert!(
        message.contains(needle),
        "expected {needle:?} in {message:?}"
    );
}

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

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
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
fn shell_options_and_shell_solver_settings() {
    let shell = "[shell]\nyoungs_modulus = \"10.5e6 psi\"\nstiffness = \"kelvin\"\n\
                 shell_mass = \"0.1 lb\"\nchi = 0.6667";
    let solver = "[solver]\node_rtol = 1e-8\nthesis_replica = true";
    let text = doc(
        "",
        SPHERE,
        GRID,
        &format!("{V}\n{shell}\ndry_frequency = \"10500 Hz/in\"\n{solver}"),
    )
    .replace("[\"rigid-vk\"]", "[\"shell-2dof\"]");
    let study = parse_ok(&text);
    let o = &study.settings().shell;
    assert_eq!(o.stiffness, ShellStiffness::Kelvin);
    assert!(close(o.shell_mass_kg, 0.1 * 0.45359237));
    assert_eq!(o.chi, 0.6667);
    assert_eq!(
        o.dry_frequency,
        Some(DryFrequency::PerGauge(10500.0 / 0.0254))
    );
    assert_eq!(study.settings().solver.ode_rtol, 1e-8);
    assert!(study.settings().solver.thesis_replica);
    // A value, and Table V's per-gauge table.
    let one = doc(
        "",
        SPHERE,
        GRID,
        &format!("{V}\n{shell}\ndry_frequency = \"340 Hz\""),
    );
    let one = parse_ok(&one);
    assert_eq!(
        one.settings().shell.dry_frequency,
        Some(DryFrequency::Value(340.0))
    );
    let table = "dry_frequency = { table = [[\"0.032 in\", \"340 Hz\"], [\"0.050 in\", \"525 Hz\"], \
                 [\"0.080 in\", \"835 Hz\"]] }";
    let t = parse_ok(&doc("", SPHERE, GRID, &format!("{V}\n{shell}\n{table}")));
    let d = t.settings().shell.dry_frequency.clone().unwrap();
    assert!(close(d.at(0.050 * 0.0254).unwrap(), 525.0));
    assert!(close(d.at(0.041 * 0.0254).unwrap(), 340.0 + 185.0 * 0.5));
    assert_eq!(d.at(0.1 * 0.0254), None, "outside the table: none");
}

#[test]
fn shell_option_errors_name_the_key() {
    let shell = |line: &str| {
        doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[shell]\nyoungs_modulus = \"70 GPa\"\n{line}"),
        )
    };
    assert_err(
        &shell("stiffness = \"stiff\""),
        "shell.stiffness",
        "unknown stiffness \"stiff\" (allowed: eq-2.34, max-concentrated, kelvin)",
    );
    assert_err(&shell("chi = 1.5"), "shell.chi", "chi must be > 0 and <= 1");
    assert_err(&shell("chi = \"0.5\""), "shell.chi", "chi is dimensionless");
    assert_err(
        &shell("shell_mass = \"-1 kg\""),
        "shell.shell_mass",
        "must be >= 0",
    );
    assert_err(
        &shell("shell_mass = 0.1"),
        "shell.shell_mass",
        "0.1 has no unit",
    );
    assert_err(
        &shell("dry_frequency = \"340 psi\""),
        "shell.dry_frequency",
        "\"psi\" is a pressure or modulus unit, not a frequency unit",
    );
    assert_err(
        &shell("dry_frequency = 340"),
        "shell.dry_frequency",
        "expected a string or a table; write a frequency (\"340 Hz\")",
    );
    assert_err(
        &shell("dry_frequency = { table = [[\"0.05 in\", \"1 Hz\"], [\"0.04 in\", \"1 Hz\"]] }"),
        "shell.dry_frequency.table[1][0]",
        "gauges must increase",
    );
    assert_err(
        &shell("dry_frequency = { table = [[\"0.05 in\"]] }"),
        "shell.dry_frequency.table[0]",
        "expected a [gauge, frequency] pair",
    );
    assert_err(
        &shell("dry_frequency = { rows = [] }"),
        "shell.dry_frequency",
        "unknown key \"rows\" (allowed in dry_frequency: table)",
    );
    assert_err(
        &shell("gauge = \"1 mm\""),
        "shell",
        "unknown key \"gauge\" (allowed: youngs_modulus, poisson, stiffness, shell_mass, chi, dry_frequency)",
    );
    let solver = |line: &str| doc("", SPHERE, GRID, &format!("{V}\n[solver]\n{line}"));
    assert_err(
        &solver("thesis_replica = 1"),
        "solver.thesis_replica",
        "expected true or false",
    );
    assert_err(
        &solver("ode_rtol = 0.1"),
        "solver.ode_rtol",
        "ode_rtol must be > 0 and <= 0.01",
    );
}

/// A model whose required input the study never gives is named in a note (every run of
/// it would be invalid); given fixed, varied or not needed, no note.
#[test]
fn a_missing_required_input_is_noted() {
    let none = parse_ok(&doc("", SPHERE, GRID, V));
    assert_eq!(
        none.notes(),
        [
            "rigid-vk needs parameters.weight, which the study does not give: every one of its runs will be invalid"
        ]
    );
    let two =
        doc("", SPHERE, GRID, V).replace("[\"rigid-vk\"]", "[\"rigid-vk\", \"sph\", \"ishigami\"]");
    assert_eq!(
        parse_ok(&two).notes(),
        [
            "rigid-vk and sph need parameters.weight, which the study does not give: every one of their runs will be invalid"
        ]
    );
    for weight in [
        "weight = \"1 kg\"",
        "weight = { levels = [\"1 kg\", \"2 kg\"] }",
    ] {
        let given = parse_ok(&doc("", SPHERE, GRID, &format!("{V}\n{weight}")));
        assert!(given.notes().is_empty(), "{:?}", given.notes());
    }
}

/// `[sph]`: given settings reach every case, defaults are reported only where `sph` runs,
/// and a bad or pointless setting is refused naming its key.
#[test]
fn sph_settings() {
    let wedge = "shape = \"wedge\"\ndeadrise = \"25 deg\"\nlength = \"1 m\"";
    let with = |tables: &str| {
        doc(
            "",
            wedge,
            GRID,
            &format!("{V}\nweight = \"60 kg\"\n{tables}"),
        )
        .replace("[\"rigid-vk\"]", "[\"rigid-vk\", \"sph\"]")
    };
    let given =
        with("[sph]\nresolution = 40\nfilter_cutoff = \"0.2 kHz\"\nsound_speed_factor = 20");
    let study = parse_ok(&given);
    assert_eq!(
        study.settings().sph,
        SphSettings {
            resolution: 40.0,
            filter_cutoff_hz: 200.0,
            sound_speed_factor: 20.0,
        }
    );
    let meta = |text: &str| -> String {
        let m: std::collections::HashMap<_, _> = parse_ok(text).metadata().into_iter().collect();
        m["splash.defaults"].clone()
    };
    assert!(!meta(&given).contains("sph."), "{}", meta(&given));
    assert!(
        meta(&with("")).contains("solver.method = converged; sph.resolution = 20; sph.filter_cutoff = 1000 Hz; sph.sound_speed_factor = 10;"),
        "{}",
        meta(&with(""))
    );
    assert_eq!(parse_ok(&with("")).settings().sph, SphSettings::default());
    // Without the sph model: nothing reported, and the table refused.
    assert!(!meta(&doc("", SPHERE, GRID, V)).contains("sph."));
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\n[sph]\nresolution = 40")),
        "sph",
        "only the sph model reads [sph]",
    );
    assert_err(
        &with("[sph]\nresolution = 2"),
        "sph.resolution",
        "resolution must be >= 4 and < 400",
    );
    assert_err(
        &with("[sph]\nsound_speed_factor = 5"),
        "sph.sound_speed_factor",
        "sound_speed_factor must be >= 10 and < 1000",
    );
    assert_err(
        &with("[sph]\nfilter_cutoff = \"1 m\""),
        "sph.filter_cutoff",
        "Hz",
    );
    assert_err(
        &with("[sph]\ncutoff = \"1 kHz\""),
        "sph",
        "unknown key \"cutoff\" (allowed: resolution, filter_cutoff, sound_speed_factor)",
    );
}

#[test]
fn all_defaults_are_reported() {
    let study = parse_ok(&doc("", SPHERE, GRID, V));
    let meta: std::collections::HashMap<_, _> = study.metadata().into_iter().collect();
    assert_eq!(
        meta["splash.defaults"],
        "seed = 0; solver.t_end = 15 ms; solver.rtol = 1e-10; solver.method = converged; parameters.pitch = 0 deg; \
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
fn grid_size_and_order() {
    let params = "velocity = { levels = [\"10 ft/s\", \"20 ft/s\"] }\nweight = { min = \"10 lb\", max = \"30 lb\", steps = 3 }\n\
                  damping = 0.01";
    let study = parse_ok(&doc(
        "",
        "shape = \"sphere\"\nradius = { levels = [\"1 m\", \"2 m\"] }",
        GRID,
        params,
    ));
    assert_eq!(study.n_points(), 2 * 3 * 2);
    assert_eq!(study.varied_properties(), [Input::Radius]);
    let got: Vec<(f64, f64, f64)> = (0..study.n_points())
        .map(|i| {
            let c = study.point(i);
            (
                c.velocity_m_s / 0.3048,
                c.mass_kg.unwrap() / 0.45359237,
                c.get(Input::Radius).unwrap(),
            )
        })
        .map(|(v, w, r)| ((v * 1e9).round() / 1e9, (w * 1e9).round() / 1e9, r))
        .collect();
    let mut want = Vec::new();
    for v in [10.0, 20.0] {
        for w in [10.0, 20.0, 30.0] {
            for r in [1.0, 2.0] {
                want.push((v, w, r));
            }
        }
    }
    assert_eq!(got, want);
    assert_eq!(study.point(5).damping_ratio, 0.01);
}

#[test]
fn grid_overflow_is_an_error() {
    let params = "velocity = { min = \"1 m/s\", max = \"2 m/s\", steps = 100000 }\n\
                  pitch = { min = \"0 deg\", max = \"10 deg\", steps = 100000 }\n\
                  damping = { min = 0, max = 1, steps = 100000 }\n\
                  vm_constant = { min = 1, max = 2, steps = 100000 }";
    assert_err(
        &doc("", SPHERE, GRID, params),
        "design",
        "the grid has more than 10000000000 points",
    );
}

fn random_study(kind: &str, seed: u64, n: u64) -> Study {
    let params = "velocity = { min = \"5 ft/s\", max = \"30 ft/s\" }\npitch = { dist = \"triangular\", min = \"-5 deg\", mode = \"0 deg\", max = \"10 deg\" }\n\
                  weight = { levels = [\"15 lb\", \"30 lb\", \"60 lb\"] }\ngauge = { dist = \"lognormal\", mean = \"0.04 in\", sd = \"0.004 in\" }\n\
                  damping = { dist = \"truncnormal\", mean = 0.03, sd = 0.02, min = 0, max = 0.1 }\n\
                  [water]\ndensity = { dist = \"normal\", mean = \"1000 kg/m^3\", sd = \"10 kg/m^3\" }";
    parse_ok(&doc(
        &format!("seed = {seed}"),
        SPHERE,
        &format!("kind = \"{kind}\"\nsamples = {n}"),
        params,
    ))
}

/// point(i) is a pure function of (study, i): the same whatever the order of calls and
/// the thread, and different under another seed.
#[test]
fn random_designs_are_reproducible_across_orders_and_threads() {
    for kind in ["lhs", "mc", "sobol"] {
        let study = random_study(kind, 11, 500);
        let forward: Vec<Case> = (0..500).map(|i| study.point(i)).collect();
        let backward: Vec<Case> = (0..500).rev().map(|i| study.point(i)).rev().collect();
        assert_eq!(forward, backward);
        let threaded: Vec<Vec<(u64, Case)>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..4u64)
                .map(|t| {
                    let study = &study;
                    s.spawn(move || {
                        (0..500)
                            .filter(|i| i % 4 == t)
                            .map(|i| (i, study.point(i)))
                            .collect()
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (i, case) in threaded.into_iter().flatten() {
            assert_eq!(case, forward[i as usize]);
        }
        assert_eq!(random_study(kind, 11, 500).point(123), forward[123]);
        let other = random_study(kind, 12, 500);
        assert!((0..500).all(|i| other.point(i).velocity_m_s != forward[i as usize].velocity_m_s));
        assert_eq!(study.varied_properties(), [Input::WaterDensity]);
        let c = &forward[7];
        assert!((-5.0..=10.0).contains(&c.pitch_deg));
        assert!((0.0..=0.1).contains(&c.damping_ratio));
    }
}

/// Every design variable of an lhs study is stratified: velocity (a uniform range) hits
/// each of the N strata once, and the three weight levels split N as evenly as N allows.
#[test]
fn lhs_study_is_stratified() {
    let n = 300;
    let study = random_study("lhs", 3, n);
    let (lo, hi) = (5.0 * 0.3048, 30.0 * 0.3048);
    let mut strata = vec![0; n as usize];
    let mut weights = [0; 3];
    for i in 0..n {
        let c = study.point(i);
        strata[((c.velocity_m_s - lo) / (hi - lo) * n as f64) as usize] += 1;
        let w = (c.mass_kg.unwrap() / 0.45359237).round();
        weights[[15.0, 30.0, 60.0].iter().position(|&x| x == w).unwrap()] += 1;
    }
    assert!(strata.iter().all(|&k| k == 1));
    assert_eq!(weights, [100, 100, 100]);
}

/// Not a benchmark: a guard against point() growing an allocation or a table walk. The
/// release build takes well under a microsecond; the bound leaves room for debug builds.
#[test]
fn point_is_cheap() {
    let saltelli = continuous_study("kind = \"saltelli\"\nsamples = 200000", "");
    for study in [
        random_study("lhs", 1, 1_000_000),
        random_study("sobol", 1, 1_000_000),
        saltelli,
    ] {
        let start = std::time::Instant::now();
        let mut sum = 0.0;
        for i in 0..20_000 {
            sum += study.point(i * 37).velocity_m_s;
        }
        let per_point = start.elapsed().as_secs_f64() / 20_000.0;
        assert!(sum > 0.0);
        assert!(
            per_point < 50e-6,
            "{}: {per_point} s per point",
            study.design_kind()
        );
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("splash-study-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn list_design_from_csv() {
    let dir = temp_dir("list");
    std::fs::write(
        dir.join("points.csv"),
        "velocity [ft/s], weight [lb], radius_m, youngs_modulus [psi]\n10, 15, 0.5, 10e6\n20.5, 30, 0.6, 11e6\n",
    )
    .unwrap();
    let text = doc(
        "",
        "shape = \"sphere\"",
        "kind = \"list\"\nfile = \"points.csv\"",
        "pitch = \"2 deg\"",
    );
    std::fs::write(dir.join("study.toml"), &text).unwrap();
    let study = Study::from_path(&dir.join("study.toml")).unwrap();
    assert_eq!(study.design_kind(), "list");
    assert_eq!(study.n_points(), 2);
    assert_eq!(
        study.varied_properties(),
        [Input::Radius, Input::YoungsModulus]
    );
    let c = study.point(1);
    assert!(close(c.velocity_m_s, 20.5 * 0.3048));
    assert!(close(c.mass_kg.unwrap(), 30.0 * 0.45359237));
    assert_eq!(c.body, Body::Sphere { radius_m: 0.6 });
    assert!(close(
        c.shell.unwrap().youngs_modulus_pa,
        11e6 * 6894.757293168361
    ));
    assert_eq!(c.shell.unwrap().poisson, 0.3);
    assert_eq!(c.pitch_deg, 2.0);
    let meta: std::collections::HashMap<_, _> = study.metadata().into_iter().collect();
    assert!(meta["splash.defaults"].contains("shell.poisson = 0.3"));
    assert!(meta["splash.list_file"].ends_with("points.csv"));
    assert_eq!(
        meta["splash.varied"],
        "velocity_m_s,mass_kg,radius_m,youngs_modulus_pa"
    );

    let list = |params: &str| {
        let text = doc("", SPHERE, "kind = \"list\"\nfile = \"points.csv\"", params);
        Study::from_toml_str(&text, &dir)
            .expect_err("an error")
            .to_string()
    };
    let e = list("velocity = { levels = [\"3 m/s\", \"4 m/s\"] }");
    assert!(
        e.starts_with("parameters.velocity: is also column 1 of"),
        "{e}"
    );
    let text = doc(
        "",
        SPHERE,
        "kind = \"list\"\nfile = \"points.csv\"",
        "velocity = \"3 m/s\"\nweight = \"1 kg\"",
    );
    let nominal = Study::from_toml_str(&text, &dir).unwrap();
    assert_eq!(nominal.point(0).velocity_m_s, 10.0 * 0.3048);
    assert_eq!(nominal.point(0).body, Body::Sphere { radius_m: 0.5 });
    assert!(
        list("pitch = { levels = [\"1 deg\", \"2 deg\"] }")
            .contains("a list design takes its varied values from")
    );
    std::fs::write(dir.join("bad.csv"), "velocity_m_s, deadrise [deg]\n1, 20\n").unwrap();
    let text = doc(
        "",
        "shape = \"sphere\"\nradius = \"1 m\"",
        "kind = \"list\"\nfile = \"bad.csv\"",
        "",
    );
    let e = Study::from_toml_str(&text, &dir).unwrap_err().to_string();
    assert!(e.contains("bad.csv, line 1, column 2 (deadrise [deg]): body shape \"sphere\" has no deadrise (its properties: radius)"), "{e}");
    std::fs::write(dir.join("empty.csv"), "velocity_m_s\n").unwrap();
    let text = doc("", SPHERE, "kind = \"list\"\nfile = \"empty.csv\"", "");
    assert!(
        Study::from_toml_str(&text, &dir)
            .unwrap_err()
            .to_string()
            .contains("has no data rows")
    );
    let text = doc("", SPHERE, "kind = \"list\"\nfile = \"missing.csv\"", "");
    assert!(
        Study::from_toml_str(&text, &dir)
            .unwrap_err()
            .to_string()
            .starts_with("design.file: cannot read")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn other_shapes() {
    let cone = parse_ok(&doc("", "shape = \"cone\"\ndeadrise = \"20 deg\"", GRID, V));
    assert_eq!(
        cone.point(0).body,
        Body::Cone {
            deadrise_rad: 20f64.to_radians(),
            nose_radius_m: 0.0,
            base_radius_m: None
        }
    );
    let meta = cone.metadata();
    let defaults = &meta.iter().find(|(k, _)| k == "splash.defaults").unwrap().1;
    assert!(
        defaults.contains("body.base_radius = none (unbounded cone flank); body.nose_radius = 0 m"),
        "{defaults}"
    );
    let wedge = parse_ok(&doc(
        "",
        "shape = \"wedge\"\ndeadrise = \"0.2 rad\"\nlength = \"2 ft\"",
        GRID,
        V,
    ));
    assert!(
        matches!(wedge.point(0).body, Body::Wedge { deadrise_rad, length_m }
        if (deadrise_rad - 0.2).abs() < 1e-15 && close(length_m, 0.6096))
    );
    let capsule = parse_ok(&doc(
        "",
        "shape = \"capsule\"\nradius = \"10.5 ft\"\nbase_radius = \"3.5 ft\"",
        GRID,
        V,
    ));
    assert!(
        matches!(capsule.point(0).body, Body::Capsule { radius_m, base_radius_m }
        if close(radius_m, 3.2004) && close(base_radius_m, 1.0668))
    );
    let cylinder = parse_ok(&doc(
        "",
        "shape = \"cylinder\"\nradius = \"10 cm\"\nlength = \"1 m\"",
        GRID,
        V,
    ));
    assert_eq!(
        cylinder.point(0).body,
        Body::Cylinder {
            radius_m: 0.1,
            length_m: 1.0
        }
    );
    let strings = parse_ok(&doc(
        "",
        "shape = \"profile\"\npoints = [[\"0 m\", \"0 m\"], [\"10 cm\", \"30 cm\"]]",
        GRID,
        V,
    ));
    let numbers = parse_ok(&doc(
        "",
        "shape = \"profile\"\nunit = \"cm\"\npoints = [[0, 0], [10.0, 30]]",
        GRID,
        V,
    ));
    assert_eq!(strings.point(0).body, numbers.point(0).body);
    assert_eq!(
        strings.point(0).body,
        Body::Profile {
            points: Arc::from(vec![(0.0, 0.0), (0.1, 0.3)])
        }
    );
}

#[test]
fn varied_properties_come_in_property_order() {
    let water = "\n[water]\nsound_speed = { min = \"1400 m/s\", max = \"1500 m/s\" }\ndensity = { levels = [\"1000 kg/m^3\", \"1025 kg/m^3\"] }";
    let body = "shape = \"cone\"\ndeadrise = { dist = \"uniform\", min = \"10 deg\", max = \"30 deg\" }\nnose_radius = \"1 cm\"";
    let study = parse_ok(&doc(
        "",
        body,
        "kind = \"mc\"\nsamples = 10",
        &format!("{V}{water}"),
    ));
    assert_eq!(
        study.varied_properties(),
        [Input::Deadrise, Input::WaterDensity, Input::SoundSpeed]
    );
    let c = study.point(3);
    let deadrise = c.get(Input::Deadrise).unwrap();
    assert!((10.0..30.0).contains(&deadrise));
    assert!([1000.0, 1025.0].contains(&c.water.density_kg_m3));
}

#[test]
fn unit_errors_name_the_key() {
    assert_err(
        &doc("", SPHERE, GRID, "velocity = \"20\""),
        "parameters.velocity",
        "\"20\" has no unit; write it with one, e.g. \"20 ft/s\" (speed units: m/s, ft/s, km/h, kn)",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocity = 20"),
        "parameters.velocity",
        "20 has no unit; write it as a string with one, e.g. \"20 ft/s\"",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\nweight = \"3 stone\"")),
        "parameters.weight",
        "unknown unit \"stone\" (mass or weight units: kg, g, lb (pound-force weight), lbf, lbm, N, kN)",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\ndamping = \"0.1 s\"")),
        "parameters.damping",
        "damping is dimensionless; write a plain number, without quotes or unit, e.g. damping = 0.1",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocity = \"5 psi\""),
        "parameters.velocity",
        "is a pressure or modulus unit",
    );
}

#[test]
fn non_finite_values_are_errors() {
    assert_err(
        &doc("", SPHERE, GRID, "velocity = \"inf ft/s\""),
        "parameters.velocity",
        "is not a finite number",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\ndamping = nan")),
        "parameters.damping",
        "NaN is not a finite number",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { levels = [\"1 m/s\", \"-inf m/s\"] }",
        ),
        "parameters.velocity.levels[1]",
        "is not a finite number",
    );
    assert_err(
        &doc("g_limit = inf", SPHERE, GRID, V),
        "g_limit",
        "inf is not a finite number",
    );
}

#[test]
fn out_of_range_values_are_errors() {
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\nweight = \"-30 lb\"")),
        "parameters.weight",
        "-30 lb is out of range: weight must be > 0",
    );
    assert_err(
        &doc("", "shape = \"sphere\"\nradius = \"-1 in\"", GRID, V),
        "body.radius",
        "radius must be > 0",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { min = \"-5 ft/s\", max = \"5 ft/s\", steps = 3 }",
        ),
        "parameters.velocity.min",
        "-5 ft/s is out of range",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\npitch = \"90 deg\"")),
        "parameters.pitch",
        "pitch must be > -90 and < 90 deg",
    );
    assert_err(
        &doc(
            "",
            "shape = \"wedge\"\ndeadrise = \"0 deg\"\nlength = \"1 m\"",
            GRID,
            V,
        ),
        "body.deadrise",
        "> 0 and < 90 deg",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[shell]\nyoungs_modulus = \"1 GPa\"\npoisson = 0.5"),
        ),
        "shell.poisson",
        ">= 0 and < 0.5",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\n[solver]\nrtol = 0.1")),
        "solver.rtol",
        "> 0 and <= 0.01",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[water]\ndensity = \"0 kg/m^3\""),
        ),
        "water.density",
        "must be > 0",
    );
    assert_err(
        &doc("g_limit = -5", SPHERE, GRID, V),
        "g_limit",
        "g_limit must be > 0",
    );
    assert_err(
        &doc("seed = -1", SPHERE, GRID, V),
        "seed",
        "seed must be a non-negative integer",
    );
    assert_err(
        &doc(
            "",
            "shape = \"capsule\"\nradius = \"1 m\"\nbase_radius = \"2 m\"",
            GRID,
            V,
        ),
        "body.base_radius",
        "must be smaller than its radius",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { dist = \"lognormal\", mean = \"-1 m/s\", sd = \"1 m/s\" }",
        ),
        "parameters.velocity.mean",
        "velocity must be > 0",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\npitch = {{ dist = \"lognormal\", mean = \"-1 deg\", sd = \"1 deg\" }}"),
        ),
        "parameters.pitch.mean",
        "a lognormal mean must be > 0",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { dist = \"normal\", mean = \"5 m/s\", sd = \"-1 m/s\" }",
        ),
        "parameters.velocity.sd",
        "sd must be > 0",
    );
}

#[test]
fn range_errors() {
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { min = \"30 ft/s\", max = \"5 ft/s\", steps = 4 }",
        ),
        "parameters.velocity",
        "min 30 ft/s is greater than max 5 ft/s",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { min = \"5 ft/s\", max = \"5 ft/s\", steps = 4 }",
        ),
        "parameters.velocity",
        "min equals max (5 ft/s)",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { min = \"1 ft/s\", max = \"5 ft/s\", steps = 1 }",
        ),
        "parameters.velocity.steps",
        "steps must be an integer >= 2",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { min = \"1 ft/s\", max = \"5 ft/s\" }",
        ),
        "parameters.velocity",
        "a min/max range in a grid needs steps",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocity = { max = \"5 ft/s\" }"),
        "parameters.velocity.min",
        "missing; a range needs min and max",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocity = { levels = [] }"),
        "parameters.velocity.levels",
        "is empty",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocity = [\"1 m/s\"]"),
        "parameters.velocity",
        "levels = [...]",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            "velocity = { min = \"1 m/s\", max = \"2 m/s\", sd = \"1 m/s\" }",
        ),
        "parameters.velocity",
        "unknown key \"sd\" (allowed for a min/max range: min, max, steps)",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"mc\"\nsamples = 5",
            "velocity = { dist = \"triangular\", min = \"1 m/s\", mode = \"3 m/s\", max = \"2 m/s\" }",
        ),
        "parameters.velocity.mode",
        "mode 3 m/s is not between min 1 m/s and max 2 m/s",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"mc\"\nsamples = 5",
            "velocity = { dist = \"truncnormal\", mean = \"0 m/s\", sd = \"1 m/s\", min = \"50 m/s\", max = \"51 m/s\" }",
        ),
        "parameters.velocity",
        "holds no probability",
    );
}

#[test]
fn distribution_errors() {
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"lhs\"\nsamples = 10",
            "velocity = { dist = \"weibull\", min = \"1 m/s\", max = \"2 m/s\" }",
        ),
        "parameters.velocity.dist",
        "unknown distribution \"weibull\" (allowed: uniform, normal, lognormal, truncnormal, triangular)",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\ngauge = {{ dist = \"normal\", mean = \"0.04 in\", sd = \"0.002 in\" }}"),
        ),
        "parameters.gauge",
        "a normal distribution cannot be used in a grid design",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"lhs\"\nsamples = 10",
            "velocity = { dist = \"normal\", mean = \"5 m/s\" }",
        ),
        "parameters.velocity.sd",
        "missing; a normal distribution needs mean, sd",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"lhs\"\nsamples = 10",
            "velocity = { dist = \"normal\", mean = \"5 m/s\", sd = \"1 m/s\", max = \"9 m/s\" }",
        ),
        "parameters.velocity",
        "unknown key \"max\" (allowed for dist = \"normal\": dist, mean, sd)",
    );
}

#[test]
fn design_errors() {
    assert_err(
        &doc("", SPHERE, "kind = \"halton\"", V),
        "design.kind",
        "unknown design \"halton\" (allowed: grid, lhs, mc, sobol, saltelli, list)",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"lhs\"\nsamples = -5", V),
        "design.samples",
        "samples must be a positive integer",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"mc\"\nsamples = 0", V),
        "design.samples",
        "samples must be a positive integer",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"lhs\"\nsamples = 1e12", V),
        "design.samples",
        "is more than the 10000000000 points",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"lhs\"\nsamples = 2.5", V),
        "design.samples",
        "expected an integer",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"lhs\"", V),
        "design.samples",
        "missing; a lhs design needs the number of points",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"grid\"\nsamples = 10", V),
        "design.samples",
        "is not used by a grid design",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"mc\"\nsamples = 10\nfile = \"x.csv\"",
            V,
        ),
        "design.file",
        "is not used by a mc design",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"list\"", V),
        "design.file",
        "missing; a list design needs its CSV file",
    );
    assert_err(
        &doc("", SPHERE, "", V),
        "design.kind",
        "missing; the design kind (allowed: grid, lhs, mc, sobol, saltelli, list)",
    );
    assert_eq!(
        parse_ok(&doc("", SPHERE, "kind = \"mc\"\nsamples = 1e3", V)).n_points(),
        1000
    );
}

#[test]
fn key_errors() {
    assert_err(
        &doc("", "shape = \"sphere\"\nradus = \"1 m\"", GRID, V),
        "body",
        "unknown key \"radus\" (allowed for shape \"sphere\": shape, radius)",
    );
    assert_err(
        &doc("", "shape = \"sphere\"", GRID, V),
        "body.radius",
        "missing; required for shape \"sphere\"",
    );
    assert_err(
        &doc("", "shape = \"torus\"", GRID, V),
        "body.shape",
        "unknown shape \"torus\" (allowed: sphere, capsule",
    );
    assert_err(
        &doc("colour = 1", SPHERE, GRID, V),
        "top level",
        "unknown key \"colour\" (allowed: name, description, seed",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocty = \"1 m/s\""),
        "parameters",
        "unknown key \"velocty\" (allowed: velocity, pitch",
    );
    assert_err(
        &doc("", SPHERE, GRID, ""),
        "parameters.velocity",
        "missing; the vertical contact velocity",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\n[shell]\npoisson = 0.3")),
        "shell.youngs_modulus",
        "missing",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[solver]\nmethod = \"rk4\""),
        ),
        "solver.method",
        "allowed: converged, bingman-fd",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\n[solver]\nt_end = 15")),
        "solver.t_end",
        "15 has no unit",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[solver]\nt_end = {{ levels = [\"1 ms\"] }}"),
        ),
        "solver.t_end",
        "expected a string such as \"1 ms\", found a table",
    );
    assert_err(
        &doc("g_limit = \"15 g\"", SPHERE, GRID, V),
        "g_limit",
        "g_limit is dimensionless",
    );
}

#[test]
fn model_list_errors() {
    let with_models =
        |models: &str| doc("", SPHERE, GRID, V).replace("models = [\"rigid-vk\"]", models);
    assert_err(
        &with_models("models = [\"rigid-xx\"]"),
        "models",
        &format!(
            "unknown model \"rigid-xx\" (allowed: {})",
            splash_registry::names().collect::<Vec<_>>().join(", ")
        ),
    );
    assert_err(&with_models("models = []"), "models", "is empty");
    assert_err(
        &with_models("models = [\"rigid-vk\", \"rigid-vk\"]"),
        "models",
        "\"rigid-vk\" is listed twice",
    );
    assert_err(
        &with_models(""),
        "models",
        "missing; name the models to run",
    );
}

#[test]
fn name_errors() {
    let named = |name: &str| doc("", SPHERE, GRID, V).replace("name = \"t\"", name);
    assert_err(
        &named("name = \"my study\""),
        "name",
        "contains ' '; use ASCII letters, digits",
    );
    assert_err(&named("name = \"..\""), "name", "starts with \".\"");
    assert_err(&named("name = \"a/b\""), "name", "contains '/'");
    assert_err(
        &named("name = 5"),
        "name",
        "expected a string, found the integer 5",
    );
    assert_err(&named(""), "name", "missing");
    assert_eq!(
        parse_ok(&named("name = \"drop_tests-2.v1\"")).name(),
        "drop_tests-2.v1"
    );
}

/// Hostile input (tests/hostile/name-too-long.toml): a name no file system takes as a
/// directory passed `splash check` and then failed `splash run` with exit code 1.
#[test]
fn a_name_longer_than_a_directory_name_is_an_error() {
    let named = |n: usize| {
        doc("", SPHERE, GRID, V).replace("name = \"t\"", &format!("name = \"{}\"", "n".repeat(n)))
    };
    assert_err(
        &named(256),
        "name",
        "is 256 characters long; a study name has at most 255",
    );
    assert_eq!(parse_ok(&named(255)).name().len(), 255);
}

/// Hostile input (tests/hostile/shell-model-without-shell.toml): a shell model with no
/// shell material anywhere passed `splash check` and ran every point as `invalid`.
#[test]
fn a_shell_model_needs_a_shell_material() {
    let text = doc(
        "",
        SPHERE,
        GRID,
        "velocity = \"5 m/s\"\nweight = \"30 lb\"\ngauge = \"1 mm\"",
    )
    .replace("[\"rigid-vk\"]", "[\"rigid-vk\", \"shell-2dof\"]");
    assert_err(
        &text,
        "shell",
        "missing; shell-2dof needs the shell material",
    );
    assert_eq!(parse_err(&text).line(), None, "located at the top level");
    // A [shell] table, or a youngs_modulus column of a list design, gives it.
    parse_ok(&format!("{text}[shell]\nyoungs_modulus = \"70 GPa\"\n"));
}

/// Hostile input (tests/hostile/binary-junk.toml): a file that is not UTF-8 was "cannot
/// read study file: stream did not contain valid UTF-8", with no line to look at.
#[test]
fn a_file_that_is_not_utf8_is_refused_at_its_first_bad_byte() {
    let dir = std::env::temp_dir().join(format!("splash-study-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.toml");
    std::fs::write(&path, b"name = \"t\"\n# caf\xe9\n").unwrap();
    let e = Study::from_path(&path).unwrap_err();
    assert_eq!(e.line(), Some(2));
    assert!(
        e.to_string()
            .ends_with("latin1.toml, line 2, column 6: byte 0xe9 is not UTF-8; a study file is UTF-8 text (TOML)"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn profile_errors() {
    let profile = |rest: &str| doc("", &format!("shape = \"profile\"\n{rest}"), GRID, V);
    assert_err(
        &profile("points = [[0, 0], [1, 1]]"),
        "body.points[0][0]",
        "0 has no unit; write it as a string such as \"0 m\", or give the unit of all points with unit = \"m\"",
    );
    assert_err(
        &profile("points = [[\"0 m\", \"0 m\"]]"),
        "body.points",
        "a profile needs at least 2",
    );
    assert_err(
        &profile("points = [[\"0 m\", \"0 m\"], [\"0 m\", \"1 m\"]]"),
        "body.points[1]",
        "z must increase strictly",
    );
    assert_err(
        &profile("points = [[\"0 m\", \"2 m\"], [\"1 m\", \"1 m\"]]"),
        "body.points[1]",
        "r must not decrease",
    );
    assert_err(
        &profile("points = [[\"0 m\", \"0 m\", \"1 m\"], [\"1 m\", \"1 m\"]]"),
        "body.points[0]",
        "expected a (z, r) pair, found 3 values",
    );
    assert_err(
        &profile("unit = \"m\"\npoints = [[\"0 m\", 0], [1, 1]]"),
        "body.points[0][0]",
        "expected a plain number in the profile's unit",
    );
    assert_err(
        &profile("unit = \"m\"\npoints = [[0, -1], [1, 1]]"),
        "body.points[0][1]",
        "-1 m is out of range: r must be >= 0",
    );
    assert_err(
        &profile("unit = \"m\"\npoints = [[0, 0], [1, 0]]"),
        "body.points",
        "the profile has no width",
    );
    assert_err(
        &profile("unit = \"furlong\"\npoints = [[0, 0], [1, 1]]"),
        "body.unit",
        "unknown unit \"furlong\"",
    );
    assert_err(
        &profile("points = [[\"0 m\", \"0 m\"], [\"1 m\", \"1 m\"]]\nradius = \"1 m\""),
        "body",
        "allowed for shape \"profile\": shape, points, unit",
    );
}

/// Key errors carry the study-file line; toml's syntax errors keep their own line and
/// column.
#[test]
fn errors_carry_lines() {
    let text = doc("", "shape = \"sphere\"\nradus = \"1 m\"", GRID, V);
    let e = parse_err(&text);
    assert_eq!(e.line(), Some(6));
    assert!(e.to_string().ends_with("(line 6)"), "{e}");
    let text = doc(
        "",
        SPHERE,
        GRID,
        "velocity = { min = \"30 ft/s\", max = \"5 ft/s\", steps = 4 }",
    );
    assert_eq!(parse_err(&text).line(), Some(10));
    let e = parse_err(&doc("", SPHERE, GRID, "velocity = \"5 m/s"));
    assert!(e.to_string().contains("line 10"), "{e}");
    assert_eq!(e.key(), None);
    let e = Study::from_path(Path::new("/nonexistent/study.toml")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("cannot read study file /nonexistent/study.toml"),
        "{e}"
    );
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

/// A study over four continuous inputs (velocity, pitch, weight, vm_constant) with the
/// given `[design]` keys; `after` goes on after `[parameters]`.
fn continuous_study(design: &str, after: &str) -> Study {
    parse_ok(&continuous_doc(design, after))
}

fn continuous_doc(design: &str, after: &str) -> String {
    doc(
        "seed = 3",
        SPHERE,
        design,
        &format!(
            "velocity = {{ min = \"5 ft/s\", max = \"30 ft/s\" }}\n\
             pitch = {{ dist = \"triangular\", min = \"-5 deg\", mode = \"0 deg\", max = \"10 deg\" }}\n\
             weight = {{ dist = \"lognormal\", mean = \"30 lb\", sd = \"6 lb\" }}\n\
             vm_constant = {{ dist = \"normal\", mean = 1.5, sd = 0.1 }}\n{after}"
        ),
    )
}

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

#[test]
fn new_design_errors_name_the_key() {
    let lhs = |extra: &str| continuous_doc(&format!("kind = \"lhs\"\nsamples = 1000\n{extra}"), "");
    assert_err(
        &lhs("optimise = \"maximin\""),
        "design.optimise",
        "unknown optimisation \"maximin\" (allowed: \"phi-p\"",
    );
    assert_err(
        &continuous_doc("kind = \"lhs\"\nsamples = 20000\noptimise = \"phi-p\"", ""),
        "design.optimise",
        "an optimised Latin hypercube has at most 10000 samples",
    );
    assert_err(
        &lhs("batch = 300"),
        "design.batch",
        "samples = 1000 is not a multiple of batch = 300",
    );
    assert_err(
        &lhs("batch = 0"),
        "design.batch",
        "batch must be an integer >= 1 and <= samples (1000)",
    );
    assert_err(&lhs("batch = 2000"), "design.batch", "<= samples (1000)");
    assert_err(
        &continuous_doc("kind = \"mc\"\nsamples = 10\nbatch = 5", ""),
        "design.batch",
        "is not used by a mc design (only by kind = \"lhs\")",
    );
    assert_err(
        &continuous_doc("kind = \"sobol\"\nsamples = 16\noptimise = \"phi-p\"", ""),
        "design.optimise",
        "is not used by a sobol design (only by kind = \"lhs\")",
    );
    assert_err(
        &continuous_doc("kind = \"sobol\"\nsamples = 5e9", ""),
        "design.samples",
        "is more than the 4294967296 samples of a sobol design",
    );
    assert_err(
        &continuous_doc("kind = \"saltelli\"\nsamples = 4e9", ""),
        "design.samples",
        "4000000000 base samples over 4 inputs are 4000000000 x 6 points",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"saltelli\"\nsamples = 64",
            "velocity = { levels = [\"5 ft/s\", \"10 ft/s\"] }",
        ),
        "parameters.velocity",
        "has levels; a saltelli design needs continuous inputs",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            "kind = \"saltelli\"\nsamples = 64",
            "velocity = { min = \"5 ft/s\", max = \"30 ft/s\", steps = 6 }",
        ),
        "parameters.velocity",
        "has levels",
    );
    assert_err(
        &doc("", SPHERE, "kind = \"saltelli\"\nsamples = 64", V),
        "design.kind",
        "at least one varied input",
    );
    let odd = continuous_study("kind = \"sobol\"\nsamples = 1000", "");
    assert!(
        odd.notes()[0].contains("1000 is not a power of two"),
        "{:?}",
        odd.notes()
    );
    assert!(
        continuous_study("kind = \"sobol\"\nsamples = 1024", "")
            .notes()
            .is_empty()
    );
}

/// The runner extends a study with `with_samples`: the new study's first points are the
/// old study's, for every design that allows it.
#[test]
fn extended_studies_keep_their_points() {
    let designs = [
        "kind = \"mc\"\nsamples = 100",
        "kind = \"sobol\"\nsamples = 128",
        "kind = \"saltelli\"\nsamples = 32",
        "kind = \"lhs\"\nsamples = 100\nbatch = 25",
        "kind = \"lhs\"\nsamples = 100\nbatch = 50\noptimise = \"phi-p\"",
    ];
    for design in designs {
        let study = continuous_study(design, "");
        let step = study.increment().unwrap();
        let grown = study
            .with_samples(study.samples().unwrap() + 2 * step)
            .unwrap();
        assert!(grown.n_points() > study.n_points(), "{design}");
        for i in 0..study.n_points() {
            assert_eq!(study.point(i), grown.point(i), "{design}: point {i}");
        }
        let meta: std::collections::HashMap<String, String> =
            grown.metadata().into_iter().collect();
        assert_eq!(meta["splash.samples"], grown.samples().unwrap().to_string());
        assert_eq!(meta["splash.study_toml"], continuous_doc(design, ""));
        assert_eq!(
            grown
                .with_samples(study.samples().unwrap())
                .unwrap()
                .n_points(),
            study.n_points()
        );
    }
    let key = "design.samples";
    let refused = |design: &str, parameters: &str| {
        let study = parse_ok(&doc("", SPHERE, design, parameters));
        assert_eq!(study.increment(), None);
        study.with_samples(1000).unwrap_err()
    };
    let e = refused(
        "kind = \"lhs\"\nsamples = 100",
        "velocity = { min = \"5 ft/s\", max = \"30 ft/s\" }",
    );
    assert_eq!(e.key().as_deref(), Some(key));
    assert!(
        e.to_string()
            .contains("an lhs design without batch cannot be extended"),
        "{e}"
    );
    assert_eq!(e.line(), Some(9));
    let e = refused(GRID, "velocity = { levels = [\"5 ft/s\", \"6 ft/s\"] }");
    assert!(
        e.to_string().contains("a grid design has no samples"),
        "{e}"
    );
    let batched = continuous_study(
        "kind = \"lhs\"\nsamples = 100\nbatch = 50\noptimise = \"phi-p\"",
        "",
    );
    let e = batched.with_samples(120).unwrap_err();
    assert_eq!(e.key().as_deref(), Some("design.batch"));
    assert!(
        e.to_string()
            .contains("samples = 120 is not a multiple of batch = 50"),
        "{e}"
    );
    let e = batched.with_samples(20_000).unwrap_err();
    assert_eq!(e.key().as_deref(), Some("design.optimise"), "{e}");
    assert!(e.to_string().contains("samples = 20000 is above it"), "{e}");
}

#[test]
fn saltelli_layout_names_the_varied_columns() {
    let study = continuous_study("kind = \"saltelli\"\nsamples = 64", "");
    let layout = study.saltelli().unwrap();
    assert_eq!(layout.base, 64);
    assert_eq!(
        layout.columns,
        ["velocity_m_s", "pitch_deg", "mass_kg", "vm_constant"]
    );
    assert_eq!(study.n_points(), layout.n_points());
    assert_eq!(study.samples(), Some(64));
    let meta: std::collections::HashMap<String, String> = study.metadata().into_iter().collect();
    assert_eq!(
        meta["splash.saltelli_columns"],
        "velocity_m_s,pitch_deg,mass_kg,vm_constant"
    );
    assert!(meta["splash.rng"].contains("block b = 0 A, 1 B, 2 + k A with input k from B"));
    assert!(
        continuous_study("kind = \"sobol\"\nsamples = 64", "")
            .saltelli()
            .is_none()
    );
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
