//! The `splash` command line: parses arguments, turns library errors into messages and exit
//! codes (0 success, 1 some runs not ok or the run could not finish, 2 bad input), and draws
//! progress. This is the only crate that uses `anyhow`.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use splash_core::Model;
use splash_core::{Status, Tally};
use splash_output::{
    Bootstrap, SOBOL_FILE, Shard, SobolLayout, SummaryOptions, write_sobol, write_summary,
};
use splash_study::Study;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

mod envelope;
mod history;
mod merge;
mod plot;
mod scaling;
mod surrogate;
mod sweep;
mod until;

pub use sweep::{RunOptions, study_hash};

/// Exit code: every run ok.
pub const EXIT_OK: i32 = 0;
/// Exit code: some runs were not ok, or the batch could not finish.
pub const EXIT_RUNS_FAILED: i32 = 1;
/// Exit code: the study file or the command line is bad; nothing was run or written.
pub const EXIT_BAD_INPUT: i32 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "splash",
    version,
    about = "Batch engine for water-impact load studies"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a study: every design point through every model, into <out>/<name>/runs.parquet
    /// and summary.parquet.
    Run {
        /// The study file (TOML).
        study: PathBuf,
        /// Output directory; results go to <out>/<study name>/.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// Run only shard K of N (1 <= K <= N): a contiguous 1/N of the design points, into
        /// <out>/<name>/shards/shard-KKKKK-of-NNNNN.parquet; `splash merge` joins the shards.
        #[arg(long, value_name = "K/N")]
        shard: Option<Shard>,
        /// Continue an interrupted run (or shard): keep the parts it committed, discard any
        /// half-written or damaged one, and compute only what is missing.
        #[arg(long)]
        resume: bool,
        /// No progress bar; only the final report.
        #[arg(long)]
        quiet: bool,
        /// Grow the design (sobol, saltelli, mc, or lhs with batch) in doublings until the 95 %
        /// interval of every model's P(peak_g > g_limit) has a half-width below H, or
        /// --max-points is reached; then run the grown study as usual.
        #[arg(long, value_name = "H")]
        until_ci: Option<f64>,
        /// The largest design --until-ci may grow to, in points.
        #[arg(
            long,
            value_name = "N",
            default_value_t = 1_000_000,
            requires = "until_ci"
        )]
        max_points: u64,
    },
    /// Join the shards under DIR/shards/ into DIR/runs.parquet and summary.parquet, after
    /// checking every shard against the sweep's manifest; lists missing or unusable shards
    /// (`missing shards: 3,7-9`, ready for `sbatch --array=`) and merges nothing if any.
    Merge {
        /// The study's output directory, <out>/<name>.
        dir: PathBuf,
    },
    /// Parse and validate a study and print its design size; runs nothing.
    Check {
        /// The study file (TOML).
        study: PathBuf,
    },
    /// For every combination of the inputs other than velocity, the largest contact velocity
    /// in the study's velocity range whose peak_g stays under the limit: <out>/<name>/
    /// envelope.parquet and envelope.png.
    Envelope {
        /// The study file (TOML).
        study: PathBuf,
        /// The limit on peak_g, in g.
        #[arg(long)]
        limit_g: f64,
        /// Output directory; results go to <out>/<study name>/.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// One run's time history (deceleration, velocity, deflection, pressure against time) as a
    /// stacked PNG, by re-running design point POINT of the study.
    History {
        /// The study file (TOML).
        study: PathBuf,
        /// The design point (0-based, as the point_id column).
        #[arg(long)]
        point: u64,
        /// The model (default: the study's first).
        #[arg(long)]
        model: Option<String>,
        /// Instants from contact to t_end.
        #[arg(long, default_value_t = 2001)]
        samples: usize,
        /// Output directory; the figure goes to <out>/<name>/history-<point>-<model>.png.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// The PNG to write instead.
        #[arg(long)]
        png: Option<PathBuf>,
    },
    /// Fit a surrogate of one model's runs (sph) as a correction of a cheap one (rigid-vk),
    /// for the sph-surrogate model.
    Surrogate {
        #[command(subcommand)]
        action: SurrogateCommand,
    },
    /// Wall time, speed-up and parallel efficiency of a whole `splash run` per thread count:
    /// <out>/<name>/scaling.parquet and scaling.png.
    Scaling {
        /// The study file (TOML).
        study: PathBuf,
        /// Thread counts to measure, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "1,2")]
        threads: Vec<usize>,
        /// Runs per thread count; the fastest is kept.
        #[arg(long, default_value_t = 3)]
        repeat: usize,
        /// Output directory; results go to <out>/<study name>/.
        #[arg(long, default_value = "results")]
        out: PathBuf,
    },
    /// A PNG scatter plot of two columns of a Parquet table (ok runs only, where the table
    /// has a status column).
    Plot {
        /// The table, e.g. results/<name>/runs.parquet.
        table: PathBuf,
        /// Column on the x axis.
        #[arg(long)]
        x: String,
        /// Column on the y axis.
        #[arg(long)]
        y: String,
        /// Column that colours the points (text: a colour per value; number: a colour scale).
        #[arg(long)]
        color: Option<String>,
        /// The PNG to write.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Subcommand, Debug)]
enum SurrogateCommand {
    /// Fit the correction to a runs.parquet holding both models at the same points and write
    /// the surrogate file a study names in [surrogate] file.
    Fit {
        /// The runs table, e.g. results/<name>/runs.parquet.
        runs: PathBuf,
        /// The model fitted to.
        #[arg(long, default_value = "sph")]
        model: String,
        /// The cheap model corrected.
        #[arg(long, default_value = "rigid-vk")]
        base: String,
        /// The study file, when the one stored in the runs cannot be re-read (a list design
        /// whose list file is elsewhere).
        #[arg(long)]
        study: Option<PathBuf>,
        /// The surrogate file to write (TOML).
        #[arg(long)]
        out: PathBuf,
    },
}

/// Entry point of the binary: returns the process exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() {
                EXIT_BAD_INPUT
            } else {
                EXIT_OK
            };
            let _ = e.print();
            return code;
        }
    };
    let outcome = match cli.command {
        Command::Check { study } => load(&study).map(|s| {
            check(&s);
            EXIT_OK
        }),
        Command::Run {
            study,
            out,
            threads,
            shard,
            resume,
            quiet,
            until_ci,
            max_points,
        } => {
            let opts = RunOptions {
                threads,
                progress: !quiet,
                resume,
            };
            let checked = load(&study).and_then(|s| {
                for note in s.notes() {
                    eprintln!("note: {note}");
                }
                if let Some(k) = shard {
                    anyhow::ensure!(
                        k.count <= s.n_points(),
                        "--shard {k}: the study has {} design points, so N may be at most {} \
                         (the form is K/N with 1 <= K <= N)",
                        s.n_points(),
                        s.n_points()
                    );
                }
                Ok(s)
            });
            let checked = match (checked, until_ci) {
                (Ok(_), Some(_)) if shard.is_some() => Err(anyhow::anyhow!(
                    "--until-ci decides the study's size, so it cannot run one --shard of it"
                )),
                (Ok(s), Some(h)) => {
                    let target = until::UntilCi {
                        half_width: h,
                        max_points,
                    };
                    println!(
                        "study {}: growing until the exceedance interval is ±{h}",
                        s.name()
                    );
                    until::grow(&s, target, threads, &mut |l| println!("{l}")).map(|g| {
                        for l in until::describe(&g) {
                            println!("{l}");
                        }
                        g.study
                    })
                }
                (c, _) => c,
            };
            match checked {
                Ok(s) => match shard {
                    Some(k) => sweep::run_shard(&s, &study, &out, k, &opts),
                    None => run(&s, &out, &opts),
                }
                .or_else(|e| {
                    eprintln!("error: {e:#}");
                    Ok(sweep::exit_code_of(&e))
                }),
                Err(e) => Err(e),
            }
        }
        Command::Merge { dir } => crate::merge::merge(&dir).or_else(|e| {
            eprintln!("error: {e:#}");
            Ok(EXIT_RUNS_FAILED)
        }),
        Command::Envelope {
            study,
            limit_g,
            out,
            threads,
        } => {
            let checked = load(&study).and_then(|s| {
                anyhow::ensure!(
                    limit_g.is_finite() && limit_g > 0.0,
                    "--limit-g {limit_g}: the limit must be a positive number of g"
                );
                let range = s
                    .velocity_range()
                    .with_context(|| format!("{}", study.display()))?;
                Ok((s, range))
            });
            match checked {
                Ok((s, range)) => {
                    crate::envelope::run(&s, range, limit_g, &out, threads).or_else(|e| {
                        eprintln!("error: {e:#}");
                        Ok(EXIT_RUNS_FAILED)
                    })
                }
                Err(e) => Err(e),
            }
        }
        Command::History {
            study,
            point,
            model,
            samples,
            out,
            png,
        } => load(&study)
            .and_then(|s| crate::history::history(&s, point, model.as_deref(), samples, &out, png))
            .map(|path| {
                println!("wrote {}", path.display());
                EXIT_OK
            }),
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
            crate::surrogate::fit_file(&runs, &model, &base, study.as_deref(), &out).map(|lines| {
                for l in lines {
                    println!("{l}");
                }
                println!("wrote {}", out.display());
                EXIT_OK
            })
        }
        Command::Scaling {
            study,
            threads,
            repeat,
            out,
        } => load(&study)
            .and_then(|s| crate::scaling::scaling(&s, &threads, repeat, &out))
            .map(|(points, table, figure)| {
                println!("threads  wall (s)  runs/s      speed-up  efficiency");
                for p in &points {
                    println!(
                        "{:>7}  {:>8.3}  {:>10.0}  {:>8.3}  {:>9.1} %",
                        p.threads,
                        p.wall_s,
                        p.runs_per_s,
                        p.speedup,
                        100.0 * p.efficiency
                    );
                }
                println!("wrote {} and {}", table.display(), figure.display());
                EXIT_OK
            }),
        Command::Plot {
            table,
            x,
            y,
            color,
            out,
        } => crate::plot::scatter(&table, &x, &y, color.as_deref(), &out).map(|_| {
            println!("wrote {}", out.display());
            EXIT_OK
        }),
    };
    match outcome {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            EXIT_BAD_INPUT
        }
    }
}

