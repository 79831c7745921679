//! The two-degree-of-freedom shell: the body's rigid mass M_R = M - M_s on the shell's spring
//! K(y1), the shell's lower centre (mass M_s) against the virtual mass m* of the water.
//!
//! Momentum (eq. 2.17-2.18): M V0 = M_R y1' + M_s y2' + m* (y1' - chi delta'), delta = y1 - y2.
//! The spring (with the damper of eq. 2.46) decelerates the rigid mass: M_R y1'' = -F,
//! F = K delta + c delta'. With M_s = 0 and chi = 1 these are eq. 2.42-2.43 in the c.g.
//! coordinates (`shell-2dof`) and eq. 2.44-2.45 in the lower surface's (`shell-2dof-wet`).
//!
//! Converged, both are integrated in one well-conditioned form. Its states are y1, the impulse
//! j = M_R (V0 - y1') the spring has delivered, delta, and the depth y_r of the rigid body of
//! the same inputs (for the oscillatory part of the acceleration, SPEC `f_coupled_hz`):
//!   y1' = V0 - j / M_R,  j' = F,  delta' = (m* y1' - j M / M_R) / (M_s + chi m*),
//!   y_r' = V0 / (1 + m*(y_r) / M).
//! Carrying j rather than y1' avoids the cancellation of eq. 2.42's M (y1' - V0) / m* (both
//! factors vanish at contact). The lower surface's acceleration of eq. 2.45 (B.7) is then
//! evaluated on this solution; integrating eq. 2.45 itself would not do, because its
//! -m*'/m* y2' term is a decay rate of -(3/2)/t that no explicit scheme can start at t = 0.
//!
//! The start is singular: at contact m* = 0 and delta' is 0/0 (B.4). Its limit is V0 / chi (the
//! wetted surface stops; j / m* vanishes like t^1.5), and the solution has half-integer powers of
//! t (r ~ t^(1/2), m* ~ t^(3/2)). Both are handled by integrating in s = sqrt(t):
//! dx/ds = 2 s f(x). In s every state is analytic at the start (y1 = V0 s^2 + ..., m* ~ s^3,
//! j / m* ~ s^3), the right-hand side at s = 0 is exactly zero, and where a stage meets m* = 0
//! the limit V0 / chi is used for delta'. So the integrator starts at t = 0 itself with its
//! full order, and no offset is needed. (A damper, c ~ sqrt(K m*) ~ s^(5/2), and the Kelvin
//! law, with its mu^2 ln(mu), leave a non-analytic term, which costs the controller a few short
//! first steps.) Peaks and zero crossings are located on the dense output (Brent's methods on
//! the interpolant), never on the step grid.
//!
//! The `thesis_replica` option instead reproduces the 1967 AFIT program (Appendix B, Tables IX
//! and X): classic RK4 at 0.00025 s in the thesis' own variables (B.2-B.4 or B.5-B.8), footprint
//! r^2 = 2 R y, masses W / 32.2 ft/s^2, started at y1 = 1e-6 ft, and a first stage whose
//! deflection rate is V0 / 2 (SPEC "Definitions"); its outputs are read off the step grid, as
//! the thesis read its tables.

use std::f64::consts::PI;
use std::ops::ControlFlow;

use crate::body::Body;
use crate::numeric;
use crate::ode::{self, Dense, OdeError, Stats, Step, Tolerance};
use crate::rigid::{RigidProblem, THESIS_G, Theory, shock_duration_s, shock_pressure};
use crate::settings::{ShellOptions, ShellStiffness, SolverSettings};
use crate::shell::stiffness::{self, StiffnessLaw};
use crate::{Case, G0, Model, Record, RunError, Sample};

/// A shell model, `shell-2dof` or `shell-2dof-wet` by its formulation, with the study's solver
/// settings and shell options.
#[derive(Clone, Debug, PartialEq)]
pub struct Shell {
    /// Which pair of equations.
    pub formulation: Formulation,
    /// Window, integrator tolerance, the thesis replica. Default [`SolverSettings::DEFAULT`].
    pub solver: SolverSettings,
    /// Spring law, shell mass, chi, dry frequency. Default [`ShellOptions::DEFAULT`].
    pub options: ShellOptions,
}

impl Shell {
    /// `shell-2dof` with the default settings and options.
    pub const CENTRE_OF_GRAVITY: Shell = Shell::new(
        Formulation::CentreOfGravity,
        SolverSettings::DEFAULT,
        ShellOptions::DEFAULT,
    );
    /// `shell-2dof-wet` with the default settings and options.
    pub const LOWER_SURFACE: Shell = Shell::new(
        Formulation::LowerSurface,
        SolverSettings::DEFAULT,
        ShellOptions::DEFAULT,
    );

    /// The model of `formulation` with these settings and options.
    pub const fn new(
        formulation: Formulation,
        solver: SolverSettings,
        options: ShellOptions,
    ) -> Shell {
        Shell {
            formulation,
            solver,
            options,
        }
    }

    /// The problem of one case, validated.
    pub fn problem(&self, case: &Case) -> Result<ShellProblem, RunError> {
        ShellProblem::new(case, self.formulation, &self.solver, &self.options)
    }
}

impl Model for Shell {
    fn name(&self) -> &'static str {
        self.formulation.model_name()
    }
    fn run(&self, case: &Case) -> Result<Record, RunError> {
        self.problem(case)?.record()
    }
    fn history(&self, case: &Case, n: usize) -> Result<Option<Vec<Sample>>, RunError> {
        self.problem(case)?.history(n).map(Some)
    }
    fn cost_hint_s(&self, _case: &Case) -> f64 {
        // Measured: about 30 us a run at the default tolerance and t_end = 15 ms.
        3e-5
    }
}

/// Which pair of equations a shell model is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Eq. 2.42-2.43 (B.2-B.4): the c.g. velocity from momentum, the c.g. acceleration from the
    /// spring.
    CentreOfGravity,
    /// Eq. 2.44-2.45 (B.5-B.8): the lower surface's velocity from momentum, its acceleration
    /// from the force on the virtual mass. Adds `peak_shell_g`.
    LowerSurface,
}

impl Formulation {
    /// The name of the model of this formulation, as study files and the `model` column
    /// spell it.
    pub fn model_name(self) -> &'static str {
        match self {
            Formulation::CentreOfGravity => "shell-2dof",
            Formulation::LowerSurface => "shell-2dof-wet",
        }
    }
}

