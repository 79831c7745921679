//! The study parser end to end, one file per concern: every key, its errors and its defaults.
//! Here, what those files share: a study file from its parts, its parse or its error, and the
//! checks an error must pass.

// Imports by name, not `super::*`: what the tests use does not hang on study.rs's own imports.
use std::path::Path;

use crate::{Study, StudyError};

mod body;
mod correlation;
mod designs;
mod errors;
mod examples;
mod lists;
mod params;
mod settings;
mod top;

const SPHERE: &str = "shape = \"sphere\"\nradius = \"1 m\"";
const GRID: &str = "kind = \"grid\"";
const V: &str = "velocity = \"5 m/s\"";

/// A study file from its parts; `params` may go on with further tables.
fn doc(top: &str, body: &str, design: &str, params: &str) -> String {
    format!(
        "name = \"t\"\nmodels = [\"rigid-vk\"]\n{top}\n[body]\n{body}\n[design]\n{design}\n[parameters]\n{params}\n"
    )
}

fn parse_ok(text: &str) -> Study {
    Study::from_toml_str(text, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n--- in ---\n{text}"))
}

fn parse_err(text: &str) -> StudyError {
    match Study::from_toml_str(text, Path::new(".")) {
        Ok(_) => panic!("expected an error from\n{text}"),
        Err(e) => e,
    }
}

/// Assert the error names `key` and its message contains `needle`.
fn assert_err(text: &str, key: &str, needle: &str) {
    let e = parse_err(text);
    let message = e.to_string();
    assert_eq!(e.key().as_deref(), Some(key), "{message}");
    assert!(message.starts_with(&format!("{key}: ")), "{message}");
    assert!(
        message.contains(needle),
        "expected {needle:?} in {message:?}"
    );
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

/// A study over four continuous inputs (velocity, pitch, weight, vm_constant) with the
/// given `[design]` keys; `after` goes on after `[parameters]`.
fn continuous_study(design: &str, after: &str) -> Study {
    parse_ok(&continuous_doc(design, after))
}

fn continuous_doc(design: &str, after: &str) -> String {
    doc(
        "seed = 3",
        SPHERE,
        design,
        &format!(
            "velocity = {{ min = \"5 ft/s\", max = \"30 ft/s\" }}\n\
             pitch = {{ dist = \"triangular\", min = \"-5 deg\", mode = \"0 deg\", max = \"10 deg\" }}\n\
             weight = {{ dist = \"lognormal\", mean = \"30 lb\", sd = \"6 lb\" }}\n\
             vm_constant = {{ dist = \"normal\", mean = 1.5, sd = 0.1 }}\n{after}"
        ),
    )
}
