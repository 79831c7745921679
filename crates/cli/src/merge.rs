//! `splash merge DIR`: checks every shard of a sweep against its manifest and joins them
//! into `DIR/runs.parquet`, then writes the summary and the figure as `splash run` does.
//!
//! Nothing is written unless every shard is there and sound. Otherwise the missing and
//! unusable shards are listed by index in Slurm's array syntax (`missing shards: 3,7-9`), so
//! that the line can be pasted into `sbatch --array=` or `scripts/slurm/submit.sh --shards`.

use anyhow::{Context, Result};
use splash_output::{
    MANIFEST_FILE, Manifest, PieceProblem, PieceSpec, RUNS_FILE, SHARD_KEY, SHARDS_DIR, Shard,
    check_piece, concat_pieces, format_index_list,
};
use splash_study::Study;
use std::path::Path;
use std::time::Instant;

use crate::sweep::{StudyTables, provenance};

/// Why one shard cannot be merged.
enum Unusable {
    /// No shard file; an interrupted run of it left `parts` part files.
    Missing { parts: usize },
    /// A shard file that failed the check.
    Bad(PieceProblem),
}

/// Runs `splash merge DIR`; returns the exit code (0 merged and every run ok, 1 some runs not
/// ok or shards missing or unusable, 2 not a sharded sweep). Errors are failures to write.
pub fn merge(dir: &Path) -> Result<i32> {
    let started = Instant::now();
    let shards_dir = dir.join(SHARDS_DIR);
    let manifest_path = shards_dir.join(MANIFEST_FILE);
    if !manifest_path.exists() {
        eprintln!(
            "error: {} does not exist: {} is not the output of a sharded sweep \
             (`splash run STUDY.toml --shard K/N` writes it)",
            manifest_path.display(),
            dir.display()
        );
        return Ok(crate::EXIT_BAD_INPUT);
    }
    let manifest = match Manifest::read(&manifest_path) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(crate::EXIT_BAD_INPUT);
        }
    };
    // The study comes from the manifest's copy of its text, so the merge needs neither the
    // file nor the directory it was in (except for a list design's CSV, checked by the hash).
    let study = match Study::from_toml_str(&manifest.study_toml, &manifest.study_dir) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: the study in {}: {e}", manifest_path.display());
            return Ok(crate::EXIT_BAD_INPUT);
        }
    };
    let t = StudyTables::new(&study)?;
    if t.hash != manifest.study_hash
        || study.n_points() != manifest.points
        || t.n_models() != manifest.models
    {
        eprintln!(
            "error: {}: the study it records now hashes to {} with {} runs, not {} with {} \
             (has its list file changed?)",
            manifest_path.display(),
            t.hash,
            t.total_runs(),
            manifest.study_hash,
            manifest.runs()
        );
        return Ok(crate::EXIT_BAD_INPUT);
    }

    let mut pieces = Vec::new();
    let mut unusable: Vec<(Shard, Unusable)> = Vec::new();
    for index in 1..=manifest.shards {
        let shard = Shard {
            index,
            count: manifest.shards,
        };
        let path = shards_dir.join(shard.file_name());
        if !path.exists() {
            let parts = count_parts(&shards_dir.join(shard.parts_dir_name()));
            unusable.push((shard, Unusable::Missing { parts }));
            continue;
        }
        let runs = shard.runs(manifest.points, manifest.models);
        let key = shard.to_string();
        let keys = [(SHARD_KEY, key.as_str())];
        let spec = PieceSpec {
            study_hash: &t.hash,
            runs: &runs,
            layout: &t.layout,
            keys: &keys,
        };
        match check_piece(&path, &spec) {
            Ok(piece) => pieces.push(piece),
            Err(problem) => unusable.push((shard, Unusable::Bad(problem))),
        }
    }

    if !unusable.is_empty() {
        for (shard, why) in &unusable {
            let path = shards_dir.join(shard.file_name());
            match why {
                Unusable::Missing { parts: 0 } => {
                    eprintln!("shard {shard}: missing ({})", path.display())
                }
                Unusable::Missing { parts } => eprintln!(
                    "shard {shard}: missing; an interrupted run left {parts} parts \
                     (`--resume` continues it)"
                ),
                Unusable::Bad(problem) => {
                    eprintln!("shard {shard}: unusable: {} {problem}", path.display())
                }
            }
        }
        let list: Vec<u64> = unusable.iter().map(|(s, _)| s.index).collect();
        eprintln!(
            "error: {} of {} shards are missing or unusable; nothing was merged",
            list.len(),
            manifest.shards
        );
        eprintln!("missing shards: {}", format_index_list(&list));
        return Ok(crate::EXIT_RUNS_FAILED);
    }

    let builds: Vec<&str> = {
        let mut seen = Vec::new();
        for p in &pieces {
            if let Some(c) = p.get("splash.commit")
                && !seen.contains(&c)
            {
                seen.push(c);
            }
        }
        seen
    };
    if builds.len() > 1 {
        eprintln!(
            "warning: the shards were computed by {} builds of splash ({}); if they differ in \
             the models, so may the data",
            builds.len(),
            builds.join(", ")
        );
    }

    let runs = 0..manifest.runs();
    let tally = pieces
        .iter()
        .fold(splash_core::Tally::default(), |a, p| a.merged(&p.tally));
    let extra = vec![("splash.shards".to_string(), manifest.shards.to_string())];
    let metadata = t.metadata(&pieces, &runs, &tally, &extra);
    let table = concat_pieces(&pieces, dir, RUNS_FILE, &t.layout, metadata.clone())
        .with_context(|| format!("joining the shards into {}", dir.join(RUNS_FILE).display()))?;
    let (summary, figure, sobol) = crate::summarize(&study, &table, provenance(&metadata))?;
    let report = crate::RunReport {
        tally,
        seconds: started.elapsed().as_secs_f64(),
        threads: 1,
        runs: table,
        summary,
        figure,
        sobol,
    };
    println!(
        "study {}: merged {} shards, {} runs, in {:.2} s",
        study.name(),
        manifest.shards,
        tally.runs,
        report.seconds
    );
    crate::print_status(&tally);
    report.print_files();
    Ok(if tally.not_ok() > 0 {
        crate::EXIT_RUNS_FAILED
    } else {
        crate::EXIT_OK
    })
}

/// Part files in a shard's scratch directory (0 when there is none): a shard that is missing
/// but has parts was interrupted, and `--resume` continues it rather than starting over.
fn count_parts(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |entries| {
        entries
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.starts_with("part-") && n.ends_with(".parquet"))
            .count()
    })
}