/// The thesis started its program at y1 = 1e-6 ft (Appendix B), m.
const THESIS_START_DEPTH: f64 = 1e-6 * 0.3048;
/// The thesis' Runge-Kutta step, s.
pub const THESIS_STEP: f64 = 0.00025;

/// The wetted footprint of the shell's spherical bottom, r(y)^2, which is also the loaded circle
/// of radius c = r of the spring laws (eq. 2.33-2.34) and the pressure's area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wetted {
    /// r^2 = 2 R y - y^2 (eq. 2.6, SPEC "Definitions"), held from `rim_depth` on: the equator of
    /// a sphere, the base of a capsule, where the flow separates (as `Footprints` has it).
    Segment {
        /// Sphere radius R, m.
        radius: f64,
        /// Depth at which the footprint stops growing, m.
        rim_depth: f64,
    },
    /// r^2 = 2 R y, the 1967 program's small-depth form (not held).
    Paraboloid {
        /// Sphere radius R, m.
        radius: f64,
    },
}

impl Wetted {
    /// r^2 at depth y >= 0, m^2.
    #[inline(always)]
    pub fn r2(&self, y: f64) -> f64 {
        match *self {
            Wetted::Segment { radius, rim_depth } => {
                let y = y.clamp(0.0, rim_depth);
                y * (2.0 * radius - y)
            }
            Wetted::Paraboloid { radius } => 2.0 * radius * y.max(0.0),
        }
    }

    /// d(r^2)/dy at depth y, m.
    #[inline(always)]
    pub fn dr2(&self, y: f64) -> f64 {
        match *self {
            Wetted::Segment { radius, rim_depth } => {
                if y < rim_depth {
                    2.0 * (radius - y.max(0.0))
                } else {
                    0.0
                }
            }
            Wetted::Paraboloid { radius } => 2.0 * radius,
        }
    }
}

/// A shell impact reduced to its ingredients, in SI as the case gives them. The fields are
/// public so that a study of the model (a test, a validation script) can change one ingredient
/// at a time; `solve`, `trace` and `replica_history` read them afresh.
#[derive(Clone, Debug, PartialEq)]
pub struct ShellProblem {
    /// The formulation (decides `peak_shell_g`, and the replica's equations).
    pub formulation: Formulation,
    /// The footprint of the converged model (the replica always uses r^2 = 2 R y).
    pub wetted: Wetted,
    /// Shell radius R, m.
    pub radius: f64,
    /// Virtual-mass constant k of m* = k rho r^3.
    pub vm_constant: f64,
    /// Water density rho, kg/m^3.
    pub rho: f64,
    /// Body mass M, kg (the shell mass included).
    pub mass: f64,
    /// Contact velocity V0, m/s.
    pub v0: f64,
    /// Window end t_end, s.
    pub t_end: f64,
    /// Gauge h, m.
    pub gauge: f64,
    /// Young's modulus E, Pa.
    pub youngs: f64,
    /// Poisson ratio nu.
    pub poisson: f64,
    /// The spring law.
    pub stiffness: ShellStiffness,
    /// Shell mass M_s, kg (part of M).
    pub shell_mass: f64,
    /// Wetted-velocity fraction chi.
    pub chi: f64,
    /// Damping ratio zeta of eq. 2.46.
    pub zeta: f64,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Reproduce the 1967 program instead of converging.
    pub replica: bool,
    /// The shell's in-air frequency, Hz, where the study gives one.
    pub dry_frequency_hz: Option<f64>,
    /// rho c V0, Pa.
    pub shock_pressure: f64,
    /// R V0 / (2 c^2), s (Section V).
    pub shock_duration: Option<f64>,
}

/// Everything the outputs are made of at one instant, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShellPoint {
    /// Time after contact, s.
    pub t: f64,
    /// C.g. penetration y1, m.
    pub depth: f64,
    /// C.g. velocity y1', m/s.
    pub velocity: f64,
    /// Relative deflection delta = y1 - y2 of the shell's lower centre, m (positive inwards).
    pub deflection: f64,
    /// delta', m/s.
    pub deflection_rate: f64,
    /// Spring and damper force F = K delta + c delta' on the rigid mass, N (the water force when
    /// M_s = 0).
    pub force: f64,
    /// C.g. deceleration F / M_R, m/s^2.
    pub accel: f64,
    /// F over the footprint area pi r(y1)^2, Pa (Bingman's pressure, eq. A.6; for eq. 2.34 it is
    /// E h delta / R^2, eq. 2.26 inverted).
    pub pressure: f64,
    /// Deceleration of the rigid body of the same inputs at the same time, m/s^2.
    pub rigid_accel: f64,
    /// Velocity of the rigid body of the same inputs at the same time, m/s.
    pub rigid_velocity: f64,
    /// Acceleration y2'' of the shell's lower centre (positive downwards), m/s^2 (eq. 2.45).
    pub shell_accel: f64,
}

/// One line of the replica's output sheet (Table IX's columns, and Table X's deflection).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplicaRow {
    /// The state and outputs at the end of the step, SI.
    pub point: ShellPoint,
    /// Acceleration as the program printed it: force / weight, in units of 32.2 ft/s^2.
    pub accel_g: f64,
}

/// The record of a converged run, with how hard the integrator worked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShellSolution {
    /// The outputs.
    pub record: Record,
    /// Integrator effort (steps, RHS evaluations).
    pub stats: Stats,
    /// Evaluations of one output on the dense output, spent locating peaks and zero crossings,
    /// plus the right-hand-side evaluations that built those dense outputs (three a step, on
    /// the steps that bracket an event).
    pub event_evals: u32,
}

