//! Shards: a sweep cut into N independent jobs (`splash run --shard K/N`), each writing one
//! runs table under `<out>/<name>/shards/`, and the manifest that ties them together so that
//! `splash merge` can tell a complete sweep from an incomplete or mixed one.
//!
//! Shard K of N (1-based, as `--array=1-N` numbers Slurm tasks) holds the design points
//! `[⌊(K−1)·P/N⌋, ⌊K·P/N⌋)` of a study with P points, with all their models: a contiguous
//! range of point_id, hence of run_id. Contiguous rather than strided (point % N) because the
//! merge is then a concatenation in shard order — no sort, no interleaving, most row groups
//! copied as encoded bytes — and a shard file is itself a slice of the final table. The price
//! is balance: where a grid's cost grows along its slowest axis, the last shards are the
//! slowest. Points are split rather than runs so a point's models stay together.

use std::fmt;
use std::fs::File;
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use splash_output::sync_dir;

use crate::SweepError;

/// Directory of the shard files, inside `<out>/<name>/`.
pub const SHARDS_DIR: &str = "shards";
/// The manifest's file name, inside the shards directory.
pub const MANIFEST_FILE: &str = "manifest.toml";
/// Metadata key of a shard file: `K/N`.
pub const SHARD_KEY: &str = "splash.shard";

/// Shard `index` of `count`, 1-based.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    /// K, from 1 to `count`.
    pub index: u64,
    /// N, at least 1.
    pub count: u64,
}

/// Why a `--shard` value was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{0}: the form is K/N with whole numbers 1 <= K <= N, e.g. 3/8 for the third of eight shards"
)]
pub struct ShardParseError(String);

impl FromStr for Shard {
    type Err = ShardParseError;

    fn from_str(s: &str) -> Result<Shard, ShardParseError> {
        let bad = |why: &str| ShardParseError(format!("\"{s}\" {why}"));
        let (k, n) = s.split_once('/').ok_or_else(|| bad("has no '/'"))?;
        let number = |t: &str| {
            if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            t.parse::<u64>().ok()
        };
        let (Some(index), Some(count)) = (number(k.trim()), number(n.trim())) else {
            return Err(bad("is not two whole numbers"));
        };
        if count == 0 {
            return Err(bad("has N = 0"));
        }
        if index == 0 || index > count {
            return Err(bad(&format!("has K = {index} outside 1..={count}")));
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The design points of this shard in a study of `n_points` points.
    ///
    /// ```
    /// use splash_sweep::Shard;
    /// let s = |k| Shard { index: k, count: 3 }.points(10);
    /// assert_eq!((s(1), s(2), s(3)), (0..3, 3..6, 6..10));
    /// ```
    pub fn points(&self, n_points: u64) -> Range<u64> {
        let at = |k: u64| (k as u128 * n_points as u128 / self.count as u128) as u64;
        at(self.index - 1)..at(self.index)
    }

    /// The run_ids of this shard (its points times `n_models`).
    pub fn runs(&self, n_points: u64, n_models: u64) -> Range<u64> {
        let p = self.points(n_points);
        p.start * n_models..p.end * n_models
    }

    /// `shard-KKKKK-of-NNNNN.parquet`.
    pub fn file_name(&self) -> String {
        format!("shard-{:05}-of-{:05}.parquet", self.index, self.count)
    }

    /// `.parts-KKKKK-of-NNNNN`: the scratch directory of the shard's parts.
    pub fn parts_dir_name(&self) -> String {
        format!(".parts-{:05}-of-{:05}", self.index, self.count)
    }
}

/// Shard indices as a Slurm array list: sorted, runs of three or more as ranges
/// (`1,3,7-9`), ready for `sbatch --array=<list>`.
///
/// ```
/// assert_eq!(splash_sweep::format_index_list(&[9, 3, 7, 8, 1, 2, 5]), "1-3,5,7-9");
/// ```
pub fn format_index_list(indices: &[u64]) -> String {
    let mut v = indices.to_vec();
    v.sort_unstable();
    v.dedup();
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        if j >= i + 2 {
            out.push(format!("{}-{}", v[i], v[j]));
        } else {
            out.extend(v[i..=j].iter().map(|x| x.to_string()));
        }
        i = j + 1;
    }
    out.join(",")
}

/// What every shard of one sweep shares: written by the first shard to start, checked by
/// every other, and read by `splash merge`.
#[derive(Clone, Debug, PartialEq)]
pub struct Manifest {
    /// The study's name.
    pub study_name: String,
    /// The study hash every shard must carry.
    pub study_hash: String,
    /// The study file's text, so that the merge needs no copy of the file.
    pub study_toml: String,
    /// The directory the study's relative paths (a list design's CSV) are resolved from.
    pub study_dir: PathBuf,
    /// N.
    pub shards: u64,
    /// Design points.
    pub points: u64,
    /// Models per point.
    pub models: u64,
    /// Splash's version.
    pub splash_version: String,
    /// The commit Splash was built from, for the record: a shard of another build is
    /// accepted (a commit that changed only documentation changes no number), and the merge
    /// warns and lists every build in the merged file's metadata.
    pub splash_commit: String,
}

impl Manifest {
    /// Runs in the sweep.
    pub fn runs(&self) -> u64 {
        self.points * self.models
    }

