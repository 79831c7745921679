//! The column tables are the one source of truth: the runs table's schema, the column docs in
//! `crates/study/README.md` and the core's input and output tables must agree. Adding an input
//! or an output is one table entry; this test then says which doc line to add.

use splash_core::{ColumnKind, INPUTS, Input, OUTPUTS};
use splash_output::{RunsLayout, RunsWriter};

mod common;

/// The README's section of input columns, as it should read.
fn input_rows() -> Vec<String> {
    INPUTS
        .iter()
        .map(|s| {
            let unit = match s.quantity.canonical_unit() {
                "" => "1",
                u => u,
            };
            let always = match s.column_kind {
                ColumnKind::Always { .. } => "always",
                ColumnKind::WhenVaried => "when varied",
            };
            format!(
                "| `{}` | `{}` | {unit} | {always} | {} |",
                s.column,
                s.path(),
                s.doc
            )
        })
        .collect()
}

/// The README's section of output columns, as it should read.
fn output_rows() -> Vec<String> {
    OUTPUTS
        .iter()
        .map(|o| format!("| `{}` | {} | {} |", o.column, o.unit, o.doc))
        .collect()
}

/// The table rows (lines starting with "| `") under the heading `heading` of the README.
fn readme_rows(readme: &str, heading: &str) -> Vec<String> {
    let start = readme
        .find(&format!("\n{heading}\n"))
        .unwrap_or_else(|| panic!("crates/study/README.md has no heading {heading:?}"));
    readme[start + heading.len() + 2..]
        .lines()
        .take_while(|l| !l.starts_with('#'))
        .filter(|l| l.starts_with("| `"))
        .map(str::to_owned)
        .collect()
}

fn assert_rows(readme: &str, heading: &str, want: Vec<String>) {
    let got = readme_rows(readme, heading);
    assert!(
        got == want,
        "crates/study/README.md, {heading}, should list exactly these rows (the table in \
         crates/core), in this order:\n{}\n\nit lists:\n{}",
        want.join("\n"),
        got.join("\n")
    );
}

#[test]
fn the_column_docs_list_the_tables() {
    let readme = std::fs::read_to_string(common::root().join("crates/study/README.md")).unwrap();
    assert_rows(&readme, "### Input columns", input_rows());
    assert_rows(&readme, "### Output columns", output_rows());
}

/// A runs table of a study that varies every input has one column per row of each table, in
/// table order, between the identifying columns and `elapsed_s`, nullable where the input
/// table says; a study that varies nothing has the design variables alone.
#[test]
fn the_runs_schema_is_the_tables() {
    let dir = common::scratch("columns-schema");
    let schema_of = |varied: &[Input]| {
        let layout = RunsLayout {
            models: vec!["rigid-vk".into()],
            inputs: Input::columns(varied),
        };
        let w = RunsWriter::create(&dir, layout, vec![]).unwrap();
        let fields: Vec<(String, bool)> = w
            .schema()
            .fields()
            .iter()
            .map(|f| (f.name().clone(), f.is_nullable()))
            .collect();
        fields
    };
    let ids = ["run_id", "point_id", "model", "status", "message"];
    let all = schema_of(&Input::ALL);
    let mut want: Vec<(String, bool)> = ids
        .iter()
        .map(|&c| (c.to_owned(), c == "message"))
        .collect();
    want.extend(INPUTS.iter().map(|s| {
        let nullable = match s.column_kind {
            ColumnKind::Always { nullable } => nullable,
            ColumnKind::WhenVaried => true,
        };
        (s.column.to_owned(), nullable)
    }));
    want.extend(OUTPUTS.iter().map(|o| (o.column.to_owned(), true)));
    want.push(("elapsed_s".to_owned(), false));
    assert_eq!(all, want);

    let none: Vec<String> = schema_of(&[]).into_iter().map(|(c, _)| c).collect();
    let always: Vec<&str> = INPUTS
        .iter()
        .filter(|s| matches!(s.column_kind, ColumnKind::Always { .. }))
        .map(|s| s.column)
        .collect();
    assert_eq!(&none[5..5 + always.len()], always.as_slice());
    assert_eq!(none.len(), 5 + always.len() + OUTPUTS.len() + 1);
    let _ = std::fs::remove_dir_all(&dir);
}
