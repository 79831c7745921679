//! Parts: how a run survives SIGKILL, a dead node or a full queue's preemption.
//!
//! A run (or a shard) writes its rows as a sequence of small runs tables, the *parts*, in a
//! scratch directory: each part is written under a temporary name, fsynced, renamed, and the
//! directory fsynced, so at any instant a part either exists whole or does not exist (a
//! `.partial` file is a part that was being written when the process died). When every part
//! is there they are joined into the final table ([`crate::concat_pieces`]) and the directory
//! is removed. A resumed run checks the parts it finds ([`PartsDir::scan`]), deletes the
//! temporary and unusable ones, and computes only the missing parts.
//!
//! Parts are fixed ranges of run_id: multiples of [`part_runs`] (a power-of-two fraction of
//! a row group for a costly model, a power-of-two multiple of it for a cheap one), clipped to
//! the run's range. So a part is never cut by how far an earlier session got, and a resumed
//! run knows every part's range before it looks. Inside a part the row groups end on the final
//! table's grid (multiples of [`ROW_GROUP_ROWS`](splash_output::ROW_GROUP_ROWS)): a part of a
//! cheap model is whole row groups of the final table, which the join copies without
//! decoding, and a table that is one part is not copied at all.

use std::collections::VecDeque;
use std::fs::File;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::thread::JoinHandle;

use splash_core::{Row, RowSink, Tally};

use splash_output::{ClosedRuns, RunsLayout, RunsWriter, create_dir_durably};

use crate::SweepError;
use crate::piece::{
    Piece, PieceProblem, PieceSpec, STATUS_COUNTS_KEY, check_piece, format_status_counts,
    range_metadata,
};

/// Work in one part, in single-core seconds by the models' cost hints.
///
/// What a kill can lose is the parts in flight, so smaller parts lose less; but each part
/// costs a file, two fsyncs and a footer, parts smaller than a row group must be decoded and
/// encoded again when the final table is joined, and a table of several parts is copied
/// once by the join. Ten seconds makes a `shell-2dof` part two row groups (2^18 runs, about
/// 8 s), an SPH part a few runs, and a rigid study of up to 8 Mi runs one part, which
/// becomes the table without a copy.
pub const PART_WORK_S: f64 = 10.0;

/// Name of the lock file inside a parts directory.
const LOCK_FILE: &str = "lock";

/// Runs per part for models whose mean cost hint is `mean_cost_s` seconds a run: the
/// largest power of two (one run at least) whose work is at most [`PART_WORK_S`]: 1, 2, …,
/// 2^17 runs (a row group, [`ROW_GROUP_ROWS`](splash_output::ROW_GROUP_ROWS)), then 2, 4, 8,
/// … row groups, so that parts tile the final table's row groups exactly.
///
/// ```
/// use splash_output::ROW_GROUP_ROWS;
/// use splash_sweep::part_runs;
/// assert_eq!(part_runs(1e-6), 64 * ROW_GROUP_ROWS as u64); // rigid models: 8 Mi runs
/// assert_eq!(part_runs(3e-5), 2 * ROW_GROUP_ROWS as u64); // shell-2dof: 7.9 s a part
/// assert_eq!(part_runs(1.5), 4); // SPH: 6 s of work a part
/// assert_eq!(part_runs(100.0), 1);
/// ```
pub fn part_runs(mean_cost_s: f64) -> u64 {
    let mut n = 1u64;
    // A zero or non-finite hint would never stop doubling: 2^40 runs is past any study.
    while n < 1 << 40 && (2 * n) as f64 * mean_cost_s <= PART_WORK_S {
        n *= 2;
    }
    n
}

