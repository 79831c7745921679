//! `splash merge DIR`: checks every shard of a sweep against its manifest and joins them
//! into `DIR/runs.parquet` (splash-sweep's `check_shards` and `merge_shards`), then writes the
//! summary and the figure as `splash run` does.
//!
//! Nothing is written unless every shard is there and sound. Otherwise the missing and
//! unusable shards are listed by index in Slurm's array syntax (`missing shards: 3,7-9`), so
//! that the line can be pasted into `sbatch --array=` or `scripts/slurm/submit.sh --shards`.

use anyhow::Result;
use splash_study::Study;
use splash_sweep::{
    MANIFEST_FILE, Manifest, SHARDS_DIR, Shard, Unusable, builds, check_shards, format_index_list,
    merge_shards, summary_metadata,
};
use std::path::Path;
use std::time::Instant;

/// Runs `splash merge DIR`; returns the exit code (0 merged and every run ok, 1 some runs not
/// ok or shards missing or unusable, 2 not a sharded sweep). Errors are failures to write.
pub fn merge(dir: &Path, json: bool) -> Result<i32> {
    let started = Instant::now();
    let (manifest, study) = match sweep_of(dir)? {
        Ok(sweep) => sweep,
        Err(why) => {
            eprintln!("error: {why}");
            return Ok(crate::EXIT_BAD_INPUT);
        }
    };
    let t = crate::sweep::tables(&study)?;
    if !manifest.describes(&t) {
        eprintln!(
            "error: {}: the study it records now hashes to {} with {} runs, not {} with {} \
             (has its list file changed?)",
            dir.join(SHARDS_DIR).join(MANIFEST_FILE).display(),
            t.hash,
            t.total_runs(),
            manifest.study_hash,
            manifest.runs()
        );
        return Ok(crate::EXIT_BAD_INPUT);
    }
    let pieces = match check_shards(&t, dir, &manifest) {
        Ok(pieces) => pieces,
        Err(unusable) => {
            report_unusable(dir, &manifest, &unusable);
            return Ok(crate::EXIT_RUNS_FAILED);
        }
    };
    let builds = builds(&pieces);
    if builds.len() > 1 {
        eprintln!(
            "warning: the shards were computed by {} builds of splash ({}); if they differ in \
             the models, so may the data",
            builds.len(),
            builds.join(", ")
        );
    }

    let done = merge_shards(&t, dir, &manifest, &pieces)?;
    let (summary, figure, sobol) = crate::summarize(
        &study,
        &done.table,
        done.tally.runs,
        summary_metadata(&done.metadata),
    )?;
    let report = crate::RunReport {
        tally: done.tally,
        computed: 0,
        seconds: started.elapsed().as_secs_f64(),
        threads: 1,
        runs: done.table,
        summary,
        figure,
        sobol,
    };
    if json {
        report.print_json(&study)?;
    } else {
        println!(
            "study {}: merged {} shards, {} runs, in {:.2} s",
            study.name(),
            manifest.shards,
            done.tally.runs,
            report.seconds
        );
        crate::print_status(&done.tally);
        report.print_files();
        report.print_headline(&study);
    }
    Ok(if done.tally.not_ok() > 0 {
        crate::EXIT_RUNS_FAILED
    } else {
        crate::EXIT_OK
    })
}

/// The sweep under `dir`: its manifest and the study the manifest records, or why `dir` is not a sweep that can be merged (bad input, not a failure).
fn sweep_of(dir: &Path) -> Result<Result<(Manifest, Study), String>> {
    let manifest_path = dir.join(SHARDS_DIR).join(MANIFEST_FILE);
    if !manifest_path.exists() {
        return Ok(Err(format!(
            "{} does not exist: {} is not the output of a sharded sweep \
             (`splash run STUDY.toml --shard K/N` writes it)",
            manifest_path.display(),
            dir.display()
        )));
    }
    let manifest = match Manifest::read(&manifest_path) {
        Ok(m) => m,
        Err(e) => return Ok(Err(e.to_string())),
    };
    // The study comes from the manifest's copy of its text, so the merge needs neither the
    // file nor the directory it was in (except for a list design's CSV, checked by the hash).
    let study = match Study::from_toml_str(&manifest.study_toml, &manifest.study_dir) {
        Ok(s) => s,
        Err(e) => {
            return Ok(Err(format!(
                "the study in {}: {e}",
                manifest_path.display()
            )));
        }
    };
    Ok(Ok((manifest, study)))
}

/// Each missing or unusable shard and why, then their indices in Slurm's array syntax.
fn report_unusable(dir: &Path, manifest: &Manifest, unusable: &[(Shard, Unusable)]) {
    for (shard, why) in unusable {
        let path = dir.join(SHARDS_DIR).join(shard.file_name());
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
}
