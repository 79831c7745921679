//! End-to-end tests of `splash run --resume`: a run killed with SIGKILL at any moment — in
//! the middle of a part, just after a part was committed, while the parts are being joined
//! — continues where it stopped, keeps what it had committed, discards what it cannot trust,
//! and ends with exactly the data of a run that was never interrupted.
//!
//! The kills are placed by watching the parts directory (after k parts exist), not by
//! timers, so each kill lands in a known state whatever the machine's speed.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::{Child, Output, Stdio};
use std::sync::OnceLock;

/// 700,000 runs of a rigid sphere: six parts (five of 2^17 runs and one of 44,480), a few
/// seconds of a debug build.
static STUDY: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    sphere_lhs(
        "resume",
        5,
        "\"rigid-vk\"",
        Some(15.0),
        700000,
        "weight = { dist = \"normal\", mean = \"30 lb\", sd = \"2 lb\" }\npitch = { min = \"0 deg\", max = \"20 deg\" }",
    )
});
const RUNS: u64 = 700_000;
const PARTS: usize = 6;
/// A rigid model's runs make one part of up to 8 Mi runs, which becomes the table; the kills
/// below need several, so these runs are cut into parts of one row group each.
const PART_RUNS: [&str; 2] = ["--part-runs", "131072"];

/// The study file, written once for all tests (they run in parallel), and the digest of an
/// uninterrupted run of it.
fn study_and_digest() -> &'static (PathBuf, u64) {
    static ONCE: OnceLock<(PathBuf, u64)> = OnceLock::new();
    ONCE.get_or_init(|| {
        let dir = scratch("resume-reference");
        let study = write_study(&dir, "resume.toml", &STUDY);
        let out = run_quiet(&study, &dir, &[]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out));
        let runs = dir.join("resume/runs.parquet");
        assert_run_ids(&runs, RUNS);
        assert_eq!(row_groups(&runs).len(), PARTS);
        // The same run in six parts, joined, is the one part made the table.
        let parted = scratch("resume-reference-parts");
        let out = run_quiet(&study, &parted, &PART_RUNS);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out));
        let joined = parted.join("resume/runs.parquet");
        assert_eq!(digest(&joined), digest(&runs));
        assert_eq!(row_groups(&joined), row_groups(&runs));
        assert!(!dir.join("resume/.parts").exists() && !parted.join("resume/.parts").exists());
        (study, digest(&runs))
    })
}

fn start(study: &Path, out: &Path, resume: bool) -> Child {
    let mut cmd = splash_cmd();
    cmd.args([
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .arg("--quiet")
    .args(PART_RUNS)
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    if resume {
        cmd.arg("--resume");
    }
    cmd.spawn().expect("the splash binary starts")
}

/// Committed part files in `parts`.
fn parts_in(parts: &Path) -> usize {
    std::fs::read_dir(parts).map_or(0, |d| {
        d.filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.starts_with("part-") && n.ends_with(".parquet"))
            .count()
    })
}

fn partial_in(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|d| {
        d.filter_map(|e| e.ok()?.file_name().into_string().ok())
            .any(|n| n.ends_with(".partial"))
    })
}

/// Where to kill a run.
#[derive(Clone, Copy, Debug)]
enum KillAt {
    /// Once `k` parts are committed and the next one is being written.
    Parts(usize),
    /// While the parts are being joined into runs.parquet.
    Joining,
}

/// Polls until the run reaches `at`, then kills it with SIGKILL. Returns its output and
/// whether it was killed (false when it finished first: the join can be too quick to catch).
fn kill_at(mut child: Child, study_dir: &Path, at: KillAt) -> (Output, bool) {
    let parts = study_dir.join(".parts");
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            assert!(
                status.success(),
                "the run ended before {at:?}: {}",
                text(&out)
            );
            return (out, false);
        }
        let reached = match at {
            KillAt::Parts(k) => parts_in(&parts) >= k && partial_in(&parts),
            KillAt::Joining => partial_in(study_dir) && !partial_in(&parts),
        };
        if reached {
            child.kill().unwrap(); // SIGKILL
            let out = child.wait_with_output().unwrap();
            return (out, true);
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
}

/// The number in "kept N parts" of a resume's report, 0 when it kept none.
fn kept(out: &Output) -> usize {
    let t = text(out);
    t.split("resume: kept ")
        .nth(1)
        .and_then(|r| r.split(' ').next()?.parse().ok())
        .unwrap_or(0)
}

