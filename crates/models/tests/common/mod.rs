//! Shared by the validation tests: the published tables in the repository's `data/published/`
//! (its README names each source by author, year, title and table).
#![allow(dead_code)] // each test file uses its own part of this module

/// The text of one of the published tables.
pub fn data(name: &str) -> String {
    let path = format!("{}/../../data/published/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Split a CSV line on commas (the published tables quote nothing).
pub fn cells(line: &str) -> Vec<&str> {
    line.split(',').collect()
}

/// Bingman's shell model (Bingman 1967, *Water Impact Loads on Structures*, Section II and
/// Appendix B): sphere R = 2 ft, W = 30 lb, aluminium E = 10.5e6 psi, nu = 0.3, water
/// rho g = 62.5 lb/ft^3, with gauge `h_in` inches at `v_fps` ft/s.
pub fn thesis_shell(h_in: f64, v_fps: f64) -> splash_models::Case {
    use splash_models::units::{FT, IN, LB_MASS, PSI};
    use splash_models::{Body, Case, ShellMaterial};
    let mut case = Case::new(Body::Sphere { radius_m: 2.0 * FT }, v_fps * FT);
    case.mass_kg = Some(30.0 * LB_MASS);
    case.water.density_kg_m3 = 62.5 * LB_MASS / (FT * FT * FT);
    case.gauge_m = Some(h_in * IN);
    case.shell = Some(ShellMaterial {
        youngs_modulus_pa: 10.5e6 * PSI,
        poisson: 0.3,
    });
    case
}
