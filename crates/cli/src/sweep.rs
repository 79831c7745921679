//! `splash run` as a sequence of durable parts: the whole study into runs.parquet, or one
//! shard (`--shard K/N`) into `shards/shard-KKKKK-of-NNNNN.parquet`, either of them resumable
//! (`--resume`) after the process was killed at any moment.
//!
//! Both go the same way: the runs are cut into parts (`splash_output::part_ranges`), each
//! part is committed as its own small runs table in a scratch directory as soon as it is
//! complete, and when all are there they are joined into the final table, which replaces any
//! earlier one in one rename, and the scratch directory is removed. Without `--resume` a
//! scratch directory holding parts is an error: an interrupted run is neither reused nor
//! thrown away unless the user says which.

use anyhow::{Context, Result};
use splash_core::Model;
use splash_core::Tally;
use splash_output::{
    MANIFEST_FILE, Manifest, PartsDir, Piece, PieceSpec, RUNS_FILE, RunsLayout, SHARD_KEY,
    SHARDS_DIR, STATUS_COUNTS_KEY, STUDY_HASH_KEY, Scan, Shard, SweepError, check_piece,
    concat_pieces, format_status_counts, part_ranges, part_runs, range_metadata,
};
use splash_runner::Plan;
use splash_study::Study;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Name of the scratch directory of an unsharded run, inside `<out>/<name>/`.
pub const PARTS_DIR: &str = ".parts";

/// How `splash run` was asked to run.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions {
    /// Worker threads (default: one per core).
    pub threads: Option<usize>,
    /// Draw a progress bar (when stderr is a terminal).
    pub progress: bool,
    /// Continue an interrupted run: keep its checked parts, compute the rest.
    pub resume: bool,
}

/// The study hash: FNV-1a (64-bit) of the study file's text and, for a list design, of its
/// CSV file's bytes, each preceded by its length so that no two inputs share a stream.
/// Every part, shard and manifest carries it, so that nothing computed from one version of
/// a study is ever joined with another's.
pub fn study_hash(study: &Study) -> Result<String> {
    let meta = study.metadata();
    let get = |k: &str| {
        meta.iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
    };
    let text = get("splash.study_toml").context("the study's metadata has no text")?;
    let mut h = Fnv::new();
    h.field(text.as_bytes());
    if let Some(list) = get("splash.list_file") {
        let bytes = std::fs::read(&list).with_context(|| format!("reading {list}"))?;
        h.field(&bytes);
    }
    Ok(format!("fnv1a64:{:016x}", h.0))
}

/// FNV-1a, 64-bit: stable across platforms, builds and Rust versions, unlike std's hasher.
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn field(&mut self, b: &[u8]) {
        self.bytes(&(b.len() as u64).to_le_bytes());
        self.bytes(b);
    }
}

/// The exit code of a failed `splash run`: 2 when nothing was run because the command
/// conflicts with what is on disk (an interrupted run without `--resume`, a manifest of
/// another sweep, another process on the same parts), 1 otherwise.
pub fn exit_code_of(e: &anyhow::Error) -> i32 {
    match e.downcast_ref::<SweepError>() {
        Some(
            SweepError::Interrupted { .. }
            | SweepError::ManifestMismatch { .. }
            | SweepError::OtherStudy { .. }
            | SweepError::Locked { .. },
        ) => crate::EXIT_BAD_INPUT,
        _ => crate::EXIT_RUNS_FAILED,
    }
}

/// The study's models, its layout and its hash: what every table of it is checked against.
pub(crate) struct StudyTables<'a> {
    pub study: &'a Study,
    pub models: Vec<&'a dyn Model>,
    pub layout: RunsLayout,
    pub hash: String,
}

