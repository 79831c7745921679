//! Time stepping: kick-drift-kick velocity Verlet of the water and the rigid body, the step
//! the stability conditions allow, and the body's two-way coupling with the water.

use super::Simulation;
use crate::error::SphError;
use crate::scene::Motion;

impl Simulation {
    /// Advance until the simulated time reaches `t_end` (s).
    pub fn run_until(&mut self, t_end: f64) -> Result<(), SphError> {
        while self.t < t_end {
            self.step()?;
        }
        Ok(())
    }

    /// The step the stability conditions allow now, s.
    fn next_dt(&self) -> f64 {
        let c = &self.consts;
        let c0 = self.eos.c0();
        let acoustic = self.h / (c0 + self.v_max + 0.6 * (c.alpha_c0 + c.beta * self.mu_max));
        let force = if self.a_max > 0.0 {
            (self.h / self.a_max).sqrt()
        } else {
            f64::INFINITY
        };
        self.cfl * acoustic.min(force)
    }

    /// One step of kick-drift-kick.
    pub fn step(&mut self) -> Result<(), SphError> {
        let dt = self.next_dt();
        let dt0 = *self.dt0.get_or_insert(dt);
        if dt.is_nan() || dt < self.min_dt_ratio * dt0 {
            return Err(SphError::StepCollapsed { t: self.t, dt, dt0 });
        }
        let half = 0.5 * dt;
        let t_new = self.t + dt;
        self.kick_drift_fluid(dt, t_new)?;
        self.kick_drift_body(dt, t_new)?;
        self.t = t_new;
        self.update_body_particles();
        self.rates();
        self.apply_body_force();
        self.kick_fluid(half);
        self.kick_body(half, t_new)?;
        self.measure_maxima();
        self.steps += 1;
        self.last_dt = dt;
        Ok(())
    }

    /// First half-kick and drift of the water, with the density predicted from the old rate;
    /// a particle that is no longer finite or has left the tank ends the run.
    fn kick_drift_fluid(&mut self, dt: f64, t_new: f64) -> Result<(), SphError> {
        let half = 0.5 * dt;
        let f = &mut self.fluid;
        let a = &mut f.a;
        for i in 0..a.x.len() {
            let (x0, z0) = (a.x[i], a.z[i]);
            let mut vx = a.vx[i] + half * f.ax[i];
            let vz = a.vz[i] + half * f.az[i];
            let mut x = x0 + dt * vx;
            let z = z0 + dt * vz;
            let rho = a.rho[i] + dt * f.drho[i];
            if self.axisym && x < 0.0 {
                // Specular reflection at the axis.
                x = -x;
                vx = -vx;
            }
            if !(x.is_finite()
                && z.is_finite()
                && vx.is_finite()
                && vz.is_finite()
                && rho.is_finite())
            {
                return Err(SphError::NonFinite {
                    t: self.t,
                    x: x0,
                    z: z0,
                });
            }
            if x < self.x_lo || x > self.x_hi || z < self.z_lo {
                return Err(SphError::Escaped { t: t_new, x, z });
            }
            a.x[i] = x;
            a.z[i] = z;
            a.vx[i] = vx;
            a.vz[i] = vz;
            a.rho[i] = rho;
        }
        Ok(())
    }

    /// First half-kick and drift of the body, with the acceleration of the last evaluation.
    fn kick_drift_body(&mut self, dt: f64, t_new: f64) -> Result<(), SphError> {
        let half = 0.5 * dt;
        if let Some(b) = &mut self.body {
            let s = &mut b.state;
            s.velocity[0] += half * s.acceleration[0];
            s.velocity[1] += half * s.acceleration[1];
            s.angular_velocity += half * b.angular_acceleration;
            s.position[0] += dt * s.velocity[0];
            s.position[1] += dt * s.velocity[1];
            s.angle += dt * s.angular_velocity;
            if !(s.position.iter().chain(&s.velocity).all(|v| v.is_finite()) && s.angle.is_finite())
            {
                return Err(SphError::BodyNonFinite { t: t_new });
            }
        }
        Ok(())
    }

    /// Second half-kick of the water with the new rates, and the density corrected to the
    /// trapezoidal mean of the old and new rates.
    fn kick_fluid(&mut self, half: f64) {
        let f = &mut self.fluid;
        for i in 0..f.a.x.len() {
            f.a.rho[i] += half * (f.drho_new[i] - f.drho[i]);
            f.a.vx[i] += half * f.ax[i];
            f.a.vz[i] += half * f.az[i];
        }
        std::mem::swap(&mut f.drho, &mut f.drho_new);
    }

    /// Second half-kick of the body with the acceleration of the new evaluation.
    fn kick_body(&mut self, half: f64, t_new: f64) -> Result<(), SphError> {
        if let Some(b) = &mut self.body {
            let s = &mut b.state;
            s.velocity[0] += half * s.acceleration[0];
            s.velocity[1] += half * s.acceleration[1];
            s.angular_velocity += half * b.angular_acceleration;
            if !(s.velocity.iter().all(|v| v.is_finite()) && s.angular_velocity.is_finite()) {
                return Err(SphError::BodyNonFinite { t: t_new });
            }
        }
        Ok(())
    }

    /// Largest speed and acceleration, for the next step.
    pub(super) fn measure_maxima(&mut self) {
        let f = &self.fluid;
        let mut v2 = 0.0f64;
        let mut a2 = 0.0f64;
        for i in 0..f.a.x.len() {
            v2 = v2.max(f.a.vx[i] * f.a.vx[i] + f.a.vz[i] * f.a.vz[i]);
            a2 = a2.max(f.ax[i] * f.ax[i] + f.az[i] * f.az[i]);
        }
        let b = &self.body_set.a;
        for i in 0..b.x.len() {
            v2 = v2.max(b.vx[i] * b.vx[i] + b.vz[i] * b.vz[i]);
        }
        self.v_max = v2.sqrt();
        self.a_max = a2.sqrt();
    }

    /// Place the body's particles from its rigid state (velocities at the half step, the
    /// acceleration of the last evaluation).
    pub(super) fn update_body_particles(&mut self) {
        let Some(b) = &self.body else { return };
        let s = &b.state;
        let (sn, cs) = s.angle.sin_cos();
        let (w, al) = (s.angular_velocity, b.angular_acceleration);
        let set = &mut self.body_set;
        for i in 0..set.a.x.len() {
            let rx = cs * set.lx[i] - sn * set.lz[i];
            let rz = sn * set.lx[i] + cs * set.lz[i];
            set.a.x[i] = s.position[0] + rx;
            set.a.z[i] = s.position[1] + rz;
            set.a.vx[i] = s.velocity[0] - w * rz;
            set.a.vz[i] = s.velocity[1] + w * rx;
            set.ax[i] = s.acceleration[0] - al * rz - w * w * rx;
            set.az[i] = s.acceleration[1] + al * rx - w * w * rz;
        }
    }

    /// The body's acceleration from the force of the last evaluation.
    pub(super) fn apply_body_force(&mut self) {
        let g = self.consts.g;
        let axisym = self.axisym;
        let Some(b) = &mut self.body else { return };
        match b.motion {
            Motion::Free { mass, inertia } => {
                let s = &mut b.state;
                if axisym {
                    s.acceleration = [0.0, s.force[1] / mass - g];
                } else {
                    s.acceleration = [s.force[0] / mass, s.force[1] / mass - g];
                    b.angular_acceleration = s.torque / inertia;
                }
            }
            Motion::Prescribed => {
                b.state.acceleration = [0.0, 0.0];
                b.angular_acceleration = 0.0;
            }
        }
    }
}
