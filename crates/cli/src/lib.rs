//! The `splash` command line: parses arguments, turns library errors into messages and exit
//! codes (0 success, 1 some runs not ok or the run could not finish, 2 bad input), and draws
//! progress. This is the only crate that uses `anyhow`.

use anyhow::{Context, Result};
use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use splash_core::Model;
use splash_core::{Status, Tally};
use splash_output::{Bootstrap, SOBOL_FILE, SummaryOptions, write_sobol, write_summary};
use splash_study::Study;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

mod args;
mod catalog;
mod envelope;
mod headline;
mod history;
mod merge;
mod plot;
mod preflight;
mod scaling;
mod surrogate;
mod sweep;
mod until;
mod validate;

pub use splash_sweep::RunOptions;

use args::{Cli, Command, RunArgs, SurrogateCommand};

/// Exit code: every run ok.
pub const EXIT_OK: i32 = 0;
/// Exit code: some runs were not ok, or the batch could not finish.
pub const EXIT_RUNS_FAILED: i32 = 1;
/// Exit code: the study file or the command line is bad; nothing was run or written.
pub const EXIT_BAD_INPUT: i32 = 2;

/// Entry point of the binary: returns the process exit code.
pub fn main() -> i32 {
    // Rust ignores SIGPIPE, so printing to a closed pipe (`splash models | head`) panicked;
    // the default ends the process quietly, after every table it wrote is complete.
    sigpipe::reset();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // `--help` and `--version` come here too, on stdout, and are not errors.
            let code = if e.use_stderr() {
                EXIT_BAD_INPUT
            } else {
                EXIT_OK
            };
            let _ = e.print();
            return code;
        }
    };
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_BAD_INPUT
        }
    }
}

/// Runs one subcommand. An `Err` is bad input (exit 2, nothing run); a command that got as far
/// as running reports its own failures and returns their exit code.
fn dispatch(command: Command) -> Result<i32> {
    match command {
        Command::Validate { models, out } => {
            let (lines, _) = crate::validate::validate(Some(&models), &out)?;
            lines.iter().for_each(|l| println!("{l}"));
            Ok(EXIT_OK)
        }
        Command::Models => {
            catalog::models().iter().for_each(|l| println!("{l}"));
            Ok(EXIT_OK)
        }
        Command::Units => {
            catalog::units().iter().for_each(|l| println!("{l}"));
            Ok(EXIT_OK)
        }
        Command::Check { study } => {
            check(&load(&study)?);
            Ok(EXIT_OK)
        }
        Command::Run(args) => run_command(args),
        Command::Merge { dir, json } => Ok(reported(crate::merge::merge(&dir, json))),
        Command::Envelope {
            study,
            limit_g,
            criterion,
            limits,
            out,
            threads,
            force,
            reduce,
        } => envelope_command(
            &study,
            (criterion, limit_g, limits),
            &out,
            threads,
            force,
            reduce,
        ),
        Command::History {
            study,
            point,
            model,
            samples,
            out,
            png,
        } => {
            let s = load(&study)?;
            for path in crate::history::history(&s, point, model.as_deref(), samples, &out, png)? {
                println!("wrote {}", path.display());
            }
            Ok(EXIT_OK)
        }
        Command::Surrogate {
            action:
                SurrogateCommand::Fit {
                    runs,
                    model,
                    base,
                    study,
                    out,
                },
        } => {
            let lines = crate::surrogate::fit_file(&runs, &model, &base, study.as_deref(), &out)?;
            for l in lines {
                println!("{l}");
            }
            println!("wrote {}", out.display());
            Ok(EXIT_OK)
        }
        Command::Scaling {
            study,
            threads,
            repeat,
            out,
        } => scaling_command(&study, &threads, repeat, &out),
        Command::Plot {
            table,
            x,
            y,
            color,
            out,
        } => {
            crate::plot::scatter(&table, &x, &y, color.as_deref(), &out)?;
            println!("wrote {}", out.display());
            Ok(EXIT_OK)
        }
    }
}

/// The exit code of a command that ran: its own, or, when it could not finish, the error
/// printed and [`EXIT_RUNS_FAILED`].
fn reported(outcome: Result<i32>) -> i32 {
    outcome.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        EXIT_RUNS_FAILED
    })
}

