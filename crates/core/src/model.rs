//! The one contract between the runner and the physics.

use crate::row::Status;
use crate::{Case, Record};

/// Why a run produced no record. Each becomes a row whose `status` is the variant's name.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The model cannot handle this body or these inputs (status `invalid`).
    #[error("{0}")]
    Invalid(String),
    /// The numerics blew up: non-finite state, step size collapse (status `diverged`).
    #[error("{0}")]
    Diverged(String),
    /// Anything else that went wrong inside the model, including a caught panic (status `failed`).
    #[error("{0}")]
    Failed(String),
    /// The time window ended before the answer was complete (a peak still rising): the
    /// numbers would be too low, so none is given (status `truncated`).
    #[error("{0}")]
    Truncated(String),
}

impl RunError {
    /// The status of the row this error becomes.
    pub fn status(&self) -> Status {
        match self {
            RunError::Invalid(_) => Status::Invalid,
            RunError::Diverged(_) => Status::Diverged,
            RunError::Failed(_) => Status::Failed,
            RunError::Truncated(_) => Status::Truncated,
        }
    }
}

/// An impact model: a design point in, one fixed record out, or a per-run error.
///
/// A model is built once per study with the study's settings (tolerances, `[sph]`, shell
/// options), and is then a pure function of the case (no interior state, no randomness),
/// which is what makes a study bit-identical for any thread count.
pub trait Model: Send + Sync {
    /// The name used in study files and the `model` column (part of the interface).
    fn name(&self) -> &'static str;
    /// Run one case.
    fn run(&self, case: &Case) -> Result<Record, RunError>;
    /// Run several cases: the records `run` gives for each, in order. A model that integrates
    /// several runs at once (in SIMD lanes) overrides it, and [`Model::batch`]; the default
    /// runs them one by one.
    fn run_batch(&self, cases: &[Case]) -> Vec<Result<Record, RunError>> {
        cases.iter().map(|c| self.run(c)).collect()
    }
    /// How many cases `run_batch` wants at once to gain from batching; 1 (the default) where
    /// it does not batch, and a runner then calls `run`.
    fn batch(&self) -> usize {
        1
    }
    /// Rough wall time of one run of `case` on one core, s: the runner sizes its chunks, and a
    /// sweep its durable parts, from it, so that progress is reported often and a kill loses
    /// little for slow models while overhead stays small for fast ones. It never affects
    /// results. It is asked of the study's first point. Default 1e-6 (a closed-form model).
    fn cost_hint_s(&self, case: &Case) -> f64 {
        let _ = case;
        1e-6
    }
    /// Where `case` lies outside the range the model's theory is stated for, why, in one
    /// sentence; `None` inside it (the default: no stated limit). A run outside stays `ok`
    /// where the number is still the model's answer, and the sentence becomes its message;
    /// `splash check` counts the design points outside before anything runs.
    fn validity(&self, case: &Case) -> Option<String> {
        let _ = case;
        None
    }
    /// The run's time history at `n` instants from contact to the window's end (the thesis'
    /// Figures 5, 6 and 12-15), for looking at one run; `Ok(None)` for a model that keeps none.
    fn history(&self, case: &Case, n: usize) -> Result<Option<Vec<Sample>>, RunError> {
        let _ = (case, n);
        Ok(None)
    }
    /// The run's crew response over time (`[crew]`), at the instants the response was stepped
    /// to, from contact to the end of its window; `Ok(None)` for a model that computes none
    /// (or a study without `[crew]`).
    fn crew_history(&self, case: &Case) -> Result<Option<Vec<CrewSample>>, RunError> {
        let _ = case;
        Ok(None)
    }
}

/// One instant of a run's crew response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrewSample {
    /// Time after contact, s.
    pub t_s: f64,
    /// The seat's specific force along the world's up (the preload and the water's
    /// deceleration), g.
    pub drive_g: f64,
    /// The dynamic response (DR_x, DR_y, DR_z), g.
    pub dr: [f64; 3],
    /// beta against the study's `[crew] limits`.
    pub beta: f64,
}

/// One instant of a run's time history, SI; `None` where the model has no such quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time after contact, s.
    pub t_s: f64,
    /// C.g. deceleration, g (positive slowing the body).
    pub accel_g: f64,
    /// C.g. velocity, m/s (positive downwards).
    pub velocity_m_s: f64,
    /// C.g. penetration below the undisturbed surface, m.
    pub depth_m: f64,
    /// Deflection of the shell's lower centre, m (positive inwards).
    pub deflection_m: Option<f64>,
    /// Mean pressure over the footprint, Pa.
    pub pressure_pa: Option<f64>,
    /// The rigid body's deceleration at the same inputs and time, g (for the shell models).
    pub rigid_accel_g: Option<f64>,
}
