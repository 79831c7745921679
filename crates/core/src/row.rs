//! What a run becomes: a row of runs.parquet, its status, the counts of a batch, and the
//! sink rows stream into. Here, below the runner and the writer, so that each of them
//! depends on this vocabulary and neither on the other.

use crate::inputs::InputValues;
use crate::outputs::Record;

/// Outcome of one run, as the `status` column spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    /// The model produced a record.
    Ok,
    /// The model cannot handle this body or input.
    Invalid,
    /// The numerics diverged.
    Diverged,
    /// Anything else, including a panic caught in the model.
    Failed,
    /// The time window ended before the answer was complete.
    Truncated,
}

impl Status {
    /// Every status, in the order of their codes.
    pub const ALL: [Status; 5] = [
        Status::Ok,
        Status::Invalid,
        Status::Diverged,
        Status::Failed,
        Status::Truncated,
    ];

    /// The `status` column's text.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Invalid => "invalid",
            Status::Diverged => "diverged",
            Status::Failed => "failed",
            Status::Truncated => "truncated",
        }
    }

    /// The status of that text.
    pub fn from_name(name: &str) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.as_str() == name)
    }
}

impl std::fmt::Display for Status {
    /// The `status` column's text.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One row of runs.parquet.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Stable id: point_id * number of models + model index.
    pub run_id: u64,
    /// Index of the design point.
    pub point_id: u64,
    /// Index of the model in the study's `models` list.
    pub model: u32,
    /// Outcome.
    pub status: Status,
    /// Why the run is not `ok`; `None` for ok runs.
    pub message: Option<String>,
    /// The point's values of the runs table's input columns, in their order.
    pub inputs: InputValues,
    /// The outputs (all `None` unless `status` is ok).
    pub record: Record,
    /// Wall time of this run, s: the only column allowed to differ between identical runs. A
    /// model that computes several runs at once (`Model::run_batch`) shares the batch's time
    /// out evenly over its runs.
    pub elapsed_s: f64,
}

/// Where rows go: the Parquet writer, a test's Vec, a hasher.
pub trait RowSink: Send {
    /// The sink's error.
    type Error: std::error::Error + Send + Sync + 'static;
    /// Take the next chunk of rows. Chunks arrive in increasing run_id order and cover the
    /// ranges the runner was given without gaps inside a range (the whole study, from run 0,
    /// for a whole run); a chunk never spans two ranges.
    fn write_rows(&mut self, rows: &[Row]) -> Result<(), Self::Error>;
}

/// Counts of a finished batch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Rows written.
    pub runs: u64,
    /// Rows per status, in `Status::ALL` order.
    pub by_status: [u64; Status::ALL.len()],
}

impl Tally {
    /// Rows whose status is not ok.
    pub fn not_ok(&self) -> u64 {
        self.runs - self.by_status[0]
    }

    /// Count one row of status `s`.
    pub fn add(&mut self, s: Status) {
        self.runs += 1;
        self.by_status[s as usize] += 1;
    }

    /// The counts of two batches together (e.g. the parts of a resumed run).
    pub fn merged(&self, other: &Tally) -> Tally {
        let mut t = *self;
        t.runs += other.runs;
        for (a, b) in t.by_status.iter_mut().zip(other.by_status) {
            *a += b;
        }
        t
    }
}
