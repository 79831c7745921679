//! `splash models` and `splash units`: the table of models and the units of every quantity,
//! printed from the tables the study parser itself checks against, so the list cannot drift
//! from what a study may say.

use splash_core::units::Quantity;
use splash_models::{SettingsTable, TimeWindow};
use splash_registry::MODELS;

/// The lines of `splash models`: each model with the inputs it needs, the study tables it
/// reads, the outputs it fills and its time window.
pub fn models() -> Vec<String> {
    let mut out = Vec::new();
    for m in MODELS {
        out.push(format!("{}: {}", m.name, m.doc));
        let needs: Vec<String> = m
            .needs
            .iter()
            .map(|i| format!("{} ({})", i.column(), i.spec().path()))
            .collect();
        if !needs.is_empty() {
            out.push(format!("  needs    {}", needs.join(", ")));
        }
        let tables: Vec<String> = m
            .tables
            .iter()
            .map(|t| {
                let what = if *t == SettingsTable::Ode {
                    "[solver] ode_rtol, thesis_replica".to_owned()
                } else {
                    format!("[{}]", t.name())
                };
                if t.required() {
                    format!("{what} (required)")
                } else {
                    what
                }
            })
            .collect();
        if !tables.is_empty() {
            out.push(format!("  reads    {}", tables.join(", ")));
        }
        let outputs: Vec<&str> = m.outputs.iter().map(|o| o.column()).collect();
        out.push(format!(
            "  outputs  {} (every other output null)",
            outputs.join(", ")
        ));
        out.push(format!("  valid    {}", m.validity));
        out.push(format!(
            "  window   {}",
            match m.window {
                TimeWindow::Solver =>
                    "[solver]'s: automatic (15 ms doubled until the peak has passed, up to t_max) or a fixed t_end".to_owned(),
                TimeWindow::Own(words) => words.to_owned(),
                TimeWindow::Timeless => "none (no time)".to_owned(),
            }
        ));
    }
    out
}

/// The lines of `splash units`: per quantity, the unit its values are held in and every unit
/// a study may write it in.
pub fn units() -> Vec<String> {
    let mut out = vec![
        "Every quantity in a study file carries its unit, e.g. \"20 ft/s\"; numbers without a \
         unit are dimensionless."
            .to_owned(),
    ];
    for q in Quantity::DIMENSIONAL {
        out.push(format!(
            "  {:<20} held in {:<7} {}",
            q.name(),
            q.canonical_unit(),
            q.unit_list()
                .split_once(": ")
                .map_or(String::new(), |(_, list)| list.to_owned())
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_model_and_unit_is_listed() {
        let m = models().join("\n");
        for info in MODELS {
            assert!(m.contains(&format!("{}: ", info.name)), "{}", info.name);
        }
        assert!(m.contains("needs    mass_kg (parameters.weight)"), "{m}");
        let u = units().join("\n");
        assert!(
            u.contains("speed") && u.contains("mph") && u.contains("psi"),
            "{u}"
        );
    }
}
