//! The crate's one error type: every variant names the file it concerns.

use std::path::{Path, PathBuf};

/// What went wrong writing or reading a Splash Parquet file.
///
/// The message names the file and what was being done; the underlying cause is the error's
/// `source()`, so `anyhow`'s `{:#}` prints both
/// ("cannot create …/runs.parquet.partial: Permission denied").
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file-system operation failed.
    #[error("{what} {}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done ("cannot create", "cannot rename to …").
        what: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The parquet library failed encoding or decoding.
    #[error("parquet error in {}", path.display())]
    Parquet {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: parquet::errors::ParquetError,
    },
    /// Arrow refused to assemble a batch (a schema mismatch: a bug, not a data problem).
    #[error("arrow error building a batch for {}", path.display())]
    Arrow {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: arrow_schema::ArrowError,
    },
    /// A row names a model index the layout does not have.
    #[error(
        "{}: run {run_id} has model index {model}, but the layout lists {n_models} models",
        path.display()
    )]
    UnknownModel {
        /// The file being written.
        path: PathBuf,
        /// The offending row's run id.
        run_id: u64,
        /// Its model index.
        model: u32,
        /// How many models the layout has.
        n_models: usize,
    },
    /// The layout or a file's columns are not what this crate writes or expects.
    #[error("{}: column `{column}`: {problem}", path.display())]
    Schema {
        /// The file.
        path: PathBuf,
        /// The column.
        column: String,
        /// What is wrong with it.
        problem: String,
    },
    /// Pieces to join do not follow each other (a gap or an overlap of run_ids).
    #[error("{}: its run_ids start at {start}, but the previous piece ends at {previous_end}", path.display())]
    NotContiguous {
        /// The piece that does not follow.
        path: PathBuf,
        /// Its first run_id.
        start: u64,
        /// Where the previous one ended.
        previous_end: u64,
    },
    /// `write_rows` was called after a previous write failed; the partial file is unusable.
    #[error("{}: an earlier write failed; the file cannot be completed", path.display())]
    Poisoned {
        /// The file.
        path: PathBuf,
    },
}

impl OutputError {
    pub(crate) fn io(path: &Path, what: impl Into<String>, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            what: what.into(),
            source,
        }
    }

    pub(crate) fn parquet(path: &Path, source: parquet::errors::ParquetError) -> Self {
        OutputError::Parquet {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn arrow(path: &Path, source: arrow_schema::ArrowError) -> Self {
        OutputError::Arrow {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn schema(path: &Path, column: &str, problem: impl Into<String>) -> Self {
        OutputError::Schema {
            path: path.to_path_buf(),
            column: column.to_string(),
            problem: problem.into(),
        }
    }
}
