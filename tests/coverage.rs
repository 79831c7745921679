//! A design that leaves a surrogate's training box is told so before anything runs, and its
//! summary shows the runs that fell outside beside the exceedance of the others.

mod common;
use common::{root, scratch, splash, text};

/// The golden study (whose surrogate, `fit.toml`, was trained on 5-25 ft/s) with velocity
/// running to 40 ft/s: a quarter of the points leave the box.
fn widened(dir: &std::path::Path) -> std::path::PathBuf {
    let golden = std::fs::read_to_string(root().join("tests/golden/golden.toml")).unwrap();
    let text = golden
        .replace(
            r#"velocity = { min = "5 ft/s", max = "25 ft/s" }"#,
            r#"velocity = { min = "5 ft/s", max = "40 ft/s" }"#,
        )
        .replace(
            r#"models = ["rigid-vk", "rigid-wagner", "shell-2dof", "shell-2dof-wet", "sph-surrogate", "ishigami", "sobol-g"]"#,
            r#"models = ["rigid-vk", "sph-surrogate"]"#,
        )
        .replace(r#"file = "fit.toml""#, &format!("file = {:?}", root().join("tests/golden/fit.toml")));
    assert!(text.contains("40 ft/s") && text.contains("\"sph-surrogate\"]"));
    let path = dir.join("golden.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn check_warns_when_the_design_leaves_the_surrogates_training_box() {
    let dir = scratch("coverage-check");
    let study = widened(&dir);
    let o = splash(&["check", study.to_str().unwrap()]);
    let said = text(&o);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("outside the training box of sph-surrogate's surrogate")
            && said.contains("velocity_m_s"),
        "{said}"
    );
    // The golden study itself stays inside: no such note.
    let inside = splash(&[
        "check",
        root().join("tests/golden/golden.toml").to_str().unwrap(),
    ]);
    assert!(!text(&inside).contains("training box"), "{}", text(&inside));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_summary_counts_each_status_beside_the_exceedance() {
    let dir = scratch("coverage-summary");
    let study = widened(&dir);
    let out = dir.join("out");
    let o = splash(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "some runs are invalid: {}",
        text(&o)
    );
    let summary = out.join("golden/summary.parquet");
    let cols =
        splash_output::read_columns(&summary, &["model", "output", "n", "n_ok", "n_invalid"])
            .unwrap();
    let model = cols[0].as_text();
    let output = cols[1].as_text();
    let [n, n_ok, n_invalid] = [2, 3, 4].map(|k| match &cols[k] {
        splash_output::Column::U64(v) => v.clone(),
        c => panic!("{c:?}"),
    });
    let row = (0..model.len())
        .find(|&i| model[i] == "sph-surrogate" && output[i] == "peak_g")
        .expect("a peak_g row of the surrogate");
    assert!(n_invalid[row] > 0, "runs outside the box are counted");
    assert_eq!(
        n_ok[row] + n_invalid[row],
        64,
        "every point is ok or invalid"
    );
    assert_eq!(n[row], n_ok[row], "the statistics are over the ok runs");
    let meta = splash_output::read_metadata(&summary).unwrap();
    let note = &meta
        .iter()
        .find(|(k, _)| k == "splash.summary.exceedance")
        .unwrap()
        .1;
    assert!(
        note.contains("n_invalid") && note.contains("not counted"),
        "{note}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
