//! Shell runs several at a time: the converged integrations of a batch of cases in the lanes
//! of [`dop853_lanes`] ([`Lane`] of them), each lane with its own step control and its own
//! `Events`, so that every record is the one `Shell::run` gives for the case alone, bit for
//! bit (tested in `shell/batch_tests.rs` over random batch compositions).
//!
//! A case whose window leaves the peak unpassed goes on, with the others that do, to the next
//! window in lanes again, and its record is settled over its windows exactly as `run`
//! settles it. What does not batch runs as `run` runs it: a case that fails validation, the
//! thesis replica and `[crew]` (whose drive follows the integration past the window). One
//! model has one formulation and one spring law, and its converged footprint is always the
//! segment, so its lanes are always alike (`Hot::put` asserts it).

use std::ops::ControlFlow;

use crate::ode::{F64x4, Lanes, OdeError, Real, Stats, Step, Tolerance, dop853_lanes};
use crate::{Case, Record, RunError};

use super::events::Events;
use super::problem::diverged;
use super::rhs::Hot;
use super::{Shell, ShellProblem};

/// What one lane's integration produced: the record and the deceleration at the window's
/// end where the peak had not passed (as `SolverSettings::settled` asks of an attempt).
type Attempt = Result<(Record, Option<f64>), RunError>;

/// The lane type: four runs, one AVX register (eight, as two interleaved registers, measured
/// no faster: benches/README.md).
pub(super) type Lane = F64x4;

/// The batch's problems in the lanes: those of `jobs`.
struct ShellLanes<'a> {
    jobs: &'a [usize],
    problems: &'a [ShellProblem],
    hots: &'a [Hot],
    packed: Hot<Lane>,
    held: [usize; Lane::LANES],
    events: [Option<Events<'a>>; Lane::LANES],
    out: Vec<Option<Attempt>>,
}

impl<'a> Lanes<Lane, 4> for ShellLanes<'a> {
    fn count(&self) -> usize {
        self.jobs.len()
    }

    fn load(&mut self, lane: usize, job: usize) -> (f64, [f64; 4], f64, f64, Tolerance<4>) {
        let job = self.jobs[job];
        let hots: &'a [Hot] = self.hots;
        self.held[lane] = job;
        self.packed.put(lane, &hots[job]);
        self.events[lane] = Some(Events::new(&hots[job]));
        // As `ShellProblem::integrate`: from contact, in s = sqrt(t).
        let p = &self.problems[job];
        let s_end = p.t_end.sqrt();
        (0.0, [0.0; 4], s_end, 2e-3 * s_end, p.tolerance())
    }

    #[inline(always)]
    fn rhs(&self, s: Lane, x: &[Lane; 4]) -> [Lane; 4] {
        self.packed.rhs_s(s, x)
    }

    fn rhs_lane(&self, lane: usize, s: f64, x: &[f64; 4]) -> [f64; 4] {
        self.hots[self.held[lane]].rhs_s(s, x)
    }

    fn step(&mut self, lane: usize, step: &Step<4>, x: &[f64; 4]) -> ControlFlow<()> {
        self.events[lane]
            .as_mut()
            .expect("a loaded lane")
            .step(step, x);
        ControlFlow::Continue(())
    }

    fn done(&mut self, lane: usize, result: Result<Stats, OdeError>) {
        let job = self.held[lane];
        let mut events = self.events[lane].take().expect("a loaded lane");
        self.out[job] = Some(match result {
            Ok(_) => Ok((events.record(&self.problems[job]), events.unpassed_g())),
            Err(e) => Err(diverged(e)),
        });
    }
}

/// The lanes' integration.
fn integrate(lanes: &mut ShellLanes<'_>) {
    dop853_lanes(lanes);
}

/// A record settled over the windows tried so far, or the next window to try.
enum Settled {
    Record(Box<Result<Record, RunError>>),
    Next(f64),
}

impl Shell {
    /// `SolverSettings::settled` over the attempts of the windows so far: its record, or the
    /// window it asks for next.
    fn settle_over(&self, attempts: &[Attempt]) -> Settled {
        let mut next = None;
        let mut tried = attempts.iter();
        let settled = self.solver.settled(|t_end| match tried.next() {
            Some(attempt) => attempt.clone(),
            None => {
                next = Some(t_end);
                Err(RunError::Failed("the next window".into()))
            }
        });
        match next {
            Some(t_end) => Settled::Next(t_end),
            None => Settled::Record(Box::new(settled.map(|(record, _)| record))),
        }
    }

    /// The records of `cases`, as `run` gives each (see the module's docs).
    pub(super) fn batch_records(&self, cases: &[Case]) -> Vec<Result<Record, RunError>> {
        if self.crew.is_some() {
            return cases.iter().map(|c| crate::Model::run(self, c)).collect();
        }
        let mut results: Vec<Option<Result<Record, RunError>>> = vec![None; cases.len()];
        let mut problems = Vec::with_capacity(cases.len());
        let mut index = Vec::with_capacity(cases.len());
        let mut hots: Vec<Hot> = Vec::with_capacity(cases.len());
        for (i, case) in cases.iter().enumerate() {
            match self.problem(case) {
                Err(e) => results[i] = Some(Err(e)),
                Ok(p) if p.replica => results[i] = Some(p.record()),
                Ok(p) => {
                    hots.push(Hot::new(&p));
                    problems.push(p);
                    index.push(i);
                }
            }
        }
        if let Some(first) = hots.first() {
            let packed = Hot::splat(first);
            let mut attempts: Vec<Vec<Attempt>> = vec![Vec::new(); problems.len()];
            let mut jobs: Vec<usize> = (0..problems.len()).collect();
            while !jobs.is_empty() {
                let mut lanes = ShellLanes {
                    jobs: &jobs,
                    problems: &problems,
                    hots: &hots,
                    packed,
                    held: [0; Lane::LANES],
                    events: [const { None }; Lane::LANES],
                    out: vec![None; problems.len()],
                };
                integrate(&mut lanes);
                let mut out = lanes.out;
                let mut further = Vec::new();
                for &j in &jobs {
                    attempts[j].push(out[j].take().expect("every job has ended"));
                    match self.settle_over(&attempts[j]) {
                        Settled::Record(r) => results[index[j]] = Some(*r),
                        Settled::Next(t_end) => {
                            problems[j].t_end = t_end;
                            further.push(j);
                        }
                    }
                }
                jobs = further;
            }
        }
        results
            .into_iter()
            .map(|r| r.expect("every case has a result"))
            .collect()
    }
}
