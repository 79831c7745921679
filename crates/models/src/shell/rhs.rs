//! The converged model's right-hand side in s = sqrt(t), and the outputs at a state: the
//! inner loop, with the problem's constants precomputed (`Hot`).

use std::f64::consts::PI;

use crate::G0;
use crate::ode::Real;
use crate::rigid::THESIS_G;
use crate::shell::stiffness::StiffnessLaw;

use super::events::Quantity;
use super::{Formulation, ShellPoint, ShellProblem, Wetted};

/// The problem compiled for the inner loop: reciprocals and products precomputed. `Hot<V>` of
/// a lane type holds one problem per lane, for the batched integration (their formulation, footprint
/// form and spring law alike); the right-hand side is one source for both.
#[derive(Clone, Copy, Debug)]
pub(super) struct Hot<R = f64> {
    pub(super) wet: Wetted<R>,
    pub(super) law: StiffnessLaw<R>,
    pub(super) v0: R,
    pub(super) m: R,
    pub(super) inv_m: R,
    pub(super) m_r: R,
    pub(super) inv_m_r: R,
    m_over_m_r: R,
    m_s: R,
    chi: R,
    inv_chi: R,
    pub(super) k_rho: R,
    /// (M / M_R) / (chi k rho).
    j_over_chi_k_rho: R,
    two_zeta: R,
    radius: R,
    pub(super) formulation: Formulation,
}

/// What the spring needs at one state: y1', r, r^2, m*, K, delta' and F.
#[derive(Clone, Copy, Debug)]
pub(super) struct Core<R = f64> {
    pub(super) v1: R,
    pub(super) r2: R,
    pub(super) ms: R,
    pub(super) k: R,
    pub(super) dd: R,
    pub(super) force: R,
}

impl<V: Real> Hot<V> {
    /// Copies of `hot` in every lane, to be replaced lane by lane with [`Hot::put`].
    pub(super) fn splat(hot: &Hot) -> Hot<V> {
        let zero = V::splat(0.0);
        let mut out = Hot {
            wet: match hot.wet {
                Wetted::Segment { .. } => Wetted::Segment {
                    radius: zero,
                    rim_depth: zero,
                },
                Wetted::Paraboloid { .. } => Wetted::Paraboloid { radius: zero },
            },
            law: hot.law.splat(),
            v0: zero,
            m: zero,
            inv_m: zero,
            m_r: zero,
            inv_m_r: zero,
            m_over_m_r: zero,
            m_s: zero,
            chi: zero,
            inv_chi: zero,
            k_rho: zero,
            j_over_chi_k_rho: zero,
            two_zeta: zero,
            radius: zero,
            formulation: hot.formulation,
        };
        for lane in 0..V::LANES {
            out.put(lane, hot);
        }
        out
    }

    /// Lane `lane` becomes `hot`, which must be alike in formulation, footprint form and
    /// spring law (as every run of one model is).
    pub(super) fn put(&mut self, lane: usize, hot: &Hot) {
        assert_eq!(
            self.formulation, hot.formulation,
            "lanes of one formulation"
        );
        match (&mut self.wet, hot.wet) {
            (
                Wetted::Segment { radius, rim_depth },
                Wetted::Segment {
                    radius: r,
                    rim_depth: d,
                },
            ) => {
                radius.set(lane, r);
                rim_depth.set(lane, d);
            }
            (Wetted::Paraboloid { radius }, Wetted::Paraboloid { radius: r }) => {
                radius.set(lane, r)
            }
            _ => panic!("lanes of one footprint form"),
        }
        self.law.put(lane, &hot.law);
        for (field, v) in [
            (&mut self.v0, hot.v0),
            (&mut self.m, hot.m),
            (&mut self.inv_m, hot.inv_m),
            (&mut self.m_r, hot.m_r),
            (&mut self.inv_m_r, hot.inv_m_r),
            (&mut self.m_over_m_r, hot.m_over_m_r),
            (&mut self.m_s, hot.m_s),
            (&mut self.chi, hot.chi),
            (&mut self.inv_chi, hot.inv_chi),
            (&mut self.k_rho, hot.k_rho),
            (&mut self.j_over_chi_k_rho, hot.j_over_chi_k_rho),
            (&mut self.two_zeta, hot.two_zeta),
            (&mut self.radius, hot.radius),
        ] {
            field.set(lane, v);
        }
    }
}