/// The parts of `runs`: the multiples of `part_runs` clipped to the range, in order.
///
/// ```
/// assert_eq!(splash_sweep::part_ranges(4, 6..15), vec![6..8, 8..12, 12..15]);
/// ```
pub fn part_ranges(part_runs: u64, runs: Range<u64>) -> Vec<Range<u64>> {
    assert!(part_runs > 0);
    let mut out = Vec::new();
    let mut start = runs.start;
    while start < runs.end {
        let end = ((start / part_runs + 1) * part_runs).min(runs.end);
        out.push(start..end);
        start = end;
    }
    out
}

/// File name of the part starting at run `start`: `part-<start / part_runs>.parquet`, the
/// index zero-padded to 7 digits so that a listing sorts in run order.
fn part_name(part_runs: u64, start: u64) -> String {
    format!("part-{:07}.parquet", start / part_runs)
}

/// The index in a part file name, if it is one.
fn part_index(name: &str) -> Option<u64> {
    name.strip_prefix("part-")?
        .strip_suffix(".parquet")?
        .parse()
        .ok()
}

/// What a resumed run found in its parts directory.
#[derive(Debug, Default)]
pub struct Scan {
    /// Parts that passed [`check_piece`], in run order: kept.
    pub done: Vec<Piece>,
    /// The ranges of the parts still to compute, in run order.
    pub todo: Vec<Range<u64>>,
    /// Files deleted, with why: temporary files of a killed write, and parts that failed the
    /// check (they are recomputed).
    pub discarded: Vec<(PathBuf, String)>,
}

impl Scan {
    /// Rows per status over the kept parts.
    pub fn tally(&self) -> Tally {
        self.done
            .iter()
            .fold(Tally::default(), |t, p| t.merged(&p.tally))
    }
}

/// The scratch directory of one run or shard, locked against a second process writing the
/// same parts.
#[derive(Debug)]
pub struct PartsDir {
    dir: PathBuf,
    /// Held open for the lock; released when dropped (or when the process dies, however it
    /// dies: the kernel drops flock locks with the descriptor).
    _lock: Option<File>,
}

