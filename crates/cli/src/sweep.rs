//! `splash run` over splash-sweep: the whole study into runs.parquet, or one shard
//! (`--shard K/N`) into `shards/shard-KKKKK-of-NNNNN.parquet`, either of them resumable
//! (`--resume`). The durable parts, the lock, the resume scan and the manifest are
//! splash-sweep's; here the study becomes its [`StudyTables`], the sweep's events become
//! messages and a progress bar, and the outcome an exit code.

use anyhow::{Context, Result};
use signal_hook::consts::{SIGINT, SIGTERM};
use splash_core::Case;
use splash_output::{RUNS_FILE, RunsLayout};
use splash_study::Study;
use splash_sweep::{
    Build, Event, PARTS_DIR, RunOptions, Shard, StudyTables, SweepError, TableTarget,
    check_same_study, clear, compute_shard, compute_table, summary_metadata,
};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

/// This build of Splash, as every part and manifest records it.
pub(crate) const BUILD: Build = Build {
    version: env!("CARGO_PKG_VERSION"),
    commit: env!("SPLASH_COMMIT"),
};

/// The exit code of a failed `splash run`: 2 when nothing was run because the command
/// conflicts with what is on disk (an interrupted run without `--resume`, a manifest of
/// another sweep, another process on the same parts, another study's result), 128 + the
/// signal's number when a signal stopped it, 1 otherwise.
pub fn exit_code_of(e: &anyhow::Error) -> i32 {
    match e.downcast_ref::<SweepError>() {
        Some(SweepError::Stopped { signal, .. }) => stopped_exit_code(*signal),
        Some(
            SweepError::Interrupted { .. }
            | SweepError::ManifestMismatch { .. }
            | SweepError::OtherStudy { .. }
            | SweepError::Locked { .. }
            | SweepError::OtherResult { .. },
        ) => crate::EXIT_BAD_INPUT,
        _ => crate::EXIT_RUNS_FAILED,
    }
}

/// The signal that asked the run to stop (SIGINT, or SIGTERM as Slurm sends at the time
/// limit), 0 until one comes. The handlers are installed on first use: the first signal lets
/// the chunks in flight finish and their complete parts be committed; a second one exits at
/// once (128 + its number), for a user who does not want to wait.
fn stop_flag() -> &'static AtomicUsize {
    static FLAG: OnceLock<Arc<AtomicUsize>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicUsize::new(0));
        let seen = Arc::new(AtomicBool::new(false));
        for sig in [SIGINT, SIGTERM] {
            // Not fatal: without handlers the signals keep their default (the parts already
            // committed survive a kill all the same).
            let _ = signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, seen.clone())
                .and_then(|_| signal_hook::flag::register(sig, seen.clone()))
                .and_then(|_| signal_hook::flag::register_usize(sig, flag.clone(), sig as usize));
        }
        flag
    })
}

/// The exit code of a run stopped by signal `signal`: 128 + its number (130 for SIGINT, 143
/// for SIGTERM), as a shell reports a process the signal killed.
pub fn stopped_exit_code(signal: usize) -> i32 {
    128 + signal as i32
}

/// The study as its sweep sees it: provenance, hash, built models, runs layout, points.
pub(crate) fn tables(study: &Study) -> Result<StudyTables<'_, impl Fn(u64) -> Case + Sync + '_>> {
    Ok(StudyTables {
        provenance: study.provenance(),
        hash: study.hash().context("hashing the study")?,
        models: crate::models_of(study),
        layout: RunsLayout {
            study: study.name().to_string(),
            models: study.models().to_vec(),
        },
        point: move |i| study.point(i),
        build: BUILD,
        stop: Some(stop_flag()),
    })
}

/// How progress is shown on stderr: a bar when it is a terminal, otherwise (a batch job's
/// log) a plain line every `every`; nothing when `show` is false (`--quiet`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Whether to show any.
    pub show: bool,
    /// The interval of the plain lines.
    pub every: std::time::Duration,
}

impl Progress {
    /// No progress at all.
    pub const NONE: Progress = Progress {
        show: false,
        every: std::time::Duration::from_secs(30),
    };
}

/// Plain progress lines for a log: done/total, the rate of this process's runs, the ETA.
struct LogLines {
    total: u64,
    kept: u64,
    started: Instant,
    last: Instant,
    every: std::time::Duration,
}

impl LogLines {
    fn line(&mut self, done: u64) {
        let now = Instant::now();
        if now.duration_since(self.last) < self.every || done >= self.total {
            return;
        }
        self.last = now;
        let secs = now.duration_since(self.started).as_secs_f64();
        let rate = (done - self.kept) as f64 / secs.max(1e-9);
        let eta = if rate > 0.0 {
            format!("{:.0} s", (self.total - done) as f64 / rate)
        } else {
            "unknown".to_owned()
        };
        eprintln!(
            "progress: {done}/{} runs ({:.1} %), {rate:.0} runs/s, ETA {eta}",
            self.total,
            100.0 * done as f64 / self.total.max(1) as f64
        );
    }
}

