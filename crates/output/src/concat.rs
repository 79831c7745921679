//! Joining pieces of a runs table (a sweep's parts or shards: runs tables that each hold a
//! contiguous range of run_ids) into one runs table with the row groups a single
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
use std::io::{Read, Seek, SeekFrom, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::arrow::arrow_reader::{
    ArrowReaderMetadata, ArrowReaderOptions, ParquetRecordBatchReaderBuilder,
};
use parquet::arrow::arrow_writer::{ArrowColumnWriter, ArrowRowGroupWriterFactory, compute_leaves};
use parquet::arrow::{ArrowSchemaConverter, ArrowWriter, add_encoded_arrow_schema_to_metadata};
use parquet::column::writer::ColumnCloseResult;
use parquet::file::metadata::{
    PageIndexPolicy, ParquetMetaData, ParquetMetaDataBuilder, ParquetMetaDataReader,
    ParquetMetaDataWriter,
};
use parquet::file::writer::SerializedFileWriter;

use crate::atomic::PartialFile;
use crate::runs::{runs_schema, writer_properties};
use crate::{OutputError, ROW_GROUP_ROWS};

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
/// `pieces` in order, each a runs table file and the run_ids it holds, with row groups on the
/// grid of [`ROW_GROUP_ROWS`] run_ids, the runs table's columns, and `metadata` (plus the units
/// note) as its key-value and arrow schema metadata. The pieces must follow each other without
/// gap or overlap; they are expected to have been checked (splash-sweep's `check_piece`).
/// Memory: one row group's encoded pages at most, whatever the number of rows.
pub fn concat_runs(
    pieces: &[(&Path, Range<u64>)],
    dir: &Path,
    name: &str,
    metadata: Vec<(String, String)>,
) -> Result<PathBuf, OutputError> {
    for w in pieces.windows(2) {
        if w[1].1.start != w[0].1.end {
            return Err(OutputError::NotContiguous {
                path: w[1].0.to_path_buf(),
                start: w[1].1.start,
                previous_end: w[0].1.end,
            });
        }
    }
    let metadata = crate::with_units_note(metadata);
    let schema = Arc::new(runs_schema().with_metadata(crate::schema_metadata(&metadata)));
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
            total: pieces.first().map_or(0, |p| p.1.start)..pieces.last().map_or(0, |p| p.1.end),
            pending: None,
        };
        for (path, runs) in pieces {
            join.piece(path, runs)?;
        }
        join.flush_pending()?;
        let mut file_writer = join.file_writer;
        file_writer
            .finish()
            .map_err(|e| OutputError::parquet(&partial.partial, e))?;
        partial.commit(file_writer.inner())
    })();
    if result.is_err() {
        partial.discard();
    }
    result
}