    /// The manifest as TOML.
    pub fn to_toml(&self) -> String {
        let s = |v: &str| toml::Value::String(v.to_string()).to_string();
        let n = |v: u64| v.to_string();
        let mut out = String::from(
            "# Written by the first `splash run --shard K/N` of this sweep; every other shard \
             checks it,\n# and `splash merge` checks every shard file against it. Do not \
             edit.\nformat = 1\n",
        );
        let rows: [(&str, String); 10] = [
            ("study_name", s(&self.study_name)),
            ("study_hash", s(&self.study_hash)),
            ("shards", n(self.shards)),
            ("points", n(self.points)),
            ("models", n(self.models)),
            ("runs", n(self.runs())),
            ("splash_version", s(&self.splash_version)),
            ("splash_commit", s(&self.splash_commit)),
            ("study_dir", s(&self.study_dir.to_string_lossy())),
            ("study_toml", s(&self.study_toml)),
        ];
        for (k, v) in rows {
            out.push_str(&format!("{k} = {v}\n"));
        }
        out
    }

    /// Parses what [`to_toml`](Manifest::to_toml) wrote.
    pub fn parse(text: &str) -> Result<Manifest, String> {
        let t: toml::Table = text.parse().map_err(|e| format!("not TOML: {e}"))?;
        let s = |k: &str| {
            t.get(k)
                .and_then(|v| v.as_str())
                .map(str::to_string)
                .ok_or_else(|| format!("`{k}` is missing or not a string"))
        };
        let n = |k: &str| {
            t.get(k)
                .and_then(|v| v.as_integer())
                .and_then(|v| u64::try_from(v).ok())
                .ok_or_else(|| format!("`{k}` is missing or not a whole number"))
        };
        if n("format")? != 1 {
            return Err("`format` is not 1: written by another version of splash".into());
        }
        let m = Manifest {
            study_name: s("study_name")?,
            study_hash: s("study_hash")?,
            study_toml: s("study_toml")?,
            study_dir: PathBuf::from(s("study_dir")?),
            shards: n("shards")?,
            points: n("points")?,
            models: n("models")?,
            splash_version: s("splash_version")?,
            splash_commit: s("splash_commit")?,
        };
        if m.shards == 0 || m.models == 0 || m.shards > m.points {
            return Err(format!(
                "{} shards of {} points and {} models is not a sweep",
                m.shards, m.points, m.models
            ));
        }
        if n("runs")? != m.runs() {
            return Err(format!("`runs` is not points x models = {}", m.runs()));
        }
        Ok(m)
    }