/// What the sweep says as it goes, on stderr, and its progress (see [`Progress`]).
/// `asked_resume`: whether the user passed `--resume` (or the run found its study's result
/// complete and only reports it).
fn reporter(progress: Progress, asked_resume: bool) -> impl FnMut(Event<'_>) + Send {
    let mut bar = None;
    let mut log: Option<LogLines> = None;
    move |event| match event {
        Event::Complete { table } if asked_resume => {
            eprintln!("resume: {} is already complete", table.display())
        }
        Event::Complete { table } => eprintln!(
            "{} is already complete for this study file; its report follows (--force \
             computes it again)",
            table.display()
        ),
        Event::Recompute { table, problem } => eprintln!(
            "resume: {} will be computed again: it {problem}",
            table.display()
        ),
        Event::Discarded { path, why } => {
            eprintln!("resume: discarded {}: it {why}", path.display())
        }
        Event::Kept { parts, runs, todo } => eprintln!(
            "resume: kept {parts} parts ({runs} runs) of an interrupted run; computing {todo} parts"
        ),
        Event::Started { runs, done } => {
            if progress.show && !std::io::stderr().is_terminal() {
                let now = Instant::now();
                log = Some(LogLines {
                    total: runs,
                    kept: done,
                    started: now,
                    last: now,
                    every: progress.every,
                });
            }
            let b = crate::progress_bar(runs, !progress.show);
            b.set_position(done);
            bar = Some(b);
        }
        Event::Progress { done } => {
            if let Some(b) = &bar {
                b.set_position(done)
            }
            if let Some(l) = &mut log {
                l.line(done)
            }
        }
        Event::Computed => {
            if let Some(b) = bar.take() {
                b.finish_and_clear()
            }
        }
    }
}

/// `splash run STUDY [--resume] [--force]`: the whole study into
/// `<out>/<name>/runs.parquet`, then the summary and the figure. Over the results of another
/// study file it refuses unless `force`, which deletes them first; over a complete result of
/// the same study it reports that result instead of computing it again (unless `force`).
pub fn run_whole(
    study: &Study,
    out: &Path,
    opts: &RunOptions,
    force: bool,
    progress: Progress,
) -> Result<crate::RunReport> {
    let started = Instant::now();
    let t = tables(study)?;
    let dir = out.join(study.name());
    let asked_resume = opts.resume;
    let mut opts = *opts;
    if force {
        let removed = clear(&dir)?;
        if !removed.is_empty() {
            eprintln!(
                "--force: deleted {} files and directories of an earlier result in {}",
                removed.len(),
                dir.display()
            );
        }
    } else {
        check_same_study(&dir, &t.hash)?;
        // The same study's complete result, with no interrupted run beside it, is only
        // reported: resuming finds it complete and computes nothing.
        let parts = dir.join(PARTS_DIR);
        let no_parts = std::fs::read_dir(&parts).map_or(true, |mut d| d.next().is_none());
        if dir.join(RUNS_FILE).exists() && no_parts {
            opts.resume = true;
        }
    }
    let target = TableTarget::whole(&dir, t.total_runs());
    let done = compute_table(&t, &target, &opts, &mut reporter(progress, asked_resume))?;
    // The tables after the runs take as many cores as the runs did.
    let (summary, figure, sobol) = pool(opts.threads)?.install(|| {
        crate::summarize(
            study,
            &done.table,
            done.tally.runs,
            summary_metadata(&done.metadata),
        )
    })?;
    Ok(crate::RunReport {
        tally: done.tally,
        computed: done.tally.runs - done.kept,
        seconds: started.elapsed().as_secs_f64(),
        threads: done.threads,
        runs: done.table,
        summary,
        figure,
        sobol,
    })
}

/// A pool of `threads` workers (default: one per core).
fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .context("starting the worker threads")
}

/// `splash run STUDY --shard K/N [--resume]`: the shard's runs into
/// `<out>/<name>/shards/shard-KKKKK-of-NNNNN.parquet`, after writing or checking the sweep's
/// manifest. Returns the exit code.
pub fn run_shard(
    study: &Study,
    study_path: &Path,
    out: &Path,
    shard: Shard,
    opts: &RunOptions,
    progress: Progress,
) -> Result<i32> {
    let started = Instant::now();
    let t = tables(study)?;
    let study_dir = std::fs::canonicalize(study_path)
        .with_context(|| format!("resolving {}", study_path.display()))?
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let dir = out.join(study.name());
    let done = compute_shard(
        &t,
        &dir,
        study_dir,
        shard,
        opts,
        &mut reporter(progress, opts.resume),
    )?;
    let secs = started.elapsed().as_secs_f64();
    let points = shard.points(study.n_points());
    println!(
        "study {} shard {shard}: {} runs (points {}..{}) in {secs:.2} s on {}",
        study.name(),
        done.tally.runs,
        points.start,
        points.end,
        crate::threads_phrase(done.threads)
    );
    crate::print_status(&done.tally);
    if done.kept > 0 {
        println!("  kept       {} runs from an interrupted run", done.kept);
    }
    println!("  shard      {}", done.table.display());
    println!(
        "  then       splash merge {} (once all {} shards are done)",
        dir.display(),
        shard.count
    );
    Ok(if done.tally.not_ok() > 0 {
        crate::EXIT_RUNS_FAILED
    } else {
        crate::EXIT_OK
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(text: &str) -> Study {
        Study::from_toml_str(text, Path::new(".")).unwrap()
    }

    const S: &str = r#"
name = "h"
models = ["rigid-vk"]
[body]
shape = "sphere"
radius = "24 in"
[design]
kind = "grid"
[parameters]
velocity = { levels = ["5 ft/s", "6 ft/s"] }
weight = "30 lb"
"#;

    /// The hash sees every byte of the study file (a comment too: the file is what is
    /// recorded) and nothing else.
    #[test]
    fn the_study_hash_follows_the_file() {
        let study_hash = |s: &Study| s.hash().unwrap();
        let h = study_hash(&study(S));
        assert!(h.starts_with("fnv1a64:") && h.len() == 8 + 16, "{h}");
        assert_eq!(h, study_hash(&study(S)));
        assert_ne!(h, study_hash(&study(&format!("{S}# note\n"))));
        assert_ne!(h, study_hash(&study(&S.replace("6 ft/s", "7 ft/s"))));
    }
}
