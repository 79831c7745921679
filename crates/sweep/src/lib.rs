//! The durable run of a study: how `splash run` survives being killed at any moment and how a
//! sweep is cut into shards and joined again. A table (the whole study's runs.parquet, or one
//! shard's file) is computed as parts, each committed the moment its last row is in
//! ([`parts`](PartsDir)); a resumed run keeps the parts that pass [`check_piece`] and computes
//! the rest ([`compute_table`]); a sharded sweep writes a [`Manifest`] that
//! [`check_shards`] and [`merge_shards`] check every shard against.
//!
//! Rows become Parquet in splash-output, and runs are fanned over the pool by splash-runner;
//! this crate decides when and where. It knows no study file: the caller describes the study
//! as [`StudyTables`] (provenance, hash, models, layout, the case of each point).
#![deny(missing_docs)]

mod error;
mod join;
mod parts;
mod piece;
mod result_dir;
mod run;
mod sharded;
mod shards;
mod tables;

pub use error::SweepError;
pub use join::concat_pieces;
pub use parts::{PART_WORK_S, PartsDir, PartsWriter, Scan, part_ranges, part_runs};
pub use piece::{
    END_RUN_KEY, FIRST_RUN_KEY, Piece, PieceProblem, PieceSpec, STATUS_COUNTS_KEY, STUDY_HASH_KEY,
    check_piece, format_status_counts, parse_status_counts, range_metadata,
};
pub use result_dir::{
    ENVELOPE_FIGURE, ENVELOPE_FILE, PEAK_FIGURE, RESULT_FIGURES, RESULT_TABLES, SCALING_FIGURE,
    SCALING_FILE, check_same_study, clear, recorded_hashes,
};
pub use run::{Event, PARTS_DIR, RunOptions, TableDone, TableTarget, compute_table};
pub use sharded::{Unusable, builds, check_shards, compute_shard, merge_shards};
pub use shards::{
    MANIFEST_FILE, Manifest, SHARD_KEY, SHARDS_DIR, Shard, ShardParseError, format_index_list,
};
pub use tables::{Build, StudyTables, summary_metadata};
