//! The top-level keys: the study's name and its models, and what those models need from the
//! rest of the file.

use super::{GRID, SPHERE, V, assert_err, doc, parse_err, parse_ok};

/// A model whose required input the study never gives is named in a note (every run of
/// it would be invalid); given fixed, varied or not needed, no note.
#[test]
fn a_missing_required_input_is_noted() {
    let none = parse_ok(&doc("", SPHERE, GRID, V));
    assert_eq!(
        none.notes(),
        [
            "rigid-vk needs parameters.weight, which the study does not give: every one of its runs will be invalid"
        ]
    );
    let two =
        doc("", SPHERE, GRID, V).replace("[\"rigid-vk\"]", "[\"rigid-vk\", \"sph\", \"ishigami\"]");
    assert_eq!(
        parse_ok(&two).notes(),
        [
            "rigid-vk and sph need parameters.weight, which the study does not give: every one of their runs will be invalid"
        ]
    );
    for weight in [
        "weight = \"1 kg\"",
        "weight = { levels = [\"1 kg\", \"2 kg\"] }",
    ] {
        let given = parse_ok(&doc("", SPHERE, GRID, &format!("{V}\n{weight}")));
        assert!(given.notes().is_empty(), "{:?}", given.notes());
    }
}

#[test]
fn model_list_errors() {
    let with_models =
        |models: &str| doc("", SPHERE, GRID, V).replace("models = [\"rigid-vk\"]", models);
    assert_err(
        &with_models("models = [\"rigid-xx\"]"),
        "models",
        &format!(
            "unknown model \"rigid-xx\" (allowed: {})",
            splash_registry::names().collect::<Vec<_>>().join(", ")
        ),
    );
    assert_err(&with_models("models = []"), "models", "is empty");
    assert_err(
        &with_models("models = [\"rigid-vk\", \"rigid-vk\"]"),
        "models",
        "\"rigid-vk\" is listed twice",
    );
    assert_err(
        &with_models(""),
        "models",
        "missing; name the models to run",
    );
}

#[test]
fn name_errors() {
    let named = |name: &str| doc("", SPHERE, GRID, V).replace("name = \"t\"", name);
    assert_err(
        &named("name = \"my study\""),
        "name",
        "contains ' '; use ASCII letters, digits",
    );
    assert_err(&named("name = \"..\""), "name", "starts with \".\"");
    assert_err(&named("name = \"a/b\""), "name", "contains '/'");
    assert_err(
        &named("name = 5"),
        "name",
        "expected a string, found the integer 5",
    );
    assert_err(&named(""), "name", "missing");
    assert_eq!(
        parse_ok(&named("name = \"drop_tests-2.v1\"")).name(),
        "drop_tests-2.v1"
    );
}

/// Hostile input (tests/hostile/name-too-long.toml): a name no file system takes as a
/// directory passed `splash check` and then failed `splash run` with exit code 1.
#[test]
fn a_name_longer_than_a_directory_name_is_an_error() {
    let named = |n: usize| {
        doc("", SPHERE, GRID, V).replace("name = \"t\"", &format!("name = \"{}\"", "n".repeat(n)))
    };
    assert_err(
        &named(256),
        "name",
        "is 256 characters long; a study name has at most 255",
    );
    assert_eq!(parse_ok(&named(255)).name().len(), 255);
}

/// Hostile input (tests/hostile/shell-model-without-shell.toml): a shell model with no
/// shell material anywhere passed `splash check` and ran every point as `invalid`.
#[test]
fn a_shell_model_needs_a_shell_material() {
    let text = doc(
        "",
        SPHERE,
        GRID,
        "velocity = \"5 m/s\"\nweight = \"30 lb\"\ngauge = \"1 mm\"",
    )
    .replace("[\"rigid-vk\"]", "[\"rigid-vk\", \"shell-2dof\"]");
    assert_err(
        &text,
        "shell",
        "missing; shell-2dof needs the shell material",
    );
    assert_eq!(parse_err(&text).line(), None, "located at the top level");
    // A [shell] table, or a youngs_modulus column of a list design, gives it.
    parse_ok(&format!("{text}[shell]\nyoungs_modulus = \"70 GPa\"\n"));
}
