//! The crate's one error type. Every message names the study-file key (or the list file, line
//! and column) and says what is allowed, because its reader is an engineer fixing a TOML file,
//! not a programmer reading a backtrace.

use std::fmt;
use std::path::{Path, PathBuf};

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Seg {
    Key(String),
    Index(usize),
}

/// Where a value lives in the study file, e.g. `parameters.velocity.min` or `body.points[2][0]`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct KeyPath(Vec<Seg>);

impl KeyPath {
    pub(crate) fn root() -> KeyPath {
        KeyPath(Vec::new())
    }

    pub(crate) fn key(&self, key: &str) -> KeyPath {
        let mut segs = self.0.clone();
        segs.push(Seg::Key(key.to_owned()));
        KeyPath(segs)
    }

    pub(crate) fn index(&self, index: usize) -> KeyPath {
        let mut segs = self.0.clone();
        segs.push(Seg::Index(index));
        KeyPath(segs)
    }

    pub(crate) fn segments(&self) -> &[Seg] {
        &self.0
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("top level");
        }
        for (i, seg) in self.0.iter().enumerate() {
            match seg {
                Seg::Key(k) if i == 0 => f.write_str(k)?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// Why a study file was rejected. `Display` gives the whole message: the key path (e.g.
/// `parameters.velocity.min`) and the study-file line where known, or the list file's line and
/// column, and what is allowed.
#[derive(Debug, thiserror::Error)]
#[error(transparent)]
pub struct StudyError(Box<Kind>);

// Boxed so that `Result<_, StudyError>` stays one pointer wide on the parse path.
#[derive(Debug, thiserror::Error)]
enum Kind {
    #[error("cannot read study file {}: {error}", path.display())]
    Read {
        path: PathBuf,
        error: std::io::Error,
    },
    // A file that is not UTF-8 (binary junk, a Latin-1 editor): said with the line and column
    // of the first offending byte, since "stream did not contain valid UTF-8" leaves the
    // engineer to bisect the file.
    #[error(
        "{}, line {line}, column {column}: byte 0x{byte:02x} is not UTF-8; a study file is UTF-8 text (TOML)",
        path.display()
    )]
    Encoding {
        path: PathBuf,
        line: usize,
        column: usize,
        byte: u8,
    },
    // toml's own message already carries line, column and a snippet.
    #[error("{}{}", .0, syntax_hint(.0))]
    Syntax(toml::de::Error),
    #[error("{key}: {message}{}", line_suffix(*line))]
    Key {
        key: KeyPath,
        /// The path whose line is reported; differs from `key` for an unknown key (reported
        /// on its table, located at itself) and a missing key (located at its table).
        locate: KeyPath,
        message: String,
        line: Option<usize>,
    },
    #[error("{}, line {line}: {message}", file.display())]
    ListLine {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{}, line {line}, column {column} ({header}): {message}", file.display())]
    ListCell {
        file: PathBuf,
        line: usize,
        column: usize,
        header: String,
        message: String,
    },
}

/// What toml's message leaves unsaid: an integer too large for TOML (whose integers are
/// 64-bit) reads as "invalid type: integer ... as i128".
fn syntax_hint(e: &toml::de::Error) -> &'static str {
    if e.message().contains("as i128") {
        "TOML integers are at most 9223372036854775807 (2^63 - 1); a seed, for one, is an \
         integer from 0 to that"
    } else {
        ""
    }
}

fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}

impl StudyError {
    /// The study-file key the error is about, as shown in the message (e.g.
    /// `"parameters.velocity.min"`); `None` for read, syntax and list-file errors.
    pub fn key(&self) -> Option<String> {
        match &*self.0 {
            Kind::Key { key, .. } => Some(key.to_string()),
            _ => None,
        }
    }

    /// Whether the message already names the study file (it could not be read, or is not
    /// UTF-8), so that a caller does not name it twice.
    pub fn names_the_file(&self) -> bool {
        matches!(&*self.0, Kind::Read { .. } | Kind::Encoding { .. })
    }

    /// The 1-based study-file line of a key error, where it could be found, or of the first
    /// byte that is not UTF-8 in a file that is not text.
    pub fn line(&self) -> Option<usize> {
        match &*self.0 {
            Kind::Key { line, .. } => *line,
            Kind::Encoding { line, .. } => Some(*line),
            _ => None,
        }
    }

    pub(crate) fn at(key: &KeyPath, message: impl Into<String>) -> StudyError {
        StudyError::located(key, key, message)
    }

    pub(crate) fn located(
        key: &KeyPath,
        locate: &KeyPath,
        message: impl Into<String>,
    ) -> StudyError {
        StudyError(Box::new(Kind::Key {
            key: key.clone(),
            locate: locate.clone(),
            message: message.into(),
            line: None,
        }))
    }

    pub(crate) fn read(path: &Path, error: std::io::Error) -> StudyError {
        StudyError(Box::new(Kind::Read {
            path: path.to_owned(),
            error,
        }))
    }

    /// The error for `bytes` of the file at `path`, which are not UTF-8 from `valid_up_to` on.
    pub(crate) fn encoding(path: &Path, bytes: &[u8], valid_up_to: usize) -> StudyError {
        let before = &bytes[..valid_up_to];
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        // The column counts characters, which the valid prefix of the line is made of.
        let column = String::from_utf8_lossy(&before[line_start..])
            .chars()
            .count()
            + 1;
        StudyError(Box::new(Kind::Encoding {
            path: path.to_owned(),
            line: before.iter().filter(|&&b| b == b'\n').count() + 1,
            column,
            byte: bytes[valid_up_to],
        }))
    }

    pub(crate) fn syntax(error: toml::de::Error) -> StudyError {
        StudyError(Box::new(Kind::Syntax(error)))
    }

    pub(crate) fn list_line(file: &Path, line: usize, message: impl Into<String>) -> StudyError {
        StudyError(Box::new(Kind::ListLine {
            file: file.to_owned(),
            line,
            message: message.into(),
        }))
    }

    pub(crate) fn list_cell(
        file: &Path,
        line: usize,
        column: usize,
        header: &str,
        message: impl Into<String>,
    ) -> StudyError {
        StudyError(Box::new(Kind::ListCell {
            file: file.to_owned(),
            line,
            column,
            header: header.to_owned(),
            message: message.into(),
        }))
    }

    /// Fill in the study-file line of a key error; `find` maps a key path to its line.
    pub(crate) fn with_line(mut self, find: impl FnOnce(&KeyPath) -> Option<usize>) -> StudyError {
        if let Kind::Key { locate, line, .. } = &mut *self.0 {
            *line = find(locate);
        }
        self
    }
}