/// `splash run`: checks the study and the shard against it, grows the design first under
/// `--until-ci`, then runs the whole study or one shard.
fn run_command(args: RunArgs) -> Result<i32> {
    let opts = RunOptions {
        threads: threads_checked(args.threads)?,
        resume: args.resume,
        part_runs: args.part_runs,
    };
    anyhow::ensure!(
        args.progress_every.is_finite() && args.progress_every > 0.0,
        "--progress-every {}: a number of seconds > 0, e.g. 30",
        args.progress_every
    );
    let progress = sweep::Progress {
        show: !args.quiet,
        every: std::time::Duration::from_secs_f64(args.progress_every),
    };
    let mut unconverged = false;
    let mut study = load(&args.study)?;
    for note in study.notes() {
        eprintln!("note: {note}");
    }
    if let Some(k) = args.shard {
        anyhow::ensure!(
            k.count <= study.n_points(),
            "--shard {k}: the study has {} design points, so N may be at most {} \
             (the form is K/N with 1 <= K <= N)",
            study.n_points(),
            study.n_points()
        );
    }
    if let Some(h) = args.until_ci {
        anyhow::ensure!(
            args.shard.is_none(),
            "--until-ci decides the study's size, so it cannot run one --shard of it"
        );
        let criterion = args.criterion.output();
        let (g, stop) = grown(&study, (h, criterion), args.max_points, opts.threads)?;
        study = g;
        unconverged = stop == until::Stop::Budget;
    }
    writable(&args.out.join(study.name()))?;
    let threads = opts
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let estimate = preflight::Preflight::of(&study, &args.out, threads, args.part_runs);
    if !args.quiet {
        eprintln!("estimate: {}", estimate.line());
    }
    anyhow::ensure!(
        !estimate.too_big() || args.force,
        "the study's runs need about {} at the peak of the join and {} has {} free: free \
         some space, choose another --out, or pass --force to run anyway",
        preflight::size(estimate.peak_bytes),
        args.out.display(),
        preflight::size(estimate.free.unwrap_or(0))
    );
    let outcome = match args.shard {
        Some(k) => sweep::run_shard(&study, &args.study, &args.out, k, &opts, progress),
        None => run(&study, &args, &opts, progress),
    };
    let code = outcome.unwrap_or_else(|e| {
        // A stop is what the user asked for, not an error: its line says what was kept.
        match e.downcast_ref::<splash_sweep::SweepError>() {
            Some(stopped @ splash_sweep::SweepError::Stopped { .. }) => eprintln!("{stopped}"),
            _ => eprintln!("error: {e:#}"),
        }
        sweep::exit_code_of(&e)
    });
    if unconverged {
        // The runs are fine; the answer is not as precise as asked.
        eprintln!(
            "until-ci: not converged: the point budget (--max-points {}) ran out before every \
             interval was within ±{}; raise --max-points",
            args.max_points,
            args.until_ci.unwrap_or_default()
        );
        return Ok(code.max(EXIT_RUNS_FAILED));
    }
    Ok(code)
}

/// The study grown (`--until-ci H`) until every model's exceedance interval is within ±H,
/// and why the growth stopped.
fn grown(
    study: &Study,
    (half_width, criterion): (f64, splash_core::Output),
    max_points: u64,
    threads: Option<usize>,
) -> Result<(Study, until::Stop)> {
    let target = until::UntilCi {
        half_width,
        max_points,
        criterion,
    };
    println!(
        "study {}: growing until the exceedance interval is ±{half_width}",
        study.name()
    );
    let g = until::grow(study, target, threads, &mut |l| println!("{l}"))?;
    for l in until::describe(&g) {
        println!("{l}");
    }
    Ok((g.study, g.stop))
}

