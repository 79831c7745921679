//! A study's provenance: what every table computed from it records about it, written into the
//! Parquet key-value metadata by [`Provenance::key_values`] and read back by
//! [`Provenance::from_key_values`]. The struct is the schema of those keys; users' notebooks
//! read them, so names, formats and order are fixed.
//!
//! Also here, next to the text it hashes: the study hash ([`Provenance::study_hash`]) that
//! ties every part, shard and manifest of a sweep to one version of its study file.

use std::path::PathBuf;

use crate::fnv::Fnv;
use crate::inputs::Input;
use crate::saltelli::SaltelliLayout;

/// Metadata key of the study hash, which the tables of a sweep carry after the build's keys
/// (it is not one of [`Provenance::key_values`]: the envelope table, which no sweep joins,
/// has none).
pub const STUDY_HASH_KEY: &str = "splash.study_hash";

const STUDY_TOML: &str = "splash.study_toml";
const STUDY_NAME: &str = "splash.study_name";
const SEED: &str = "splash.seed";
const DESIGN_KIND: &str = "splash.design_kind";
const N_POINTS: &str = "splash.n_points";
const MODELS: &str = "splash.models";
const VARIED: &str = "splash.varied";
const DEFAULTS: &str = "splash.defaults";
const G_LIMIT: &str = "splash.g_limit";
const LIST_FILE: &str = "splash.list_file";
const SAMPLES: &str = "splash.samples";
const SALTELLI_BASE: &str = "splash.saltelli_base";
const SALTELLI_COLUMNS: &str = "splash.saltelli_columns";
const NOTES: &str = "splash.notes";
const RNG: &str = "splash.rng";

/// Written for an empty list of defaults.
const NO_DEFAULTS: &str = "none";

/// Where a study's tables come from, as their key-value metadata records it. Each field names
/// its key. Lists are written comma-separated without spaces, except the defaults and notes,
/// which are `; `-separated; numbers as Rust formats them (an `f64` as the shortest text that
/// reads back to the same number). So every field reads back exactly, save a default or note
/// that itself contained `; `, which would read back split (none does).
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    /// `splash.study_toml`: the study file's text, verbatim.
    pub study_toml: String,
    /// `splash.study_name`.
    pub study_name: String,
    /// `splash.seed`.
    pub seed: u64,
    /// `splash.design_kind`: `grid`, `lhs`, `mc`, `sobol`, `saltelli` or `list`.
    pub design_kind: String,
    /// `splash.n_points`: design points.
    pub n_points: u64,
    /// `splash.models` (comma list): the models, in the study's order.
    pub models: Vec<String>,
    /// `splash.varied` (comma list of runs.parquet columns): every input the design varies,
    /// in table order.
    pub varied: Vec<Input>,
    /// `splash.defaults` (`; `-separated, or `none`): every default the parser applied.
    pub defaults: Vec<String>,
    /// `splash.g_limit`, if the study sets one: the crew g limit, in g0.
    pub g_limit: Option<f64>,
    /// `splash.list_file`: a list design's CSV, as the study resolved its path.
    pub list_file: Option<PathBuf>,
    /// `splash.samples`: `design.samples` of a random design as it was built (which differs
    /// from the file's after the study was grown).
    pub samples: Option<u64>,
    /// `splash.saltelli_base` and `splash.saltelli_columns` (comma list): a saltelli design's
    /// layout.
    pub saltelli: Option<SaltelliLayout>,
    /// `splash.notes` (`; `-separated), when there are any: the remarks `splash check` shows.
    pub notes: Vec<String>,
    /// `splash.rng`: how a random design's uniforms are addressed, so that a point can be
    /// recomputed elsewhere.
    pub rng: Option<String>,
}

