//! The one table of outputs: every number a run can produce, as a runs.parquet column with its
//! unit and meaning, and the `Record` a model returns, one field per output.
//!
//! The table is written once, in the `outputs!` invocation below; the `Output` enum, the
//! `OUTPUTS` rows and `Record`'s fields are all generated from it, so adding an output is one
//! entry there (and the model that fills it). Everything that lists outputs (the runs schema,
//! the summary, the Sobol table, the surrogate, the divergence check) reads `Output::ALL`.
//!
//! A field a model does not produce stays `None` and becomes a null, never a zero, so a
//! notebook cannot mistake "not computed" for "computed as nothing".

use std::ops::{Index, IndexMut};

/// One row of the output table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutputSpec {
    /// Which output this row describes.
    pub id: Output,
    /// The runs.parquet column (the unit is in the name where it has one).
    pub column: &'static str,
    /// The unit of its values: an SI unit, `g0` (multiples of standard gravity), `%`, or `1`
    /// for a pure number.
    pub unit: &'static str,
    /// What it is: one or two sentences.
    pub doc: &'static str,
    /// For a categorical output, the names of its levels: the record holds the index of one
    /// (as a number) and runs.parquet the name, a dictionary-encoded string column. Empty for
    /// a number.
    pub levels: &'static [&'static str],
}