/// Six kills at six different points of one run, each followed by `--resume`: in the first
/// part, after 1, 2, 3 and 5 committed parts, and (when it can be caught) while the parts are
/// joined. Every resume keeps at least the parts seen committed, and the end is the
/// uninterrupted run's data, each run_id once.
#[test]
fn killed_at_six_points_the_resumed_run_equals_an_uninterrupted_one() {
    let (study, expected) = study_and_digest();
    let dir = scratch("resume-kills");
    let study_dir = dir.join("resume");
    let mut child = Some(start(study, &dir, false));
    let mut kills = 0;
    let mut finished = None;
    for at in [
        KillAt::Parts(0),
        KillAt::Parts(1),
        KillAt::Parts(2),
        KillAt::Parts(3),
        KillAt::Parts(5),
        KillAt::Joining,
    ] {
        let (out, killed) = kill_at(child.take().expect("a running session"), &study_dir, at);
        if !killed {
            finished = Some(out);
            break;
        }
        kills += 1;
        let committed = parts_in(&study_dir.join(".parts"));
        if let KillAt::Parts(k) = at {
            assert!(committed >= k, "{at:?}: {committed} parts on disk");
        }
        assert!(
            !study_dir.join("runs.parquet").exists(),
            "{at:?}: no runs.parquet before the run completes: {}",
            text(&out)
        );
        child = Some(start(study, &dir, true));
    }
    let out = match (finished, child) {
        (Some(out), _) => out,
        (None, Some(child)) => child.wait_with_output().unwrap(),
        (None, None) => unreachable!("a session is running unless one finished"),
    };
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    eprintln!("{kills} kills landed (the sixth, while joining, when it could be caught)");
    assert!(kills >= 5, "only {kills} kills landed");
    let runs = study_dir.join("runs.parquet");
    assert_run_ids(&runs, RUNS);
    assert_eq!(digest(&runs), *expected, "resumed data differ");
    assert_eq!(row_groups(&runs).len(), PARTS);
    assert!(!study_dir.join(".parts").exists(), "the parts are removed");
    assert!(!partial_in(&study_dir));
}

/// Each resume reports the parts it kept: at least as many as were committed when the
/// previous session was killed.
#[test]
fn a_resume_keeps_every_committed_part() {
    let (study, expected) = study_and_digest();
    let dir = scratch("resume-kept");
    let study_dir = dir.join("resume");
    let (_, killed) = kill_at(start(study, &dir, false), &study_dir, KillAt::Parts(2));
    assert!(killed);
    let committed = parts_in(&study_dir.join(".parts"));
    let (out, killed) = kill_at(start(study, &dir, true), &study_dir, KillAt::Parts(4));
    assert!(killed);
    assert!(
        kept(&out) >= committed && committed >= 2,
        "kept {} of {committed}: {}",
        kept(&out),
        text(&out)
    );
    let out = start(study, &dir, true).wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert!(kept(&out) >= 4, "{}", text(&out));
    assert_eq!(digest(&study_dir.join("runs.parquet")), *expected);
}

/// A truncated part, a part overwritten with garbage and a leftover temporary file are
/// discarded (and named), and their runs computed again.
#[test]
fn a_truncated_or_garbage_part_is_discarded_and_recomputed() {
    let (study, expected) = study_and_digest();
    let dir = scratch("resume-damaged");
    let study_dir = dir.join("resume");
    let parts = study_dir.join(".parts");
    let (_, killed) = kill_at(start(study, &dir, false), &study_dir, KillAt::Parts(3));
    assert!(killed);
    let p = |i: usize| parts.join(format!("part-{i:07}.parquet"));
    let bytes = std::fs::read(p(1)).unwrap();
    std::fs::write(p(1), &bytes[..bytes.len() - 100]).unwrap();
    std::fs::write(p(2), b"PAR1 this is not a parquet file PAR1").unwrap();
    std::fs::write(parts.join("part-0000005.parquet.partial"), &bytes[..1000]).unwrap();

    let out = start(study, &dir, true).wait_with_output().unwrap();
    let t = text(&out);
    assert_eq!(out.status.code(), Some(0), "{t}");
    for name in [
        "part-0000001.parquet:",
        "part-0000002.parquet:",
        "part-0000005.parquet.partial:",
    ] {
        assert!(t.contains("discarded") && t.contains(name), "{name}: {t}");
    }
    assert!(kept(&out) >= 1, "part 0 is kept: {t}");
    let runs = study_dir.join("runs.parquet");
    assert_run_ids(&runs, RUNS);
    assert_eq!(digest(&runs), *expected);
}

