//! `splash scaling STUDY.toml --threads 1,2,...`: how a study's whole `splash run` (runs,
//! runs.parquet, summary) speeds up with worker threads. Each thread count runs the study
//! `repeat` times into a scratch directory and keeps the fastest wall time (the least
//! disturbed by anything else on the machine); speed-up is against the smallest thread count
//! measured, efficiency is speed-up over the thread ratio. Beside each it measures the
//! machine's own ceiling: as many independent single-threaded `splash run` processes of the
//! study at once as there are threads (nothing shared but what the machine shares: cores'
//! caches, memory bandwidth, turbo), their wall time against one such process alone; a
//! threaded run cannot beat that, so its efficiency is also given as a fraction of it.
//! Writes `<out>/<name>/scaling.parquet` and `scaling.png`, and checks that every thread count
//! gave the same data (digest).

use anyhow::{Context, Result, ensure};
use splash_core::STUDY_HASH_KEY;
use splash_output::{Column, data_digest, write_table};
use splash_plot::{Line, lines};
use splash_study::Study;
use splash_sweep::{SCALING_FIGURE, SCALING_FILE};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::RunOptions;
use crate::sweep::run_whole;

/// One measured thread count.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// Worker threads.
    pub threads: usize,
    /// Fastest wall time of the repeats, s.
    pub wall_s: f64,
    /// Runs per second at that time.
    pub runs_per_s: f64,
    /// Wall time at the first thread count over this one.
    pub speedup: f64,
    /// Speed-up over (threads / first thread count).
    pub efficiency: f64,
    /// The machine's ceiling: one single-threaded run alone over `threads` of them at once
    /// (their fastest wall times).
    pub ceiling: f64,
    /// `efficiency` over `ceiling`.
    pub of_ceiling: f64,
}

/// The fastest of `repeat` wall times of `n` independent `splash run --threads 1` processes
/// of `study_file` started together, s.
fn processes_wall(study_file: &Path, n: usize, repeat: usize, scratch: &Path) -> Result<f64> {
    let exe = std::env::current_exe().context("finding the splash binary")?;
    let mut best = f64::INFINITY;
    for _ in 0..repeat {
        let _ = std::fs::remove_dir_all(scratch);
        let started = Instant::now();
        let children = (0..n)
            .map(|k| {
                Command::new(&exe)
                    .arg("run")
                    .arg(study_file)
                    .args(["--threads", "1", "--quiet", "--out"])
                    .arg(scratch.join(format!("process-{k}")))
                    .stdin(Stdio::null())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .with_context(|| format!("starting {}", exe.display()))
            })
            .collect::<Result<Vec<_>>>()?;
        for child in children {
            let out = child.wait_with_output().context("waiting for a run")?;
            // 1 is "some runs not ok", which is still a whole run.
            ensure!(
                matches!(out.status.code(), Some(0 | 1)),
                "a single-threaded run for the ceiling failed ({}): {}",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            );
        }
        best = best.min(started.elapsed().as_secs_f64());
    }
    let _ = std::fs::remove_dir_all(scratch);
    Ok(best)
}