impl ShellProblem {
    /// Validate a case and reduce it, with the study's solver settings and shell options;
    /// `RunError::Invalid` names what to set or change.
    pub fn new(
        case: &Case,
        formulation: Formulation,
        solver: &SolverSettings,
        opts: &ShellOptions,
    ) -> Result<ShellProblem, RunError> {
        let inv = |m: String| Err(RunError::Invalid(m));
        let (radius, rim_depth) = match case.body {
            Body::Sphere { radius_m } => (radius_m, radius_m),
            Body::Capsule {
                radius_m,
                base_radius_m,
            } if case.pitch_deg == 0.0 => (
                radius_m,
                radius_m
                    - (radius_m * radius_m - base_radius_m * base_radius_m)
                        .max(0.0)
                        .sqrt(),
            ),
            Body::Capsule { .. } => {
                return inv(format!(
                    "the shell models load the capsule's spherical bottom at its apex; pitch {} deg \
                     moves the load off it (set parameters.pitch = \"0 deg\")",
                    case.pitch_deg
                ));
            }
            ref b => {
                return inv(format!(
                    "the shell models need a spherical shell bottom (body shape sphere or capsule), \
                     not a {}",
                    b.shape_name()
                ));
            }
        };
        if case.mass_kg.is_none() {
            return inv("the shell models need the body's weight (parameters.weight)".into());
        }
        let Some(gauge) = case.gauge_m else {
            return inv("the shell models need the shell gauge h (parameters.gauge)".into());
        };
        let Some(shell) = case.shell else {
            return inv(
                "the shell models need the shell material ([shell] youngs_modulus = ...)".into(),
            );
        };
        // Velocity, mass, vm_constant, water density and the body's own dimensions.
        let rigid = RigidProblem::new(case, Theory::VonKarman, solver)?;
        if !(gauge.is_finite() && gauge > 0.0 && gauge < radius) {
            return inv(format!(
                "gauge {gauge} m must be positive and below the radius"
            ));
        }
        let (youngs, poisson) = (shell.youngs_modulus_pa, shell.poisson);
        if !(youngs.is_finite() && youngs > 0.0) {
            return inv(format!("Young's modulus {youngs} Pa must be positive"));
        }
        if !(0.0..0.5).contains(&poisson) {
            return inv(format!("Poisson ratio {poisson} must be in [0, 0.5)"));
        }
        let (shell_mass, chi) = (opts.shell_mass_kg, opts.chi);
        if !(shell_mass.is_finite() && shell_mass >= 0.0 && shell_mass < rigid.mass) {
            return inv(format!(
                "shell mass {shell_mass} kg must be at least 0 and below the body mass {} kg",
                rigid.mass
            ));
        }
        if !(chi > 0.0 && chi <= 1.0) {
            return inv(format!("shell.chi {chi} must be in (0, 1]"));
        }
        let zeta = case.damping_ratio;
        if !(zeta.is_finite() && zeta >= 0.0) {
            return inv(format!("damping ratio {zeta} must be 0 or positive"));
        }
        let t_end = solver.t_end_s;
        if !(t_end.is_finite() && t_end > 0.0) {
            return inv(format!("t_end {t_end} s must be positive"));
        }
        let rtol = solver.ode_rtol;
        if !(rtol > 0.0 && rtol <= 1e-2) {
            return inv(format!("solver.ode_rtol {rtol} must be in (0, 0.01]"));
        }
        let replica = solver.thesis_replica;
        if replica {
            if !matches!(case.body, Body::Sphere { .. }) {
                return inv(
                    "thesis_replica reproduces the 1967 program, which had a sphere".into(),
                );
            }
            if shell_mass != 0.0 || chi != 1.0 {
                return inv(
                    "thesis_replica reproduces the 1967 program, which had M_s = 0 and chi = 1 \
                     (remove shell.shell_mass and shell.chi)"
                        .into(),
                );
            }
        }
        Ok(ShellProblem {
            formulation,
            wetted: Wetted::Segment { radius, rim_depth },
            radius,
            vm_constant: rigid.k_eff,
            rho: rigid.rho,
            mass: rigid.mass,
            v0: rigid.v0,
            t_end,
            gauge,
            youngs,
            poisson,
            stiffness: opts.stiffness,
            shell_mass,
            chi,
            zeta,
            rtol,
            replica,
            dry_frequency_hz: opts.dry_frequency.as_ref().and_then(|d| d.at(gauge)),
            shock_pressure: shock_pressure(case),
            shock_duration: shock_duration_s(case),
        })
    }

    /// The problem compiled for the inner loop. The replica's masses are the program's: W over
    /// 32.2 ft/s^2 where mass_kg is W / g0, so g0 / 32.2 ft/s^2 times ours (m* / M is unchanged,
    /// K / M is not); and its footprint r^2 = 2 R y.
    fn hot(&self) -> Hot {
        let scale = if self.replica { G0 / THESIS_G } else { 1.0 };
        let (m, m_s) = (self.mass * scale, self.shell_mass * scale);
        let m_r = m - m_s;
        Hot {
            wet: if self.replica {
                Wetted::Paraboloid {
                    radius: self.radius,
                }
            } else {
                self.wetted
            },
            law: StiffnessLaw::new(
                self.stiffness,
                self.radius,
                self.gauge,
                self.youngs,
                self.poisson,
            ),
            v0: self.v0,
            m,
            inv_m: 1.0 / m,
            m_r,
            inv_m_r: 1.0 / m_r,
            m_over_m_r: m / m_r,
            m_s,
            chi: self.chi,
            inv_chi: 1.0 / self.chi,
            k_rho: self.vm_constant * self.rho * scale,
            j_over_chi_k_rho: m / m_r / (self.chi * self.vm_constant * self.rho * scale),
            two_zeta: 2.0 * self.zeta,
            radius: self.radius,
            formulation: self.formulation,
        }
    }

    fn tolerance(&self) -> Tolerance<4> {
        // Floors far below anything the error test meets after the first step: lengths against
        // the travel V0 t_end, the impulse against M V0.
        let travel = self.v0 * self.t_end;
        let floor = 1e-6 * self.rtol;
        Tolerance::new(
            self.rtol,
            [
                floor * travel,
                floor * self.mass * self.v0,
                floor * travel,
                floor * travel,
            ],
        )
    }

    /// Integrate to t_end, handing every accepted step (in s = sqrt(t)) to `on_step`.
    fn integrate(
        &self,
        hot: &Hot,
        mut on_step: impl FnMut(&Step<4>, &[f64; 4]),
    ) -> Result<Stats, RunError> {
        let s_end = self.t_end.sqrt();
        ode::dop853(
            |s, x| hot.rhs_s(s, x),
            0.0,
            [0.0; 4],
            s_end,
            // About the controller's own choice for the first step at contact; a poor guess
            // costs a rejection or two.
            2e-3 * s_end,
            &self.tolerance(),
            |d, x| {
                on_step(d, x);
                ControlFlow::Continue(())
            },
        )
        .map_err(diverged)
    }