impl<R: Real> Hot<R> {
    /// (r, r^2, m*) at depth y.
    #[inline(always)]
    pub(super) fn water(&self, y: R) -> (R, R, R) {
        let r2 = self.wet.r2(y);
        let r = r2.sqrt();
        (r, r2, self.k_rho * r2 * r)
    }

    /// Viscous damping coefficient of eq. 2.46, c = 2 zeta sqrt(K mu) with mu = M m*/(M + m*)
    /// (SPEC "Definitions"), N s/m.
    #[inline(always)]
    pub(super) fn damping(&self, k: R, ms: R) -> R {
        let zero = R::splat(0.0);
        R::pick(
            self.two_zeta.eq(zero),
            || zero,
            || self.two_zeta * (k * self.m * ms / (self.m + ms)).sqrt(),
        )
    }

    /// delta' from momentum (eq. 2.18 with j): (m* y1' - j M / M_R) / (M_s + chi m*), and its
    /// limit y1' / chi at the contact of a massless shell (m* = 0: the wetted surface stops).
    #[inline(always)]
    fn deflection_rate(&self, ms: R, v1: R, j: R) -> R {
        let den = self.m_s + self.chi * ms;
        R::pick(
            den.eq(R::splat(0.0)),
            || v1 / self.chi,
            || (ms * v1 - j * self.m_over_m_r) / den,
        )
    }

    #[inline(always)]
    pub(super) fn core(&self, x: &[R; 4]) -> Core<R> {
        let zero = R::splat(0.0);
        let v1 = self.v0 - x[1] * self.inv_m_r;
        let r2 = self.wet.r2(x[0]);
        let r = r2.sqrt();
        let ms = self.k_rho * r2 * r;
        let dd = R::pick(
            R::and(self.m_s.eq(zero), r2.gt(zero)),
            || {
                // Massless shell: delta' = y1'/chi - j (M/M_R) / (chi k rho r^3), with 1/r^3
                // formed as r / r^4 so that the division need not wait for the square root.
                let inv_r4 = R::splat(1.0) / (r2 * r2);
                v1 * self.inv_chi - x[1] * self.j_over_chi_k_rho * r * inv_r4
            },
            || self.deflection_rate(ms, v1, x[1]),
        );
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
    pub(super) fn rigid_velocity(&self, y: R) -> R {
        let (_, _, ms) = self.water(y);
        self.v0 / (ms * self.inv_m + 1.0)
    }

    /// d/dt of the converged state [y1, j, delta, y_r].
    #[inline(always)]
    fn rhs_t(&self, x: &[R; 4]) -> [R; 4] {
        let c = self.core(x);
        [c.v1, c.force, c.dd, self.rigid_velocity(x[3])]
    }

    /// d/ds in s = sqrt(t): 2 s f, exactly zero at s = 0.
    #[inline(always)]
    pub(super) fn rhs_s(&self, s: R, x: &[R; 4]) -> [R; 4] {
        let zero = R::splat(0.0);
        let at_contact = s.eq(zero);
        let d = self.rhs_t(x);
        let two_s = s * 2.0;
        let pick = |di: R| R::pick(at_contact, || zero, || two_s * di);
        [pick(d[0]), pick(d[1]), pick(d[2]), pick(d[3])]
    }
}

impl Hot {
    /// `p` compiled for the inner loop. The replica's masses are the program's: W over
    /// 32.2 ft/s^2 where mass_kg is W / g0, so g0 / 32.2 ft/s^2 times ours (m* / M is unchanged,
    /// K / M is not); and its footprint r^2 = 2 R y.
    pub(super) fn new(p: &ShellProblem) -> Hot {
        let scale = if p.replica { G0 / THESIS_G } else { 1.0 };
        let (m, m_s) = (p.mass * scale, p.shell_mass * scale);
        let m_r = m - m_s;
        Hot {
            wet: if p.replica {
                Wetted::Paraboloid { radius: p.radius }
            } else {
                p.wetted
            },
            law: StiffnessLaw::new(p.stiffness, p.radius, p.gauge, p.youngs, p.poisson),
            v0: p.v0,
            m,
            inv_m: 1.0 / m,
            m_r,
            inv_m_r: 1.0 / m_r,
            m_over_m_r: m / m_r,
            m_s,
            chi: p.chi,
            inv_chi: 1.0 / p.chi,
            k_rho: p.vm_constant * p.rho * scale,
            j_over_chi_k_rho: m / m_r / (p.chi * p.vm_constant * p.rho * scale),
            two_zeta: 2.0 * p.zeta,
            radius: p.radius,
            formulation: p.formulation,
        }
    }

