//! A finished result is never overwritten, or left beside another study's, without a word:
//! a run over the result of another version of the study file is refused (exit 2, naming
//! both hashes) unless `--force`, which first deletes everything Splash wrote there; a run
//! over a complete result of the same study reports it again without computing.

mod common;
use common::{scratch, splash, text};

use std::path::Path;

const STUDY: &str = r#"
name = "twice"
models = ["rigid-vk"]
[body]
shape = "sphere"
radius = "24 in"
[design]
kind = "grid"
[parameters]
velocity = { levels = ["5 ft/s", "10 ft/s"] }
weight = "30 lb"
"#;

fn write(dir: &Path, text: &str) -> std::path::PathBuf {
    let path = dir.join("twice.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(study: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    common::run_quiet(study, out, extra)
}

#[test]
fn an_edited_study_is_refused_over_the_old_result_unless_forced() {
    let dir = scratch("overwrite-edit");
    let out = dir.join("results");
    let study = write(&dir, STUDY);
    let first = run(&study, &out, &[]);
    assert_eq!(first.status.code(), Some(0), "{}", text(&first));
    let result = out.join("twice");
    let runs = std::fs::read(result.join("runs.parquet")).unwrap();
    // An envelope of the first version beside it, as `splash envelope` leaves one.
    let env = splash(&[
        "envelope",
        study.to_str().unwrap(),
        "--limit-g",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(env.status.code(), Some(0), "{}", text(&env));
    assert!(result.join("envelope.parquet").exists());

    write(&dir, &STUDY.replace("10 ft/s", "12 ft/s"));
    let refused = run(&study, &out, &[]);
    let said = text(&refused);
    assert_eq!(refused.status.code(), Some(2), "{said}");
    assert!(
        said.contains("holds the results of another study file"),
        "{said}"
    );
    assert!(
        said.contains("study hash fnv1a64:") && said.contains("--force"),
        "{said}"
    );
    assert_eq!(
        std::fs::read(result.join("runs.parquet")).unwrap(),
        runs,
        "the old result is untouched"
    );

    std::fs::write(result.join("my-notes.txt"), "mine").unwrap();
    let forced = run(&study, &out, &["--force"]);
    assert_eq!(forced.status.code(), Some(0), "{}", text(&forced));
    assert!(
        !result.join("envelope.parquet").exists() && !result.join("envelope.png").exists(),
        "the old study's envelope is gone with it"
    );
    assert!(
        result.join("my-notes.txt").exists(),
        "files Splash did not write stay"
    );
    assert_ne!(std::fs::read(result.join("runs.parquet")).unwrap(), runs);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_same_study_again_reports_its_result_without_computing() {
    let dir = scratch("overwrite-same");
    let out = dir.join("results");
    let study = write(&dir, STUDY);
    assert_eq!(run(&study, &out, &[]).status.code(), Some(0));
    let runs = out.join("twice/runs.parquet");
    let before = std::fs::metadata(&runs).unwrap().modified().unwrap();
    let again = run(&study, &out, &[]);
    let said = text(&again);
    assert_eq!(again.status.code(), Some(0), "{said}");
    assert!(
        said.contains("already complete for this study file"),
        "{said}"
    );
    assert!(said.contains("2 ok"), "the report is printed again: {said}");
    assert_eq!(
        std::fs::metadata(&runs).unwrap().modified().unwrap(),
        before,
        "runs.parquet was not written again"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn force_cannot_be_combined_with_resume() {
    let dir = scratch("overwrite-flags");
    let study = write(&dir, STUDY);
    let o = run(&study, &dir, &["--force", "--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}