    /// The time history at `n` instants evenly spaced over [0, t_end] (converged), or the
    /// replica's own step grid when `replica` is set.
    pub fn history(&self, n: usize) -> Result<Vec<Sample>, RunError> {
        let sample = |p: &ShellPoint, accel_g: f64| Sample {
            t_s: p.t,
            accel_g,
            velocity_m_s: p.velocity,
            depth_m: p.depth,
            deflection_m: Some(p.deflection),
            pressure_pa: Some(p.pressure),
            rigid_accel_g: Some(p.rigid_accel / G0),
        };
        if self.replica {
            return Ok(self
                .replica_history()
                .iter()
                .map(|r| sample(&r.point, r.accel_g))
                .collect());
        }
        let trace = self.trace()?;
        let n = n.max(2);
        Ok((0..n)
            .map(|i| {
                let p = trace.at(self.t_end * i as f64 / (n - 1) as f64);
                sample(&p, p.accel / G0)
            })
            .collect())
    }

    /// The record of this case: converged, or the replica's when `replica` is set.
    pub fn record(&self) -> Result<Record, RunError> {
        if self.replica {
            return Ok(self.replica_record(&self.replica_history()));
        }
        self.solve().map(|s| s.record)
    }

    /// Integrate to t_end (converged), locating the outputs on the dense output. With `replica`
    /// set, this is the thesis' own model (r^2 = 2 R y, masses W / 32.2 ft/s^2) converged.
    pub fn solve(&self) -> Result<ShellSolution, RunError> {
        let hot = self.hot();
        let mut events = Events::new(&hot);
        let stats = self.integrate(&hot, |d, x| events.step(d, x))?;
        Ok(ShellSolution {
            record: events.record(self),
            stats,
            event_evals: events.evals,
        })
    }

    /// Integrate to t_end as `solve` does and keep every step, for reading the solution
    /// anywhere.
    pub fn trace(&self) -> Result<Trace, RunError> {
        let hot = self.hot();
        let mut events = Events::new(&hot);
        let mut steps = Vec::with_capacity(128);
        let stats = self.integrate(&hot, |d, x| {
            events.step(d, x);
            steps.push(d.dense(|s, x| hot.rhs_s(s, x)));
        })?;
        let solution = ShellSolution {
            record: events.record(self),
            stats,
            event_evals: events.evals,
        };
        Ok(Trace {
            hot,
            steps,
            solution,
        })
    }

    fn common_record(&self) -> Record {
        let p_cr = stiffness::critical_pressure(self.youngs, self.gauge, self.radius, self.poisson);
        Record {
            p_cr_pa: Some(p_cr),
            f_dry_hz: self.dry_frequency_hz,
            shock_pressure_pa: Some(self.shock_pressure),
            shock_duration_s: self.shock_duration,
            ..Record::default()
        }
    }

    /// Fill the margins and the frequency shift from the located values.
    fn finish(&self, mut rec: Record) -> Record {
        let limit = stiffness::limiting_deflection(self.gauge, self.poisson);
        rec.buckling_margin = rec
            .p_cr_pa
            .zip(rec.peak_pressure_pa)
            .filter(|&(_, p)| p > 0.0)
            .map(|(c, p)| c / p - 1.0);
        rec.deflection_margin = rec
            .max_deflection_m
            .filter(|&d| d > 0.0)
            .map(|d| limit / d - 1.0);
        rec.f_shift_pct = rec
            .f_coupled_hz
            .zip(rec.f_dry_hz)
            .map(|(c, d)| (c - d) / d * 100.0);
        rec
    }

    /// The lower-surface formulation B.5-B.8 (eq. 2.44-2.45, with eq. 2.46's damper): d/dt of
    /// [y1, y2, y2', y_r] with this problem's constants (the program's when `replica` is set).
    /// The replica integrates it; it is singular at contact (its -m*'/m* y2' term decays like
    /// -(3/2)/t), so a converged integration of it must start after t = 0.
    pub fn lower_surface_derivative(&self, x: &[f64; 4]) -> [f64; 4] {
        self.hot().lower_surface_rhs(x)
    }

    /// The 1967 program's output sheet: one row per 0.00025 s step up to t_end (the thesis ran
    /// to 0.015 s), whatever `replica` says.
    pub fn replica_history(&self) -> Vec<ReplicaRow> {
        let hot = ShellProblem {
            replica: true,
            ..self.clone()
        }
        .hot();
        let v0 = self.v0;
        let mut x = match self.formulation {
            // Appendix B: y(1) = 1e-6 ft, y(2) = V0, y(3) = 0.
            Formulation::CentreOfGravity => [THESIS_START_DEPTH, v0, 0.0, THESIS_START_DEPTH],
            // y(1) = y(2) = 1e-6 ft, y(3) = 0.
            Formulation::LowerSurface => [
                THESIS_START_DEPTH,
                THESIS_START_DEPTH,
                0.0,
                THESIS_START_DEPTH,
            ],
        };
        let n = (self.t_end / THESIS_STEP * (1.0 + 1e-9)).floor() as usize;
        let mut rows = Vec::with_capacity(n);
        for i in 0..n {
            let t = i as f64 * THESIS_STEP;
            // B.4 is 0/0 at the start; the program's first stage behaved as if delta' = V0/2.
            let first =
                (i == 0 && self.formulation == Formulation::CentreOfGravity).then_some(0.5 * v0);
            let k1 = hot.replica_rhs(&x, first);
            x = ode::rk4_step(|_, y| hot.replica_rhs(y, None), t, &x, THESIS_STEP, &k1);
            rows.push(hot.replica_row((i + 1) as f64 * THESIS_STEP, &x));
        }
        rows
    }

    /// The record of a replica history: every output read off the step grid, as the thesis
    /// read its output sheets; zero crossings interpolated linearly between steps.
    pub fn replica_record(&self, rows: &[ReplicaRow]) -> Record {
        let mut rec = self.common_record();
        let best = rows
            .iter()
            .copied()
            .reduce(|a, b| if b.accel_g > a.accel_g { b } else { a });
        if let Some(best) = best {
            rec.peak_g = Some(best.accel_g);
            rec.t_peak_s = Some(best.point.t);
            rec.peak_force_n = Some(best.point.force);
            rec.pressure_at_peak_pa = Some(best.point.pressure);
        }
        rec.first_peak_g = rows
            .windows(3)
            .find(|w| w[0].accel_g < w[1].accel_g && w[1].accel_g >= w[2].accel_g)
            .map(|w| w[1].accel_g);
        rec.peak_pressure_pa = rows.iter().map(|r| r.point.pressure).reduce(f64::max);
        rec.max_deflection_m = rows.iter().map(|r| r.point.deflection).reduce(f64::max);
        if self.formulation == Formulation::LowerSurface {
            rec.peak_shell_g = rows
                .iter()
                .map(|r| r.point.shell_accel.abs() / THESIS_G)
                .reduce(f64::max);
        }
        let mut zeros = Zeros::default();
        let mut prev: Option<(f64, f64)> = None;
        for r in rows {
            let z = r.point.accel - r.point.rigid_accel;
            if let Some((t0, z0)) = prev
                && (z0 < 0.0) != (z < 0.0)
            {
                zeros.push(t0 + (r.point.t - t0) * z0 / (z0 - z));
            }
            prev = Some((r.point.t, z));
        }
        rec.f_coupled_hz = zeros.first_frequency();
        rec.f_late_hz = zeros.last_frequency();
        self.finish(rec)
    }
}