/// `splash envelope`: checks the limit, the study's velocity range and the result directory
/// (writable, and holding no other study's results unless `force`), then computes.
fn envelope_command(
    study: &Path,
    (criterion, limit_g, limits): (args::Criterion, Option<f64>, Option<args::Level>),
    out: &Path,
    threads: Option<usize>,
    force: bool,
    reduce: Option<crate::envelope::Reduce>,
) -> Result<i32> {
    threads_checked(threads)?;
    let mut s = load(study)?;
    if let Some(level) = limits {
        anyhow::ensure!(
            criterion == args::Criterion::Beta,
            "--limits is the crew's DR limits of --criterion beta; add --criterion beta"
        );
        s = s
            .with_crew_limits(splash_models::crew::CrewLimits::Level(level.risk_level()))
            .with_context(|| {
                format!(
                    "--limits: {} has no [crew] table, so its models compute no crew response",
                    study.display()
                )
            })?;
    }
    let held = match criterion {
        args::Criterion::PeakG => {
            let limit_g = match limit_g.or(s.g_limit()) {
                Some(g) => g,
                None => anyhow::bail!(
                    "the study sets no g_limit: give the limit with --limit-g G (in g, e.g. 15)"
                ),
            };
            anyhow::ensure!(
                limit_g.is_finite() && limit_g > 0.0,
                "--limit-g {limit_g}: the limit must be a positive number of g"
            );
            (criterion.output(), limit_g)
        }
        args::Criterion::Beta => {
            anyhow::ensure!(
                limit_g.is_none(),
                "--limit-g is the limit of --criterion peak_g; beta's limit is 1, set by the \
                 study's [crew] limits"
            );
            anyhow::ensure!(
                s.crew_limits().is_some(),
                "--criterion beta: {} has no [crew] table, so its models compute no crew \
                 response; add [crew] (limits = \"low\" by default)",
                study.display()
            );
            (criterion.output(), splash_core::BETA_LIMIT)
        }
    };
    let range = s
        .velocity_range()
        .with_context(|| format!("{}", study.display()))?;
    let dir = out.join(s.name());
    writable(&dir)?;
    if force {
        splash_sweep::clear(&dir)?;
    } else {
        splash_sweep::check_same_study(&dir, &s.hash()?)?;
    }
    Ok(reported(crate::envelope::run(
        &s, range, held, out, threads, reduce,
    )))
}

/// `--threads`: at least one (left out, one per core); more than the machine's cores is
/// allowed (a shared node may report fewer) but said, since the runs then compete for them.
fn threads_checked(threads: Option<usize>) -> Result<Option<usize>> {
    if let Some(t) = threads {
        anyhow::ensure!(
            t >= 1,
            "--threads {t}: give at least 1 (leave it out for one per core)"
        );
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        if t > cores {
            eprintln!(
                "warning: --threads {t} is more than this machine's {cores} cores: the runs \
                 will take turns on them, slower than on {cores} threads"
            );
        }
    }
    Ok(threads)
}

/// Fails, before any work, unless `dir` can be created and written to.
fn writable(dir: &Path) -> Result<()> {
    // One probe per process: shards of a job array start in the same directory at once, and
    // one's removing a shared probe made another's removal fail.
    let probe = dir.join(format!(".splash-write-probe-{}", std::process::id()));
    std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .with_context(|| format!("{} is not a directory splash can write to", dir.display()))
}

/// `splash scaling`: measures, then prints the table of figures.
fn scaling_command(study: &Path, threads: &[usize], repeat: usize, out: &Path) -> Result<i32> {
    let s = load(study)?;
    writable(&out.join(s.name()))?;
    let (points, table, figure) = crate::scaling::scaling(&s, study, threads, repeat, out)?;
    println!("threads  wall (s)  runs/s      speed-up  efficiency  machine's ceiling  of it");
    for p in &points {
        println!(
            "{:>7}  {:>8.3}  {:>10.0}  {:>8.3}  {:>9.1} %  {:>15.1} %  {:>5.1} %",
            p.threads,
            p.wall_s,
            p.runs_per_s,
            p.speedup,
            100.0 * p.efficiency,
            100.0 * p.ceiling,
            100.0 * p.of_ceiling
        );
    }
    println!(
        "(the machine's ceiling: one single-threaded `splash run` process alone against as many \
         at once as threads)"
    );
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let slower = points.iter().skip(1).any(|p| p.speedup < 1.0);
    let beyond = points.iter().any(|p| p.threads > cores);
    if slower || beyond {
        // A speed-up below 1 is the machine's state, not a property of Splash: say what it was.
        let load = std::fs::read_to_string("/proc/loadavg")
            .ok()
            .and_then(|l| l.split_whitespace().next().map(str::to_owned))
            .unwrap_or_else(|| "unknown".to_owned());
        println!(
            "note: this machine has {cores} cores{}; its load average was {load} at the end. \
             More threads than free cores share them and run slower: measure on an idle \
             machine, with at most {cores} threads.",
            if beyond {
                ", fewer than the thread counts measured"
            } else {
                ""
            }
        );
    }
    println!("wrote {} and {}", table.display(), figure.display());
    Ok(EXIT_OK)
}

