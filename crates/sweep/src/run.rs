//! One table of a sweep computed as a sequence of durable parts: the whole study into
//! runs.parquet, or one shard into its shard file, either of them resumable after the process
//! was killed at any moment.
//!
//! The steps, each a function below: open (and lock) the table's parts directory; on resume,
//! accept a table already complete; size the parts from the models' cost; find the parts still
//! to compute (all of them, or on resume those missing or failing their check); compute them
//! on a worker pool, each committed as soon as it is complete; join them into the final table,
//! which replaces any earlier one in one rename, and remove the parts directory. Without
//! resume a parts directory holding parts is an error: an interrupted run is neither reused
//! nor thrown away unless the user says which.
//!
//! What happens along the way is told to the caller as [`Event`]s, for it to print.

use std::ops::Range;
use std::path::{Path, PathBuf};

use splash_core::{Case, Tally};
use splash_output::{RUNS_FILE, adopt_runs};

use crate::SweepError;
use crate::join::concat_pieces;
use crate::parts::{PartsDir, PartsWriter, Scan, part_ranges, part_runs};
use crate::piece::{Piece, PieceProblem, PieceSpec, check_piece};
use crate::shards::{SHARD_KEY, Shard};
use crate::tables::StudyTables;

/// Name of the parts directory of an unsharded run, inside `<out>/<name>/`.
pub const PARTS_DIR: &str = ".parts";

/// How a table is to be computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Worker threads (default: one per core).
    pub threads: Option<usize>,
    /// Continue an interrupted run: keep its checked parts, compute the rest.
    pub resume: bool,
    /// Runs per part (default: [`part_runs`] of the models' mean cost hint). A resume with
    /// another size finds no part of its own and computes everything again.
    pub part_runs: Option<u64>,
}

/// Where one table of a sweep goes and which runs it holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TableTarget {
    /// The directory of the table.
    pub dir: PathBuf,
    /// Its file name.
    pub name: String,
    /// Its parts directory.
    pub parts: PathBuf,
    /// Its run_ids.
    pub runs: Range<u64>,
    /// Keys the table and each of its parts carry, and are checked for (a shard's index).
    pub extra: Vec<(String, String)>,
}

impl TableTarget {
    /// The whole study's runs table, `<dir>/runs.parquet`, its parts in `<dir>/.parts/`.
    pub fn whole(dir: &Path, total_runs: u64) -> TableTarget {
        TableTarget {
            dir: dir.to_path_buf(),
            name: RUNS_FILE.to_string(),
            parts: dir.join(PARTS_DIR),
            runs: 0..total_runs,
            extra: vec![],
        }
    }

    /// Shard `shard`'s table in the shards directory `shards`, of a study of `n_points`
    /// points and `n_models` models.
    pub fn shard(shards: &Path, shard: Shard, n_points: u64, n_models: u64) -> TableTarget {
        TableTarget {
            dir: shards.to_path_buf(),
            name: shard.file_name(),
            parts: shards.join(shard.parts_dir_name()),
            runs: shard.runs(n_points, n_models),
            extra: vec![(SHARD_KEY.to_string(), shard.to_string())],
        }
    }

    /// The table's path.
    pub fn path(&self) -> PathBuf {
        self.dir.join(&self.name)
    }
}

/// One table computed (or found complete).
#[derive(Clone, Debug, PartialEq)]
pub struct TableDone {
    /// The table.
    pub table: PathBuf,
    /// Its metadata.
    pub metadata: Vec<(String, String)>,
    /// Every row of it, per status.
    pub tally: Tally,
    /// Runs kept from an earlier, interrupted session.
    pub kept: u64,
    /// Worker threads of this session.
    pub threads: usize,
}