    /// The rigid body's deceleration at depth y, eq. 2.10 with eq. 2.2: V0^2 mu' / (1 + mu)^3.
    #[inline(always)]
    pub(super) fn rigid_decel(&self, y: f64) -> f64 {
        let (r, _, ms) = self.water(y);
        let mu = ms * self.inv_m;
        // mu' = 3 k rho r^2 r' / M = (3/2) k rho r d(r^2)/dy / M.
        let dmu = 1.5 * self.k_rho * r * self.wet.dr2(y) * self.inv_m;
        let d = 1.0 + mu;
        self.v0 * self.v0 * dmu / (d * d * d)
    }

    /// The rigid body's largest deceleration over the whole immersion of the shell (depth 0
    /// to R), m/s^2: sampled, and refined by Brent's method about the largest sample.
    pub(super) fn rigid_peak(&self) -> f64 {
        let radius = self.radius;
        const SAMPLES: usize = 64;
        let y = |i: usize| radius * (i as f64 / SAMPLES as f64).powi(2);
        let best = (1..=SAMPLES)
            .max_by(|&a, &b| self.rigid_decel(y(a)).total_cmp(&self.rigid_decel(y(b))))
            .expect("samples");
        let (lo, hi) = (y(best - 1), y((best + 1).min(SAMPLES)));
        let (_, peak) = crate::numeric::maximize(|y| self.rigid_decel(y), lo, hi, 1e-9 * radius);
        peak.max(self.rigid_decel(y(best)))
    }

    /// F over the footprint area; at contact its limit, K(0) delta' / (pi d(r^2)/dt) =
    /// K(0) / (2 pi R chi) for a massless shell (nonzero for the point-load stiffness).
    #[inline(always)]
    pub(super) fn pressure(&self, c: &Core) -> f64 {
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
    pub(super) fn shell_accel(&self, y1: f64, c: &Core) -> f64 {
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

    pub(super) fn outputs(&self, t: f64, y1: f64, delta: f64, c: &Core, y_r: f64) -> ShellPoint {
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
    pub(super) fn point(&self, t: f64, x: &[f64; 4]) -> ShellPoint {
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
    pub(super) fn quantity(&self, q: Quantity, x: &[f64; 4]) -> f64 {
        match q {
            Quantity::Deflection => x[2],
            Quantity::Accel => self.force(x) * self.inv_m_r,
            Quantity::Pressure => self.pressure(&self.core(x)),
            Quantity::ShellAccel => self.shell_accel(x[0], &self.core(x)).abs(),
            Quantity::Oscillation => self.force(x) * self.inv_m_r - self.rigid_decel(x[3]),
        }
    }
}
