//! Numerical parameters of the SPH solver, as a plain struct whose field docs give unit and
//! default (the style of rapier's `IntegrationParameters`).

use crate::eos::Eos;
use crate::kernel::Kernel;

/// How the artificial sound speed c0 is chosen.
///
/// The rule: c0 = 10 x the fastest flow the run will see, and never above the real water's
/// sound speed. A weakly-compressible fluid at Mach number M = U/c0 varies in density by about
/// M^2, so 10 x keeps the bulk within 1 % (Monaghan 1994; Challa's 100 m/s at 9.8 m/s is the
/// same rule for the body speed alone). The fastest flow is the largest of:
/// - the body's contact velocity V0;
/// - the free-fall speed sqrt(2 g H) of the tallest water (a collapsing column, or the
///   hydrostatic compression of a deep tank);
/// - for a water entry (see `crate::entry`), Wagner's contact-line speed dc/dt = kappa V0 dr/dy,
///   the speed at which the spray root runs out along the body, at the depth of the von Karman
///   impact peak (or two particle spacings in, where the load is largest at contact): a wedge
///   (pi/2) V0 cot(deadrise), 4.3 V0 at 20 deg; a cone (4/pi) V0 cot(deadrise); a cylinder or
///   sphere V0 sqrt(R/y)-like, a few V0 at its peak depth.
///
/// The last term is what the body speed alone missed: measured on a 20 deg wedge at constant
/// velocity (y in [12, 20] mm, 20 particles per half-width) the force is 0.63, 0.78, 0.85 and
/// 0.93 of Wagner's at c0 = 10, 20, 43 and 80 V0, so with c0 = 10 V0 (Mach 0.43 at the spray
/// root) it fell below the mid-point of von Karman and Wagner; and a sphere's peak at 10 V0 did
/// not converge monotonically. The time step scales as 1/c0, so a steep sharp keel costs what
/// it did (a 67.5 deg cone's flank: dc/dt = 0.53 V0) and a flat or round one more: a 20 deg
/// wedge about four times the old cost, Challa's round-nosed cone (peak on the nose) twice. A
/// 5 deg wedge at 8 m/s would need 1480 m/s, where the cap holds it (real slamming that flat is
/// acoustic and air-cushioned, outside this model anyway).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SoundSpeed {
    /// c0 = factor x the fastest flow speed of the rule above, capped at the real water's
    /// sound speed (`case.water.sound_speed_m_s`) in an entry.
    Auto {
        /// Multiple of the largest expected flow speed, dimensionless. Default 10.
        factor: f64,
    },
    /// A fixed sound speed, m/s (Challa used 100 m/s).
    Fixed {
        /// c0, m/s.
        m_s: f64,
    },
}

impl Default for SoundSpeed {
    fn default() -> SoundSpeed {
        // The factor a study may set, stated once in `SphSettings::default`.
        SoundSpeed::Auto {
            factor: splash_models::SphSettings::default().sound_speed_factor,
        }
    }
}

impl SoundSpeed {
    /// The sound speed for a largest expected flow speed `v_ref` (m/s).
    pub fn resolve(self, v_ref: f64) -> f64 {
        match self {
            SoundSpeed::Auto { factor } => factor * v_ref,
            SoundSpeed::Fixed { m_s } => m_s,
        }
    }
}

