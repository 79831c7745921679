//! The command line's flag table: every subcommand, its arguments and their help text, in one
//! place that `splash --help` is drawn from.

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use splash_sweep::Shard;

use crate::envelope::Reduce;

#[derive(Parser, Debug)]
#[command(
    name = "splash",
    version,
    about = "Batch engine for water-impact load studies",
    after_help = "`splash models` lists the models a study may name; `splash units` the units its quantities may be written in."
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// Run a study: every design point through every model, into <out>/<name>/runs.parquet
    /// and summary.parquet.
    Run(RunArgs),
    /// Join the shards under DIR/shards/ into DIR/runs.parquet and summary.parquet, after
    /// checking every shard against the sweep's manifest; lists missing or unusable shards
    /// (`missing shards: 3,7-9`, ready for `sbatch --array=`) and merges nothing if any.
    Merge {
        /// The study's output directory, <out>/<name>.
        dir: PathBuf,
        /// Print the report as one JSON object (runs by status, files, the headline per
        /// model) instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Rerun the published drop tests the repository carries (Bingman's sphere and shells,
    /// Challa's object) through the models: <out>/validation.parquet and validation.md.
    Validate {
        /// The models, comma-separated, each on the cases it applies to; a shell model may carry
        /// a [shell] preset, as shell-2dof:validated (default: rigid-vk, rigid-wagner, rigid-mlm,
        /// rigid-gwm, shell-2dof, shell-2dof:validated, shell-2dof-wet; sph takes minutes a case).
        #[arg(long, value_delimiter = ',')]
        models: Vec<String>,
        /// Where the table and report go.
        #[arg(long, default_value = "results/validation")]
        out: PathBuf,
    },
    /// Every model: what it is, the inputs it needs, the study tables it reads, the outputs
    /// it fills and its time window.
    Models,
    /// Every quantity a study may give, the unit it is held in, and the units it may be
    /// written in.
    Units,
    /// Parse and validate a study and print its design size; runs nothing.
    Check {
        /// The study file (TOML).
        study: PathBuf,
    },
    /// For every combination of the inputs other than velocity, the largest contact velocity
    /// in the study's velocity range whose peak_g (or the crew's beta) stays under the limit:
    /// <out>/<name>/envelope.parquet and envelope.png.
    Envelope {
        /// The study file (TOML).
        study: PathBuf,
        /// The limit on peak_g, in g (default: the study's g_limit); for `--criterion peak_g`.
        #[arg(long)]
        limit_g: Option<f64>,
        /// What is held to its limit: `peak_g` (to --limit-g), or `beta`, the crew's beta_max
        /// (to 1 against the study's [crew] limits, or --limits; the study needs [crew]).
        #[arg(long, value_enum, default_value = "peak_g")]
        criterion: Criterion,
        /// With --criterion beta: read beta against this risk level of Brinkley et al. 1990
        /// in place of the study's [crew] limits.
        #[arg(long, value_enum)]
        limits: Option<Level>,
        /// Output directory; results go to <out>/<study name>/.
        #[arg(long, default_value = "results")]
        out: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// Delete the results another study file left under <out>/<name>/ first; without it
        /// the envelope is refused there.
        #[arg(long)]
        force: bool,
        /// How envelope.png draws many combinations: per bin of the plotted input (the first
        /// input other than velocity that varies; a bin per value where it takes at most 20,
        /// else up to 20 of equal width), `worst`, the smallest v_max of the bin, or `pNN`, its
        /// NN-th percentile (p05: 5 %). A random design (lhs, mc, sobol, saltelli), every
        /// point its own combination, is drawn so with `worst` by default; a grid or list
        /// design draws every combination unless this is given. envelope.parquet keeps every
        /// combination either way.
        #[arg(long, value_name = "worst|pNN")]
        reduce: Option<Reduce>,
    },
    /// One run's time history (deceleration, velocity, deflection, pressure and, with [crew],
    /// the crew's dynamic response against time) as a stacked PNG, by re-running design point
    /// POINT of the study; the samples go beside it as Parquet.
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
pub(crate) enum SurrogateCommand {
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

/// `--part-runs`: a whole number of runs, at least one.
fn runs_per_part(text: &str) -> Result<u64, String> {
    match text.parse::<u64>() {
        Ok(n) if n >= 1 => Ok(n),
        Ok(_) => Err("a part holds at least 1 run".to_string()),
        Err(_) => Err(format!("{text:?} is not a whole number of runs")),
    }
}

/// `splash run`'s arguments.
#[derive(clap::Args, Debug)]
pub(crate) struct RunArgs {
    /// The study file (TOML).
    pub(crate) study: PathBuf,
    /// Output directory; results go to <out>/<study name>/.
    #[arg(long, default_value = "results")]
    pub(crate) out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub(crate) threads: Option<usize>,
    /// Run only shard K of N (1 <= K <= N): a contiguous 1/N of the design points, into
    /// <out>/<name>/shards/shard-KKKKK-of-NNNNN.parquet; `splash merge` joins the shards.
    #[arg(long, value_name = "K/N")]
    pub(crate) shard: Option<Shard>,
    /// Continue an interrupted run (or shard): keep the parts it committed, discard any
    /// half-written or damaged one, and compute only what is missing.
    #[arg(long)]
    pub(crate) resume: bool,
    /// Runs per part of the run's crash-safe parts directory, what a kill can lose (default:
    /// about ten seconds of work by the models' cost hints; a cheap model's run of up to
    /// 8 Mi runs is one part). A resume must be given the same number: parts of another size
    /// are discarded and computed again.
    #[arg(long, value_name = "N", value_parser = runs_per_part)]
    pub(crate) part_runs: Option<u64>,
    /// No progress bar; only the final report.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// When stderr is not a terminal (a batch job's log), a plain progress line (done/total,
    /// rate, ETA) every this many seconds.
    #[arg(long, value_name = "SECS", default_value_t = 30.0)]
    pub(crate) progress_every: f64,
    /// Delete the results another study file left under <out>/<name>/ (every table, figure,
    /// shard and part Splash wrote there, nothing else) and run this one; without it such a
    /// run is refused. Over a complete result of the same study, compute it again.
    #[arg(long, conflicts_with_all = ["resume", "shard"])]
    pub(crate) force: bool,
    /// Print the report as one JSON object (runs by status, rate, files, and per model the
    /// peak_g quantiles, the exceedance with its interval, the smallest buckling margin, and
    /// the leading Sobol indices) instead of the table.
    #[arg(long, conflicts_with = "shard")]
    pub(crate) json: bool,
    /// Grow the design (sobol, saltelli, mc, or lhs with batch) in doublings until the 95 %
    /// interval of every model's P(peak_g > g_limit) (or P(beta_max > 1) with --criterion
    /// beta) has a half-width below H, or --max-points is reached; then run the grown study
    /// as usual.
    #[arg(long, value_name = "H")]
    pub(crate) until_ci: Option<f64>,
    /// The largest design --until-ci may grow to, in points.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1_000_000,
        requires = "until_ci"
    )]
    pub(crate) max_points: u64,
    /// Whose exceedance --until-ci narrows: `peak_g` (P(peak_g > g_limit)) or `beta`
    /// (P(beta_max > 1), against the study's [crew] limits).
    #[arg(long, value_enum, default_value = "peak_g", requires = "until_ci")]
    pub(crate) criterion: Criterion,
}

/// A published risk level of the crew's DR limits (Brinkley et al. 1990).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Level {
    /// Low risk of injury.
    Low,
    /// Moderate risk.
    Moderate,
    /// High risk.
    High,
}

impl Level {
    /// The models' name for it.
    pub fn risk_level(self) -> splash_models::crew::RiskLevel {
        match self {
            Level::Low => splash_models::crew::RiskLevel::Low,
            Level::Moderate => splash_models::crew::RiskLevel::Moderate,
            Level::High => splash_models::crew::RiskLevel::High,
        }
    }
}

/// What `splash envelope` holds to a limit, and whose exceedance `--until-ci` narrows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Criterion {
    /// The peak c.g. deceleration, against --limit-g or the study's g_limit.
    #[value(name = "peak_g")]
    PeakG,
    /// The crew's beta_max against 1 (the study's `[crew] limits`).
    #[value(name = "beta")]
    Beta,
}

impl Criterion {
    /// The output it holds to a limit.
    pub fn output(self) -> splash_core::Output {
        match self {
            Criterion::PeakG => splash_core::Output::PeakG,
            Criterion::Beta => splash_core::Output::BetaMax,
        }
    }
}
