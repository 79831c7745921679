//! The replica of Bingman's 1967 AFIT program (Appendix B): classic RK4 at 0.00025 s in the
//! thesis' own variables, its output sheet, and the record read off that sheet.

use crate::Record;
use crate::ode;
use crate::rigid::THESIS_G;

use super::events::Zeros;
use super::rhs::{Core, Hot};
use super::{Formulation, ReplicaRow, ShellProblem};

/// The thesis started its program at y1 = 1e-6 ft (Appendix B), m.
const THESIS_START_DEPTH: f64 = 1e-6 * 0.3048;
/// The thesis' Runge-Kutta step, s.
pub const THESIS_STEP: f64 = 0.00025;

impl ShellProblem {
    /// The lower-surface formulation B.5-B.8 (eq. 2.44-2.45, with eq. 2.46's damper): d/dt of
    /// [y1, y2, y2', y_r] with this problem's constants (the program's when `replica` is set).
    /// The replica integrates it; it is singular at contact (its -m*'/m* y2' term decays like
    /// -(3/2)/t), so a converged integration of it must start after t = 0.
    pub fn lower_surface_derivative(&self, x: &[f64; 4]) -> [f64; 4] {
        Hot::new(self).lower_surface_rhs(x)
    }

    /// The 1967 program's output sheet: one row per 0.00025 s step up to t_end (the thesis ran
    /// to 0.015 s), whatever `replica` says.
    pub fn replica_history(&self) -> Vec<ReplicaRow> {
        let hot = Hot::new(&ShellProblem {
            replica: true,
            ..self.clone()
        });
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

impl Hot {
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