/// Why key-value metadata does not parse back into a [`Provenance`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ProvenanceError {
    /// A key every study's tables carry is not there (a table not written by Splash).
    #[error("no `{0}` in the metadata: not a table written by splash from a study")]
    Missing(&'static str),
    /// A key's value is not what Splash writes there.
    #[error("`{key}` = {value:?}: {problem}")]
    Bad {
        /// The key.
        key: &'static str,
        /// Its value.
        value: String,
        /// What is wrong with it.
        problem: &'static str,
    },
}

impl Provenance {
    /// The key-value pairs, in the order every table writes them first: `splash.study_toml`,
    /// `splash.study_name`, `splash.seed`, `splash.design_kind`, `splash.n_points`,
    /// `splash.models`, `splash.varied`, `splash.defaults`, then where they apply
    /// `splash.g_limit`, `splash.list_file`, `splash.samples`, `splash.saltelli_base`,
    /// `splash.saltelli_columns`, `splash.notes` and `splash.rng`.
    pub fn key_values(&self) -> Vec<(String, String)> {
        let mut kv: Vec<(&str, String)> = vec![
            (STUDY_TOML, self.study_toml.clone()),
            (STUDY_NAME, self.study_name.clone()),
            (SEED, self.seed.to_string()),
            (DESIGN_KIND, self.design_kind.clone()),
            (N_POINTS, self.n_points.to_string()),
            (MODELS, self.models.join(",")),
            (
                VARIED,
                self.varied
                    .iter()
                    .map(|i| i.column())
                    .collect::<Vec<_>>()
                    .join(","),
            ),
            (
                DEFAULTS,
                if self.defaults.is_empty() {
                    NO_DEFAULTS.to_owned()
                } else {
                    self.defaults.join("; ")
                },
            ),
        ];
        if let Some(g) = self.g_limit {
            kv.push((G_LIMIT, g.to_string()));
        }
        if let Some(file) = &self.list_file {
            kv.push((LIST_FILE, file.display().to_string()));
        }
        if let Some(samples) = self.samples {
            kv.push((SAMPLES, samples.to_string()));
        }
        if let Some(layout) = &self.saltelli {
            kv.push((SALTELLI_BASE, layout.base.to_string()));
            kv.push((SALTELLI_COLUMNS, layout.columns.join(",")));
        }
        if !self.notes.is_empty() {
            kv.push((NOTES, self.notes.join("; ")));
        }
        if let Some(rng) = &self.rng {
            kv.push((RNG, rng.clone()));
        }
        kv.into_iter().map(|(k, v)| (k.to_owned(), v)).collect()
    }

