//! Bingman's flexible spherical shell entering water (Section II, eq. 2.17-2.46, Appendix B):
//! a rigid mass on a spring K(y) (the shell) against the virtual mass of water.
//!
//! `stiffness` holds the shell's spring laws and buckling limits; `model` the model type, its
//! two formulations (`shell-2dof`, eq. 2.42-2.43, and `shell-2dof-wet`, eq. 2.44-2.45) and the
//! physics they share. The converged integration is in `problem` (validation and the runs),
//! `rhs` (the right-hand side and the outputs at a state), `events` (peaks and zero
//! crossings on the dense output) and `batch` (runs four at a time in SIMD lanes); `crew` drives the crew's response (`[crew]`) on the same
//! integration, followed past the window; `replica` is the 1967 Runge-Kutta program.

mod batch;
#[cfg(test)]
mod batch_tests;
mod cap;
pub mod cases;
mod crew;
mod events;
pub mod model;
mod problem;
mod replica;
mod rhs;
pub mod stiffness;

pub use crate::rigid::shock_duration_s;

pub use events::Trace;
pub use model::{Formulation, ReplicaRow, Shell, ShellPoint, ShellSolution};
pub use problem::{ShellProblem, Wetted};
pub use replica::THESIS_STEP;
