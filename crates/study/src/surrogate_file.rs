//! The surrogate file: what `splash surrogate fit` writes and a study's `[surrogate] file`
//! reads back into the `sph-surrogate` model's coefficients. TOML, so an engineer can read what
//! was fitted (inputs and their training ranges, the degree, the leave-one-out error) without
//! Splash; the format lives here, in one place, for both directions.
//!
//! ```toml
//! format = "splash-surrogate-1"
//! base = "rigid-vk"
//! target = "sph"
//! shape = "wedge"
//! source = "results/sph-wedge-pitch/runs.parquet"
//! [[input]]
//! column = "velocity_m_s"
//! lo = 2.0
//! hi = 6.0
//! [[correction]]
//! output = "peak_g"
//! degree = 2
//! coef = [0.1, 0.02, ...]
//! loo_rms = 0.031
//! train_rms = 0.018
//! n = 48
//! ```

use splash_models::surrogate::{CORRECTED, Correction, Surrogate, SurrogateInput};
use toml::Value;

/// The value of `format` this version writes and reads.
pub const FORMAT: &str = "splash-surrogate-1";

/// Why a surrogate file could not be read: the key and what is wrong with it.
#[derive(Debug, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct SurrogateFileError {
    /// The key path in the surrogate file, e.g. `correction[0].coef`.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

fn err(key: impl Into<String>, message: impl Into<String>) -> SurrogateFileError {
    SurrogateFileError {
        key: key.into(),
        message: message.into(),
    }
}

/// The file's text for a fitted surrogate; `source` names the runs it was fitted to.
pub fn to_toml(s: &Surrogate, source: &str) -> String {
    let mut root = toml::map::Map::new();
    root.insert("format".into(), Value::String(FORMAT.into()));
    root.insert("base".into(), Value::String(s.base.clone()));
    root.insert("target".into(), Value::String(s.target.clone()));
    root.insert("shape".into(), Value::String(s.shape.clone()));
    root.insert("source".into(), Value::String(source.into()));
    let inputs = s
        .inputs
        .iter()
        .map(|i| {
            let mut t = toml::map::Map::new();
            t.insert("column".into(), Value::String(i.column.clone()));
            t.insert("lo".into(), Value::Float(i.lo));
            t.insert("hi".into(), Value::Float(i.hi));
            Value::Table(t)
        })
        .collect();
    root.insert("input".into(), Value::Array(inputs));
    let corrections = s
        .corrections
        .iter()
        .map(|c| {
            let mut t = toml::map::Map::new();
            t.insert("output".into(), Value::String(c.output.column().into()));
            t.insert("degree".into(), Value::Integer(i64::from(c.degree)));
            t.insert(
                "coef".into(),
                Value::Array(c.coef.iter().map(|&v| Value::Float(v)).collect()),
            );
            t.insert("loo_rms".into(), Value::Float(c.loo_rms));
            t.insert("train_rms".into(), Value::Float(c.train_rms));
            t.insert("n".into(), Value::Integer(c.n as i64));
            Value::Table(t)
        })
        .collect();
    root.insert("correction".into(), Value::Array(corrections));
    format!(
        "# A fitted sph-surrogate, written by `splash surrogate fit`: ln(y_{} / y_{}) as a \
         polynomial in the inputs scaled to [-1, 1] over their training ranges.\n{}",
        s.target,
        s.base,
        toml::to_string(&Value::Table(root)).expect("plain values serialise")
    )
}

/// Read a surrogate file's text. Keys are checked in a fixed order (format, each input, each
/// correction, then base, target and shape), so a file with several mistakes always names
/// the same one.
pub fn from_toml(text: &str) -> Result<Surrogate, SurrogateFileError> {
    let root: toml::Table = toml::from_str(text).map_err(|e| err("top level", e.to_string()))?;
    let format = string(&root, "format", "")?;
    if format != FORMAT {
        return Err(err(
            "format",
            format!("\"{format}\": this Splash reads \"{FORMAT}\""),
        ));
    }
    let inputs = tables(&root, "input")?
        .into_iter()
        .enumerate()
        .map(|(i, t)| parse_input(t, &format!("input[{i}].")))
        .collect::<Result<Vec<_>, _>>()?;
    let d = inputs.len();
    let corrections = tables(&root, "correction")?
        .into_iter()
        .enumerate()
        .map(|(i, t)| parse_correction(t, &format!("correction[{i}]."), d))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Surrogate {
        base: string(&root, "base", "")?,
        target: string(&root, "target", "")?,
        shape: string(&root, "shape", "")?,
        inputs,
        corrections,
    })
}

