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

use crate::ode::Stats;
use crate::settings::{CrewSettings, ShellOptions, SolverSettings};
use crate::{Body, Case, Model, Record, RunError, Sample};
use splash_core::CrewSample;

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
    /// The crew response added to every run (`[crew]`), or none. Default none.
    pub crew: Option<CrewSettings>,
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
            crew: None,
        }
    }

    /// The same model adding the crew response of `crew` to every run.
    pub fn with_crew(self, crew: Option<CrewSettings>) -> Shell {
        Shell { crew, ..self }
    }

    /// The problem of one case with a crew response to add, validated: the thesis replica
    /// has its one fixed window, which the response cannot be followed past.
    fn crew_problem(&self, case: &Case) -> Result<ShellProblem, RunError> {
        let p = self.problem(case)?;
        if p.replica {
            return Err(RunError::Invalid(REPLICA_CREW.into()));
        }
        Ok(p)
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
    /// Over each window of the study's solver settings in turn until the deceleration's
    /// peak has passed (the thesis replica keeps its one window).
    fn run(&self, case: &Case) -> Result<Record, RunError> {
        if let Some(crew) = &self.crew {
            let mut p = self.crew_problem(case)?;
            return super::crew::settle_with_crew(&self.solver, &mut p, crew, case.pitch_deg, None);
        }
        let mut p = self.problem(case)?;
        if p.replica {
            return p.record();
        }
        settle(&self.solver, &mut p).map(|(record, _)| record)
    }
    /// Four runs at a time in SIMD lanes, each record the one `run` gives (`shell::batch`).
    fn run_batch(&self, cases: &[Case]) -> Vec<Result<Record, RunError>> {
        self.batch_records(cases)
    }
    fn batch(&self) -> usize {
        if self.crew.is_some() { 1 } else { BATCH }
    }
    /// The response at every sample it was driven by: the window's accepted steps, then the
    /// integration's past it.
    fn crew_history(&self, case: &Case) -> Result<Option<Vec<CrewSample>>, RunError> {
        let Some(crew) = &self.crew else {
            return Ok(None);
        };
        let mut p = self.crew_problem(case)?;
        let mut out = Vec::new();
        let mut keep = |s: CrewSample| out.push(s);
        super::crew::settle_with_crew(&self.solver, &mut p, crew, case.pitch_deg, Some(&mut keep))?;
        Ok(Some(out))
    }
    /// Over the window the run's outputs settled on (see `run`).
    fn history(&self, case: &Case, n: usize) -> Result<Option<Vec<Sample>>, RunError> {
        let mut p = self.problem(case)?;
        if !p.replica {
            p.t_end = settle(&self.solver, &mut p)?.1;
        }
        p.history(n).map(Some)
    }
    /// Incompressible (as the rigid models), and a thin shell: the shallow-shell stiffness
    /// (eq. 2.22-2.35) and p_cr (eq. 2.29) are stated for R/h of [`MIN_RADIUS_GAUGE`] and up.
    fn validity(&self, case: &Case) -> Option<String> {
        if let Some(why) = crate::settings::compressible(case) {
            return Some(why);
        }
        let (&Body::Sphere { radius_m } | &Body::Capsule { radius_m, .. }, Some(h)) =
            (&case.body, case.gauge_m)
        else {
            return None;
        };
        (radius_m / h < MIN_RADIUS_GAUGE).then(|| {
            format!(
                "outside the model's stated range: R/h = {:.1} is below {MIN_RADIUS_GAUGE}, \
                 where thin-shell theory holds",
                radius_m / h
            )
        })
    }
    fn cost_hint_s(&self, _case: &Case) -> f64 {
        // Measured: about 30 us a run at the default tolerance and t_end = 15 ms; with
        // [crew], whose integration goes on ten times as far, 5.6 times the instructions.
        if self.crew.is_some() { 1.7e-4 } else { 3e-5 }
    }
}

/// The converged record of `p` over the windows of `solver` ([`SolverSettings::settled`]),
/// and the window's end it came from.
fn settle(solver: &SolverSettings, p: &mut ShellProblem) -> Result<(Record, f64), RunError> {
    solver.settled(|t_end| {
        p.t_end = t_end;
        let solution = p.solve()?;
        Ok((solution.record, solution.unpassed_g))
    })
}

/// Cases a runner hands `run_batch` at once: enough that the four lanes stay full while
/// runs of different lengths end and are replaced.
const BATCH: usize = 64;

/// Why the thesis replica gives no crew response.
pub const REPLICA_CREW: &str = "the crew response ([crew]) is followed past the model's window, \
     which the thesis replica (the 1967 program's one fixed window) has no way to do: remove \
     [solver] thesis_replica or [crew]";

/// The smallest radius-to-gauge ratio R/h the shell models' thin-shell theory is stated for.
pub const MIN_RADIUS_GAUGE: f64 = 20.0;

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
    /// The c.g. deceleration at the window's end, g, when its peak had not passed there
    /// (see [`PEAK_PASSED_FRACTION`](crate::PEAK_PASSED_FRACTION)); `None` when complete.
    pub unpassed_g: Option<f64>,
    /// Integrator effort (steps, RHS evaluations).
    pub stats: Stats,
    /// Evaluations of one output on the dense output, spent locating peaks and zero crossings,
    /// plus the right-hand-side evaluations that built those dense outputs (three a step, on
    /// the steps that bracket an event).
    pub event_evals: u32,
}

// Reachable here as well as at `shell::` because this module was once the whole model and
// `shell::model::X` was a public path.
pub use super::{ShellProblem, THESIS_STEP, Trace, Wetted};