impl PartsDir {
    /// Creates `dir` if needed and locks it. Fails with [`SweepError::Locked`] when another
    /// process holds the lock (two array tasks given the same shard, a run started twice).
    /// A file system without `flock` support (some network mounts) gives no lock, and the
    /// run goes on: the lock is a guard against mistakes, not what makes the parts safe.
    pub fn open(dir: &Path) -> Result<PartsDir, SweepError> {
        create_dir_durably(dir)?;
        let path = dir.join(LOCK_FILE);
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(|e| SweepError::io(&path, "cannot create", e))?;
        let lock = match file.try_lock() {
            Ok(()) => Some(file),
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(SweepError::Locked {
                    dir: dir.to_path_buf(),
                });
            }
            Err(std::fs::TryLockError::Error(_)) => None,
        };
        Ok(PartsDir {
            dir: dir.to_path_buf(),
            _lock: lock,
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Number of part files and temporary files in the directory: what an interrupted run
    /// left. Zero for a fresh directory.
    pub fn leftovers(&self) -> Result<usize, SweepError> {
        Ok(self
            .entries()?
            .iter()
            .filter(|n| part_index(n).is_some() || n.ends_with(".partial"))
            .count())
    }

    fn entries(&self) -> Result<Vec<String>, SweepError> {
        let read = std::fs::read_dir(&self.dir)
            .map_err(|e| SweepError::io(&self.dir, "cannot list", e))?;
        let mut names = Vec::new();
        for entry in read {
            let entry = entry.map_err(|e| SweepError::io(&self.dir, "cannot list", e))?;
            if let Ok(name) = entry.file_name().into_string() {
                names.push(name);
            }
        }
        names.sort();
        Ok(names)
    }

    /// Checks every part file against the parts of `runs` (grid `part_runs`): keeps those
    /// that pass [`check_piece`] with `spec`'s hash, layout and keys; deletes temporary
    /// files, unreadable parts, parts with another range, row count or columns (a part cut
    /// short, a part from a build with another part size) and part files outside the range;
    /// lists what is left to compute.
    ///
    /// A readable part of another study is not deleted: that is someone's data, and mixing
    /// studies is refused with [`SweepError::OtherStudy`].
    pub fn scan(
        &self,
        part_runs: u64,
        runs: Range<u64>,
        spec: &PieceSpec<'_>,
    ) -> Result<Scan, SweepError> {
        let ranges = part_ranges(part_runs, runs);
        let mut scan = Scan::default();
        let mut present = std::collections::HashSet::new();
        for name in self.entries()? {
            let path = self.dir.join(&name);
            if name.ends_with(".partial") {
                self.discard(
                    &path,
                    "is a temporary file of a write that never finished",
                    &mut scan,
                )?;
            } else if let Some(i) = part_index(&name) {
                let wanted = ranges
                    .binary_search_by_key(&i, |r| r.start / part_runs)
                    .ok()
                    .filter(|&k| part_name(part_runs, ranges[k].start) == name);
                let Some(k) = wanted else {
                    self.discard(&path, "is not one of this run's parts", &mut scan)?;
                    continue;
                };
                let part_spec = PieceSpec {
                    runs: &ranges[k],
                    ..*spec
                };
                match check_piece(&path, &part_spec) {
                    Ok(piece) => {
                        present.insert(k);
                        scan.done.push(piece);
                    }
                    Err(PieceProblem::OtherStudy { found, expected }) => {
                        return Err(SweepError::OtherStudy {
                            path,
                            found,
                            expected,
                        });
                    }
                    Err(problem) => self.discard(&path, &problem.to_string(), &mut scan)?,
                }
            }
        }
        scan.done.sort_by_key(|p| p.runs.start);
        scan.todo = ranges
            .into_iter()
            .enumerate()
            .filter(|(k, _)| !present.contains(k))
            .map(|(_, r)| r)
            .collect();
        Ok(scan)
    }

    fn discard(&self, path: &Path, why: &str, scan: &mut Scan) -> Result<(), SweepError> {
        std::fs::remove_file(path).map_err(|e| SweepError::io(path, "cannot delete", e))?;
        scan.discarded.push((path.to_path_buf(), why.to_string()));
        Ok(())
    }

    /// A sink that writes the parts `todo` (ranges of the grid `part_runs`, in order) into
    /// this directory, each a runs table with `metadata` plus its range and status counts.
    pub fn writer(
        &self,
        part_runs: u64,
        todo: Vec<Range<u64>>,
        layout: RunsLayout,
        metadata: Vec<(String, String)>,
    ) -> PartsWriter {
        PartsWriter {
            dir: self.dir.clone(),
            part_runs,
            todo: todo.into(),
            layout,
            metadata,
            current: None,
            committer: Committer::start(),
        }
    }

    /// Deletes the directory and everything in it (the run is complete and joined).
    ///
    /// The parent directory is not fsynced afterwards: if a power cut brings the directory
    /// back, the next run asks for `--resume`, which finds every part and joins them again.
    pub fn remove(self) -> Result<(), SweepError> {
        let dir = self.dir.clone();
        drop(self);
        match std::fs::remove_dir_all(&dir) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(SweepError::io(&dir, "cannot remove", e)),
        }
    }
}

/// The part being written.
#[derive(Debug)]
struct Current {
    writer: RunsWriter,
    runs: Range<u64>,
    next: u64,
    tally: Tally,
}

/// Commits closed parts (fsync, rename, directory fsync) on a thread of its own, in order.
/// The fsyncs are most of a commit's time, spent waiting on the disk: the pool worker that
/// encoded the part hands it over and goes back to work.
#[derive(Debug)]
struct Committer {
    tx: Option<mpsc::Sender<(ClosedRuns, Piece)>>,
    handle: Option<JoinHandle<Result<Vec<Piece>, SweepError>>>,
}

impl Committer {
    fn start() -> Committer {
        let (tx, rx) = mpsc::channel::<(ClosedRuns, Piece)>();
        let handle = std::thread::spawn(move || {
            let mut done = Vec::new();
            for (closed, mut piece) in rx {
                piece.path = closed.commit()?;
                done.push(piece);
            }
            Ok(done)
        });
        Committer {
            tx: Some(tx),
            handle: Some(handle),
        }
    }