/// Measure, write the table and the figure; returns the points and the two paths.
pub fn scaling(
    study: &Study,
    study_file: &Path,
    threads: &[usize],
    repeat: usize,
    out: &Path,
) -> Result<(Vec<Point>, PathBuf, PathBuf)> {
    ensure!(
        !threads.is_empty() && threads.iter().all(|&t| t >= 1),
        "--threads: a comma-separated list of thread counts >= 1, e.g. 1,2"
    );
    ensure!(repeat >= 1, "--repeat {repeat}: at least 1");
    let dir = out.join(study.name());
    let scratch = dir.join(".scaling");
    let mut points: Vec<Point> = Vec::new();
    let mut digest: Option<u64> = None;
    let alone = processes_wall(study_file, 1, repeat, &scratch)?;
    for &t in threads {
        let mut best = f64::INFINITY;
        let mut runs = 0;
        for _ in 0..repeat {
            let _ = std::fs::remove_dir_all(&scratch);
            let opts = RunOptions {
                threads: Some(t),
                resume: false,
                part_runs: None,
            };
            let report = run_whole(study, &scratch, &opts, true, crate::sweep::Progress::NONE)
                .with_context(|| format!("running {} on {t} threads", study.name()))?;
            best = best.min(report.seconds);
            runs = report.tally.runs;
            let d = data_digest(&report.runs, &["elapsed_s"]).context("reading back the runs")?;
            match digest {
                None => digest = Some(d),
                Some(first) => ensure!(
                    first == d,
                    "{} threads gave different data from {} (digest {d:016x} vs {first:016x})",
                    t,
                    threads[0]
                ),
            }
        }
        let base = points.first().map_or((t, best), |p| (p.threads, p.wall_s));
        let speedup = base.1 / best;
        let efficiency = speedup / (t as f64 / base.0 as f64);
        let ceiling = if t == 1 {
            1.0
        } else {
            alone / processes_wall(study_file, t, repeat, &scratch)?
        };
        points.push(Point {
            threads: t,
            wall_s: best,
            runs_per_s: runs as f64 / best,
            speedup,
            efficiency,
            ceiling,
            of_ceiling: efficiency / ceiling,
        });
    }
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let col = |f: fn(&Point) -> f64| Column::F64(points.iter().map(|p| Some(f(p))).collect());
    let table = write_table(
        &dir,
        SCALING_FILE,
        &[
            (
                "threads",
                Column::U64(points.iter().map(|p| p.threads as u64).collect()),
            ),
            ("wall_s", col(|p| p.wall_s)),
            ("runs_per_s", col(|p| p.runs_per_s)),
            ("speedup", col(|p| p.speedup)),
            ("efficiency", col(|p| p.efficiency)),
            ("ceiling", col(|p| p.ceiling)),
            ("of_ceiling", col(|p| p.of_ceiling)),
        ],
        &[
            ("splash.study_name".into(), study.name().into()),
            (STUDY_HASH_KEY.into(), study.hash()?),
            ("splash.version".into(), env!("CARGO_PKG_VERSION").into()),
            ("splash.commit".into(), env!("SPLASH_COMMIT").into()),
            (
                "splash.scaling.load_average".into(),
                std::fs::read_to_string("/proc/loadavg")
                    .map_or("unknown".to_owned(), |l| l.trim().to_owned()),
            ),
            (
                "splash.scaling.cores".into(),
                std::thread::available_parallelism()
                    .map_or(0, |n| n.get())
                    .to_string(),
            ),
            (
                "splash.scaling".into(),
                format!(
                    "fastest of {repeat} whole runs per thread count (runs, runs.parquet, summary); speed-up against {} thread(s); ceiling = the wall time of one single-threaded splash run process alone over that of as many such processes at once as threads; of_ceiling = efficiency / ceiling",
                    threads[0]
                ),
            ),
        ],
    )?;
    let figure = dir.join(SCALING_FIGURE);
    let x: Vec<f64> = points.iter().map(|p| p.threads as f64).collect();
    let first = points[0].threads as f64;
    lines(
        &figure,
        &format!("{}: speed-up of a whole run", study.name()),
        "worker threads",
        "speed-up (wall time ratio)",
        &[
            Line {
                label: "measured".into(),
                x: x.clone(),
                y: points.iter().map(|p| p.speedup).collect(),
                markers_only: false,
                colour: None,
                style: None,
            },
            Line {
                label: "ideal".into(),
                x: x.clone(),
                y: x.iter().map(|t| t / first).collect(),
                markers_only: false,
                colour: None,
                style: None,
            },
            Line {
                label: "machine's ceiling (independent processes)".into(),
                x: x.clone(),
                y: points
                    .iter()
                    .map(|p| p.threads as f64 / first * p.ceiling)
                    .collect(),
                markers_only: false,
                colour: None,
                style: None,
            },
        ],
    )
    .with_context(|| format!("drawing {}", figure.display()))?;
    Ok((points, table, figure))
}