/// Numerical parameters of the weakly-compressible solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphParams {
    /// Smoothing kernel. Default Wendland C2.
    pub kernel: Kernel,
    /// Smoothing length over particle spacing, h/dx, dimensionless. Default 1.5: 28
    /// neighbours inside the 2h support in 2-D, and a support of exactly three lattice
    /// spacings. Measured on a still tank, Wendland C2 at 1.3 (PySPH's choice) lets the square
    /// start lattice rearrange into a standing current of ~2 % of sqrt(2 g H) with the floor
    /// pressure 3 % high; 1.5 and 2.0 stay at rest within 1 %, 1.6-1.7 do not. Cost grows as
    /// (h/dx)^2 per step, less per simulated second (dt grows with h).
    pub h_over_dx: f64,
    /// Equation of state. Default Tait with gamma = 7.
    pub eos: Eos,
    /// Artificial sound speed. Default `Auto { factor: 10 }`.
    pub sound_speed: SoundSpeed,
    /// Monaghan artificial-viscosity alpha (Challa eq. 20-21), dimensionless. Default 0.05:
    /// it damps a particle mode of a few g that follows the peak of heavy, slow slams (the
    /// ripple of a 60 kg/m wedge at 5 m/s: 4.3 g at 0.02, 1.5 g at 0.05), and the effective
    /// viscosity alpha h c0 / 8 leaves a dam-break front within 2.5 % of PySPH's (alpha 0.1,
    /// no delta-SPH). results/validation/sph.md, sections 2 and 5.
    pub alpha: f64,
    /// Monaghan artificial-viscosity beta (the quadratic, shock term), dimensionless. Default 0
    /// (no shocks at Mach 0.1).
    pub beta: f64,
    /// delta-SPH density-diffusion coefficient (Molteni & Colagrossi 2009, with the
    /// hydrostatic correction of Fourtakas et al. 2019), dimensionless. Default 0.1.
    pub delta: f64,
    /// Courant number C_CFL of Challa eq. 22, applied to the acoustic-viscous and the force
    /// conditions, dimensionless. Default 0.2.
    pub cfl: f64,
    /// Floor of the water pressure, Pa (gauge). Default 0: the water holds no tension. SPH
    /// particles under tension attract and clump (the tensile instability), which at a spray
    /// root or behind a decelerating keel turns into noise in the load; real water cavitates
    /// at about -100 kPa gauge, so the cut-off at zero only removes the suction a decelerating
    /// body feels after its impact peak.
    pub min_pressure_pa: f64,
    /// A step smaller than this fraction of the first step means the run has blown up
    /// (`SphError::StepCollapsed`), dimensionless. Default 1e-3.
    pub min_dt_ratio: f64,
}

impl Default for SphParams {
    fn default() -> SphParams {
        SphParams {
            kernel: Kernel::WendlandC2,
            h_over_dx: 1.5,
            eos: Eos::TAIT_WATER,
            sound_speed: SoundSpeed::default(),
            alpha: 0.05,
            beta: 0.0,
            delta: 0.1,
            cfl: 0.2,
            min_pressure_pa: 0.0,
            min_dt_ratio: 1e-3,
        }
    }
}

impl SphParams {
    /// Check every field is in its valid range; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {v} must be positive"))
            }
        };
        let nonneg = |name: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {v} must be zero or positive"))
            }
        };
        pos("h_over_dx", self.h_over_dx)?;
        if self.h_over_dx > 3.0 {
            return Err(format!(
                "h_over_dx = {} is above 3 (over 110 neighbours per particle): surely a slip",
                self.h_over_dx
            ));
        }
        if let Eos::Tait { gamma } = self.eos {
            pos("eos gamma", gamma)?;
        }
        match self.sound_speed {
            SoundSpeed::Auto { factor } => pos("sound_speed factor", factor)?,
            SoundSpeed::Fixed { m_s } => pos("sound_speed", m_s)?,
        }
        nonneg("alpha", self.alpha)?;
        nonneg("beta", self.beta)?;
        nonneg("delta", self.delta)?;
        pos("cfl", self.cfl)?;
        pos("min_dt_ratio", self.min_dt_ratio)?;
        if !(self.min_pressure_pa.is_finite() && self.min_pressure_pa <= 0.0) {
            return Err(format!(
                "min_pressure_pa = {} must be zero or negative (a floor on gauge pressure)",
                self.min_pressure_pa
            ));
        }
        Ok(())
    }
}