fn load(path: &Path) -> Result<Study> {
    Study::from_path(path).with_context(|| format!("{}", path.display()))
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
    let varied: Vec<_> = study
        .varied_properties()
        .iter()
        .map(|p| p.column())
        .collect();
    if !varied.is_empty() {
        println!("  varied     {}", varied.join(", "));
    }
    println!("  runs       {}", n.saturating_mul(m));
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

fn run(study: &Study, out: &Path, opts: &RunOptions) -> Result<i32> {
    let report = sweep::run_whole(study, out, opts)?;
    report.print(study);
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
/// terminal. Shared by `splash run` and the end-to-end benchmark. An interrupted earlier run
/// of the study under `out` is an error (see [`RunOptions::resume`]).
pub fn run_study(
    study: &Study,
    out: &Path,
    threads: Option<usize>,
    progress: bool,
) -> Result<RunReport> {
    let opts = RunOptions {
        threads,
        progress,
        resume: false,
    };
    sweep::run_whole(study, out, &opts)
}

/// summary.parquet and peak_g.png next to a finished runs.parquet: what `splash run` and
/// `splash merge` both do once the runs are in one table.
fn summarize(
    study: &Study,
    runs: &Path,
    metadata: Vec<(String, String)>,
) -> Result<(PathBuf, Option<PathBuf>, Option<PathBuf>)> {
    let summary = write_summary(
        runs,
        &SummaryOptions {
            g_limit: study.g_limit(),
        },
        metadata.clone(),
    )
    .context("writing summary.parquet")?;
    let figure = crate::plot::peak_histogram(study, runs).context("drawing peak_g.png")?;
    // A Saltelli design's runs also give Sobol indices, with bootstrap intervals drawn from
    // the study's seed (so they are as reproducible as the runs).
    let sobol = match study.saltelli() {
        Some(layout) => {
            let dir = runs.parent().unwrap_or(Path::new("."));
            let out = write_sobol(
                runs,
                &SobolLayout {
                    base: layout.base,
                    inputs: layout.columns.iter().map(|c| c.to_string()).collect(),
                },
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
        println!(
            "study {}: {} runs in {secs:.2} s on {} threads ({:.0} runs/s)",
            study.name(),
            tally.runs,
            self.threads,
            tally.runs as f64 / secs.max(1e-9)
        );
        print_status(tally);
        self.print_files();
        if tally.not_ok() > 0 {
            println!(
                "  {} runs are not ok: their status and message are in runs.parquet",
                tally.not_ok()
            );
        }
    }
}