impl<'a> StudyTables<'a> {
    pub fn new(study: &'a Study) -> Result<StudyTables<'a>> {
        Ok(StudyTables {
            study,
            models: crate::models_of(study),
            layout: RunsLayout {
                models: study.models().to_vec(),
                inputs: study.columns(),
            },
            hash: study_hash(study)?,
        })
    }

    pub fn n_models(&self) -> u64 {
        self.models.len() as u64
    }

    pub fn total_runs(&self) -> u64 {
        self.study.n_points() * self.n_models()
    }

    /// The final table's metadata: the study's provenance, the builds and thread counts that
    /// computed its pieces (each listed once, normally one of each), the study hash, `extra`
    /// (a shard's index), its run range and status counts.
    pub fn metadata(
        &self,
        pieces: &[Piece],
        runs: &Range<u64>,
        tally: &Tally,
        extra: &[(String, String)],
    ) -> Vec<(String, String)> {
        let distinct = |key: &str| {
            let mut seen: Vec<&str> = Vec::new();
            for v in pieces.iter().filter_map(|p| p.get(key)) {
                for v in v.split(',') {
                    if !seen.contains(&v) {
                        seen.push(v);
                    }
                }
            }
            seen.join(",")
        };
        let mut m = self.study.metadata();
        m.push(("splash.version".into(), distinct("splash.version")));
        m.push(("splash.commit".into(), distinct("splash.commit")));
        m.push(("splash.threads".into(), distinct("splash.threads")));
        m.push((STUDY_HASH_KEY.into(), self.hash.clone()));
        m.extend(extra.iter().cloned());
        m.extend(range_metadata(runs));
        m.push((STATUS_COUNTS_KEY.into(), format_status_counts(tally)));
        m
    }
}

/// The provenance of a table without the keys that describe it as a piece (its range and
/// counts): what the summary's metadata repeats.
pub(crate) fn provenance(metadata: &[(String, String)]) -> Vec<(String, String)> {
    let piece_keys = [
        splash_output::FIRST_RUN_KEY,
        splash_output::END_RUN_KEY,
        STATUS_COUNTS_KEY,
    ];
    metadata
        .iter()
        .filter(|(k, _)| !piece_keys.contains(&k.as_str()))
        .cloned()
        .collect()
}

/// One table computed (or found complete).
pub(crate) struct TableDone {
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

/// Computes the runs `runs` of the study into `<dir>/<name>` through the parts directory
/// `parts_path`, resuming if asked; `extra` are metadata keys the table and its parts must
/// carry (a shard's `splash.shard`).
fn compute_table(
    t: &StudyTables<'_>,
    dir: &Path,
    name: &str,
    parts_path: &Path,
    runs: Range<u64>,
    extra: Vec<(String, String)>,
    opts: &RunOptions,
) -> Result<TableDone> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    let threads = pool.current_num_threads();
    let target = dir.join(name);
    let parts = PartsDir::open(parts_path)?;
    let leftovers = parts.leftovers()?;
    if leftovers > 0 && !opts.resume {
        return Err(SweepError::Interrupted {
            dir: parts_path.to_path_buf(),
            parts: leftovers,
        }
        .into());
    }
    let keys: Vec<(&str, &str)> = extra
        .iter()
        .map(|(k, v)| (k.as_str(), v.as_str()))
        .collect();
    let spec = PieceSpec {
        study_hash: &t.hash,
        runs: &runs,
        layout: &t.layout,
        keys: &keys,
    };

    // Killed after the table was renamed into place but before the scratch directory went:
    // the table is complete, and a resume has nothing to compute.
    if opts.resume && leftovers == 0 && target.exists() {
        match check_piece(&target, &spec) {
            Ok(piece) => {
                parts.remove()?;
                eprintln!("resume: {} is already complete", target.display());
                return Ok(TableDone {
                    table: target,
                    tally: piece.tally,
                    kept: runs.end - runs.start,
                    metadata: piece.metadata,
                    threads,
                });
            }
            Err(problem) => eprintln!(
                "resume: {} will be computed again: it {problem}",
                target.display()
            ),
        }
    }

    // The models' mean cost, not the sum: a part is a range of runs, whatever their model.
    // Sized for the study's first point: a model's cost follows the study's settings (sph's
    // resolution), which every point shares.
    let mean_cost = if t.study.n_points() == 0 {
        0.0
    } else {
        let first = t.study.point(0);
        t.models.iter().map(|m| m.cost_hint_s(&first)).sum::<f64>() / t.n_models() as f64
    };
    let part = part_runs(mean_cost);
    let scan = if opts.resume {
        parts.scan(part, runs.clone(), &spec)?
    } else {
        Scan {
            todo: part_ranges(part, runs.clone()),
            ..Scan::default()
        }
    };
    for (path, why) in &scan.discarded {
        eprintln!("resume: discarded {}: it {why}", path.display());
    }
    let kept = scan.tally().runs;
    if opts.resume && !scan.done.is_empty() {
        eprintln!(
            "resume: kept {} parts ({kept} runs) of an interrupted run; computing {} parts",
            scan.done.len(),
            scan.todo.len()
        );
    }