fn diverged(e: OdeError) -> RunError {
    RunError::Diverged(format!(
        "shell model integration failed: {e} (t is s = sqrt(time / 1 s) there)"
    ))
}

/// The problem compiled for the inner loop: reciprocals and products precomputed.
#[derive(Clone, Copy, Debug)]
struct Hot {
    wet: Wetted,
    law: StiffnessLaw,
    v0: f64,
    m: f64,
    inv_m: f64,
    m_r: f64,
    inv_m_r: f64,
    m_over_m_r: f64,
    m_s: f64,
    chi: f64,
    inv_chi: f64,
    k_rho: f64,
    /// (M / M_R) / (chi k rho).
    j_over_chi_k_rho: f64,
    two_zeta: f64,
    radius: f64,
    formulation: Formulation,
}

/// What the spring needs at one state: y1', r, r^2, m*, K, delta' and F.
#[derive(Clone, Copy, Debug)]
struct Core {
    v1: f64,
    r2: f64,
    ms: f64,
    k: f64,
    dd: f64,
    force: f64,
}

impl Hot {
    /// (r, r^2, m*) at depth y.
    #[inline(always)]
    fn water(&self, y: f64) -> (f64, f64, f64) {
        let r2 = self.wet.r2(y);
        let r = r2.sqrt();
        (r, r2, self.k_rho * r2 * r)
    }

    /// Viscous damping coefficient of eq. 2.46, c = 2 zeta sqrt(K mu) with mu = M m*/(M + m*)
    /// (SPEC "Definitions"), N s/m.
    #[inline(always)]
    fn damping(&self, k: f64, ms: f64) -> f64 {
        if self.two_zeta == 0.0 {
            0.0
        } else {
            self.two_zeta * (k * self.m * ms / (self.m + ms)).sqrt()
        }
    }

    /// delta' from momentum (eq. 2.18 with j): (m* y1' - j M / M_R) / (M_s + chi m*), and its
    /// limit y1' / chi at the contact of a massless shell (m* = 0: the wetted surface stops).
    #[inline(always)]
    fn deflection_rate(&self, ms: f64, v1: f64, j: f64) -> f64 {
        let den = self.m_s + self.chi * ms;
        if den == 0.0 {
            v1 / self.chi
        } else {
            (ms * v1 - j * self.m_over_m_r) / den
        }
    }

    #[inline(always)]
    fn core(&self, x: &[f64; 4]) -> Core {
        let v1 = self.v0 - x[1] * self.inv_m_r;
        let r2 = self.wet.r2(x[0]);
        let (r, ms, dd) = if self.m_s == 0.0 && r2 > 0.0 {
            // Massless shell: delta' = y1'/chi - j (M/M_R) / (chi k rho r^3), with 1/r^3 formed
            // as r / r^4 so that the division need not wait for the square root.
            let inv_r4 = 1.0 / (r2 * r2);
            let r = r2.sqrt();
            let dd = v1 * self.inv_chi - x[1] * self.j_over_chi_k_rho * r * inv_r4;
            (r, self.k_rho * r2 * r, dd)
        } else {
            let r = r2.sqrt();
            let ms = self.k_rho * r2 * r;
            (r, ms, self.deflection_rate(ms, v1, x[1]))
        };
        let k = self.law.at(r, r2);
        let force = k * x[2] + self.damping(k, ms) * dd;
        Core {
            v1,
            r2,
            ms,
            k,
            dd,
            force,
        }
    }

    /// The rigid body's velocity at depth y, eq. 2.2: V0 / (1 + m*/M).
    #[inline(always)]
    fn rigid_velocity(&self, y: f64) -> f64 {
        let (_, _, ms) = self.water(y);
        self.v0 / (1.0 + ms * self.inv_m)
    }

    /// The rigid body's deceleration at depth y, eq. 2.10 with eq. 2.2: V0^2 mu' / (1 + mu)^3.
    #[inline(always)]
    fn rigid_decel(&self, y: f64) -> f64 {
        let (r, _, ms) = self.water(y);
        let mu = ms * self.inv_m;
        // mu' = 3 k rho r^2 r' / M = (3/2) k rho r d(r^2)/dy / M.
        let dmu = 1.5 * self.k_rho * r * self.wet.dr2(y) * self.inv_m;
        let d = 1.0 + mu;
        self.v0 * self.v0 * dmu / (d * d * d)
    }

    /// d/dt of the converged state [y1, j, delta, y_r].
    #[inline(always)]
    fn rhs_t(&self, x: &[f64; 4]) -> [f64; 4] {
        let c = self.core(x);
        [c.v1, c.force, c.dd, self.rigid_velocity(x[3])]
    }

    /// d/ds in s = sqrt(t): 2 s f, exactly zero at s = 0.
    #[inline(always)]
    fn rhs_s(&self, s: f64, x: &[f64; 4]) -> [f64; 4] {
        if s == 0.0 {
            return [0.0; 4];
        }
        let d = self.rhs_t(x);
        let two_s = 2.0 * s;
        [two_s * d[0], two_s * d[1], two_s * d[2], two_s * d[3]]
    }

    /// F over the footprint area; at contact its limit, K(0) delta' / (pi d(r^2)/dt) =
    /// K(0) / (2 pi R chi) for a massless shell (nonzero for the point-load stiffness).
    #[inline(always)]
    fn pressure(&self, c: &Core) -> f64 {
        if c.r2 > 0.0 {
            c.force / (PI * c.r2)
        } else if self.m_s == 0.0 {
            c.k / (2.0 * PI * self.radius * self.chi)
        } else {
            0.0
        }
    }

