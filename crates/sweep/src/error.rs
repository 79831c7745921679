//! The crate's one error type: what went wrong with the pieces of a sweep (parts, shards,
//! their manifest and their join) or with running it. Every variant names the file or
//! directory it concerns and says what to do.

use std::path::PathBuf;

use splash_output::OutputError;
use splash_runner::RunnerError;

use crate::piece::PieceProblem;

/// What went wrong keeping, checking or joining the pieces of a run, or running it.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Reading or writing a Parquet file failed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A run was interrupted here and the caller did not ask to resume it: its parts are
    /// neither reused nor deleted without being told.
    #[error(
        "{} holds {parts} part files of an interrupted run; pass --resume to continue it, or \
         remove that directory to start over",
        dir.display()
    )]
    Interrupted {
        /// The parts directory.
        dir: PathBuf,
        /// Part and temporary files found in it.
        parts: usize,
    },
    /// Another process holds the lock of this parts directory.
    #[error(
        "{} is locked by another splash process writing the same runs; wait for it, or stop it",
        dir.display()
    )]
    Locked {
        /// The parts directory.
        dir: PathBuf,
    },
    /// A readable part or shard belongs to another study (the study file changed since it
    /// was written): it is kept, and the run refuses to mix the two.
    #[error(
        "{} was written for another version of the study file (study hash {found}; this file \
         has {expected}); remove it, or run the study under another --out",
        path.display()
    )]
    OtherStudy {
        /// The file.
        path: PathBuf,
        /// Its study hash.
        found: String,
        /// This study's hash.
        expected: String,
    },
    /// The result directory holds tables of another study, or another version of this one:
    /// a run does not overwrite them, nor leave them beside its own, unless told to.
    #[error(
        "{} holds the results of another study file ({} has study hash {found}; this study \
         has {expected}); run it under another --out, or pass --force to delete the results \
         there and run this study",
        dir.display(),
        table.display()
    )]
    OtherResult {
        /// The result directory.
        dir: PathBuf,
        /// A table in it of the other study.
        table: PathBuf,
        /// Its study hash (`none` when it records none).
        found: String,
        /// This study's hash.
        expected: String,
    },
    /// A piece file is unusable (only where it cannot simply be recomputed).
    #[error("{}: {problem}", path.display())]
    BadPiece {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        problem: PieceProblem,
    },
    /// Rows reached a parts writer out of the order or range it was set up for (a bug).
    #[error(
        "{}: rows out of order: got run {found}, {}",
        dir.display(),
        expected.map_or("beyond the last part".to_string(), |e| format!("expected run {e}"))
    )]
    RowOrder {
        /// The parts directory.
        dir: PathBuf,
        /// The run_id the writer expected.
        expected: Option<u64>,
        /// The run_id it got.
        found: u64,
    },
    /// A parts writer was finished before every part it was given was written (a bug).
    #[error("{}: {missing} parts were never completed", dir.display())]
    Incomplete {
        /// The parts directory.
        dir: PathBuf,
        /// Parts left.
        missing: usize,
    },
    /// The shard manifest cannot be read or is malformed.
    #[error("{}: {problem}", path.display())]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// The shard manifest describes another sweep than this run.
    #[error(
        "{} describes another sweep ({key} = {found}, this run has {expected}); the shards \
         of one sweep must all be run with the same study file and shard count. Remove that \
         shards directory to start a new sweep, or use another --out",
        path.display()
    )]
    ManifestMismatch {
        /// The manifest.
        path: PathBuf,
        /// The key that differs.
        key: String,
        /// Its value in the manifest.
        found: String,
        /// This run's value.
        expected: String,
    },
    /// The run was stopped (a signal): the parts committed before it are kept.
    #[error(
        "interrupted: {kept} of {total} runs kept in {}; rerun with --resume",
        dir.display()
    )]
    Stopped {
        /// The parts directory.
        dir: PathBuf,
        /// Runs in the parts kept (from this and earlier sessions).
        kept: u64,
        /// Runs of the table.
        total: u64,
        /// The signal's number.
        signal: usize,
    },
    /// The worker threads could not be started.
    #[error("starting the worker threads")]
    Pool(#[source] rayon::ThreadPoolBuildError),
    /// The runs stopped: the parts writer failed (a run that fails is a row, never this).
    #[error("running the study")]
    Run(#[source] Box<RunnerError<SweepError>>),
    /// The pieces, all there and checked, could not be joined into the table.
    #[error("joining the {what} into {}", table.display())]
    Join {
        /// `parts` or `shards`.
        what: &'static str,
        /// The table being written.
        table: PathBuf,
        /// The cause.
        #[source]
        source: OutputError,
    },
}

impl SweepError {
    /// A file-system failure, as the output crate words it.
    pub(crate) fn io(
        path: impl Into<PathBuf>,
        what: impl Into<String>,
        source: std::io::Error,
    ) -> Self {
        // The file-system failure is the output crate's own, wrapped.
        SweepError::Output(OutputError::Io {
            path: path.into(),
            what: what.into(),
            source,
        })
    }
}