/// Without `--resume`, an interrupted run is neither reused nor deleted: the command stops
/// (exit 2) and says what to do, and the parts are still there for the `--resume` after it.
#[test]
fn without_resume_an_interrupted_run_is_an_error_and_left_alone() {
    let (study, expected) = study_and_digest();
    let dir = scratch("resume-refused");
    let study_dir = dir.join("resume");
    let (_, killed) = kill_at(start(study, &dir, false), &study_dir, KillAt::Parts(1));
    assert!(killed);
    let before = parts_in(&study_dir.join(".parts"));
    let out = run_quiet(study, &dir, &PART_RUNS);
    let t = text(&out);
    assert_eq!(out.status.code(), Some(2), "{t}");
    assert!(t.contains("--resume") && t.contains(".parts"), "{t}");
    assert_eq!(
        parts_in(&study_dir.join(".parts")),
        before,
        "parts untouched"
    );
    let out = run_quiet(study, &dir, &[&PART_RUNS[..], &["--resume"]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert_eq!(digest(&study_dir.join("runs.parquet")), *expected);

    // A resume of a run that completed has nothing to compute.
    let out = run_quiet(study, &dir, &[&PART_RUNS[..], &["--resume"]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert!(text(&out).contains("already complete"), "{}", text(&out));
    assert_eq!(digest(&study_dir.join("runs.parquet")), *expected);
}

/// A shard is resumed the same way: killed after its first part, `--resume` keeps that part,
/// and the merge of the resumed shard with the other one is the uninterrupted run's data.
#[test]
fn an_interrupted_shard_resumes_and_merges_into_the_uninterrupted_data() {
    let (study, expected) = study_and_digest();
    let dir = scratch("resume-shard");
    let study_dir = dir.join("resume");
    let parts = study_dir.join("shards/.parts-00001-of-00002");
    let mut cmd = splash_cmd();
    cmd.args([
        "run",
        study.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ])
    .args(["--quiet", "--shard", "1/2"])
    .args(PART_RUNS)
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let mut child = cmd.spawn().unwrap();
    while !(parts_in(&parts) >= 1 && partial_in(&parts)) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the shard ended before its second part"
        );
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let out = run_quiet(
        study,
        &dir,
        &[&PART_RUNS[..], &["--shard", "1/2", "--resume"]].concat(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert!(kept(&out) >= 1, "{}", text(&out));
    // Only the killed write's temporary file is discarded, never the committed part.
    assert!(
        !text(&out).contains("part-0000000.parquet:"),
        "{}",
        text(&out)
    );
    let out = run_quiet(study, &dir, &[&PART_RUNS[..], &["--shard", "2/2"]].concat());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let out = splash(&["merge", study_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert_eq!(digest(&study_dir.join("runs.parquet")), *expected);
}

/// Sends `signal` (`TERM`, `INT`) once `k` parts are committed; returns the run's output.
fn signal_at(mut child: Child, parts: &Path, k: usize, signal: &str) -> Output {
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            panic!("the run ended ({status}) before {k} parts: {}", text(&out));
        }
        if parts_in(parts) >= k {
            let pid = child.id().to_string();
            let sent = std::process::Command::new("kill")
                .args([&format!("-{signal}"), &pid])
                .status()
                .unwrap();
            assert!(sent.success());
            return child.wait_with_output().unwrap();
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
}

/// SIGTERM (what Slurm sends at the time limit) and SIGINT (Ctrl-C) stop a run after the
/// chunks in flight: it keeps every committed part, says how many runs it kept and what to
/// do, exits 143 or 130, and `--resume` ends with the data of an uninterrupted run.
#[test]
fn sigterm_and_sigint_keep_the_committed_parts_and_say_so() {
    let (study, expected) = study_and_digest();
    for (signal, code) in [("TERM", 143), ("INT", 130)] {
        let dir = scratch(&format!("resume-sig{signal}"));
        let parts = dir.join("resume/.parts");
        let out = signal_at(start(study, &dir, false), &parts, 2, signal);
        let said = text(&out);
        assert_eq!(out.status.code(), Some(code), "SIG{signal}: {said}");
        assert!(
            said.contains("interrupted: ")
                && said.contains(" of 700000 runs kept")
                && said.contains("rerun with --resume"),
            "{said}"
        );
        let kept_runs: u64 = said
            .split("interrupted: ")
            .nth(1)
            .and_then(|r| r.split(' ').next()?.parse().ok())
            .unwrap();
        assert!(
            kept_runs >= 2 * (1 << 17),
            "the two parts seen committed are kept: {said}"
        );
        assert!(!partial_in(&parts), "no half-written part is left behind");
        let resumed = start(study, &dir, true).wait_with_output().unwrap();
        assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed));
        assert_eq!(digest(&dir.join("resume/runs.parquet")), *expected);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
