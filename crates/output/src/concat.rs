//! Joining pieces (parts, shards) into one runs table with the row groups a single
//! uninterrupted run would have written.
//!
//! The final table's row groups are on a fixed grid of run_id: group g holds the runs
//! `[g·R, (g+1)·R)` with R = [`ROW_GROUP_ROWS`], clipped to the table's range. That is what
//! the streaming writer of an unsharded run always produced, so a merged or resumed table
//! matches it group for group. A piece's row group that is exactly one group of the grid (the
//! usual case: a part of a cheap model is one, and so is every group of a shard away from its
//! ends) is copied as encoded bytes, without decoding, at the speed of the disk; the other
//! groups of the grid (those that straddle two shards, or gather many small parts of an
//! expensive model) are decoded and encoded again, one group at a time.

use std::fs::File;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::{
    ArrowReaderMetadata, ArrowReaderOptions, ParquetRecordBatchReaderBuilder,
};
use parquet::arrow::arrow_writer::{ArrowColumnWriter, ArrowRowGroupWriterFactory, compute_leaves};
use parquet::column::writer::ColumnCloseResult;
use parquet::file::metadata::{PageIndexPolicy, ParquetMetaData, ParquetMetaDataReader};
use parquet::file::writer::SerializedFileWriter;

use crate::atomic::PartialFile;
use crate::piece::Piece;
use crate::runs::{runs_schema, writer_properties};
use crate::{OutputError, ROW_GROUP_ROWS, RunsLayout, SweepError};

/// The number of rows of each row group of the Parquet file at `path`, in file order (the
/// footer only is read): how a test or a user checks that a joined table has the row groups
/// of a streamed one.
pub fn row_group_rows(path: &Path) -> Result<Vec<u64>, OutputError> {
    let file = File::open(path).map_err(|e| OutputError::io(path, "cannot open", e))?;
    let meta = ParquetMetaDataReader::new()
        .parse_and_finish(&file)
        .map_err(|e| OutputError::parquet(path, e))?;
    Ok(meta
        .row_groups()
        .iter()
        .map(|g| g.num_rows().max(0) as u64)
        .collect())
}

/// Rows per batch when a group is decoded to be encoded again.
const REENCODE_BATCH: usize = 1 << 13;

/// Writes `<dir>/<name>` (through `<name>.partial`, fsync and rename) holding the rows of
/// `pieces` in order, with row groups on the grid of [`ROW_GROUP_ROWS`] run_ids, the
/// columns of `layout`, and `metadata` (plus the units note) as its key-value and arrow
/// schema metadata. The pieces must follow each other without gap or overlap; they are
/// expected to have been checked ([`crate::check_piece`]). Memory: one row group's encoded
/// pages at most, whatever the number of rows.
pub fn concat_pieces(
    pieces: &[Piece],
    dir: &Path,
    name: &str,
    layout: &RunsLayout,
    metadata: Vec<(String, String)>,
) -> Result<PathBuf, SweepError> {
    for w in pieces.windows(2) {
        if w[1].runs.start != w[0].runs.end {
            return Err(SweepError::NotContiguous {
                path: w[1].path.clone(),
                start: w[1].runs.start,
                previous_end: w[0].runs.end,
            });
        }
    }
    let metadata = crate::with_units_note(metadata);
    let schema = Arc::new(runs_schema(layout).with_metadata(crate::schema_metadata(&metadata)));
    let props = writer_properties(&schema, &metadata);
    let (partial, handle) = PartialFile::create(dir, name)?;
    let result = (|| {
        // The arrow writer sets up the parquet schema, the properties and `ARROW:schema`
        // exactly as for a streamed table; its lower half takes both encoded and copied
        // row groups.
        let writer = ArrowWriter::try_new(handle, schema.clone(), Some(props))
            .map_err(|e| OutputError::parquet(&partial.partial, e))?;
        let (file_writer, factory) = writer
            .into_serialized_writer()
            .map_err(|e| OutputError::parquet(&partial.partial, e))?;
        let mut join = Join {
            out: &partial.partial,
            file_writer,
            factory,
            schema,
            total: pieces.first().map_or(0, |p| p.runs.start)
                ..pieces.last().map_or(0, |p| p.runs.end),
            pending: None,
        };
        for piece in pieces {
            join.piece(piece)?;
        }
        join.flush_pending()?;
        let mut file_writer = join.file_writer;
        file_writer
            .finish()
            .map_err(|e| OutputError::parquet(&partial.partial, e))?;
        partial
            .commit(file_writer.inner())
            .map_err(SweepError::from)
    })();
    if result.is_err() {
        partial.discard();
    }
    result
}