/// Makes the runs table `piece`, which holds the runs `runs` with its row groups on the
/// grid, into `<dir>/<name>` without copying it: the piece's footer is written again with
/// `metadata` (plus the units note) as its key-value and arrow schema metadata, exactly as
/// [`concat_runs`] of that one piece would write them, and the file is fsynced and renamed.
/// The piece's name is gone afterwards. The join of a table that is a single part.
///
/// The rows, the row groups and their page indexes stay where they are. Until the new footer
/// is whole the piece is unreadable: a crash there costs the piece (a resume computes it
/// again), never a table that looks complete.
pub fn adopt_runs(
    piece: &Path,
    runs: Range<u64>,
    dir: &Path,
    name: &str,
    metadata: Vec<(String, String)>,
) -> Result<PathBuf, OutputError> {
    let metadata = crate::with_units_note(metadata);
    let schema = runs_schema().with_metadata(crate::schema_metadata(&metadata));
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(piece)
        .map_err(|e| OutputError::io(piece, "cannot open", e))?;
    let parquet = |e| OutputError::parquet(piece, e);
    let meta = ParquetMetaDataReader::new()
        .with_page_index_policy(PageIndexPolicy::Skip)
        .parse_and_finish(&file)
        .map_err(parquet)?;
    let expected = ArrowSchemaConverter::new()
        .convert(&schema)
        .map_err(parquet)?;
    if meta.file_metadata().schema_descr().root_schema() != expected.root_schema() {
        return Err(OutputError::schema(
            piece,
            "*",
            "the piece's parquet schema differs from the runs table's",
        ));
    }
    let mut start = runs.start;
    for (i, rg) in meta.row_groups().iter().enumerate() {
        let end = start + rg.num_rows().max(0) as u64;
        if grid_group(start / ROW_GROUP_ROWS as u64, &runs) != (start..end) {
            return Err(OutputError::schema(
                piece,
                "run_id",
                format!("row group {i} (runs {start}..{end}) is not a row group of the table"),
            ));
        }
        start = end;
    }
    if start != runs.end {
        return Err(OutputError::schema(
            piece,
            "run_id",
            format!("{} rows for runs {runs:?}", start - runs.start),
        ));
    }
    // The key-value pairs as a writer sets them: the pairs, then `ARROW:schema` from the
    // schema that carries them.
    let mut props = writer_properties(&schema, &metadata);
    add_encoded_arrow_schema_to_metadata(&schema, &mut props);
    let meta = ParquetMetaDataBuilder::new_from_metadata(meta)
        .set_key_value_metadata(props.key_value_metadata().cloned())
        .build();
    let mut footer = Vec::new();
    ParquetMetaDataWriter::new(&mut footer, &meta)
        .finish()
        .map_err(parquet)?;
    // The old footer is the file's last 8 + length bytes (length, then "PAR1").
    let io = |what: &'static str| move |e| OutputError::io(piece, what, e);
    let len = file.metadata().map_err(io("cannot stat"))?.len();
    let mut tail = [0u8; 8];
    file.seek(SeekFrom::Start(len.saturating_sub(8)))
        .and_then(|_| file.read_exact(&mut tail))
        .map_err(io("cannot read the footer of"))?;
    let old = u64::from(u32::from_le_bytes(tail[..4].try_into().expect("4 bytes")));
    let data_end = len
        .checked_sub(8 + old)
        .ok_or_else(|| OutputError::schema(piece, "*", "has a footer longer than the file"))?;
    file.set_len(data_end)
        .and_then(|_| file.seek(SeekFrom::Start(data_end)))
        .and_then(|_| file.write_all(&footer))
        .map_err(io("cannot write the footer of"))?;
    PartialFile {
        partial: piece.to_path_buf(),
        target: dir.join(name),
    }
    .commit(&file)
}