fn load(path: &Path) -> Result<Study> {
    Study::from_path(path).map_err(|e| {
        if e.names_the_file() {
            anyhow::Error::new(e)
        } else {
            anyhow::Error::new(e).context(path.display().to_string())
        }
    })
}

/// The study's models, built with its settings, as the runner takes them.
fn models_of(study: &Study) -> Vec<&dyn Model> {
    study.built_models().iter().map(|m| &**m).collect()
}

fn check(study: &Study) {
    let n = study.n_points();
    let m = study.models().len() as u64;
    println!("study {}: valid", study.name());
    println!("  design     {} with {n} points", study.design_kind());
    println!("  models     {}", study.models().join(", "));
    let varied: Vec<_> = study.varied().iter().map(|p| p.column()).collect();
    if !varied.is_empty() {
        println!("  varied     {}", varied.join(", "));
    }
    println!("  runs       {}", n.saturating_mul(m));
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let estimate = preflight::Preflight::of(study, Path::new("results"), threads, None);
    println!(
        "  estimate   {} (on {threads} threads, into results/)",
        estimate.line()
    );
    // Models that share a window are listed together.
    let mut windows: Vec<(Vec<&str>, String)> = Vec::new();
    for (model, window) in study.windows() {
        match windows.iter_mut().find(|(_, w)| *w == window) {
            Some((models, _)) => models.push(model),
            None => windows.push((vec![model], window)),
        }
    }
    for (models, window) in windows {
        println!("  window     {}: {window}", models.join(", "));
    }
    if let Some(layout) = study.saltelli() {
        println!(
            "  saltelli   {} base samples over {} (A, B and one AB block each: {} points)",
            layout.base,
            layout.columns.join(", "),
            n
        );
    }
    for note in study.notes() {
        println!("  note       {note}");
    }
}

fn run(study: &Study, args: &RunArgs, opts: &RunOptions, progress: sweep::Progress) -> Result<i32> {
    let report = sweep::run_whole(study, &args.out, opts, args.force, progress)?;
    if args.json {
        report.print_json(study)?;
    } else {
        report.print(study);
    }
    Ok(if report.tally.not_ok() > 0 {
        EXIT_RUNS_FAILED
    } else {
        EXIT_OK
    })
}

/// What a finished `splash run` did.
#[derive(Debug)]
pub struct RunReport {
    /// Counts per status.
    pub tally: Tally,
    /// Runs computed by this process (not kept from an interrupted run or a complete result).
    pub computed: u64,
    /// Wall time, s.
    pub seconds: f64,
    /// Worker threads used.
    pub threads: usize,
    /// The runs table.
    pub runs: PathBuf,
    /// The summary table.
    pub summary: PathBuf,
    /// The histogram of peak_g (`None` when no run gave one).
    pub figure: Option<PathBuf>,
    /// The Sobol indices (`None` unless the design is saltelli).
    pub sobol: Option<PathBuf>,
}

/// Run a study end to end (design, runs, runs.parquet, summary.parquet) under `out/<name>/`,
/// on `threads` workers (default: one per core). `progress` draws a bar when stderr is a
/// terminal. Shared by `splash run` and the end-to-end benchmark. It always computes:
/// whatever Splash wrote under `out/<name>/` before is deleted first (`splash run --force`).
pub fn run_study(
    study: &Study,
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<RunReport> {
    let opts = RunOptions {
        threads,
        resume: false,
        part_runs: None,
    };
    let progress = sweep::Progress {
        show: progress,
        ..sweep::Progress::NONE
    };
    sweep::run_whole(study, out, &opts, true, progress)
}

/// summary.parquet and peak_g.png next to a finished runs.parquet: what `splash run` and
/// `splash merge` both do once the runs are in one table (of `n_runs` rows). On the current
/// rayon pool.
fn summarize(
    study: &Study,
    runs: &Path,
    n_runs: u64,
    metadata: Vec<(String, String)>,
) -> Result<(PathBuf, Option<PathBuf>, Option<PathBuf>)> {
    // The figure reads runs.parquet on its own while the summary reduces it, on the current
    // pool, when two columns of values fit in memory at once (each holds one, 8 bytes a run);
    // one after the other above that.
    let summary = || {
        write_summary(
            runs,
            &SummaryOptions {
                g_limit: study.g_limit(),
            },
            metadata.clone(),
        )
    };
    let figure = || crate::plot::peak_histogram(study, runs);
    let (figure, summary) = if n_runs <= splash_output::PARALLEL_SUMMARY_MAX_RUNS as u64 {
        rayon::join(figure, summary)
    } else {
        let s = summary();
        (figure(), s)
    };
    let summary = summary.context("writing summary.parquet")?;
    let figure = figure.context("drawing peak_g.png")?;
    // A Saltelli design's runs also give Sobol indices, with bootstrap intervals drawn from
    // the study's seed (so they are as reproducible as the runs).
    let sobol = match study.saltelli() {
        Some(layout) => {
            let dir = runs.parent().unwrap_or(Path::new("."));
            let out = write_sobol(
                runs,
                &layout,
                &dir.join(SOBOL_FILE),
                &Bootstrap {
                    seed: study.seed(),
                    ..Bootstrap::default()
                },
                metadata,
            )
            .context("writing sobol.parquet")?;
            Some(out)
        }
        None => None,
    };
    Ok((summary, figure, sobol))
}

fn progress_bar(total: u64, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{wide_bar}] {human_pos}/{human_len} runs, {rate}, ETA {eta}",
        )
        .expect("static template")
        .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{:.0} runs/s", s.per_sec());
        })
        .progress_chars("=> "),
    );
    bar
}

