//! The top-level keys: name, description, seed, models (checked against the table of models)
//! and the g limit.

use splash_core::units::Quantity;
use splash_models::ModelInfo;
use toml::Value;

use crate::error::StudyError;
use crate::params::{Bounds, Quant, parse_fixed};
use crate::reader::{Field, Table};

/// The longest study name: a directory name, which ext4, XFS, APFS and NTFS all limit to 255
/// bytes (the name is ASCII, so characters).
const MAX_NAME_LEN: usize = 255;

/// What the top level says.
pub(super) struct Top {
    pub name: String,
    pub description: Option<String>,
    pub seed: u64,
    /// The models, in the file's order.
    pub models: Vec<&'static ModelInfo>,
    pub g_limit: Option<f64>,
}

/// Reads the top-level keys, in the order their errors are reported.
pub(super) fn parse(root: &Table, defaults: &mut Vec<String>) -> Result<Top, StudyError> {
    let name = parse_name(root)?;
    let description = root
        .get("description")
        .map(|f| f.str().map(str::to_owned))
        .transpose()?;
    let seed = match root.get("seed") {
        Some(field) => parse_seed(&field)?,
        None => {
            defaults.push("seed = 0".to_owned());
            0
        }
    };
    let models = parse_models(root)?;
    let g_limit = root
        .get("g_limit")
        .map(|f| {
            parse_fixed(
                &f,
                &Quant::new("g_limit", Quantity::Dimensionless, Bounds::Positive),
            )
        })
        .transpose()?;
    Ok(Top {
        name,
        description,
        seed,
        models,
        g_limit,
    })
}

fn parse_name(root: &Table) -> Result<String, StudyError> {
    let field = root.get("name").ok_or_else(|| {
        root.missing(
            "name",
            "give the study a name, e.g. name = \"drop-tests\" (it names the results directory)",
        )
    })?;
    let name = field.str()?;
    let allowed =
        "use ASCII letters, digits, \"-\", \"_\" and \".\" only (the name becomes a directory)";
    if name.is_empty() {
        return Err(field.err(format!("is empty; {allowed}")));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.')))
    {
        return Err(field.err(format!("\"{name}\" contains {c:?}; {allowed}")));
    }
    if name.len() > MAX_NAME_LEN {
        // Caught here, not when `splash run` fails to create the directory after the check
        // said the study was valid.
        return Err(field.err(format!(
            "is {} characters long; a study name has at most {MAX_NAME_LEN} (it becomes a directory name, which most file systems limit to 255 bytes)",
            name.len()
        )));
    }
    if name.starts_with('.') {
        // "." and ".." would write outside results/, and ".x" would be hidden.
        return Err(field.err(format!(
            "\"{name}\" starts with \".\"; start it with a letter or digit"
        )));
    }
    Ok(name.to_owned())
}

fn parse_seed(field: &Field) -> Result<u64, StudyError> {
    match field.value {
        Value::Integer(i) => u64::try_from(*i).map_err(|_| {
            field.err(format!(
                "{i} is out of range: seed must be a non-negative integer"
            ))
        }),
        _ => Err(field.expected("a non-negative integer")),
    }
}

/// `models`: names of the table of models, none twice.
fn parse_models(root: &Table) -> Result<Vec<&'static ModelInfo>, StudyError> {
    let names: Vec<&str> = splash_registry::names().collect();
    let allowed = format!("allowed: {}", names.join(", "));
    let field = root.get("models").ok_or_else(|| {
        root.missing(
            "models",
            &format!(
                "name the models to run, e.g. models = [\"{}\"] ({allowed})",
                names[0]
            ),
        )
    })?;
    let items = field.array()?;
    if items.is_empty() {
        return Err(field.err(format!("is empty; name at least one model ({allowed})")));
    }
    let mut models: Vec<&'static ModelInfo> = Vec::with_capacity(items.len());
    for item in &items {
        let name = item.str()?;
        let Some(info) = splash_registry::find(name) else {
            return Err(StudyError::located(
                &field.path,
                &item.path,
                format!("unknown model \"{name}\" ({allowed})"),
            ));
        };
        if models.iter().any(|m| m.name == name) {
            return Err(StudyError::located(
                &field.path,
                &item.path,
                format!("\"{name}\" is listed twice"),
            ));
        }
        models.push(info);
    }
    Ok(models)
}