    /// Queues a part; the committer's error if it has stopped.
    fn send(&mut self, closed: ClosedRuns, piece: Piece) -> Result<(), SweepError> {
        let sent = self
            .tx
            .as_ref()
            .is_some_and(|tx| tx.send((closed, piece)).is_ok());
        if sent {
            Ok(())
        } else {
            self.join().map(|_| ())
        }
    }

    /// Waits for every queued part; the parts committed, in order.
    fn join(&mut self) -> Result<Vec<Piece>, SweepError> {
        drop(self.tx.take());
        match self.handle.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => panic!("the part committer panicked"),
            None => Ok(Vec::new()),
        }
    }
}

impl Drop for Committer {
    /// Parts already closed are complete: they are committed before the writer goes.
    fn drop(&mut self) {
        let _ = self.join();
    }
}

/// A [`RowSink`] that cuts the rows into parts and commits each part as soon as its last row
/// is in: the parquet writer of one part (one row group at most) is all it holds.
#[derive(Debug)]
pub struct PartsWriter {
    dir: PathBuf,
    part_runs: u64,
    todo: VecDeque<Range<u64>>,
    layout: RunsLayout,
    metadata: Vec<(String, String)>,
    current: Option<Current>,
    committer: Committer,
}

impl PartsWriter {
    fn open_next(&mut self, first: u64) -> Result<&mut Current, SweepError> {
        let Some(runs) = self.todo.pop_front() else {
            return Err(SweepError::RowOrder {
                dir: self.dir.clone(),
                expected: None,
                found: first,
            });
        };
        let mut metadata = self.metadata.clone();
        metadata.extend(range_metadata(&runs));
        let name = part_name(self.part_runs, runs.start);
        let writer = RunsWriter::create_named(&self.dir, &name, self.layout.clone(), metadata)?;
        Ok(self.current.insert(Current {
            writer,
            next: runs.start,
            runs,
            tally: Tally::default(),
        }))
    }

    /// After a stop: the parts committed so far. The rows of the part in progress are not
    /// kept (dropping its writer removes its `.partial` file); a resume computes that part.
    pub fn finish_stopped(mut self) -> Result<Vec<Piece>, SweepError> {
        drop(self.current.take());
        self.committer.join()
    }

    /// The parts written, in order, once every one is committed; an error if any part given
    /// to it is incomplete.
    pub fn finish(mut self) -> Result<Vec<Piece>, SweepError> {
        let written = self.committer.join()?;
        let missing = self.todo.len() + usize::from(self.current.is_some());
        if missing > 0 {
            return Err(SweepError::Incomplete {
                dir: self.dir.clone(),
                missing,
            });
        }
        Ok(written)
    }
}

impl RowSink for PartsWriter {
    type Error = SweepError;