    /// Eq. 2.45 generalised (B.7): (M_s + chi m*) y2'' = F (1 + (1 - chi) m*/M_R) - m*' y1' w,
    /// w = y1' - chi delta' the water's velocity; its limit at a massless shell's contact is 0.
    fn shell_accel(&self, y1: f64, c: &Core) -> f64 {
        let den = self.m_s + self.chi * c.ms;
        if den > 0.0 {
            let r = c.r2.sqrt();
            let dms = 1.5 * self.k_rho * r * self.wet.dr2(y1);
            let w = c.v1 - self.chi * c.dd;
            (c.force * (1.0 + (1.0 - self.chi) * c.ms * self.inv_m_r) - dms * c.v1 * w) / den
        } else {
            0.0
        }
    }

    fn outputs(&self, t: f64, y1: f64, delta: f64, c: &Core, y_r: f64) -> ShellPoint {
        ShellPoint {
            t,
            depth: y1,
            velocity: c.v1,
            deflection: delta,
            deflection_rate: c.dd,
            force: c.force,
            accel: c.force * self.inv_m_r,
            pressure: self.pressure(c),
            rigid_accel: self.rigid_decel(y_r),
            rigid_velocity: self.rigid_velocity(y_r),
            shell_accel: self.shell_accel(y1, c),
        }
    }

    /// The outputs at time t of the converged state [y1, j, delta, y_r].
    fn point(&self, t: f64, x: &[f64; 4]) -> ShellPoint {
        self.outputs(t, x[0], x[2], &self.core(x), x[3])
    }

    /// The spring and damper force at a state: without a damper, K delta needs neither the
    /// footprint radius nor delta'.
    #[inline]
    fn force(&self, x: &[f64; 4]) -> f64 {
        if self.two_zeta == 0.0 {
            self.law.at_c2(self.wet.r2(x[0])) * x[2]
        } else {
            self.core(x).force
        }
    }

    /// One output at a converged state (what the event location evaluates).
    #[inline]
    fn quantity(&self, q: Quantity, x: &[f64; 4]) -> f64 {
        match q {
            Quantity::Deflection => x[2],
            Quantity::Accel => self.force(x) * self.inv_m_r,
            Quantity::Pressure => self.pressure(&self.core(x)),
            Quantity::ShellAccel => self.shell_accel(x[0], &self.core(x)).abs(),
            Quantity::Oscillation => self.force(x) * self.inv_m_r - self.rigid_decel(x[3]),
        }
    }

    // ----- the 1967 program ------------------------------------------------------------------

    /// The replica's state derivative: B.2-B.4 on [y1, y1', delta, y_r], or B.5-B.8 on
    /// [y1, y2, y2', y_r], with an optional override of delta' (B.4's first stage).
    fn replica_rhs(&self, x: &[f64; 4], first_stage: Option<f64>) -> [f64; 4] {
        match self.formulation {
            Formulation::CentreOfGravity => {
                let (m, v0) = (self.m, self.v0);
                let (r, r2, ms) = self.water(x[0]);
                let k = self.law.at(r, r2);
                let rigid = self.rigid_velocity(x[3]);
                // B.4 as written: M/m* [(1 + m*/M) y(2) - V0].
                let dd = first_stage.unwrap_or_else(|| m / ms * ((1.0 + ms / m) * x[1] - v0));
                // B.3 with eq. 2.46's damper.
                [x[1], -(k * x[2] + self.damping(k, ms) * dd) / m, dd, rigid]
            }
            Formulation::LowerSurface => self.lower_surface_rhs(x),
        }
    }

    /// B.5-B.8 (eq. 2.44-2.45, with eq. 2.46's damper): d/dt of [y1, y2, y2', y_r]. B.5:
    /// y1' = V0 - (m*/M) y2'; B.7 with B.8: y2'' = [K (y1 - y2) - m*' y2'] / m*, m*' =
    /// (3/2) k rho r d(r^2)/dy y1'.
    fn lower_surface_rhs(&self, x: &[f64; 4]) -> [f64; 4] {
        let (r, r2, ms) = self.water(x[0]);
        let k = self.law.at(r, r2);
        let v1 = self.v0 - ms * self.inv_m * x[2];
        let force = k * (x[0] - x[1]) + self.damping(k, ms) * (v1 - x[2]);
        let dms = 1.5 * self.k_rho * r * self.wet.dr2(x[0]) * v1;
        [
            v1,
            x[2],
            (force - dms * x[2]) / ms,
            self.rigid_velocity(x[3]),
        ]
    }

    /// The replica's output line for state x at time t.
    fn replica_row(&self, t: f64, x: &[f64; 4]) -> ReplicaRow {
        let (r, r2, ms) = self.water(x[0]);
        let k = self.law.at(r, r2);
        let d = self.replica_rhs(x, None);
        let (v1, delta, dd) = match self.formulation {
            Formulation::CentreOfGravity => (x[1], x[2], d[2]),
            Formulation::LowerSurface => (d[0], x[0] - x[1], d[0] - x[2]),
        };
        let force = k * delta + self.damping(k, ms) * dd;
        let c = Core {
            v1,
            r2,
            ms,
            k,
            dd,
            force,
        };
        let mut point = self.outputs(t, x[0], delta, &c, x[3]);
        if self.formulation == Formulation::LowerSurface {
            // The program's own y2'' (B.7), rather than eq. 2.45 re-evaluated on its state.
            point.shell_accel = d[2];
        }
        ReplicaRow {
            point,
            // W = M g with the program's g: force / W.
            accel_g: force / (self.m * THESIS_G),
        }
    }
}

/// The first five and the last five zero crossings of the oscillatory acceleration.
#[derive(Clone, Copy, Debug, Default)]
struct Zeros {
    first: [f64; 5],
    last: [f64; 5],
    n: usize,
}

impl Zeros {
    fn push(&mut self, t: f64) {
        if self.n < 5 {
            self.first[self.n] = t;
        }
        self.last[self.n % 5] = t;
        self.n += 1;
    }

    /// 2 / (t_z4 - t_z0): two full cycles over the first five crossings (SPEC).
    fn first_frequency(&self) -> Option<f64> {
        (self.n >= 5).then(|| 2.0 / (self.first[4] - self.first[0]))
    }

    /// The same over the last five crossings of the window.
    fn last_frequency(&self) -> Option<f64> {
        (self.n >= 5).then(|| {
            let newest = self.last[(self.n - 1) % 5];
            let oldest = self.last[self.n % 5];
            2.0 / (newest - oldest)
        })
    }
}

