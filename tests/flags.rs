//! Small promises of the command line: a thread count of 0 is refused rather than read as
//! "all cores", too many threads are warned about, `envelope` takes the study's own g limit
//! and reduces a random design's figure per bin, and `mph` is a speed.

mod common;
use common::{root, scratch, splash, text};

fn study() -> String {
    root()
        .join("studies/bingman-table-viii.toml")
        .display()
        .to_string()
}

#[test]
fn threads_zero_is_refused_and_too_many_is_warned_about() {
    let dir = scratch("flags-threads");
    let out = dir.to_str().unwrap();
    let o = splash(&["run", &study(), "--out", out, "--threads", "0", "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("--threads 0: give at least 1"),
        "{}",
        text(&o)
    );
    let o = splash(&[
        "run",
        &study(),
        "--out",
        out,
        "--threads",
        "1000",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        text(&o).contains("warning: --threads 1000 is more than"),
        "{}",
        text(&o)
    );
    let o = splash(&[
        "envelope",
        &study(),
        "--out",
        out,
        "--limit-g",
        "20",
        "--threads",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn envelope_takes_the_studys_g_limit_when_no_limit_is_given() {
    let dir = scratch("flags-envelope");
    let grid = root().join("studies/capsule-pitch-grid.toml");
    let text_of = std::fs::read_to_string(&grid).unwrap();
    assert!(text_of.contains("g_limit"), "the study sets a limit");
    let o = splash(&[
        "envelope",
        grid.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // A grid's figure draws every combination: nothing to reduce unless asked.
    assert!(
        text(&o).contains("figure shows every combination's v_max against pitch_deg"),
        "{}",
        text(&o)
    );
    // Without a limit anywhere, the message says what to give.
    let bare = dir.join("bare.toml");
    std::fs::write(
        &bare,
        text_of
            .lines()
            .filter(|l| !l.starts_with("g_limit"))
            .collect::<Vec<_>>()
            .join("\n"),
    )
    .unwrap();
    let o = splash(&[
        "envelope",
        bare.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--limit-g G"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--criterion beta`: the envelope holds the crew's beta to 1 (the study's `[crew]
/// limits`), says so, and names the criterion's column in the table; without limits, or with a
/// g limit beside it, it is refused (exit 2) saying what to give.
#[test]
fn envelope_can_hold_the_crews_beta_to_its_limits() {
    let dir = scratch("flags-envelope-beta");
    let grid = root().join("studies/capsule-pitch-grid.toml");
    let base = std::fs::read_to_string(&grid).unwrap();
    let crew = dir.join("crew.toml");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        &crew,
        format!("{base}\n[crew]\nlimits = {{ x = [20, -20], y = [10, -10], z = [8, -8] }}\n"),
    )
    .unwrap();
    let out = dir.to_str().unwrap();
    let o = splash(&[
        "envelope",
        crew.to_str().unwrap(),
        "--criterion",
        "beta",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("beta_max <= 1"), "{}", text(&o));
    let table = dir.join("capsule-pitch-grid/envelope.parquet");
    let cols = splash_output::read_columns(&table, &["beta_max", "status"]).unwrap();
    let (beta, status) = (cols[0].as_f64(), cols[1].as_text());
    for (b, s) in beta.iter().zip(&status) {
        if s == "ok" {
            assert!(*b <= 1.0 && *b > 0.99, "{b}");
        }
    }
    assert!(status.iter().any(|s| s == "ok"), "{status:?}");
    let meta = splash_output::read_metadata(&table).unwrap();
    let said = |key: &str| meta.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
    assert!(
        said("splash.envelope.crew_limits")
            .unwrap()
            .starts_with("the study's own (x 20/-20")
    );

    // --limits reads beta against one of Brinkley's levels instead: looser than the study's.
    let v_max = |path: &std::path::Path| {
        let c = splash_output::read_columns(path, &["v_max_m_s", "status"]).unwrap();
        let (v, s) = (c[0].as_f64(), c[1].as_text());
        v.into_iter().zip(s).collect::<Vec<_>>()
    };
    let own = v_max(&table);
    let o = splash(&[
        "envelope",
        crew.to_str().unwrap(),
        "--criterion",
        "beta",
        "--limits",
        "high",
        "--out",
        out,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let meta = splash_output::read_metadata(&table).unwrap();
    let said = |key: &str| meta.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
    assert_eq!(
        said("splash.envelope.crew_limits").as_deref(),
        Some("high (Brinkley et al. 1990)")
    );
    let high = v_max(&table);
    // At the high level no velocity of the study's range exceeds: v_max is its top.
    assert!(
        high.iter()
            .all(|(v, s)| s == "none_exceed" && *v == 35.0 * 0.3048),
        "{high:?}"
    );
    assert!(own.iter().all(|(v, _)| *v <= 35.0 * 0.3048));
    for (args, says) in [
        (
            vec![grid.to_str().unwrap(), "--criterion", "beta"],
            "has no [crew] table",
        ),
        (
            vec![grid.to_str().unwrap(), "--limits", "low"],
            "--limits is the crew's DR limits of --criterion beta",
        ),
        (
            vec![
                grid.to_str().unwrap(),
                "--criterion",
                "beta",
                "--limits",
                "low",
            ],
            "has no [crew] table",
        ),
        (
            vec![
                crew.to_str().unwrap(),
                "--criterion",
                "beta",
                "--limits",
                "medium",
            ],
            "possible values: low, moderate, high",
        ),
        (
            vec![
                crew.to_str().unwrap(),
                "--criterion",
                "beta",
                "--limit-g",
                "5",
            ],
            "--limit-g is the limit of --criterion peak_g",
        ),
    ] {
        let mut a = vec!["envelope"];
        a.extend(args);
        a.extend(["--out", out, "--force"]);
        let o = splash(&a);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains(says), "{}", text(&o));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--reduce`: a random design's figure is one worst case (or percentile) per bin of the
/// plotted input, said on the console and in the table, whose rows stay one per combination;
/// a value it does not know is refused, naming the flag and what it allows.
#[test]
fn envelope_of_a_random_design_is_drawn_per_bin() {
    let dir = scratch("flags-reduce");
    let params = "pitch = { min = \"0 deg\", max = \"20 deg\" }\nweight = { min = \"15 lb\", max = \"60 lb\" }";
    let body = common::sphere_lhs("lhs", 1, "\"rigid-vk\"", Some(20.0), 100, params);
    let study = common::write_study(&dir, "lhs.toml", &body);
    let envelope = |extra: &[&str]| {
        let mut args = vec!["envelope", study.to_str().unwrap(), "--out"];
        args.push(dir.to_str().unwrap());
        args.extend_from_slice(extra);
        splash(&args)
    };
    let o = envelope(&[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // sqrt(100) = 10 bins of the first input other than velocity that varies.
    let said = "worst case of v_max in 10 bins of pitch_deg";
    assert!(
        text(&o).contains(&format!("figure shows {said}")),
        "{}",
        text(&o)
    );
    let table = dir.join("lhs/envelope.parquet");
    let meta = splash_output::read_metadata(&table).unwrap();
    assert!(
        meta.contains(&("splash.envelope.figure_reduce".into(), said.into())),
        "{meta:?}"
    );
    let ids = splash_output::read_columns(&table, &["combo_id"]).unwrap();
    assert_eq!(
        ids[0].as_f64().len(),
        100,
        "the table keeps every combination"
    );
    let png = png::Decoder::new(std::fs::File::open(dir.join("lhs/envelope.png")).unwrap());
    let info = png.read_info().unwrap().info().clone();
    assert_eq!((info.width, info.height), (1000, 700));

    let o = envelope(&["--reduce", "p05"]);
    assert!(
        text(&o).contains("figure shows 5th percentile of v_max in 10 bins of pitch_deg"),
        "{}",
        text(&o)
    );
    let o = envelope(&["--reduce", "median"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("--reduce") && text(&o).contains("give worst, or pNN"),
        "{}",
        text(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mph_is_a_speed() {
    let dir = scratch("flags-mph");
    let path = dir.join("mph.toml");
    std::fs::write(
        &path,
        "name = \"mph\"\nmodels = [\"rigid-vk\"]\n[body]\nshape = \"sphere\"\nradius = \"24 in\"\n\
         [design]\nkind = \"grid\"\n[parameters]\nvelocity = { levels = [\"10 mph\"] }\nweight = \"30 lb\"\n",
    )
    .unwrap();
    let study = splash_study::Study::from_path(&path).unwrap();
    assert!((study.point(0).velocity_m_s - 4.4704).abs() < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_and_run_say_what_a_study_will_cost() {
    let o = splash(&["check", &study()]);
    let said = text(&o);
    assert!(o.status.success(), "{said}");
    // 16 runs are one part, which becomes the table: no join, so no peak above the table.
    assert!(
        said.contains("estimate   16 runs, about ") && said.contains("(one part, no join; "),
        "{said}"
    );
    let dir = scratch("flags-estimate");
    let o = splash(&["run", &study(), "--out", dir.to_str().unwrap()]);
    assert!(text(&o).contains("estimate: 16 runs"), "{}", text(&o));
    // In parts of 4 runs the join doubles the table for a moment.
    let o = splash(&[
        "run",
        &study(),
        "--out",
        dir.to_str().unwrap(),
        "--part-runs",
        "4",
        "--force",
    ]);
    assert!(text(&o).contains("at the peak of the join"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Messages seen by users who made the mistakes: each names the file once and says what to
/// write instead.
#[test]
fn common_file_mistakes_get_plain_messages() {
    let dir = scratch("flags-mistakes");
    let bad = dir.join("latin1.toml");
    std::fs::write(&bad, b"name = \"caf\xe9\"\n").unwrap();
    let said = text(&splash(&["check", bad.to_str().unwrap()]));
    assert_eq!(said.matches("latin1.toml").count(), 1, "{said}");
    assert!(
        said.contains("line 1, column 12: byte 0xe9 is not UTF-8"),
        "{said}"
    );

    let seed = dir.join("seed.toml");
    std::fs::write(&seed, "name = \"s\"\nseed = 99999999999999999999999\n").unwrap();
    let said = text(&splash(&["check", seed.to_str().unwrap()]));
    assert!(
        said.contains("TOML integers are at most 9223372036854775807"),
        "{said}"
    );

    let study = dir.join("list.toml");
    std::fs::write(
        &study,
        "name = \"l\"\nmodels = [\"rigid-vk\"]\n[body]\nshape = \"sphere\"\nradius = \"24 in\"\n\
         [design]\nkind = \"list\"\nfile = \"l.csv\"\n[parameters]\nweight = \"30 lb\"\n",
    )
    .unwrap();
    std::fs::write(dir.join("l.csv"), "velocity [ft/s];weight [lb]\n5;30\n").unwrap();
    let said = text(&splash(&["check", study.to_str().unwrap()]));
    assert!(said.contains("seems to use ';'"), "{said}");
    // A spreadsheet's quoted export reads as written.
    std::fs::write(
        dir.join("l.csv"),
        "\"velocity [ft/s]\",\"weight [lb]\"\n\"5\",\"30\"\n",
    )
    .unwrap();
    let o = splash(&["check", study.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// An output directory that cannot be written is the same bad input (exit 2, before any
/// work) for every command that writes one.
#[test]
fn an_unwritable_out_is_exit_2_before_any_work_in_every_command() {
    let dir = scratch("flags-readonly");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    let out = file.to_str().unwrap();
    let grid = root().join("studies/capsule-pitch-grid.toml");
    let grid = grid.to_str().unwrap();
    for args in [
        vec!["run", grid, "--out", out],
        vec!["envelope", grid, "--out", out],
        vec!["scaling", grid, "--out", out, "--repeat", "1"],
    ] {
        let o = splash(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(
            text(&o).contains("is not a directory splash can write to"),
            "{}",
            text(&o)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `splash scaling` says when its figures are the machine's state (more threads than cores, a
/// speed-up below 1), and its table records the build, the cores and the load.
#[test]
fn scaling_names_the_machine_and_its_load() {
    let dir = scratch("flags-scaling");
    let o = splash(&[
        "scaling",
        &study(),
        "--threads",
        "1,512",
        "--repeat",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let said = text(&o);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("fewer than the thread counts measured"),
        "{said}"
    );
    let meta =
        splash_output::read_metadata(&dir.join("bingman-table-viii/scaling.parquet")).unwrap();
    for key in [
        "splash.study_hash",
        "splash.version",
        "splash.commit",
        "splash.scaling.cores",
        "splash.scaling.load_average",
    ] {
        assert!(meta.iter().any(|(k, _)| k == key), "{key} in {meta:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A design point outside a model's stated range is said by `check` before anything runs,
/// and its rows stay `ok` (the number is still the model's answer) with the reason as their
/// message.
#[test]
fn points_outside_a_models_stated_range_are_said_and_marked() {
    let dir = scratch("flags-validity");
    let path = dir.join("range.toml");
    std::fs::write(
        &path,
        "name = \"range\"\nmodels = [\"rigid-vk\", \"shell-2dof\"]\n[body]\nshape = \"sphere\"\n\
         radius = \"24 in\"\n[shell]\nyoungs_modulus = \"10.5e6 psi\"\n[design]\nkind = \"list\"\n\
         file = \"points.csv\"\n[parameters]\nweight = \"30 lb\"\ngauge = \"0.04 in\"\n",
    )
    .unwrap();
    // Point 0 inside both ranges; point 1 too fast for momentum theory (rigid-vk only runs
    // it fast); point 2 a shell 2 in thick on 24 in, R/h = 12.
    std::fs::write(
        dir.join("points.csv"),
        "velocity [ft/s],gauge [in]\n20,0.04\n300,0.04\n20,2\n",
    )
    .unwrap();
    let said = text(&splash(&["check", path.to_str().unwrap()]));
    assert!(
        said.contains("rigid-vk: 1 of 3 design points are outside its stated range"),
        "{said}"
    );
    assert!(said.contains("shell-2dof: 2 of 3 design points"), "{said}");
    let o = splash(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "outside the range is still ok: {}",
        text(&o)
    );
    let cols = splash_output::read_columns(
        &dir.join("range/runs.parquet"),
        &["point_id", "model", "status", "message"],
    )
    .unwrap();
    let (model, status, message) = (cols[1].as_text(), cols[2].as_text(), &cols[3]);
    let message = match message {
        splash_output::Column::Text(m) => m.clone(),
        c => panic!("{c:?}"),
    };
    assert!(status.iter().all(|s| s == "ok"));
    assert_eq!(message[0], None, "point 0 rigid-vk is inside");
    assert!(
        message[2]
            .as_deref()
            .unwrap()
            .contains("of the water's sound speed"),
        "{:?}",
        message[2]
    );
    assert_eq!(model[5], "shell-2dof");
    assert!(
        message[5].as_deref().unwrap().contains("R/h = 12.0"),
        "{:?}",
        message[5]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `splash models | head -1`: a closed stdout ends the process as it ends any Unix filter,
/// without a panic message. The read end is closed before splash prints (it starts in
/// milliseconds; closing takes microseconds), so its first line already meets a closed pipe.
#[test]
fn a_closed_stdout_ends_quietly() {
    use std::process::Stdio;
    let mut child = common::splash_cmd()
        .arg("models")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}