/// The runs of row group `g` of the grid ([`ROW_GROUP_ROWS`] run_ids each) within a table
/// of the runs `table`.
fn grid_group(g: u64, table: &Range<u64>) -> Range<u64> {
    let r = ROW_GROUP_ROWS as u64;
    (g * r).max(table.start)..((g + 1) * r).min(table.end)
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
    fn parquet(&self, e: parquet::errors::ParquetError) -> OutputError {
        OutputError::parquet(self.out, e)
    }

    /// The runs of grid group `g` within the table.
    fn group_range(&self, g: u64) -> Range<u64> {
        grid_group(g, &self.total)
    }

    fn piece(&mut self, path: &Path, piece_runs: &Range<u64>) -> Result<(), OutputError> {
        let file = File::open(path).map_err(|e| OutputError::io(path, "cannot open", e))?;
        // The page index is copied with a group, so readers that prune pages keep working.
        let meta: ParquetMetaData = ParquetMetaDataReader::new()
            .with_page_index_policy(PageIndexPolicy::Optional)
            .parse_and_finish(&file)
            .map_err(|e| OutputError::parquet(path, e))?;
        if meta.file_metadata().schema_descr().root_schema()
            != self.file_writer.schema_descr().root_schema()
        {
            return Err(OutputError::schema(
                path,
                "*",
                "the piece's parquet schema differs from the table being joined",
            ));
        }
        let meta = Arc::new(meta);
        let mut start = piece_runs.start;
        for (i, rg) in meta.row_groups().iter().enumerate() {
            let runs = start..start + rg.num_rows() as u64;
            start = runs.end;
            if runs.is_empty() {
                continue;
            }
            let g = runs.start / ROW_GROUP_ROWS as u64;
            if (runs.end - 1) / ROW_GROUP_ROWS as u64 != g {
                return Err(OutputError::schema(
                    path,
                    "run_id",
                    format!("row group {i} (runs {runs:?}) straddles two row groups of the table"),
                ));
            }
            if self.pending.as_ref().is_some_and(|p| p.group != g) {
                self.flush_pending()?;
            }
            if self.pending.is_none() && runs == self.group_range(g) {
                self.copy_group(&file, &meta, i)?;
            } else {
                self.reencode_group(path, &file, &meta, i, g)?;
            }
        }
        if start != piece_runs.end {
            return Err(OutputError::schema(
                path,
                "run_id",
                format!(
                    "{} rows for runs {:?}",
                    start - piece_runs.start,
                    piece_runs
                ),
            ));
        }
        Ok(())
    }

    /// Row group `i` of `file` as the next group of the table, bytes copied as they are.
    fn copy_group(
        &mut self,
        file: &File,
        meta: &ParquetMetaData,
        i: usize,
    ) -> Result<(), OutputError> {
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
    ) -> Result<(), OutputError> {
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
    fn flush_pending(&mut self) -> Result<(), OutputError> {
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
    use crate::testutil::{TempDir, layout, sample_rows};
    use crate::{RunsWriter, data_digest, read_metadata};
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use splash_core::{Row, RowSink};

    /// Every key-value pair of the footer, `ARROW:schema` included.
    fn all_pairs(path: &Path) -> Vec<(String, Option<String>)> {
        let reader = SerializedFileReader::new(File::open(path).unwrap()).unwrap();
        let kv = reader
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .cloned();
        kv.unwrap_or_default()
            .into_iter()
            .map(|kv| (kv.key, kv.value))
            .collect()
    }

    /// A piece that starts off the grid (as a shard's part does), written by the streaming
    /// writer, adopted as a table: the same rows, row groups and metadata as the join of that
    /// one piece, and the piece's name is gone.
    #[test]
    fn an_adopted_piece_is_its_join() {
        let tmp = TempDir::new("adopt");
        let r = ROW_GROUP_ROWS as u64;
        let runs = r - 1000..2 * r + 500;
        let mut rows = sample_rows(runs.end as usize);
        rows.drain(..runs.start as usize);
        let piece_meta = vec![("splash.part".to_string(), "yes".to_string())];
        // Chunks across the grid's lines, and chunks that end on them: cut on the grid alike.
        let across: Vec<&[Row]> = rows.chunks(30_000).collect();
        let on = vec![
            &rows[..1000],
            &rows[1000..1000 + r as usize],
            &rows[1000 + r as usize..],
        ];
        let mut pieces = Vec::new();
        for (k, chunks) in [across, on].into_iter().enumerate() {
            let name = format!("piece-{k}.parquet");
            let mut w =
                RunsWriter::create_named(tmp.path(), &name, layout(), piece_meta.clone()).unwrap();
            for c in chunks {
                w.write_rows(c).unwrap();
            }
            let piece = w.finish().unwrap();
            assert_eq!(
                row_group_rows(&piece).unwrap(),
                [1000, r, 500],
                "cut on the grid"
            );
            pieces.push(piece);
        }
        let piece = pieces.pop().unwrap();

        let meta = vec![
            ("splash.seed".to_string(), "7".to_string()),
            ("splash.status_counts".to_string(), "ok=1".to_string()),
        ];
        let joined = concat_runs(
            &[(piece.as_path(), runs.clone())],
            tmp.path(),
            "joined.parquet",
            meta.clone(),
        )
        .unwrap();
        let adopted =
            adopt_runs(&piece, runs.clone(), tmp.path(), "adopted.parquet", meta).unwrap();
        assert!(!piece.exists());
        assert_eq!(
            data_digest(&adopted, &[]).unwrap(),
            data_digest(&joined, &[]).unwrap()
        );
        assert_eq!(
            row_group_rows(&adopted).unwrap(),
            row_group_rows(&joined).unwrap()
        );
        assert_eq!(all_pairs(&adopted), all_pairs(&joined));
        assert_eq!(read_metadata(&adopted).unwrap()[0].0, "splash.seed");
    }

    /// A piece whose groups are not the table's, or whose rows are not its runs, is refused
    /// and left as it was.
    #[test]
    fn a_piece_off_the_grid_is_not_adopted() {
        let tmp = TempDir::new("adopt-refused");
        let rows = sample_rows(3000);
        let mut w =
            RunsWriter::create_named(tmp.path(), "piece.parquet", layout(), vec![]).unwrap();
        w.write_rows(&rows).unwrap();
        let piece = w.finish().unwrap();
        let before = std::fs::read(&piece).unwrap();
        // One row too many, and a group across the grid's line at R.
        let r = ROW_GROUP_ROWS as u64;
        for runs in [0..2999, r - 10..r + 2990] {
            let e = adopt_runs(&piece, runs, tmp.path(), "t.parquet", vec![]).unwrap_err();
            assert!(e.to_string().contains("run_id"), "{e}");
        }
        assert_eq!(std::fs::read(&piece).unwrap(), before);
        assert!(!tmp.path().join("t.parquet").exists());
    }
}