/// Which output an event follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quantity {
    Accel,
    Pressure,
    Deflection,
    ShellAccel,
    /// The oscillatory part of the acceleration, flexible minus rigid (SPEC `f_coupled_hz`).
    Oscillation,
}

/// A located maximum: where (in s), its value, and the state there.
#[derive(Clone, Copy, Debug)]
struct Located {
    s: f64,
    value: f64,
    x: [f64; 4],
}

/// Maxima of one output along the integration: the last two samples (s, value) bracket a local
/// maximum when the next one falls; the first local one and the largest are kept.
#[derive(Clone, Copy, Debug)]
struct Maxima {
    quantity: Quantity,
    samples: [(f64, f64); 2],
    n: usize,
    first: Option<Located>,
    best: Option<Located>,
}

impl Maxima {
    fn new(quantity: Quantity) -> Maxima {
        Maxima {
            quantity,
            samples: [(0.0, 0.0); 2],
            n: 0,
            first: None,
            best: None,
        }
    }

    fn offer(&mut self, at: Located, local: bool) {
        if local && self.first.is_none() {
            self.first = Some(at);
        }
        if self.best.is_none_or(|b| at.value > b.value) {
            self.best = Some(at);
        }
    }
}

/// A step and, once something has asked for it, its dense output (three more evaluations of
/// the right-hand side, so built only for the steps that bracket an event).
#[derive(Clone, Copy, Debug)]
struct LazyDense {
    step: Step<4>,
    dense: Option<Dense<4>>,
}

impl LazyDense {
    fn new(step: Step<4>) -> LazyDense {
        LazyDense { step, dense: None }
    }

    fn get(&mut self, hot: &Hot, evals: &mut u32) -> &Dense<4> {
        self.dense.get_or_insert_with(|| {
            *evals += 3;
            self.step.dense(|s, x| hot.rhs_s(s, x))
        })
    }
}

/// Locates the outputs on the dense output as the steps arrive, without storing them: each
/// maximum is bracketed by three step-end samples and refined by Brent's maximiser on the two
/// steps' interpolants; each zero crossing of the oscillatory acceleration is bracketed by one
/// step and refined by Brent's root finder on its interpolant.
struct Events<'a> {
    hot: &'a Hot,
    /// The latest step and the one before it.
    cur: Option<LazyDense>,
    prev: Option<LazyDense>,
    maxima: [Maxima; 4],
    n_maxima: usize,
    zeros: Zeros,
    z_prev: f64,
    evals: u32,
    /// The state at the latest sample (the window end once the integration is done).
    last: (f64, [f64; 4]),
    /// The steps of crossings after the fifth, by crossing index mod 5.
    pending: [Option<LazyDense>; 5],
}

