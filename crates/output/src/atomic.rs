//! Write-to-temp-then-rename, so that no reader ever sees a half-written Parquet file.
//!
//! Parquet puts its index (the footer) at the end of the file: a file cut short by a crash or
//! a full disk has no footer and no reader can open it, and a file with a footer but missing
//! row groups would silently lose runs. So the data go to `<name>.partial`; only after the
//! footer is written and the bytes are fsynced is it renamed over `<name>`. A rename within one
//! directory is atomic on POSIX file systems, and fsyncing the directory afterwards makes the
//! new name itself survive a power cut.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::OutputError;

/// A file being written under a temporary name next to its final name.
#[derive(Debug)]
pub(crate) struct PartialFile {
    /// `<dir>/<name>.partial`, where the bytes go.
    pub partial: PathBuf,
    /// `<dir>/<name>`, what it becomes.
    pub target: PathBuf,
}

impl PartialFile {
    /// Creates `dir` if needed and `<dir>/<name>.partial` (truncating a leftover from a crashed
    /// earlier run, which is unreadable anyway). An existing `<dir>/<name>` is left alone until
    /// `commit` replaces it, so a reader sees the old complete file until the new one is ready.
    pub fn create(dir: &Path, name: &str) -> Result<(PartialFile, File), OutputError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| OutputError::io(dir, "cannot create directory", e))?;
        let target = dir.join(name);
        let partial = dir.join(format!("{name}.partial"));
        let file =
            File::create(&partial).map_err(|e| OutputError::io(&partial, "cannot create", e))?;
        Ok((PartialFile { partial, target }, file))
    }

    /// fsyncs `file` (the partial file, closed by the parquet writer's `finish` but still
    /// open), renames it to the target and fsyncs the directory. Returns the target path.
    pub fn commit(&self, file: &File) -> Result<PathBuf, OutputError> {
        file.sync_all()
            .map_err(|e| OutputError::io(&self.partial, "cannot fsync", e))?;
        std::fs::rename(&self.partial, &self.target).map_err(|e| {
            OutputError::io(
                &self.partial,
                format!("cannot rename to {} from", self.target.display()),
                e,
            )
        })?;
        sync_dir(&self.target)?;
        Ok(self.target.clone())
    }

    /// Removes the partial file (best effort: it is garbage either way, and this runs on error
    /// paths and in `Drop`, where there is no one left to tell).
    pub fn discard(&self) {
        let _ = std::fs::remove_file(&self.partial);
    }
}

/// Creates `dir` (and its parents) so that the new entry survives a power cut: a part
/// committed inside a directory whose own name was never made durable could vanish with it.
pub fn create_dir_durably(dir: &Path) -> Result<(), OutputError> {
    if dir.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, "cannot create directory", e))?;
    sync_dir(dir)
}

/// fsync the directory holding `path`, so the rename is durable. Only Unix lets one open a
/// directory for this; elsewhere the rename's own guarantees are all there is.
pub fn sync_dir(path: &Path) -> Result<(), OutputError> {
    #[cfg(unix)]
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        File::open(dir)
            .and_then(|d| d.sync_all())
            .map_err(|e| OutputError::io(dir, "cannot fsync directory", e))?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}