    /// Reads and parses the manifest at `path`.
    pub fn read(path: &Path) -> Result<Manifest, SweepError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| SweepError::io(path, "cannot read", e))?;
        Manifest::parse(&text).map_err(|problem| SweepError::Manifest {
            path: path.to_path_buf(),
            problem,
        })
    }

    /// Writes the manifest at `path` unless one is there, and otherwise checks that the one
    /// there describes the same sweep (study hash, N, design size).
    ///
    /// Many array tasks start at once, so the file is written under a unique temporary name,
    /// fsynced, and hard-linked to `path`: the link fails if another task got there first,
    /// so the manifest is never overwritten and never seen half-written. (On a file system
    /// without hard links it is renamed instead, where two first tasks would race with
    /// identical contents.)
    pub fn write_or_check(&self, path: &Path, tag: &str) -> Result<(), SweepError> {
        if !path.exists() {
            self.write_new(path, tag)?;
        }
        let found = Manifest::read(path)?;
        self.check(path, &found)
    }

    fn write_new(&self, path: &Path, tag: &str) -> Result<(), SweepError> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let tmp = path.with_extension(format!("toml.{tag}-{}-{nanos}.partial", std::process::id()));
        let result = (|| {
            let mut f = File::create(&tmp).map_err(|e| SweepError::io(&tmp, "cannot create", e))?;
            f.write_all(self.to_toml().as_bytes())
                .and_then(|()| f.sync_all())
                .map_err(|e| SweepError::io(&tmp, "cannot write", e))?;
            match std::fs::hard_link(&tmp, path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(_) if !path.exists() => std::fs::rename(&tmp, path)
                    .map_err(|e| SweepError::io(path, "cannot create", e))?,
                Err(_) => {}
            }
            sync_dir(path).map_err(SweepError::from)
        })();
        let _ = std::fs::remove_file(&tmp);
        result
    }

    /// `Ok` when `found` (read from `path`) describes the same sweep as `self`.
    pub fn check(&self, path: &Path, found: &Manifest) -> Result<(), SweepError> {
        let pairs = [
            ("study_hash", &found.study_hash, &self.study_hash),
            (
                "shards",
                &found.shards.to_string(),
                &self.shards.to_string(),
            ),
            ("runs", &found.runs().to_string(), &self.runs().to_string()),
        ];
        for (key, f, e) in pairs {
            if f != e {
                return Err(SweepError::ManifestMismatch {
                    path: path.to_path_buf(),
                    key: key.to_string(),
                    found: f.clone(),
                    expected: e.clone(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use splash_output::testutil::TempDir;

    #[test]
    fn shard_values_parse_and_errors_show_the_form() {
        assert_eq!("3/8".parse(), Ok(Shard { index: 3, count: 8 }));
        assert_eq!("1/1".parse(), Ok(Shard { index: 1, count: 1 }));
        for bad in ["0/4", "5/4", "3", "3/0", "a/4", "-1/4", "3/8/2", "", "+3/8"] {
            let err = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(err.contains("K/N") && err.contains(bad), "{bad}: {err}");
        }
        let s = Shard { index: 3, count: 8 };
        assert_eq!(s.to_string(), "3/8");
        assert_eq!(s.file_name(), "shard-00003-of-00008.parquet");
        assert_eq!(s.parts_dir_name(), ".parts-00003-of-00008");
    }

    /// The shards of any count tile the design: contiguous, in order, none empty while
    /// N <= P, sizes within one point of each other.
    #[test]
    fn shards_tile_the_design() {
        for (p, n) in [
            (10, 3),
            (7, 7),
            (1_000_003, 64),
            (5, 1),
            (u32::MAX as u64 * 9, 1000),
        ] {
            let mut next = 0;
            for k in 1..=n {
                let r = Shard { index: k, count: n }.points(p);
                assert_eq!(r.start, next);
                assert!(!r.is_empty());
                assert!((r.end - r.start).abs_diff(p / n) <= 1);
                next = r.end;
            }
            assert_eq!(next, p);
        }
        assert_eq!(Shard { index: 2, count: 3 }.runs(10, 2), 6..12);
    }

    #[test]
    fn index_lists_are_slurm_array_lists() {
        assert_eq!(format_index_list(&[]), "");
        assert_eq!(format_index_list(&[4]), "4");
        assert_eq!(format_index_list(&[3, 7, 8, 9]), "3,7-9");
        assert_eq!(format_index_list(&[1, 2, 5, 6, 7, 7]), "1,2,5-7");
    }

    fn manifest() -> Manifest {
        Manifest {
            study_name: "s".into(),
            study_hash: "fnv1a64:0011".into(),
            study_toml: "name = \"s\"\n# a \"quoted\" line\\n\n".into(),
            study_dir: PathBuf::from("/data/studies"),
            shards: 4,
            points: 100,
            models: 2,
            splash_version: "0.1.0".into(),
            splash_commit: "abc".into(),
        }
    }

    #[test]
    fn a_manifest_round_trips_and_the_first_writer_wins() {
        let m = manifest();
        assert_eq!(Manifest::parse(&m.to_toml()), Ok(m.clone()));
        assert!(Manifest::parse(&m.to_toml().replace("runs = 200", "runs = 201")).is_err());

        let tmp = TempDir::new("manifest");
        let path = tmp.path().join(MANIFEST_FILE);
        m.write_or_check(&path, "1").unwrap();
        m.write_or_check(&path, "2").unwrap();
        let other = Manifest {
            shards: 5,
            ..m.clone()
        };
        let err = other.write_or_check(&path, "3").unwrap_err().to_string();
        assert!(err.contains("shards = 4") && err.contains("5"), "{err}");
        assert_eq!(Manifest::read(&path).unwrap(), m, "never overwritten");
        let names: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "no temporary files left");
        let rebuilt = Manifest {
            splash_commit: "def".into(),
            ..m.clone()
        };
        rebuilt.write_or_check(&path, "4").unwrap();
        let edited = Manifest {
            study_hash: "fnv1a64:0012".into(),
            ..m
        };
        let err = edited.write_or_check(&path, "5").unwrap_err().to_string();
        assert!(err.contains("study_hash"), "{err}");
    }
}