impl<'a> Events<'a> {
    fn new(hot: &'a Hot) -> Events<'a> {
        let wet = hot.formulation == Formulation::LowerSurface;
        let mut ev = Events {
            hot,
            cur: None,
            prev: None,
            maxima: [
                Maxima::new(Quantity::Accel),
                Maxima::new(Quantity::Pressure),
                Maxima::new(Quantity::Deflection),
                Maxima::new(Quantity::ShellAccel),
            ],
            n_maxima: if wet { 4 } else { 3 },
            zeros: Zeros::default(),
            z_prev: 0.0,
            evals: 0,
            last: (0.0, [0.0; 4]),
            pending: [None; 5],
        };
        // The sample at contact: s = 0, every state zero.
        for m in ev.maxima[..ev.n_maxima].iter_mut() {
            m.samples[1] = (0.0, hot.quantity(m.quantity, &[0.0; 4]));
            m.n = 1;
        }
        ev
    }

    /// The dense output of whichever of the last two steps covers s.
    fn dense_at(&mut self, s: f64) -> &Dense<4> {
        let in_prev = matches!(&self.cur, Some(c) if s < c.step.t0()) && self.prev.is_some();
        let d = if in_prev {
            &mut self.prev
        } else {
            &mut self.cur
        };
        d.as_mut()
            .expect("a step has arrived")
            .get(self.hot, &mut self.evals)
    }

    /// One output at s from whichever of the last two steps covers it.
    fn eval(&mut self, q: Quantity, s: f64) -> f64 {
        self.evals += 1;
        let hot = self.hot;
        let d = self.dense_at(s);
        if q == Quantity::Deflection {
            d.component(2, s)
        } else {
            hot.quantity(q, &d.at(s))
        }
    }

    fn state_at(&mut self, s: f64) -> [f64; 4] {
        self.dense_at(s).at(s)
    }

    fn step(&mut self, d: &Step<4>, x: &[f64; 4]) {
        self.prev = self.cur.take();
        self.cur = Some(LazyDense::new(*d));
        let s1 = d.t1();
        let hot = self.hot;
        let c = hot.core(x);
        let accel = c.force * hot.inv_m_r;
        let samples = [
            accel,
            hot.pressure(&c),
            x[2],
            if self.n_maxima == 4 {
                hot.shell_accel(x[0], &c).abs()
            } else {
                0.0
            },
        ];
        for (i, &g) in samples.iter().enumerate().take(self.n_maxima) {
            let m = self.maxima[i];
            let q = m.quantity;
            let [(s_a, g_a), (s_b, g_b)] = m.samples;
            if m.n == 1 && g_b > g {
                // Falling from contact: the left end is a maximum (the point-load stiffness
                // gives a finite pressure at t = 0+).
                let at = Located {
                    s: 0.0,
                    value: g_b,
                    x: [0.0; 4],
                };
                self.maxima[i].offer(at, true);
            }
            // Refine a bracketed maximum that can matter: the first (first_peak_g) or one whose
            // sample reaches half the largest so far. With the 7 to 10 steps a cycle the
            // tolerance gives, a sample is within a few percent of the maximum it brackets.
            let wanted = (q == Quantity::Accel && m.first.is_none())
                || m.best.is_none_or(|b| g_b >= 0.5 * b.value);
            if m.n >= 2 && g_a < g_b && g_b >= g && wanted {
                // Brent on the interpolants: a maximum is flat, so placing it to 1e-4 of the
                // bracket (about 1e-4 radian of the oscillation) gives its value to about 1e-8.
                let (s, v) = numeric::maximize(|s| self.eval(q, s), s_a, s1, 1e-4 * (s1 - s_a));
                let (s, v) = if v >= g_b { (s, v) } else { (s_b, g_b) };
                let x = self.state_at(s);
                self.maxima[i].offer(Located { s, value: v, x }, true);
            }
            let m = &mut self.maxima[i];
            m.samples = [(s_b, g_b), (s1, g)];
            m.n += 1;
        }
        let z = accel - hot.rigid_decel(x[3]);
        if self.z_prev != 0.0 && (self.z_prev < 0.0) != (z < 0.0) {
            // The first five crossings are located now; later ones are kept as their step, and
            // only the last five of the window are located at the end.
            let mut step = self.cur.expect("set above");
            if self.zeros.n < 5 {
                let t = self.crossing(&mut step);
                self.cur = Some(step);
                self.zeros.push(t);
            } else {
                self.pending[self.zeros.n % 5] = Some(step);
                self.zeros.push(f64::NAN);
            }
        }
        if z != 0.0 {
            self.z_prev = z;
        }
        self.last = (s1, *x);
    }

    /// The zero crossing of the oscillatory acceleration inside step d, as t.
    fn crossing(&mut self, d: &mut LazyDense) -> f64 {
        self.evals += 1;
        let hot = self.hot;
        let mut evals = 0;
        let (t0, t1) = (d.step.t0(), d.step.t1());
        let d = d.get(hot, &mut self.evals);
        let root = numeric::root(
            |s| {
                evals += 1;
                hot.quantity(Quantity::Oscillation, &d.at(s))
            },
            t0,
            t1,
            // 1e-9 of a step is about 1e-12 s: crossing times to 1e-9 of a cycle.
            1e-9 * (t1 - t0),
        )
        .unwrap_or(t1);
        self.evals += evals;
        root * root
    }

    /// Locate the last five crossings left pending.
    fn finish_zeros(&mut self) {
        for k in self.zeros.n.saturating_sub(5).max(5)..self.zeros.n {
            if let Some(mut d) = self.pending[k % 5] {
                self.zeros.last[k % 5] = self.crossing(&mut d);
            }
        }
    }

    /// Rising into the window end, an output may still peak inside the last two steps (up,
    /// then a little down): they are searched too, and the end itself is a candidate for the
    /// largest value (not a local maximum).
    fn finish_maxima(&mut self) {
        if self.cur.is_none() {
            return;
        }
        for i in 0..self.n_maxima {
            let m = self.maxima[i];
            let [(s_a, g_a), (s_b, g_b)] = m.samples;
            let end = Located {
                s: s_b,
                value: g_b,
                x: self.last.1,
            };
            if m.n >= 2 && g_a < g_b {
                let q = m.quantity;
                let (s, v) = numeric::maximize(|s| self.eval(q, s), s_a, s_b, 1e-4 * (s_b - s_a));
                if v > g_b && s < s_b {
                    let x = self.state_at(s);
                    self.maxima[i].offer(Located { s, value: v, x }, true);
                }
            }
            self.maxima[i].offer(end, false);
        }
    }

    fn record(&mut self, p: &ShellProblem) -> Record {
        self.finish_zeros();
        self.finish_maxima();
        let mut rec = p.common_record();
        let largest = |m: &Maxima| m.best.expect("every output has its end sample");
        let accel = &self.maxima[0];
        let peak = largest(accel);
        let at_peak = self.hot.point(peak.s * peak.s, &peak.x);
        rec.peak_g = Some(peak.value / G0);
        rec.t_peak_s = Some(peak.s * peak.s);
        rec.peak_force_n = Some(peak.value * self.hot.m_r);
        rec.pressure_at_peak_pa = Some(at_peak.pressure);
        rec.first_peak_g = accel.first.map(|f| f.value / G0);
        rec.peak_pressure_pa = Some(largest(&self.maxima[1]).value);
        rec.max_deflection_m = Some(largest(&self.maxima[2]).value);
        if self.n_maxima == 4 {
            rec.peak_shell_g = Some(largest(&self.maxima[3]).value / G0);
        }
        rec.f_coupled_hz = self.zeros.first_frequency();
        rec.f_late_hz = self.zeros.last_frequency();
        p.finish(rec)
    }
}

/// A converged run with every step kept: the solution anywhere in [0, t_end].
pub struct Trace {
    hot: Hot,
    steps: Vec<Dense<4>>,
    /// The record and effort, as `ShellProblem::solve` gives them.
    pub solution: ShellSolution,
}

impl Trace {
    /// The outputs at time t in [0, t_end].
    pub fn at(&self, t: f64) -> ShellPoint {
        let s = t.max(0.0).sqrt();
        let i = self
            .steps
            .partition_point(|d| d.t1() < s)
            .min(self.steps.len() - 1);
        self.hot.point(t, &self.steps[i].at(s))
    }

    /// The largest value of `f` over [t0, t1] and where: sampled at the step ends inside,
    /// refined by Brent's maximiser around the largest sample.
    pub fn max_over(&self, t0: f64, t1: f64, f: impl Fn(&ShellPoint) -> f64) -> (f64, f64) {
        let mut ts: Vec<f64> = vec![t0];
        ts.extend(
            self.steps
                .iter()
                .map(|d| d.t1() * d.t1())
                .filter(|&t| t > t0 && t < t1),
        );
        ts.push(t1);
        let vals: Vec<f64> = ts.iter().map(|&t| f(&self.at(t))).collect();
        let i = (0..vals.len())
            .max_by(|&a, &b| vals[a].total_cmp(&vals[b]))
            .unwrap_or(0);
        let (lo, hi) = (ts[i.saturating_sub(1)], ts[(i + 1).min(ts.len() - 1)]);
        let (t, v) = numeric::maximize(|t| f(&self.at(t)), lo, hi, 1e-12 * t1);
        if v >= vals[i] {
            (t, v)
        } else {
            (ts[i], vals[i])
        }
    }

    /// Times in (0, t_end] where `f` crosses `level`, located on the dense output.
    pub fn crossings(&self, level: f64, f: impl Fn(&ShellPoint) -> f64) -> Vec<f64> {
        let g = |t: f64| f(&self.at(t)) - level;
        let mut out = vec![];
        let mut prev: Option<(f64, f64)> = None;
        for d in &self.steps {
            let t = d.t1() * d.t1();
            let v = g(t);
            if let Some((t0, v0)) = prev
                && (v0 < 0.0) != (v < 0.0)
            {
                out.push(numeric::root(g, t0, t, 1e-15).unwrap_or(t));
            }
            prev = Some((t, v));
        }
        out
    }
}
