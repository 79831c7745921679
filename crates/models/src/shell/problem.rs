//! A shell impact reduced to its validated ingredients (`ShellProblem`, with its footprint
//! `Wetted`), and the converged runs made of it: integrate, locate the outputs, fill the record.

use std::ops::ControlFlow;

use crate::body::Body;
use crate::ode::{self, OdeError, Real, Stats, Step, Tolerance};
use crate::rigid::{RigidProblem, Theory, shock_duration_s, shock_pressure};
use crate::settings::{ShellMass, ShellOptions, ShellStiffness, SolverSettings};
use crate::shell::stiffness::{self, StiffnessLaw};
use crate::{Case, G0, Record, RunError, Sample, ShellMaterial};

use super::cap::CapInputs;
use super::events::{Events, Trace};
use super::rhs::Hot;
use super::{Formulation, ShellPoint, ShellSolution};

/// The wetted footprint of the shell's spherical bottom, r(y)^2, which is also the loaded circle
/// of radius c = r of the spring laws (eq. 2.33-2.34) and the pressure's area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wetted<R = f64> {
    /// r^2 = 2 R y - y^2 (eq. 2.6, SPEC "Definitions"), held from `rim_depth` on: the equator of
    /// a sphere, the base of a capsule, where the flow separates (as `Footprints` has it).
    Segment {
        /// Sphere radius R, m.
        radius: R,
        /// Depth at which the footprint stops growing, m.
        rim_depth: R,
    },
    /// r^2 = 2 R y, the 1967 program's small-depth form (not held).
    Paraboloid {
        /// Sphere radius R, m.
        radius: R,
    },
}

impl<R: Real> Wetted<R> {
    /// r^2 at depth y >= 0, m^2.
    #[inline(always)]
    pub fn r2(&self, y: R) -> R {
        let zero = R::splat(0.0);
        match *self {
            Wetted::Segment { radius, rim_depth } => {
                let y = y.clamp(zero, rim_depth);
                y * (radius * 2.0 - y)
            }
            Wetted::Paraboloid { radius } => radius * 2.0 * y.max(zero),
        }
    }