    /// The provenance recorded in a table's key-value metadata (as `read_metadata` gives it):
    /// the inverse of [`key_values`](Self::key_values). Other keys (the build, the study hash,
    /// a piece's range, a summary's notes) are ignored; the first of a repeated key counts.
    pub fn from_key_values(kv: &[(String, String)]) -> Result<Provenance, ProvenanceError> {
        let get = |key: &'static str| kv.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
        let need = |key: &'static str| get(key).ok_or(ProvenanceError::Missing(key));
        let number = |key: &'static str, v: &str| {
            v.parse::<u64>().map_err(|_| ProvenanceError::Bad {
                key,
                value: v.to_owned(),
                problem: "not a whole number",
            })
        };
        let list = |v: &str| -> Vec<String> {
            if v.is_empty() {
                Vec::new()
            } else {
                v.split(',').map(str::to_owned).collect()
            }
        };
        let column = |key: &'static str, name: &str| {
            Input::from_column(name).ok_or_else(|| ProvenanceError::Bad {
                key,
                value: name.to_owned(),
                problem: "not an input column",
            })
        };
        let varied = list(need(VARIED)?)
            .iter()
            .map(|c| column(VARIED, c))
            .collect::<Result<_, _>>()?;
        let defaults = match need(DEFAULTS)? {
            NO_DEFAULTS => Vec::new(),
            v => v.split("; ").map(str::to_owned).collect(),
        };
        let g_limit = get(G_LIMIT)
            .map(|v| {
                v.parse::<f64>().map_err(|_| ProvenanceError::Bad {
                    key: G_LIMIT,
                    value: v.to_owned(),
                    problem: "not a number",
                })
            })
            .transpose()?;
        let saltelli = match (get(SALTELLI_BASE), get(SALTELLI_COLUMNS)) {
            (None, None) => None,
            (Some(base), Some(columns)) => Some(SaltelliLayout {
                base: number(SALTELLI_BASE, base)?,
                columns: list(columns)
                    .iter()
                    .map(|c| column(SALTELLI_COLUMNS, c).map(Input::column))
                    .collect::<Result<_, _>>()?,
            }),
            (None, Some(_)) => return Err(ProvenanceError::Missing(SALTELLI_BASE)),
            (Some(_), None) => return Err(ProvenanceError::Missing(SALTELLI_COLUMNS)),
        };
        Ok(Provenance {
            study_toml: need(STUDY_TOML)?.to_owned(),
            study_name: need(STUDY_NAME)?.to_owned(),
            seed: number(SEED, need(SEED)?)?,
            design_kind: need(DESIGN_KIND)?.to_owned(),
            n_points: number(N_POINTS, need(N_POINTS)?)?,
            models: list(need(MODELS)?),
            varied,
            defaults,
            g_limit,
            list_file: get(LIST_FILE).map(PathBuf::from),
            samples: get(SAMPLES).map(|v| number(SAMPLES, v)).transpose()?,
            saltelli,
            notes: get(NOTES).map_or_else(Vec::new, |v| v.split("; ").map(str::to_owned).collect()),
            rng: get(RNG).map(str::to_owned),
        })
    }

    /// The study hash, `fnv1a64:` and 16 hex digits: FNV-1a (64-bit) of the study file's text
    /// and, for a list design, of its CSV file's bytes `list_csv`, each preceded by its length
    /// so that no two inputs share a stream. Every part, shard and manifest carries it, so
    /// that nothing computed from one version of a study is ever joined with another's.
    ///
    /// ```
    /// # use splash_core::Provenance;
    /// assert_eq!(Provenance::study_hash("", None), "fnv1a64:a8c7f832281a39c5");
    /// ```
    pub fn study_hash(study_toml: &str, list_csv: Option<&[u8]>) -> String {
        let mut h = Fnv::new();
        h.field(study_toml.as_bytes());
        if let Some(bytes) = list_csv {
            h.field(bytes);
        }
        format!("fnv1a64:{:016x}", h.finish())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every field set, with a `; ` list, a non-integral g limit and a saltelli layout.
    fn full() -> Provenance {
        Provenance {
            study_toml: "name = \"s\"\n# a, b; c\n".into(),
            study_name: "s".into(),
            seed: 2025,
            design_kind: "saltelli".into(),
            n_points: 64 * 4,
            models: vec!["rigid-vk".into(), "shell-2dof".into()],
            varied: vec![Input::Velocity, Input::Weight],
            defaults: vec![
                "water.density = 1025 kg/m^3".into(),
                "solver.t_end = 0.05 s".into(),
            ],
            g_limit: Some(0.1 + 0.2),
            list_file: Some(PathBuf::from("studies/points.csv")),
            samples: Some(64),
            saltelli: Some(SaltelliLayout {
                base: 64,
                columns: vec!["velocity_m_s", "mass_kg"],
            }),
            notes: vec!["samples = 64".into(), "a second note".into()],
            rng: Some("Sobol points, scrambled".into()),
        }
    }

    /// The least a study has: no optional key.
    fn bare() -> Provenance {
        Provenance {
            study_toml: String::new(),
            study_name: "grid".into(),
            seed: 0,
            design_kind: "grid".into(),
            n_points: 1,
            models: vec!["rigid-vk".into()],
            varied: vec![],
            defaults: vec![],
            g_limit: None,
            list_file: None,
            samples: None,
            saltelli: None,
            notes: vec![],
            rng: None,
        }
    }

    #[test]
    fn key_values_read_back_to_the_same_provenance() {
        for p in [full(), bare()] {
            let kv = p.key_values();
            assert_eq!(Provenance::from_key_values(&kv), Ok(p.clone()));
            // Among other keys, in any position, the same.
            let mut mixed = vec![("splash.version".to_string(), "0.1.0".to_string())];
            mixed.extend(kv.iter().rev().cloned());
            mixed.push((STUDY_HASH_KEY.into(), "fnv1a64:0".into()));
            assert_eq!(Provenance::from_key_values(&mixed), Ok(p));
        }
    }

    /// The keys, their order and the values' formats, as notebooks read them.
    #[test]
    fn key_values_are_the_documented_keys_in_order() {
        let kv = full().key_values();
        let keys: Vec<&str> = kv.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys,
            [
                STUDY_TOML,
                STUDY_NAME,
                SEED,
                DESIGN_KIND,
                N_POINTS,
                MODELS,
                VARIED,
                DEFAULTS,
                G_LIMIT,
                LIST_FILE,
                SAMPLES,
                SALTELLI_BASE,
                SALTELLI_COLUMNS,
                NOTES,
                RNG
            ]
        );
        let get = |k: &str| kv.iter().find(|(key, _)| key == k).unwrap().1.as_str();
        assert_eq!(get(MODELS), "rigid-vk,shell-2dof");
        assert_eq!(get(VARIED), "velocity_m_s,mass_kg");
        assert_eq!(
            get(DEFAULTS),
            "water.density = 1025 kg/m^3; solver.t_end = 0.05 s"
        );
        assert_eq!(get(G_LIMIT), "0.30000000000000004");
        assert_eq!(get(SALTELLI_COLUMNS), "velocity_m_s,mass_kg");
        assert_eq!(get(NOTES), "samples = 64; a second note");
        let bare = bare().key_values();
        let get = |k: &str| bare.iter().find(|(key, _)| key == k).unwrap().1.as_str();
        assert_eq!(bare.len(), 8);
        assert_eq!((get(VARIED), get(DEFAULTS)), ("", "none"));
    }

    #[test]
    fn foreign_metadata_is_refused_by_key() {
        let mut kv = full().key_values();
        kv.retain(|(k, _)| k != SEED);
        assert_eq!(
            Provenance::from_key_values(&kv),
            Err(ProvenanceError::Missing(SEED))
        );
        let mut kv = full().key_values();
        kv.iter_mut().find(|(k, _)| k == VARIED).unwrap().1 = "velocity_in_s".into();
        let err = Provenance::from_key_values(&kv).unwrap_err().to_string();
        assert!(
            err.contains("velocity_in_s") && err.contains(VARIED),
            "{err}"
        );
        let mut kv = full().key_values();
        kv.retain(|(k, _)| k != SALTELLI_BASE);
        assert!(Provenance::from_key_values(&kv).is_err());
        assert!(Provenance::from_key_values(&[]).is_err());
    }

    /// The algorithm of every study hash written so far: length-prefixed text, then
    /// length-prefixed CSV bytes, FNV-1a 64.
    #[test]
    fn the_study_hash_is_fnv_of_length_prefixed_fields() {
        let mut h = Fnv::new();
        h.bytes(&3u64.to_le_bytes());
        h.bytes(b"a=1");
        h.bytes(&4u64.to_le_bytes());
        h.bytes(b"x\n1\n");
        let expected = format!("fnv1a64:{:016x}", h.finish());
        assert_eq!(Provenance::study_hash("a=1", Some(b"x\n1\n")), expected);
        assert_ne!(Provenance::study_hash("a=1", None), expected);
        assert_ne!(
            Provenance::study_hash("a=1", Some(b"")),
            Provenance::study_hash("a=1", None),
            "an empty list file is not no list file"
        );
        let h = Provenance::study_hash("", None);
        assert!(h.starts_with("fnv1a64:") && h.len() == 8 + 16, "{h}");
    }
}