/// The string at `key` of `t`; `path` is `t`'s key path in messages ("" or "input[0].").
fn string(t: &toml::Table, key: &str, path: &str) -> Result<String, SurrogateFileError> {
    t.get(key)
        .and_then(Value::as_str)
        .map(str::to_owned)
        .ok_or_else(|| err(format!("{path}{key}"), "missing, or not a string"))
}

/// The finite number at `key` of `t` (an integer is taken as one).
fn float(t: &toml::Table, key: &str, path: &str) -> Result<f64, SurrogateFileError> {
    let v = match t.get(key) {
        Some(Value::Float(v)) => *v,
        Some(Value::Integer(i)) => *i as f64,
        _ => return Err(err(format!("{path}{key}"), "missing, or not a number")),
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(format!("{path}{key}"), "not finite"))
    }
}

/// The array of tables at the top-level `key` (`[[input]]`, `[[correction]]`).
fn tables<'a>(
    root: &'a toml::Table,
    key: &str,
) -> Result<Vec<&'a toml::Table>, SurrogateFileError> {
    match root.get(key) {
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(i, v)| {
                v.as_table()
                    .ok_or_else(|| err(format!("{key}[{i}]"), "not a table"))
            })
            .collect(),
        _ => Err(err(key, "missing, or not an array of tables")),
    }
}

/// One `[[input]]`: its training range (lo <= hi), then its column.
fn parse_input(t: &toml::Table, path: &str) -> Result<SurrogateInput, SurrogateFileError> {
    let (lo, hi) = (float(t, "lo", path)?, float(t, "hi", path)?);
    if lo > hi {
        return Err(err(format!("{path}lo"), format!("{lo} is above hi = {hi}")));
    }
    Ok(SurrogateInput {
        column: string(t, "column", path)?,
        lo,
        hi,
    })
}

