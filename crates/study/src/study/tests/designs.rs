//! `[design]`: grid order and size, random designs as pure functions of (study, i), Latin
//! hypercube strata, extension by `with_samples`, the Saltelli layout, and the keys' errors.

use splash_core::{Case, Input};

use crate::Study;

use super::{GRID, SPHERE, V, assert_err, continuous_doc, continuous_study, doc, parse_ok};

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
