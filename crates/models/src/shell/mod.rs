//! Bingman's flexible spherical shell entering water (Section II, eq. 2.17-2.46, Appendix B):
//! a rigid mass on a spring K(y) (the shell) against the virtual mass of water.
//!
//! `stiffness` holds the shell's spring laws and buckling limits; `model` the two formulations
//! (`shell-2dof`, eq. 2.42-2.43, and `shell-2dof-wet`, eq. 2.44-2.45), their converged
//! integration and the replica of the 1967 Runge-Kutta program.

pub mod cases;
pub mod model;
pub mod stiffness;

pub use crate::rigid::shock_duration_s;

pub use model::{
    Formulation, ReplicaRow, Shell, ShellPoint, ShellProblem, ShellSolution, THESIS_STEP, Trace,
    Wetted,
};