/// "1 thread", "2 threads".
pub(crate) fn threads_phrase(n: usize) -> String {
    if n == 1 {
        "1 thread".to_string()
    } else {
        format!("{n} threads")
    }
}

/// The `status` line of a report: the count of each status that occurs.
fn print_status(tally: &Tally) {
    let counts: Vec<String> = Status::ALL
        .iter()
        .zip(tally.by_status)
        .filter(|(_, n)| *n > 0)
        .map(|(s, n)| format!("{n} {}", s.as_str()))
        .collect();
    println!("  status     {}", counts.join(", "));
}

impl RunReport {
    /// The lines naming the files written.
    fn print_files(&self) {
        println!("  runs       {}", self.runs.display());
        println!("  summary    {}", self.summary.display());
        if let Some(f) = &self.figure {
            println!("  figure     {}", f.display());
        }
        if let Some(f) = &self.sobol {
            println!("  sobol      {}", f.display());
        }
    }

    fn print(&self, study: &Study) {
        let (tally, secs) = (&self.tally, self.seconds);
        let rate = if self.computed == 0 {
            "nothing computed: the result was complete".to_owned()
        } else if (self.computed as f64) < secs {
            format!(
                "{} computed, {:.2} s per run",
                self.computed,
                secs / self.computed as f64
            )
        } else {
            format!(
                "{} computed, {:.0} runs/s",
                self.computed,
                self.computed as f64 / secs.max(1e-9)
            )
        };
        println!(
            "study {}: {} runs in {secs:.2} s on {} ({rate})",
            study.name(),
            tally.runs,
            threads_phrase(self.threads),
        );
        print_status(tally);
        self.print_files();
        if tally.not_ok() > 0 {
            println!(
                "  {} runs are not ok: their status and message are in runs.parquet",
                tally.not_ok()
            );
        }
        self.print_headline(study);
    }

    /// The headline table, read back from the summary (a summary that cannot be read is
    /// said, not fatal: the tables are written).
    fn print_headline(&self, study: &Study) {
        match headline::Headline::read(
            &self.summary,
            &self.runs,
            study.models(),
            self.sobol.as_deref(),
        ) {
            Ok(h) => h.lines().iter().for_each(|l| println!("{l}")),
            Err(e) => eprintln!("warning: no headline: {e:#}"),
        }
    }

    /// The report as one JSON object (`--json`).
    fn print_json(&self, study: &Study) -> Result<()> {
        let h = headline::Headline::read(
            &self.summary,
            &self.runs,
            study.models(),
            self.sobol.as_deref(),
        )?;
        let status: serde_json::Map<String, serde_json::Value> = Status::ALL
            .iter()
            .zip(self.tally.by_status)
            .map(|(s, n)| (s.as_str().to_owned(), n.into()))
            .collect();
        let mut v = serde_json::json!({
            "study": study.name(),
            "runs": self.tally.runs,
            "computed": self.computed,
            "seconds": self.seconds,
            "threads": self.threads,
            "status": status,
            "files": {
                "runs": self.runs,
                "summary": self.summary,
                "figure": self.figure,
                "sobol": self.sobol,
            },
        });
        if let (Some(obj), serde_json::Value::Object(more)) = (v.as_object_mut(), h.json()) {
            obj.extend(more);
        }
        println!("{v}");
        Ok(())
    }
}
