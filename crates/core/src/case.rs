//! One fully resolved design point: every input a model may read, in SI.
//!
//! The study crate builds a `Case` per design point; a model reads what it needs and says
//! `RunError::Invalid` when something it needs is missing, so a missing input is a row with a
//! reason, never a silent default. Settings that are the same at every point of a study (the
//! solver's tolerances, `[sph]`, the shell options, a surrogate) are not here: a model is
//! built with them once. Which field is which study key and runs.parquet column, and its
//! default, is the input table (`crate::inputs::INPUTS`).

use crate::body::Body;
use crate::inputs::{INPUTS, Input, InputTable};

/// Water properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Water {
    /// Density rho, kg/m^3. Default 1000 (the input table's `water.density`).
    pub density_kg_m3: f64,
    /// Speed of sound c, m/s, for the acoustic shock pressure rho c V0. Default 1480 (the
    /// input table's `water.sound_speed`).
    pub sound_speed_m_s: f64,
}

impl Default for Water {
    fn default() -> Self {
        Water {
            density_kg_m3: Input::WaterDensity
                .spec()
                .default_value()
                .unwrap_or(f64::NAN),
            sound_speed_m_s: Input::SoundSpeed.spec().default_value().unwrap_or(f64::NAN),
        }
    }
}

/// Elastic properties of a shell bottom (read by the shell models only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShellMaterial {
    /// Young's modulus E, Pa. No default.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio nu, dimensionless. Default 0.3.
    pub poisson: f64,
}

/// How many dimensionless analytic inputs (`x1`..`x8`) a case carries.
pub const N_X: usize = 8;

/// A design point, resolved to SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Vertical contact velocity V0 at first touch, m/s (positive downwards).
    pub velocity_m_s: f64,
    /// Pitch of the body axis from vertical, degrees. Default 0.
    pub pitch_deg: f64,
    /// Body mass M, kg (a weight in lb is converted with g0). Required by every impact model.
    pub mass_kg: Option<f64>,
    /// Shell thickness h, m. Required by the shell models.
    pub gauge_m: Option<f64>,
    /// Damping ratio zeta of the shell (eq. 2.46). Default 0.
    pub damping_ratio: f64,
    /// Virtual-mass constant k: m* = k rho r^3 (3-D) or k rho c^2 per unit length (2-D).
    /// Default pi/2 (Bingman eq. 2.5/2.7; von Karman's semicircle in 2-D).
    pub vm_constant: f64,
    /// Body geometry.
    pub body: Body,
    /// Water properties.
    pub water: Water,
    /// Shell material, where the study gives one.
    pub shell: Option<ShellMaterial>,
    /// Dimensionless inputs `x1`..`x8` of the analytic test models (`ishigami`, `sobol-g`),
    /// which check the UQ layer against known answers; unset (`None`) in physical studies.
    pub x: [Option<f64>; N_X],
}

impl Case {
    /// A case with the input table's defaults for everything but body and velocity; mass,
    /// gauge, shell and the analytic inputs are left unset.
    pub fn new(body: Body, velocity_m_s: f64) -> Case {
        let mut case = Case {
            velocity_m_s,
            pitch_deg: f64::NAN,
            mass_kg: None,
            gauge_m: None,
            damping_ratio: f64::NAN,
            vm_constant: f64::NAN,
            body,
            water: Water::default(),
            shell: None,
            x: [None; N_X],
        };
        for spec in INPUTS.iter().filter(|s| s.table == InputTable::Parameters) {
            if let Some(v) = spec.default_value() {
                (spec.set)(&mut case, v);
            }
        }
        case
    }

    /// The value of `input` in this case, in the unit of its column; `None` where the case has
    /// none (an unset mass, a property the body's shape does not have).
    pub fn get(&self, input: Input) -> Option<f64> {
        (input.spec().get)(self)
    }

    /// The value of the runs.parquet input column `column`, `None` where the case has none or
    /// no input has that column.
    pub fn column_value(&self, column: &str) -> Option<f64> {
        Input::from_column(column).and_then(|i| self.get(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_case_takes_the_table_defaults() {
        let c = Case::new(Body::Sphere { radius_m: 0.6 }, 3.0);
        assert_eq!(c.velocity_m_s, 3.0);
        assert_eq!(c.pitch_deg, 0.0);
        assert_eq!(c.damping_ratio, 0.0);
        assert_eq!(c.vm_constant, std::f64::consts::FRAC_PI_2);
        assert_eq!((c.mass_kg, c.gauge_m, c.shell), (None, None, None));
        assert_eq!(c.water.density_kg_m3, 1000.0);
        assert_eq!(c.water.sound_speed_m_s, 1480.0);
        assert_eq!(c.x, [None; N_X]);
        assert_eq!(c.column_value("radius_m"), Some(0.6));
        assert_eq!(c.column_value("length_m"), None);
        assert_eq!(c.column_value("nope"), None);
    }
}