/// What a table's computation tells its caller as it goes, in this order (each where it
/// applies).
#[derive(Clone, Copy, Debug)]
pub enum Event<'a> {
    /// On resume, the table was found complete (killed after its rename, before the parts
    /// directory went): nothing is computed.
    Complete {
        /// The table.
        table: &'a Path,
    },
    /// On resume, a table found in place failed its check and is computed again.
    Recompute {
        /// The table.
        table: &'a Path,
        /// What is wrong with it.
        problem: &'a PieceProblem,
    },
    /// On resume, a file of the parts directory was deleted.
    Discarded {
        /// The file.
        path: &'a Path,
        /// Why.
        why: &'a str,
    },
    /// On resume, parts of an interrupted run were kept.
    Kept {
        /// Parts kept.
        parts: usize,
        /// Runs in them.
        runs: u64,
        /// Parts still to compute.
        todo: usize,
    },
    /// The computation starts: `runs` in the table, `done` of them already computed.
    Started {
        /// Runs of the table.
        runs: u64,
        /// Runs kept from an interrupted run.
        done: u64,
    },
    /// Runs of the table done so far, kept ones included.
    Progress {
        /// Runs done.
        done: u64,
    },
    /// Every run is computed; the parts are being joined.
    Computed,
}

/// Computes the runs `target.runs` of the study into `target`'s table through its parts
/// directory, resuming if asked; `report` hears what happens.
pub fn compute_table<P: Fn(u64) -> Case + Sync>(
    t: &StudyTables<'_, P>,
    target: &TableTarget,
    opts: &RunOptions,
    report: &mut (dyn FnMut(Event<'_>) + Send),
) -> Result<TableDone, SweepError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .map_err(SweepError::Pool)?;
    let threads = pool.current_num_threads();
    let (parts, leftovers) = open_parts(&target.parts, opts.resume)?;
    let keys: Vec<(&str, &str)> = target
        .extra
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    let spec = PieceSpec {
        study_hash: &t.hash,
        runs: &target.runs,
        keys: &keys,
    };
    if opts.resume
        && leftovers == 0
        && let Some(piece) = complete_table(target, &spec, report)
    {
        parts.remove()?;
        return Ok(TableDone {
            table: piece.path,
            tally: piece.tally,
            kept: target.runs.end - target.runs.start,
            metadata: piece.metadata,
            threads,
        });
    }
    let part = opts
        .part_runs
        .unwrap_or_else(|| part_runs(t.mean_cost_s()))
        .max(1);
    let scan = parts_to_compute(&parts, part, &spec, opts.resume, report)?;
    let kept = scan.tally().runs;
    let metadata = t.part_metadata(threads, &target.extra);
    let writer = parts.writer(part, scan.todo.clone(), t.layout.clone(), metadata);
    report(Event::Started {
        runs: target.runs.end - target.runs.start,
        done: kept,
    });
    let mut pieces = scan.done;
    match compute_parts(t, &pool, writer, &scan.todo, kept, report)? {
        Computed::All(new) => pieces.extend(new),
        Computed::Stopped(new, signal) => {
            pieces.extend(new);
            return Err(SweepError::Stopped {
                dir: target.parts.clone(),
                kept: pieces.iter().map(|p| p.runs.end - p.runs.start).sum(),
                total: target.runs.end - target.runs.start,
                signal,
            });
        }
    }
    let done = join_parts(t, target, pieces, kept, threads)?;
    parts.remove()?;
    Ok(done)
}

/// Step 1: the parts directory, created and locked, and the number of part and temporary
/// files an interrupted run left in it, which without `resume` are an error.
fn open_parts(dir: &Path, resume: bool) -> Result<(PartsDir, usize), SweepError> {
    let parts = PartsDir::open(dir)?;
    let leftovers = parts.leftovers()?;
    if leftovers > 0 && !resume {
        return Err(SweepError::Interrupted {
            dir: dir.to_path_buf(),
            parts: leftovers,
        });
    }
    Ok((parts, leftovers))
}

/// Step 2, on resume with an empty parts directory: the table, if it is in place and passes
/// the check (a run killed after its rename but before the parts directory went).
fn complete_table(
    target: &TableTarget,
    spec: &PieceSpec<'_>,
    report: &mut (dyn FnMut(Event<'_>) + Send),
) -> Option<Piece> {
    let table = target.path();
    if !table.exists() {
        return None;
    }
    match check_piece(&table, spec) {
        Ok(piece) => {
            report(Event::Complete { table: &table });
            Some(piece)
        }
        Err(problem) => {
            report(Event::Recompute {
                table: &table,
                problem: &problem,
            });
            None
        }
    }
}

/// Step 3: the parts (of `part` runs each) already done and those still to compute: on
/// resume those that pass their check are kept, and the rest deleted and listed; otherwise
/// every part is to compute.
fn parts_to_compute(
    parts: &PartsDir,
    part: u64,
    spec: &PieceSpec<'_>,
    resume: bool,
    report: &mut (dyn FnMut(Event<'_>) + Send),
) -> Result<Scan, SweepError> {
    if !resume {
        return Ok(Scan {
            todo: part_ranges(part, spec.runs.clone()),
            ..Scan::default()
        });
    }
    let scan = parts.scan(part, spec.runs.clone(), spec)?;
    for (path, why) in &scan.discarded {
        report(Event::Discarded { path, why });
    }
    if !scan.done.is_empty() {
        report(Event::Kept {
            parts: scan.done.len(),
            runs: scan.tally().runs,
            todo: scan.todo.len(),
        });
    }
    Ok(scan)
}

/// What step 4 computed: every part, or (after a stop, with the signal's number) the parts
/// committed before it.
enum Computed {
    All(Vec<Piece>),
    Stopped(Vec<Piece>, usize),
}

/// Step 4: the parts `todo` computed on `pool` into `writer`, which commits each as soon as
/// it is complete; the pieces written, in order. Progress counts the `kept` runs too.
fn compute_parts<P: Fn(u64) -> Case + Sync>(
    t: &StudyTables<'_, P>,
    pool: &rayon::ThreadPool,
    writer: PartsWriter,
    todo: &[Range<u64>],
    kept: u64,
    report: &mut (dyn FnMut(Event<'_>) + Send),
) -> Result<Computed, SweepError> {
    let plan = t.plan();
    let (writer, tally) = pool
        .install(|| {
            splash_runner::run_ranges(&plan, todo, writer, &mut |done| {
                report(Event::Progress { done: kept + done })
            })
        })
        .map_err(|e| SweepError::Run(Box::new(e)))?;
    let wanted: u64 = todo.iter().map(|r| r.end - r.start).sum();
    let signal = t
        .stop
        .map_or(0, |s| s.load(std::sync::atomic::Ordering::Relaxed));
    if tally.runs < wanted && signal != 0 {
        report(Event::Computed);
        return Ok(Computed::Stopped(writer.finish_stopped()?, signal));
    }
    report(Event::Computed);
    writer.finish().map(Computed::All)
}

/// Step 5: every piece of the table, kept or computed, joined into it.
fn join_parts<P: Fn(u64) -> Case + Sync>(
    t: &StudyTables<'_, P>,
    target: &TableTarget,
    mut pieces: Vec<Piece>,
    kept: u64,
    threads: usize,
) -> Result<TableDone, SweepError> {
    pieces.sort_by_key(|p| p.runs.start);
    let tally = pieces
        .iter()
        .fold(Tally::default(), |acc, p| acc.merged(&p.tally));
    let metadata = t.metadata(&pieces, &target.runs, &tally, &target.extra);
    // A table that is one part (a cheap model's whole run) becomes that part, not a copy.
    let joined = match pieces.as_slice() {
        [one] if one.runs == target.runs => adopt_runs(
            &one.path,
            one.runs.clone(),
            &target.dir,
            &target.name,
            metadata.clone(),
        ),
        _ => concat_pieces(&pieces, &target.dir, &target.name, metadata.clone()),
    };
    let table = joined.map_err(|source| SweepError::Join {
        what: "parts",
        table: target.path(),
        source,
    })?;
    Ok(TableDone {
        table,
        metadata,
        tally,
        kept,
        threads,
    })
}