    let mut part_metadata = vec![
        (STUDY_HASH_KEY.to_string(), t.hash.clone()),
        ("splash.version".into(), env!("CARGO_PKG_VERSION").into()),
        ("splash.commit".into(), env!("SPLASH_COMMIT").into()),
        ("splash.threads".into(), threads.to_string()),
    ];
    // The parts carry the shard's keys too: `scan` checks them as it checks the table.
    part_metadata.extend(extra.iter().cloned());
    let writer = parts.writer(part, scan.todo.clone(), t.layout.clone(), part_metadata);
    let bar = crate::progress_bar(runs.end - runs.start, !opts.progress);
    bar.set_position(kept);
    let plan = Plan {
        models: &t.models,
        n_points: t.study.n_points(),
        point: |i| t.study.point(i),
        columns: &t.layout.inputs,
    };
    let (writer, _) = pool
        .install(|| {
            splash_runner::run_ranges(&plan, &scan.todo, writer, &mut |done| {
                bar.set_position(kept + done)
            })
        })
        .context("running the study")?;
    bar.finish_and_clear();
    let mut pieces = scan.done;
    pieces.extend(writer.finish()?);
    pieces.sort_by_key(|p| p.runs.start);
    let tally = pieces
        .iter()
        .fold(Tally::default(), |acc, p| acc.merged(&p.tally));
    let metadata = t.metadata(&pieces, &runs, &tally, &extra);
    let table = concat_pieces(&pieces, dir, name, &t.layout, metadata.clone())
        .with_context(|| format!("joining the parts into {}", target.display()))?;
    parts.remove()?;
    Ok(TableDone {
        table,
        metadata,
        tally,
        kept,
        threads,
    })
}

/// `splash run STUDY [--resume]`: the whole study into `<out>/<name>/runs.parquet`, then the
/// summary and the figure.
pub fn run_whole(study: &Study, out: &Path, opts: &RunOptions) -> Result<crate::RunReport> {
    let started = Instant::now();
    let t = StudyTables::new(study)?;
    let dir = out.join(study.name());
    let done = compute_table(
        &t,
        &dir,
        RUNS_FILE,
        &dir.join(PARTS_DIR),
        0..t.total_runs(),
        vec![],
        opts,
    )?;
    let (summary, figure, sobol) =
        crate::summarize(study, &done.table, provenance(&done.metadata))?;
    Ok(crate::RunReport {
        tally: done.tally,
        seconds: started.elapsed().as_secs_f64(),
        threads: done.threads,
        runs: done.table,
        summary,
        figure,
        sobol,
    })
}

/// `splash run STUDY --shard K/N [--resume]`: the shard's runs into
/// `<out>/<name>/shards/shard-KKKKK-of-NNNNN.parquet`, after writing or checking the sweep's
/// manifest. Returns the exit code.
pub fn run_shard(
    study: &Study,
    study_path: &Path,
    out: &Path,
    shard: Shard,
    opts: &RunOptions,
) -> Result<i32> {
    let started = Instant::now();
    let t = StudyTables::new(study)?;
    let shards = out.join(study.name()).join(SHARDS_DIR);
    std::fs::create_dir_all(&shards).with_context(|| format!("creating {}", shards.display()))?;
    let study_dir = std::fs::canonicalize(study_path)
        .with_context(|| format!("resolving {}", study_path.display()))?
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let text = study
        .metadata()
        .into_iter()
        .find(|(k, _)| k == "splash.study_toml")
        .map(|(_, v)| v)
        .unwrap_or_default();
    let manifest = Manifest {
        study_name: study.name().to_string(),
        study_hash: t.hash.clone(),
        study_toml: text,
        study_dir,
        shards: shard.count,
        points: study.n_points(),
        models: t.n_models(),
        splash_version: env!("CARGO_PKG_VERSION").into(),
        splash_commit: env!("SPLASH_COMMIT").into(),
    };
    manifest.write_or_check(&shards.join(MANIFEST_FILE), &shard.index.to_string())?;
    let runs = shard.runs(study.n_points(), t.n_models());
    let done = compute_table(
        &t,
        &shards,
        &shard.file_name(),
        &shards.join(shard.parts_dir_name()),
        runs.clone(),
        vec![(SHARD_KEY.to_string(), shard.to_string())],
        opts,
    )?;
    let secs = started.elapsed().as_secs_f64();
    let points = shard.points(study.n_points());
    println!(
        "study {} shard {shard}: {} runs (points {}..{}) in {secs:.2} s on {} threads",
        study.name(),
        done.tally.runs,
        points.start,
        points.end,
        done.threads
    );
    crate::print_status(&done.tally);
    if done.kept > 0 {
        println!("  kept       {} runs from an interrupted run", done.kept);
    }
    println!("  shard      {}", done.table.display());
    println!(
        "  then       splash merge {} (once all {} shards are done)",
        shards.parent().unwrap_or(&shards).display(),
        shard.count
    );
    Ok(if done.tally.not_ok() > 0 {
        crate::EXIT_RUNS_FAILED
    } else {
        crate::EXIT_OK
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(text: &str) -> Study {
        Study::from_toml_str(text, Path::new(".")).unwrap()
    }

    const S: &str = r#"
name = "h"
models = ["rigid-vk"]
[body]
shape = "sphere"
radius = "24 in"
[design]
kind = "grid"
[parameters]
velocity = { levels = ["5 ft/s", "6 ft/s"] }
weight = "30 lb"
"#;

    /// The hash sees every byte of the study file (a comment too: the file is what is
    /// recorded) and nothing else.
    #[test]
    fn the_study_hash_follows_the_file() {
        let h = study_hash(&study(S)).unwrap();
        assert!(h.starts_with("fnv1a64:") && h.len() == 8 + 16, "{h}");
        assert_eq!(h, study_hash(&study(S)).unwrap());
        assert_ne!(h, study_hash(&study(&format!("{S}# note\n"))).unwrap());
        assert_ne!(
            h,
            study_hash(&study(&S.replace("6 ft/s", "7 ft/s"))).unwrap()
        );
    }
}