    /// d(r^2)/dy at depth y, m.
    #[inline(always)]
    pub fn dr2(&self, y: R) -> R {
        let zero = R::splat(0.0);
        match *self {
            Wetted::Segment { radius, rim_depth } => {
                R::pick(y.lt(rim_depth), || (radius - y.max(zero)) * 2.0, || zero)
            }
            Wetted::Paraboloid { radius } => radius * 2.0,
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

impl ShellProblem {
    /// Validate a case and reduce it, with the study's solver settings and shell options;
    /// `RunError::Invalid` names what to set or change.
    pub fn new(
        case: &Case,
        formulation: Formulation,
        solver: &SolverSettings,
        opts: &ShellOptions,
    ) -> Result<ShellProblem, RunError> {
        // Each step returns the first fault it finds, so their order decides which message a
        // case with several faults gets: keep it when adding a check.
        let (radius, rim_depth) = spherical_bottom(case)?;
        let (gauge, shell) = shell_inputs(case)?;
        // Velocity, mass, vm_constant, water density and the body's own dimensions.
        let rigid = RigidProblem::new(case, Theory::VonKarman, solver)?;
        check_material(gauge, radius, &shell)?;
        let stiffness = StiffnessLaw::new(
            opts.stiffness,
            radius,
            gauge,
            shell.youngs_modulus_pa,
            shell.poisson,
        );
        let wetted = Wetted::Segment { radius, rim_depth };
        let shell_mass = match opts.shell_mass {
            ShellMass::Fixed(kg) => kg,
            ShellMass::Cap { density_kg_m3 } => {
                if !(density_kg_m3.is_finite() && density_kg_m3 > 0.0) {
                    return invalid(format!(
                        "shell.density {density_kg_m3} kg/m^3 must be positive"
                    ));
                }
                let cap = CapInputs {
                    law: stiffness,
                    wetted,
                    radius,
                    gauge,
                    density: density_kg_m3,
                    mass: rigid.mass,
                    chi: opts.chi,
                    k_rho: rigid.k_eff * rigid.rho,
                    v0: rigid.v0,
                };
                check_chi(opts.chi)?;
                cap.solve()?.0
            }
        };
        check_options(shell_mass, opts.chi, rigid.mass)?;
        check_damping(case.damping_ratio)?;
        check_solver(solver)?;
        if solver.thesis_replica {
            check_replica(case, opts)?;
        }
        Ok(ShellProblem {
            formulation,
            wetted,
            radius,
            vm_constant: rigid.k_eff,
            rho: rigid.rho,
            mass: rigid.mass,
            v0: rigid.v0,
            t_end: solver.t_end_s,
            gauge,
            youngs: shell.youngs_modulus_pa,
            poisson: shell.poisson,
            stiffness: opts.stiffness,
            shell_mass,
            chi: opts.chi,
            zeta: case.damping_ratio,
            rtol: solver.ode_rtol,
            replica: solver.thesis_replica,
            dry_frequency_hz: opts.dry_frequency.as_ref().and_then(|d| d.at(gauge)),
            shock_pressure: shock_pressure(case),
            shock_duration: shock_duration_s(case),
        })
    }

    pub(super) fn tolerance(&self) -> Tolerance<4> {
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
        self.solve_observed(&Hot::new(self), |_, _| {})
    }

    /// As `solve`, handing every accepted step to `observe` as well: what rides on the same
    /// integration (the crew response) costs no second one.
    pub(super) fn solve_observed(
        &self,
        hot: &Hot,
        mut observe: impl FnMut(&Step<4>, &[f64; 4]),
    ) -> Result<ShellSolution, RunError> {
        let mut events = Events::new(hot);
        let stats = self.integrate(hot, |d, x| {
            events.step(d, x);
            observe(d, x);
        })?;
        let record = events.record(self);
        Ok(ShellSolution {
            record,
            unpassed_g: events.unpassed_g(),
            stats,
            event_evals: events.evals,
        })
    }

    /// Integrate on from the state `x0` at `s0` (in s = sqrt(t): a window's end) towards
    /// `s_end` at relative tolerance `rtol`, from a first trial step `h0`, handing every
    /// accepted step to `on_step` until it breaks.
    pub(super) fn integrate_on(
        &self,
        hot: &Hot,
        (s0, x0): (f64, [f64; 4]),
        s_end: f64,
        h0: f64,
        rtol: f64,
        on_step: impl FnMut(&Step<4>, &[f64; 4]) -> ControlFlow<()>,
    ) -> Result<Stats, RunError> {
        let tol = Tolerance {
            rtol,
            ..self.tolerance()
        };
        ode::dop853(|s, x| hot.rhs_s(s, x), s0, x0, s_end, h0, &tol, on_step).map_err(diverged)
    }

    /// Integrate to t_end as `solve` does and keep every step, for reading the solution
    /// anywhere.
    pub fn trace(&self) -> Result<Trace, RunError> {
        let hot = Hot::new(self);
        let mut events = Events::new(&hot);
        let mut steps = Vec::with_capacity(128);
        let stats = self.integrate(&hot, |d, x| {
            events.step(d, x);
            steps.push(d.dense(|s, x| hot.rhs_s(s, x)));
        })?;
        let record = events.record(self);
        let solution = ShellSolution {
            record,
            unpassed_g: events.unpassed_g(),
            stats,
            event_evals: events.evals,
        };
        Ok(Trace {
            hot,
            steps,
            solution,
        })
    }

    pub(super) fn common_record(&self) -> Record {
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
    pub(super) fn finish(&self, mut rec: Record) -> Record {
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
}

fn invalid<T>(message: String) -> Result<T, RunError> {
    Err(RunError::Invalid(message))
}

/// The radius of the case's spherical shell bottom and the depth its footprint is held from
/// (the equator of a sphere, the base of an unpitched capsule).
fn spherical_bottom(case: &Case) -> Result<(f64, f64), RunError> {
    match case.body {
        Body::Sphere { radius_m } => Ok((radius_m, radius_m)),
        Body::Capsule {
            shoulder_radius_m: Some(_),
            ..
        } => invalid(
            "the shell models load a capsule's spherical bottom; a capsule with a shoulder \
             (shoulder_radius) is for the rigid models"
                .into(),
        ),
        Body::Capsule {
            radius_m,
            base_radius_m,
            ..
        } if case.pitch_deg == 0.0 => Ok((
            radius_m,
            radius_m
                - (radius_m * radius_m - base_radius_m * base_radius_m)
                    .max(0.0)
                    .sqrt(),
        )),
        Body::Capsule { .. } => invalid(format!(
            "the shell models load the capsule's spherical bottom at its apex; pitch {} deg \
             moves the load off it (set parameters.pitch = \"0 deg\")",
            case.pitch_deg
        )),
        ref b => invalid(format!(
            "the shell models need a spherical shell bottom (body shape sphere or capsule), \
             not a {}",
            b.shape_name()
        )),
    }
}

/// The inputs only the shell models need, present: the weight (whose value the rigid problem
/// checks), the gauge and the material.
fn shell_inputs(case: &Case) -> Result<(f64, ShellMaterial), RunError> {
    if case.mass_kg.is_none() {
        return invalid("the shell models need the body's weight (parameters.weight)".into());
    }
    let Some(gauge) = case.gauge_m else {
        return invalid("the shell models need the shell gauge h (parameters.gauge)".into());
    };
    let Some(shell) = case.shell else {
        return invalid(
            "the shell models need the shell material ([shell] youngs_modulus = ...)".into(),
        );
    };
    Ok((gauge, shell))
}

fn check_material(gauge: f64, radius: f64, shell: &ShellMaterial) -> Result<(), RunError> {
    if !(gauge.is_finite() && gauge > 0.0 && gauge < radius) {
        return invalid(format!(
            "gauge {gauge} m must be positive and below the radius"
        ));
    }
    let (youngs, poisson) = (shell.youngs_modulus_pa, shell.poisson);
    if !(youngs.is_finite() && youngs > 0.0) {
        return invalid(format!("Young's modulus {youngs} Pa must be positive"));
    }
    if !(0.0..0.5).contains(&poisson) {
        return invalid(format!("Poisson ratio {poisson} must be in [0, 0.5)"));
    }
    Ok(())
}

fn check_options(shell_mass: f64, chi: f64, body_mass: f64) -> Result<(), RunError> {
    if !(shell_mass.is_finite() && shell_mass >= 0.0 && shell_mass < body_mass) {
        return invalid(format!(
            "shell mass {shell_mass} kg must be at least 0 and below the body mass {body_mass} kg"
        ));
    }
    check_chi(chi)
}

fn check_chi(chi: f64) -> Result<(), RunError> {
    if !(chi > 0.0 && chi <= 1.0) {
        return invalid(format!("shell.chi {chi} must be in (0, 1]"));
    }
    Ok(())
}

fn check_damping(zeta: f64) -> Result<(), RunError> {
    if !(zeta.is_finite() && zeta >= 0.0) {
        return invalid(format!("damping ratio {zeta} must be 0 or positive"));
    }
    Ok(())
}

fn check_solver(solver: &SolverSettings) -> Result<(), RunError> {
    let t_end = solver.t_end_s;
    if !(t_end.is_finite() && t_end > 0.0) {
        return invalid(format!("t_end {t_end} s must be positive"));
    }
    let rtol = solver.ode_rtol;
    if !(rtol > 0.0 && rtol <= 1e-2) {
        return invalid(format!("solver.ode_rtol {rtol} must be in (0, 0.01]"));
    }
    Ok(())
}

/// What the 1967 program could not represent.
fn check_replica(case: &Case, opts: &ShellOptions) -> Result<(), RunError> {
    if !matches!(case.body, Body::Sphere { .. }) {
        return invalid("thesis_replica reproduces the 1967 program, which had a sphere".into());
    }
    if opts.shell_mass != ShellMass::Fixed(0.0) || opts.chi != 1.0 {
        return invalid(
            "thesis_replica reproduces the 1967 program, which had M_s = 0 and chi = 1 \
             (remove shell.shell_mass and shell.chi)"
                .into(),
        );
    }
    Ok(())
}

pub(super) fn diverged(e: OdeError) -> RunError {
    RunError::Diverged(format!(
        "shell model integration failed: {e} (t is s = sqrt(time / 1 s) there)"
    ))
}