/// A group of the grid being encoded from decoded rows.
struct Pending {
    group: u64,
    writers: Vec<ArrowColumnWriter>,
}

struct Join<'a> {
    out: &'a Path,
    file_writer: SerializedFileWriter<File>,
    factory: ArrowRowGroupWriterFactory,
    schema: arrow_schema::SchemaRef,
    total: Range<u64>,
    pending: Option<Pending>,
}

impl Join<'_> {
    fn parquet(&self, e: parquet::errors::ParquetError) -> SweepError {
        OutputError::parquet(self.out, e).into()
    }

    /// The runs of grid group `g` within the table.
    fn group_range(&self, g: u64) -> Range<u64> {
        let r = ROW_GROUP_ROWS as u64;
        (g * r).max(self.total.start)..((g + 1) * r).min(self.total.end)
    }

    fn piece(&mut self, piece: &Piece) -> Result<(), SweepError> {
        let file =
            File::open(&piece.path).map_err(|e| OutputError::io(&piece.path, "cannot open", e))?;
        // The page index is copied with a group, so readers that prune pages keep working.
        let meta: ParquetMetaData = ParquetMetaDataReader::new()
            .with_page_index_policy(PageIndexPolicy::Optional)
            .parse_and_finish(&file)
            .map_err(|e| OutputError::parquet(&piece.path, e))?;
        if meta.file_metadata().schema_descr().root_schema()
            != self.file_writer.schema_descr().root_schema()
        {
            return Err(OutputError::schema(
                &piece.path,
                "*",
                "the piece's parquet schema differs from the table being joined",
            )
            .into());
        }
        let meta = Arc::new(meta);
        let mut start = piece.runs.start;
        for (i, rg) in meta.row_groups().iter().enumerate() {
            let runs = start..start + rg.num_rows() as u64;
            start = runs.end;
            if runs.is_empty() {
                continue;
            }
            let g = runs.start / ROW_GROUP_ROWS as u64;
            if (runs.end - 1) / ROW_GROUP_ROWS as u64 != g {
                return Err(OutputError::schema(
                    &piece.path,
                    "run_id",
                    format!("row group {i} (runs {runs:?}) straddles two row groups of the table"),
                )
                .into());
            }
            if self.pending.as_ref().is_some_and(|p| p.group != g) {
                self.flush_pending()?;
            }
            if self.pending.is_none() && runs == self.group_range(g) {
                self.copy_group(&file, &meta, i)?;
            } else {
                self.reencode_group(&piece.path, &file, &meta, i, g)?;
            }
        }
        if start != piece.runs.end {
            return Err(OutputError::schema(
                &piece.path,
                "run_id",
                format!(
                    "{} rows for runs {:?}",
                    start - piece.runs.start,
                    piece.runs
                ),
            )
            .into());
        }
        Ok(())
    }

    /// Row group `i` of `file` as the next group of the table, bytes copied as they are.
    fn copy_group(
        &mut self,
        file: &File,
        meta: &ParquetMetaData,
        i: usize,
    ) -> Result<(), SweepError> {
        let rg = meta.row_group(i);
        let page_index = meta.page_index();
        let out = self.out;
        let mut rg_out = self
            .file_writer
            .next_row_group()
            .map_err(|e| OutputError::parquet(out, e))?;
        for (c, column) in rg.columns().iter().enumerate() {
            let close = ColumnCloseResult {
                bytes_written: column.compressed_size() as u64,
                rows_written: rg.num_rows() as u64,
                metadata: column.clone(),
                bloom_filter: None,
                column_index: page_index.and_then(|x| x.column_index(i, c).cloned()),
                offset_index: page_index.and_then(|x| x.offset_index(i, c).cloned()),
            };
            rg_out
                .append_column(file, close)
                .map_err(|e| OutputError::parquet(self.out, e))?;
        }
        rg_out.close().map_err(|e| self.parquet(e))?;
        Ok(())
    }

    /// Decodes row group `i` of `file` into the column writers of grid group `g`.
    fn reencode_group(
        &mut self,
        path: &Path,
        file: &File,
        meta: &Arc<ParquetMetaData>,
        i: usize,
        g: u64,
    ) -> Result<(), SweepError> {
        if self.pending.is_none() {
            let index = self.file_writer.flushed_row_groups().len();
            let writers = self
                .factory
                .create_column_writers(index)
                .map_err(|e| self.parquet(e))?;
            self.pending = Some(Pending { group: g, writers });
        }
        let arrow_meta = ArrowReaderMetadata::try_new(meta.clone(), ArrowReaderOptions::new())
            .map_err(|e| OutputError::parquet(path, e))?;
        let handle = file
            .try_clone()
            .map_err(|e| OutputError::io(path, "cannot reopen", e))?;
        let reader = ParquetRecordBatchReaderBuilder::new_with_metadata(handle, arrow_meta)
            .with_row_groups(vec![i])
            .with_batch_size(REENCODE_BATCH)
            .build()
            .map_err(|e| OutputError::parquet(path, e))?;
        let pending = self.pending.as_mut().expect("pending group");
        for batch in reader {
            let batch = batch.map_err(|e| OutputError::arrow(path, e))?;
            let mut writers = pending.writers.iter_mut();
            for (field, column) in self.schema.fields().iter().zip(batch.columns()) {
                for leaf in
                    compute_leaves(field, column).map_err(|e| OutputError::parquet(path, e))?
                {
                    writers
                        .next()
                        .expect("one writer per leaf")
                        .write(&leaf)
                        .map_err(|e| OutputError::parquet(self.out, e))?;
                }
            }
        }
        Ok(())
    }

    /// Closes the group being encoded, if any, and appends it to the table.
    fn flush_pending(&mut self) -> Result<(), SweepError> {
        let Some(pending) = self.pending.take() else {
            return Ok(());
        };
        let out = self.out;
        let mut rg_out = self
            .file_writer
            .next_row_group()
            .map_err(|e| OutputError::parquet(out, e))?;
        for w in pending.writers {
            let chunk = w.close().map_err(|e| OutputError::parquet(self.out, e))?;
            chunk
                .append_to_row_group(&mut rg_out)
                .map_err(|e| OutputError::parquet(self.out, e))?;
        }
        rg_out
            .close()
            .map_err(|e| OutputError::parquet(self.out, e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parts::{PartsDir, part_ranges};
    use crate::piece::STUDY_HASH_KEY;
    use crate::testutil::{TempDir, layout, sample_rows};
    use crate::{RunsWriter, data_digest};
    use splash_core::RowSink;

    fn group_rows(path: &Path) -> Vec<u64> {
        row_group_rows(path).unwrap()
    }

    /// Parts of every size, and pieces cut anywhere, join into the same data and the same
    /// row groups as one streamed table: the copy path, the re-encode path and a mix.
    #[test]
    fn joined_pieces_equal_one_streamed_table() {
        let tmp = TempDir::new("concat");
        let r = ROW_GROUP_ROWS as u64;
        let total = 2 * r + 1000;
        let rows = sample_rows(total as usize);
        let meta = vec![(STUDY_HASH_KEY.to_string(), "h".to_string())];
        let mut w = RunsWriter::create(tmp.path(), layout(), meta.clone()).unwrap();
        for c in rows.chunks(10_000) {
            w.write_rows(c).unwrap();
        }
        let whole = w.finish().unwrap();
        let expected = data_digest(&whole, &[]).unwrap();
        assert_eq!(group_rows(&whole), [r, r, 1000]);

        // (name, part size, cut points of the pieces): whole groups copied; small parts
        // re-encoded; two pieces cut inside a group (one group of each kind).
        let cases: [(&str, u64, &[u64]); 3] = [
            ("copy", r, &[]),
            ("small-parts", r / 4, &[]),
            ("cut", r, &[r + 17]),
        ];
        for (name, part, cuts) in cases {
            let mut bounds = vec![0];
            bounds.extend_from_slice(cuts);
            bounds.push(total);
            let mut pieces = Vec::new();
            for (k, b) in bounds.windows(2).enumerate() {
                let dir = PartsDir::open(&tmp.path().join(format!("{name}-{k}"))).unwrap();
                let todo = part_ranges(part, b[0]..b[1]);
                let mut pw = dir.writer(part, todo, layout(), meta.clone());
                for c in rows[b[0] as usize..b[1] as usize].chunks(7_777) {
                    pw.write_rows(c).unwrap();
                }
                pieces.extend(pw.finish().unwrap());
            }
            let out = concat_pieces(
                &pieces,
                &tmp.path().join(name),
                "runs.parquet",
                &layout(),
                meta.clone(),
            )
            .unwrap();
            assert_eq!(data_digest(&out, &[]).unwrap(), expected, "{name}");
            assert_eq!(group_rows(&out), [r, r, 1000], "{name}");
            let got = crate::read_metadata(&out).unwrap();
            assert_eq!(got[0], meta[0], "{name}: the caller's metadata");
        }
    }

    #[test]
    fn pieces_with_a_gap_are_refused() {
        let tmp = TempDir::new("concat-gap");
        let dir = PartsDir::open(&tmp.path().join("p")).unwrap();
        let rows = sample_rows(40);
        let meta = vec![(STUDY_HASH_KEY.to_string(), "h".to_string())];
        let mut w = dir.writer(8, vec![0..8, 16..24], layout(), meta.clone());
        w.write_rows(&rows[0..8]).unwrap();
        w.write_rows(&rows[16..24]).unwrap();
        let pieces = w.finish().unwrap();
        let err = concat_pieces(&pieces, tmp.path(), "out.parquet", &layout(), meta).unwrap_err();
        assert!(matches!(
            err,
            SweepError::NotContiguous {
                start: 16,
                previous_end: 8,
                ..
            }
        ));
        assert!(!tmp.path().join("out.parquet").exists());
        assert!(!tmp.path().join("out.parquet.partial").exists());
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use crate::parts::{PartsDir, part_ranges};
    use crate::piece::STUDY_HASH_KEY;
    use crate::testutil::{TempDir, layout, sample_rows};
    use splash_core::RowSink;

    /// Time of joining 10^6 rows of whole-row-group parts (the copy path) and of parts an
    /// eighth of a row group (the re-encode path), best of three. Run in release:
    /// `cargo test --release -p splash-output join_rate -- --ignored --nocapture`.
    #[test]
    #[ignore = "timing; run in release"]
    fn join_rate_1e6_rows() {
        let rows = sample_rows(1_000_000);
        let layout = layout();
        let meta = vec![(STUDY_HASH_KEY.to_string(), "h".to_string())];
        for part in [ROW_GROUP_ROWS as u64, ROW_GROUP_ROWS as u64 / 8] {
            let tmp = TempDir::new("join-rate");
            let dir = PartsDir::open(&tmp.path().join("parts")).unwrap();
            let mut w = dir.writer(
                part,
                part_ranges(part, 0..1_000_000),
                layout.clone(),
                meta.clone(),
            );
            for c in rows.chunks(8192) {
                w.write_rows(c).unwrap();
            }
            let pieces = w.finish().unwrap();
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let t0 = std::time::Instant::now();
                concat_pieces(&pieces, tmp.path(), "runs.parquet", &layout, meta.clone()).unwrap();
                best = best.min(t0.elapsed().as_secs_f64());
            }
            println!("join of {} parts of {part} runs: {best:.3} s", pieces.len());
        }
    }
}