    fn write_rows(&mut self, mut rows: &[Row]) -> Result<(), SweepError> {
        while let Some(first) = rows.first().map(|r| r.run_id) {
            let cur = match self.current.take() {
                Some(c) => self.current.insert(c),
                None => self.open_next(first)?,
            };
            let take = rows.len().min((cur.runs.end - cur.next) as usize);
            let (now, rest) = rows.split_at(take);
            if let Some((i, r)) = now
                .iter()
                .enumerate()
                .find(|(i, r)| r.run_id != cur.next + *i as u64)
            {
                let (expected, found) = (cur.next + i as u64, r.run_id);
                return Err(SweepError::RowOrder {
                    dir: self.dir.clone(),
                    expected: Some(expected),
                    found,
                });
            }
            cur.writer.write_rows(now)?;
            now.iter().for_each(|r| cur.tally.add(r.status));
            cur.next += take as u64;
            if cur.next == cur.runs.end {
                let Current {
                    mut writer,
                    runs,
                    tally,
                    ..
                } = self.current.take().expect("current part");
                writer.append_metadata(STATUS_COUNTS_KEY, &format_status_counts(&tally));
                let closed = writer.close()?;
                let piece = Piece {
                    path: self.dir.join(part_name(self.part_runs, runs.start)),
                    runs,
                    tally,
                    // As the file has it (what `check_piece` would read back).
                    metadata: closed.metadata().to_vec(),
                };
                self.committer.send(closed, piece)?;
            }
            rows = rest;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::piece::STUDY_HASH_KEY;
    use splash_output::ROW_GROUP_ROWS;
    use splash_output::testutil::{TempDir, layout, sample_rows};

    /// What a scan checks parts against: study hash "h", no extra keys.
    fn spec_of() -> PieceSpec<'static> {
        PieceSpec {
            study_hash: "h",
            runs: &(0..0),
            keys: &[],
        }
    }

    fn meta() -> Vec<(String, String)> {
        vec![(STUDY_HASH_KEY.to_string(), "h".to_string())]
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        v.sort();
        v
    }

    /// Parts are the largest power of two of runs within the work of a part: fractions of a
    /// row group for a costly model, whole row groups for a cheap one, so that they tile the
    /// table's row groups either way.
    #[test]
    fn part_sizes_are_powers_of_two_that_tile_the_row_groups() {
        let r = ROW_GROUP_ROWS as u64;
        assert_eq!(part_runs(1e-4), 65536);
        assert_eq!(part_runs(3e-5), 2 * r);
        assert_eq!(part_runs(1e-6), 64 * r);
        assert_eq!(part_runs(0.0), 1 << 40, "a zero hint stops somewhere");
        assert_eq!(part_runs(f64::NAN), 1);
        for c in [1e-7, 1e-6, 1e-5, 1e-3, 0.1, 1.5, 40.0] {
            let n = part_runs(c);
            assert!(n.is_power_of_two() && (r.is_multiple_of(n) || n.is_multiple_of(r)));
            assert!(n == 1 || n as f64 * c <= PART_WORK_S);
            assert!(2.0 * n as f64 * c > PART_WORK_S);
        }
        assert_eq!(part_ranges(10, 0..10), vec![0..10]);
        assert_eq!(part_ranges(10, 5..5), Vec::<Range<u64>>::new());
        assert_eq!(part_ranges(8, 3..20), vec![3..8, 8..16, 16..20]);
    }

    /// Rows fed in chunks that do not line up with the parts come out as whole parts, each
    /// committed as soon as it is complete, with its range and counts; a scan finds them all.
    #[test]
    fn rows_are_cut_into_parts_and_a_scan_keeps_them() {
        let tmp = TempDir::new("parts");
        let dir = PartsDir::open(&tmp.path().join(".parts")).unwrap();
        let rows = sample_rows(50);
        let todo = part_ranges(16, 3..50);
        let mut w = dir.writer(16, todo.clone(), layout(), meta());
        w.write_rows(&rows[3..10]).unwrap();
        assert_eq!(
            names(dir.path()),
            ["lock", "part-0000000.parquet.partial"],
            "nothing committed before a part is complete"
        );
        w.write_rows(&rows[10..40]).unwrap();
        assert_eq!(names(dir.path()).len(), 4, "{:?}", names(dir.path()));
        w.write_rows(&rows[40..50]).unwrap();
        let parts = w.finish().unwrap();
        assert_eq!(
            parts.iter().map(|p| p.runs.clone()).collect::<Vec<_>>(),
            todo
        );
        assert_eq!(
            names(dir.path()),
            [
                "lock",
                "part-0000000.parquet",
                "part-0000001.parquet",
                "part-0000002.parquet",
                "part-0000003.parquet"
            ]
        );
        let spec = spec_of();
        let scan = dir.scan(16, 3..50, &spec).unwrap();
        assert!(scan.todo.is_empty() && scan.discarded.is_empty());
        assert_eq!(scan.done, parts);
        assert_eq!(scan.tally().runs, 47);
        assert_eq!(dir.leftovers().unwrap(), 4);
    }

    /// A killed write (`.partial`), a truncated part and a part of the wrong range are
    /// deleted and listed; a part of another study stops the scan and stays.
    #[test]
    fn a_scan_discards_what_cannot_be_trusted_and_refuses_other_studies() {
        let tmp = TempDir::new("parts-scan");
        let dir = PartsDir::open(&tmp.path().join(".parts")).unwrap();
        let rows = sample_rows(64);
        let mut w = dir.writer(16, part_ranges(16, 0..64), layout(), meta());
        w.write_rows(&rows).unwrap();
        w.finish().unwrap();
        let p = |i: u64| dir.path().join(part_name(16, i * 16));
        // Truncate part 1, replace part 2 with garbage, leave a temp file.
        let bytes = std::fs::read(p(1)).unwrap();
        std::fs::write(p(1), &bytes[..bytes.len() - 9]).unwrap();
        std::fs::write(p(2), b"not parquet").unwrap();
        std::fs::write(dir.path().join("part-0000003.parquet.partial"), b"PAR1").unwrap();
        let spec = spec_of();
        let scan = dir.scan(16, 0..64, &spec).unwrap();
        assert_eq!(scan.todo, vec![16..32, 32..48]);
        assert_eq!(scan.done.len(), 2);
        assert_eq!(scan.discarded.len(), 3, "{:?}", scan.discarded);
        assert!(!p(1).exists() && !p(2).exists());

        // With a part size of 8 the same files are other ranges: all recomputed.
        let scan = dir.scan(8, 0..64, &spec).unwrap();
        assert_eq!(scan.todo.len(), 8);
        assert!(scan.done.is_empty());

        let mut w = dir.writer(
            16,
            part_ranges(16, 0..16),
            layout(),
            vec![(STUDY_HASH_KEY.into(), "other".into())],
        );
        w.write_rows(&rows[..16]).unwrap();
        w.finish().unwrap();
        let err = dir.scan(16, 0..64, &spec).unwrap_err();
        assert!(matches!(err, SweepError::OtherStudy { .. }), "{err}");
        assert!(p(0).exists(), "another study's part is not deleted");
    }

    #[test]
    fn a_second_process_cannot_take_the_same_parts() {
        let tmp = TempDir::new("parts-lock");
        let first = PartsDir::open(&tmp.path().join(".parts")).unwrap();
        let second = PartsDir::open(first.path());
        assert!(matches!(second, Err(SweepError::Locked { .. })));
        let path = first.path().to_path_buf();
        first.remove().unwrap();
        assert!(!path.exists());
    }

    /// Rows out of place are refused rather than written under the wrong part.
    #[test]
    fn rows_out_of_order_are_an_error() {
        let tmp = TempDir::new("parts-order");
        let dir = PartsDir::open(&tmp.path().join("p")).unwrap();
        let rows = sample_rows(20);
        let mut w = dir.writer(8, part_ranges(8, 0..20), layout(), meta());
        assert!(matches!(
            w.write_rows(&rows[1..4]),
            Err(SweepError::RowOrder {
                expected: Some(0),
                found: 1,
                ..
            })
        ));
        let mut w = dir.writer(8, part_ranges(8, 0..8), layout(), meta());
        w.write_rows(&rows[..8]).unwrap();
        assert!(w.write_rows(&rows[8..9]).is_err(), "beyond the last part");
        let w = dir.writer(8, part_ranges(8, 0..8), layout(), meta());
        assert!(matches!(w.finish(), Err(SweepError::Incomplete { .. })));
    }
}
