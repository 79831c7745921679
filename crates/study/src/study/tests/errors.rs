//! How an error is located: the key it names, the study-file line, and a non-UTF-8 file's
//! first bad byte.

use std::path::Path;

use crate::Study;

use super::{GRID, SPHERE, V, assert_err, doc, parse_err};

#[test]
fn key_errors() {
    assert_err(
        &doc("", "shape = \"sphere\"\nradus = \"1 m\"", GRID, V),
        "body",
        "unknown key \"radus\" (allowed for shape \"sphere\": shape, radius)",
    );
    assert_err(
        &doc("", "shape = \"sphere\"", GRID, V),
        "body.radius",
        "missing; required for shape \"sphere\"",
    );
    assert_err(
        &doc("", "shape = \"torus\"", GRID, V),
        "body.shape",
        "unknown shape \"torus\" (allowed: sphere, capsule",
    );
    assert_err(
        &doc("colour = 1", SPHERE, GRID, V),
        "top level",
        "unknown key \"colour\" (allowed: name, description, seed",
    );
    assert_err(
        &doc("", SPHERE, GRID, "velocty = \"1 m/s\""),
        "parameters",
        "unknown key \"velocty\" (allowed: velocity, pitch",
    );
    assert_err(
        &doc("", SPHERE, GRID, ""),
        "parameters.velocity",
        "missing; the vertical contact velocity",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\n[shell]\npoisson = 0.3")),
        "shell.youngs_modulus",
        "missing",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[solver]\nmethod = \"rk4\""),
        ),
        "solver.method",
        "allowed: converged, bingman-fd",
    );
    assert_err(
        &doc("", SPHERE, GRID, &format!("{V}\n[solver]\nt_end = 15")),
        "solver.t_end",
        "15 has no unit",
    );
    assert_err(
        &doc(
            "",
            SPHERE,
            GRID,
            &format!("{V}\n[solver]\nt_end = {{ levels = [\"1 ms\"] }}"),
        ),
        "solver.t_end",
        "expected a string such as \"1 ms\", found a table",
    );
    assert_err(
        &doc("g_limit = \"15 g\"", SPHERE, GRID, V),
        "g_limit",
        "g_limit is dimensionless",
    );
}

/// Hostile input (tests/hostile/binary-junk.toml): a file that is not UTF-8 was "cannot
/// read study file: stream did not contain valid UTF-8", with no line to look at.
#[test]
fn a_file_that_is_not_utf8_is_refused_at_its_first_bad_byte() {
    let dir = std::env::temp_dir().join(format!("splash-study-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.toml");
    std::fs::write(&path, b"name = \"t\"\n# caf\xe9\n").unwrap();
    let e = Study::from_path(&path).unwrap_err();
    assert_eq!(e.line(), Some(2));
    assert!(
        e.to_string()
            .ends_with("latin1.toml, line 2, column 6: byte 0xe9 is not UTF-8; a study file is UTF-8 text (TOML)"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Key errors carry the study-file line; toml's syntax errors keep their own line and
/// column.
#[test]
fn errors_carry_lines() {
    let text = doc("", "shape = \"sphere\"\nradus = \"1 m\"", GRID, V);
    let e = parse_err(&text);
    assert_eq!(e.line(), Some(6));
    assert!(e.to_string().ends_with("(line 6)"), "{e}");
    let text = doc(
        "",
        SPHERE,
        GRID,
        "velocity = { min = \"30 ft/s\", max = \"5 ft/s\", steps = 4 }",
    );
    assert_eq!(parse_err(&text).line(), Some(10));
    let e = parse_err(&doc("", SPHERE, GRID, "velocity = \"5 m/s"));
    assert!(e.to_string().contains("line 10"), "{e}");
    assert_eq!(e.key(), None);
    let e = Study::from_path(Path::new("/nonexistent/study.toml")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("cannot read study file /nonexistent/study.toml"),
        "{e}"
    );
}