macro_rules! outputs {
    ($( $(#[doc = $doc:literal])+ $id:ident $field:ident $unit:literal
        $([ $($level:literal),+ ])?, )+) => {
        /// An output of a run: the name of a row of [`OUTPUTS`], in its order.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u8)]
        pub enum Output {
            $( $(#[doc = $doc])+ $id, )+
        }

        /// How many outputs there are.
        pub const N_OUTPUTS: usize = [$(Output::$id),+].len();

        impl Output {
            /// Every output, in table (and column) order.
            pub const ALL: [Output; N_OUTPUTS] = [$(Output::$id),+];
        }

        /// The output table, one row per [`Output`], in its order.
        pub static OUTPUTS: [OutputSpec; N_OUTPUTS] = [
            $( OutputSpec {
                id: Output::$id,
                column: stringify!($field),
                unit: $unit,
                doc: concat!($($doc),+).trim_ascii(),
                levels: &[$($($level),+)?],
            }, )+
        ];

        /// Outputs of one run, one field per row of [`OUTPUTS`] (`None` = not produced).
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Record {
            $( $(#[doc = $doc])+ pub $field: Option<f64>, )+
        }

        impl Index<Output> for Record {
            type Output = Option<f64>;
            fn index(&self, o: Output) -> &Option<f64> {
                match o { $( Output::$id => &self.$field, )+ }
            }
        }

        impl IndexMut<Output> for Record {
            fn index_mut(&mut self, o: Output) -> &mut Option<f64> {
                match o { $( Output::$id => &mut self.$field, )+ }
            }
        }

        impl Record {
            /// The first output that is a non-finite number, in table order, if any: a run
            /// that produced one diverged. Field by field (every run asks it, and an index by
            /// `Output` is a jump through a match).
            pub fn first_non_finite(&self) -> Option<(Output, f64)> {
                $( if let Some(v) = self.$field && !v.is_finite() {
                    return Some((Output::$id, v));
                } )+
                None
            }
        }
    };
}

outputs! {
    /// Maximum c.g. deceleration over the window, in units of g0.
    PeakG peak_g "g0",
    /// The first local maximum of the c.g. deceleration (the impact peak), g0.
    FirstPeakG first_peak_g "g0",
    /// Time of `peak_g` after first contact.
    TPeak t_peak_s "s",
    /// Maximum water force on the body (for 2-D bodies: per unit length times the length).
    PeakForce peak_force_n "N",
    /// Maximum mean footprint pressure (null where it is unbounded as t -> 0: the momentum
    /// models, and a round nose under the Logvinovich models).
    PeakPressure peak_pressure_pa "Pa",
    /// Mean footprint pressure (force / footprint area) at the time of the peak.
    PressureAtPeak pressure_at_peak_pa "Pa",
    /// Critical (buckling) pressure p_cr of the shell (eq. 2.29).
    PCr p_cr_pa "Pa",
    /// p_cr / peak pressure - 1; negative means the shell buckles.
    BucklingMargin buckling_margin "1",
    /// Maximum relative deflection of the shell.
    MaxDeflection max_deflection_m "m",
    /// 1.21 h / max deflection - 1 (eq. 2.30).
    DeflectionMargin deflection_margin "1",
    /// Coupled shell-water frequency over the first two cycles.
    FCoupled f_coupled_hz "Hz",
    /// Coupled frequency over the last cycles of the window.
    FLate f_late_hz "Hz",
    /// In-air shell frequency.
    FDry f_dry_hz "Hz",
    /// (f_coupled - f_dry) / f_dry, percent.
    FShift f_shift_pct "%",
    /// Peak acceleration of the shell's lower surface, g0.
    PeakShellG peak_shell_g "g0",
    /// Acoustic shock pressure rho c V0 of the first instant.
    ShockPressure shock_pressure_pa "Pa",
    /// How long the acoustic shock pressure lasts, R V0 / (2 c^2) (Bingman Section V); null for
    /// a body without a spherical bottom.
    ShockDuration shock_duration_s "s",
    /// Largest Brinkley dynamic response DR_x of the crew (eyeballs in), g0; with `[crew]` only.
    DrXMax dr_x_max "g0",
    /// Most negative DR_x (eyeballs out), g0; positive where DR_x never goes below zero.
    DrXMin dr_x_min "g0",
    /// Largest absolute DR_y (lateral), g0.
    DrYMax dr_y_max "g0",
    /// Largest DR_z (eyeballs down: along the spine, headward push), g0.
    DrZMax dr_z_max "g0",
    /// Most negative DR_z (eyeballs up), g0; positive where DR_z never goes below zero.
    DrZMin dr_z_min "g0",
    /// Largest beta = sqrt(sum (DR_i / limit_i)^2) against `[crew] limits` (Brinkley's low
    /// level by default; each limit by the sign of DR_i); above 1 the limits are exceeded.
    BetaMax beta_max "1",
    /// When beta was largest, after first contact.
    TBetaMax t_beta_max_s "s",
    /// The strictest of Brinkley's risk levels (Brinkley et al. 1990) whose limits the crew's
    /// response stays within (beta <= 1): `low`, `moderate`, `high`, or `above-high`.
    CrewRisk crew_risk "level" ["low", "moderate", "high", "above-high"],
}

/// The limit of `beta_max`: above 1 the crew's DR limits are exceeded (what the summary's
/// exceedance, `--until-ci --criterion beta` and `splash envelope --criterion beta` hold it to).
pub const BETA_LIMIT: f64 = 1.0;

impl std::fmt::Display for Output {
    /// The runs.parquet column.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.column())
    }
}

impl Output {
    /// The crew's columns, which every model with a crew response fills with `[crew]`.
    pub const CREW: [Output; 8] = [
        Output::DrXMax,
        Output::DrXMin,
        Output::DrYMax,
        Output::DrZMax,
        Output::DrZMin,
        Output::BetaMax,
        Output::TBetaMax,
        Output::CrewRisk,
    ];

    /// This output's row of the table.
    pub fn spec(self) -> &'static OutputSpec {
        &OUTPUTS[self as usize]
    }

    /// The runs.parquet column.
    pub fn column(self) -> &'static str {
        self.spec().column
    }

    /// Whether it is categorical (a name from [`OutputSpec::levels`]) rather than a number.
    pub fn is_categorical(self) -> bool {
        !self.spec().levels.is_empty()
    }

    /// The output whose runs.parquet column is `column`.
    pub fn from_column(column: &str) -> Option<Output> {
        OUTPUTS.iter().find(|s| s.column == column).map(|s| s.id)
    }
}

impl Record {
    /// The outputs in table order.
    pub fn values(&self) -> [Option<f64>; N_OUTPUTS] {
        Output::ALL.map(|o| self[o])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_record_is_indexed_by_the_table_in_order() {
        let mut r = Record::default();
        for (i, o) in Output::ALL.into_iter().enumerate() {
            assert_eq!(o.spec().id, o);
            assert_eq!(Output::from_column(o.column()), Some(o));
            assert!(!o.spec().doc.is_empty() && !o.spec().doc.starts_with(' '));
            r[o] = Some(i as f64);
        }
        assert_eq!(
            r.values().map(|v| v.unwrap() as usize),
            std::array::from_fn(|i| i)
        );
        assert_eq!(r.t_peak_s, Some(2.0));
        assert_eq!(Output::TPeak.column(), "t_peak_s");
        assert_eq!(Output::from_column("nope"), None);
        assert_eq!(r.first_non_finite(), None);
        r.f_late_hz = Some(f64::NAN);
        assert!(matches!(r.first_non_finite(), Some((Output::FLate, v)) if v.is_nan()));
        r.first_peak_g = Some(f64::NEG_INFINITY);
        assert_eq!(
            r.first_non_finite(),
            Some((Output::FirstPeakG, f64::NEG_INFINITY)),
            "the first in table order"
        );
    }
}