/// One `[[correction]]` over `d` inputs: the output it corrects, its degree, as many
/// coefficients as that degree has in `d` inputs, then its fit's figures.
fn parse_correction(
    t: &toml::Table,
    path: &str,
    d: usize,
) -> Result<Correction, SurrogateFileError> {
    let name = string(t, "output", path)?;
    let Some(output) = CORRECTED.into_iter().find(|o| o.column() == name) else {
        let allowed: Vec<&str> = CORRECTED.iter().map(|o| o.column()).collect();
        return Err(err(
            format!("{path}output"),
            format!("\"{name}\": one of {}", allowed.join(", ")),
        ));
    };
    let degree = match t.get("degree") {
        Some(Value::Integer(k @ 0..=2)) => *k as u8,
        _ => return Err(err(format!("{path}degree"), "missing, or not 0, 1 or 2")),
    };
    let coef: Vec<f64> = match t.get("coef") {
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(k, v)| match v {
                Value::Float(x) if x.is_finite() => Ok(*x),
                Value::Integer(n) => Ok(*n as f64),
                _ => Err(err(format!("{path}coef[{k}]"), "not a finite number")),
            })
            .collect::<Result<_, _>>()?,
        _ => return Err(err(format!("{path}coef"), "missing, or not an array")),
    };
    // A full polynomial: the constant, d linear terms, d(d+1)/2 quadratic ones.
    let want = match degree {
        0 => 1,
        1 => 1 + d,
        _ => 1 + d + d * (d + 1) / 2,
    };
    if coef.len() != want {
        return Err(err(
            format!("{path}coef"),
            format!(
                "{} coefficients; degree {degree} in {d} inputs has {want}",
                coef.len()
            ),
        ));
    }
    let n = match t.get("n") {
        Some(Value::Integer(n)) if *n >= 0 => *n as usize,
        _ => return Err(err(format!("{path}n"), "missing, or not a count")),
    };
    Ok(Correction {
        output,
        degree,
        coef,
        loo_rms: float(t, "loo_rms", path)?,
        train_rms: float(t, "train_rms", path)?,
        n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Surrogate {
        Surrogate {
            base: "rigid-vk".into(),
            target: "sph".into(),
            shape: "wedge".into(),
            inputs: vec![
                SurrogateInput {
                    column: "velocity_m_s".into(),
                    lo: 2.0,
                    hi: 6.0,
                },
                SurrogateInput {
                    column: "pitch_deg".into(),
                    lo: 0.0,
                    hi: 0.0,
                },
            ],
            corrections: vec![Correction {
                output: splash_models::Output::PeakG,
                degree: 1,
                coef: vec![0.1, -0.2, 1.0 / 3.0],
                loo_rms: 0.031,
                train_rms: 0.0125,
                n: 48,
            }],
        }
    }

    #[test]
    fn round_trips_bit_for_bit() {
        let s = sample();
        let text = to_toml(&s, "runs.parquet");
        assert!(text.starts_with("# A fitted sph-surrogate"));
        assert_eq!(from_toml(&text).unwrap(), s);
    }

    #[test]
    fn bad_files_name_the_key() {
        let text = to_toml(&sample(), "runs.parquet");
        for (from, to, key) in [
            (FORMAT, "splash-surrogate-0", "format"),
            ("degree = 1", "degree = 3", "correction[0].degree"),
            (
                "output = \"peak_g\"",
                "output = \"f_late_hz\"",
                "correction[0].output",
            ),
            ("lo = 2.0", "lo = 7.0", "input[0].lo"),
            ("coef = [0.1, ", "coef = [", "correction[0].coef"),
        ] {
            assert!(text.contains(from), "{from}");
            let e = from_toml(&text.replacen(from, to, 1)).unwrap_err();
            assert_eq!(e.key, key, "{e}");
        }
        assert_eq!(from_toml("format = 3").unwrap_err().key, "format");
    }

    #[test]
    fn a_study_reads_its_surrogate_and_refuses_a_missing_or_stray_one() {
        let dir =
            std::env::temp_dir().join(format!("splash-surrogate-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("fit.toml"), to_toml(&sample(), "runs.parquet")).unwrap();
        let study = |models: &str, table: &str| {
            crate::Study::from_toml_str(
                &format!(
                    "name = \"s\"\nmodels = [{models}]\n[body]\nshape = \"wedge\"\ndeadrise = \"20 deg\"\n\
                     length = \"1 m\"\n[design]\nkind = \"mc\"\nsamples = 4\n[parameters]\n\
                     velocity = {{ min = \"2 m/s\", max = \"6 m/s\" }}\nweight = \"50 kg\"\n{table}"
                ),
                &dir,
            )
        };
        let s = study("\"sph-surrogate\"", "[surrogate]\nfile = \"fit.toml\"").unwrap();
        assert_eq!(s.settings().surrogate.as_deref(), Some(&sample()));
        assert_eq!(s.built_models()[0].name(), "sph-surrogate");
        let e = study("\"sph-surrogate\"", "").unwrap_err().to_string();
        assert!(
            e.contains("surrogate") && e.contains("splash surrogate fit"),
            "{e}"
        );
        let e = study("\"rigid-vk\"", "[surrogate]\nfile = \"fit.toml\"")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("surrogate.file") && e.contains("only the sph-surrogate"),
            "{e}"
        );
        let e = study("\"sph-surrogate\"", "[surrogate]\nfile = \"nope.toml\"")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("surrogate.file") && e.contains("cannot read"),
            "{e}"
        );
        std::fs::write(dir.join("bad.toml"), "format = \"x\"").unwrap();
        let e = study("\"sph-surrogate\"", "[surrogate]\nfile = \"bad.toml\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("surrogate.file") && e.contains("format"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
