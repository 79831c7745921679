//! A study's result directory, `<out>/<name>/`: the files Splash writes there, the study each
//! of its tables was computed from (its study hash), and clearing them (`--force`). A run
//! refuses to overwrite the result of another study file, or to leave such a result's
//! envelope or figures beside its own runs.

use std::path::{Path, PathBuf};

use splash_output::{RUNS_FILE, RunsFooter, SOBOL_FILE, SUMMARY_FILE};

use crate::SweepError;
use crate::piece::STUDY_HASH_KEY;
use crate::run::PARTS_DIR;
use crate::shards::SHARDS_DIR;

/// `splash envelope`'s table.
pub const ENVELOPE_FILE: &str = "envelope.parquet";
/// `splash envelope`'s figure.
pub const ENVELOPE_FIGURE: &str = "envelope.png";
/// `splash scaling`'s table.
pub const SCALING_FILE: &str = "scaling.parquet";
/// `splash scaling`'s figure.
pub const SCALING_FIGURE: &str = "scaling.png";
/// The histogram of peak_g beside runs.parquet.
pub const PEAK_FIGURE: &str = "peak_g.png";

/// The tables Splash writes in a result directory, each carrying its study hash.
pub const RESULT_TABLES: [&str; 5] = [
    RUNS_FILE,
    SUMMARY_FILE,
    SOBOL_FILE,
    ENVELOPE_FILE,
    SCALING_FILE,
];

/// The figures Splash writes there (and `history-*.png`).
pub const RESULT_FIGURES: [&str; 3] = [PEAK_FIGURE, ENVELOPE_FIGURE, SCALING_FIGURE];

/// Each table of [`RESULT_TABLES`] in `dir` and the study hash it records (`None` when it
/// records none, or cannot be read: then it is not known to be this study's).
pub fn recorded_hashes(dir: &Path) -> Vec<(PathBuf, Option<String>)> {
    RESULT_TABLES
        .iter()
        .map(|name| dir.join(name))
        .filter(|path| path.exists())
        .map(|path| {
            let footer = RunsFooter::read(&path).ok();
            let hash = footer.and_then(|f| f.get(STUDY_HASH_KEY).map(str::to_owned));
            (path, hash)
        })
        .collect()
}

/// The first table in `dir` that is not of the study hashing to `hash`, as the error a run
/// over it gives.
pub fn check_same_study(dir: &Path, hash: &str) -> Result<(), SweepError> {
    match recorded_hashes(dir)
        .into_iter()
        .find(|(_, h)| h.as_deref() != Some(hash))
    {
        None => Ok(()),
        Some((table, found)) => Err(SweepError::OtherResult {
            dir: dir.to_path_buf(),
            table,
            found: found.unwrap_or_else(|| "none".to_owned()),
            expected: hash.to_owned(),
        }),
    }
}

/// Deletes every file and directory Splash writes in `dir` (its tables, figures,
/// `history-*.png`, `shards/` and `.parts/`), and nothing else; returns what it deleted.
pub fn clear(dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let mut removed = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(removed);
    };
    for entry in entries {
        let entry = entry.map_err(|e| SweepError::io(dir, "cannot list", e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        let ours_file = RESULT_TABLES.contains(&name.as_str())
            || RESULT_FIGURES.contains(&name.as_str())
            || (name.starts_with("history-") && name.ends_with(".png"));
        if ours_file {
            std::fs::remove_file(&path).map_err(|e| SweepError::io(&path, "cannot remove", e))?;
        } else if name == SHARDS_DIR || name == PARTS_DIR {
            std::fs::remove_dir_all(&path)
                .map_err(|e| SweepError::io(&path, "cannot remove", e))?;
        } else {
            continue;
        }
        removed.push(path);
    }
    removed.sort();
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use splash_output::testutil::TempDir;
    use splash_output::{Column, write_table};

    fn table(dir: &Path, name: &str, hash: Option<&str>) {
        let meta: Vec<(String, String)> = hash
            .map(|h| vec![(STUDY_HASH_KEY.to_string(), h.to_string())])
            .unwrap_or_default();
        write_table(dir, name, &[("x", Column::U64(vec![1]))], &meta).unwrap();
    }

    #[test]
    fn a_table_of_another_study_or_of_none_is_refused() {
        let dir = TempDir::new("result-dir");
        assert!(check_same_study(dir.path(), "fnv1a64:a").is_ok(), "empty");
        table(dir.path(), RUNS_FILE, Some("fnv1a64:a"));
        assert!(check_same_study(dir.path(), "fnv1a64:a").is_ok());
        table(dir.path(), ENVELOPE_FILE, Some("fnv1a64:b"));
        let e = check_same_study(dir.path(), "fnv1a64:a").unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("envelope.parquet has study hash fnv1a64:b"),
            "{text}"
        );
        assert!(text.contains("--force"), "{text}");
        table(dir.path(), ENVELOPE_FILE, None);
        let e = check_same_study(dir.path(), "fnv1a64:a").unwrap_err();
        assert!(e.to_string().contains("study hash none"), "{e}");
    }

    #[test]
    fn clear_removes_what_splash_wrote_and_nothing_else() {
        let dir = TempDir::new("result-clear");
        table(dir.path(), RUNS_FILE, Some("h"));
        table(dir.path(), ENVELOPE_FILE, Some("h"));
        for f in [
            PEAK_FIGURE,
            "history-3-rigid-vk.png",
            "notes.txt",
            "mine.parquet",
        ] {
            std::fs::write(dir.path().join(f), b"x").unwrap();
        }
        std::fs::create_dir_all(dir.path().join(SHARDS_DIR).join("x")).unwrap();
        let removed = clear(dir.path()).unwrap();
        assert_eq!(removed.len(), 5, "{removed:?}");
        let mut left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, ["mine.parquet", "notes.txt"]);
    }
}
