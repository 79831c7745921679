//! The spring of the shell models: the stiffness K = P / delta of a shallow spherical shell
//! under a load P spread uniformly over a circle of radius c at its apex (Bingman eq. 2.21-2.35,
//! after Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, pp. 488-561), with the
//! Kelvin function it needs, and the shell's buckling limits (eq. 2.26-2.30).
//!
//! Eq. 2.22 gives the centre deflection w0 = sqrt(12 (1 - nu^2)) / pi * P a / (E h^2) * B(mu)
//! with B(mu) = 1/mu^2 - (pi / (2 mu)) psi4'(mu), mu = c / l, l = sqrt(a h) / (12 (1 - nu^2))^(1/4).
//! Timoshenko's psi4 is -(2/pi) ker, so psi4' = -(2/pi) ker' and B = (1 + mu ker'(mu)) / mu^2.
//! For large mu, B -> 1/mu^2 and K -> pi E h c^2 / a^2 (eq. 2.33); at mu = 0, B = pi/8 and K is
//! the point-load stiffness of eq. 2.35.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_8, PI, SQRT_2};

use crate::ode::Real;
use crate::settings::ShellStiffness;

/// Euler's constant gamma.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Above this mu the thesis (after Timoshenko) took psi4' from the asymptotic eq. 2.23.
pub const ASYMPTOTIC_FROM: f64 = 6.0;

/// B(mu) * mu^2 = 1 + mu ker'(mu), summed from the ascending series of ber, bei and ker
/// (Abramowitz & Stegun 9.9.10-9.9.12) with the constant term cancelled analytically, so that
/// it stays accurate as mu -> 0. With q = mu^2/4 and t_n = q^n / (n!)^2 it is
/// sum_{n>=1} t_n s_n [2n (psi(n+1) - ln(mu/2)) - 1] for even n, t_n s_n (pi/2) n for odd n,
/// s_n = (-1)^floor(n/2), psi the digamma function. Returned divided by 4q = mu^2.
fn bracket_series(mu: f64) -> f64 {
    if mu == 0.0 {
        return FRAC_PI_8;
    }
    let q = 0.25 * mu * mu;
    let ln_half = (0.5 * mu).ln();
    // t_n / q, which starts at 1 for n = 1, and psi(n + 1).
    let mut t = 1.0;
    let mut psi = 1.0 - EULER_GAMMA;
    let mut sum = FRAC_PI_2; // n = 1: s = +1, (pi/2) * 1
    for n in 2..60u32 {
        let nf = n as f64;
        t *= q / (nf * nf);
        psi += 1.0 / nf;
        let s = if (n / 2) % 2 == 0 { 1.0 } else { -1.0 };
        let term = if n % 2 == 0 {
            s * t * (2.0 * nf * (psi - ln_half) - 1.0)
        } else {
            s * t * FRAC_PI_2 * nf
        };
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() && nf > q {
            break;
        }
    }
    0.25 * sum
}

/// psi4'(mu) = -(2/pi) ker'(mu) from the series (any mu > 0; accurate to about 1e-13 up to
/// mu = 10, cancellation grows beyond).
pub fn psi4_prime_series(mu: f64) -> f64 {
    // mu ker'(mu) = mu^2 B(mu) - 1.
    -2.0 / PI * (mu * mu * bracket_series(mu) - 1.0) / mu
}

/// Eq. 2.23: psi4'(mu) = sqrt(2/(pi mu)) exp(-mu/sqrt 2) cos(mu/sqrt 2 - pi/8), the leading
/// term of the asymptotic expansion, which Timoshenko calls sufficiently accurate above mu = 6.
pub fn psi4_prime_asymptotic(mu: f64) -> f64 {
    let x = mu / SQRT_2;
    (2.0 / (PI * mu)).sqrt() * (-x).exp() * (x - FRAC_PI_8).cos()
}

/// psi4'(mu) as the thesis evaluated it: the series (Timoshenko's Table 84) up to mu = 6,
/// eq. 2.23 above.
pub fn psi4_prime(mu: f64) -> f64 {
    if mu <= ASYMPTOTIC_FROM {
        psi4_prime_series(mu)
    } else {
        psi4_prime_asymptotic(mu)
    }
}

/// The bracket of eq. 2.22, B(mu) = 1/mu^2 - (pi/(2 mu)) psi4'(mu), with psi4' as `psi4_prime`.
pub fn bracket(mu: f64) -> f64 {
    if mu <= ASYMPTOTIC_FROM {
        bracket_series(mu)
    } else {
        1.0 / (mu * mu) - FRAC_PI_2 / mu * psi4_prime_asymptotic(mu)
    }
}

/// The spring law of one shell: K as a function of the footprint radius c (`StiffnessLaw<V>` of
/// a lane type: one shell's law of one kind per lane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StiffnessLaw<R = f64> {
    kind: ShellStiffness,
    /// pi E h / R^2: K = this * c^2 (eq. 2.33), N/m^3.
    membrane: R,
    /// Point-load stiffness of eq. 2.35, N/m.
    concentrated: R,
    /// mu per metre of c: (12 (1 - nu^2))^(1/4) / sqrt(R h) (eq. 2.24), 1/m.
    mu_per_c: R,
}

impl StiffnessLaw {
    /// The law of a shell of radius R, gauge h, modulus E and Poisson ratio nu.
    pub fn new(kind: ShellStiffness, radius: f64, gauge: f64, youngs: f64, poisson: f64) -> Self {
        let one_nu2 = 1.0 - poisson * poisson;
        StiffnessLaw {
            kind,
            membrane: PI * youngs * gauge / (radius * radius),
            concentrated: 4.0 * youngs * gauge * gauge / ((3.0 * one_nu2).sqrt() * radius),
            mu_per_c: (12.0 * one_nu2).sqrt().sqrt() / (radius * gauge).sqrt(),
        }
    }

    /// The point-load stiffness K_{c=0} of eq. 2.35, N/m.
    pub fn concentrated(&self) -> f64 {
        self.concentrated
    }

    /// K from c^2 alone (the square root is taken only where the law needs c itself), N/m.
    #[inline]
    pub fn at_c2(&self, c2: f64) -> f64 {
        match self.kind {
            ShellStiffness::Kelvin => self.at(c2.sqrt(), c2),
            _ => self.at(0.0, c2),
        }
    }

    /// The law in every lane of `V`.
    pub fn splat<V: Real>(&self) -> StiffnessLaw<V> {
        StiffnessLaw {
            kind: self.kind,
            membrane: V::splat(self.membrane),
            concentrated: V::splat(self.concentrated),
            mu_per_c: V::splat(self.mu_per_c),
        }
    }
}

impl<V: Real> StiffnessLaw<V> {
    /// Lane `lane` becomes `law`, which must be of the same kind.
    pub fn put(&mut self, lane: usize, law: &StiffnessLaw) {
        assert_eq!(self.kind, law.kind, "lanes of one spring law");
        self.membrane.set(lane, law.membrane);
        self.concentrated.set(lane, law.concentrated);
        self.mu_per_c.set(lane, law.mu_per_c);
    }
}

impl<R: Real> StiffnessLaw<R> {
    /// K at footprint radius c (with c2 = c^2, which the caller has), N/m.
    #[inline]
    pub fn at(&self, c: R, c2: R) -> R {
        match self.kind {
            ShellStiffness::Eq234 => self.membrane * c2,
            ShellStiffness::MaxConcentrated => (self.membrane * c2).max(self.concentrated),
            // K = P / w0 = pi E h^2 / (sqrt(12 (1 - nu^2)) a B) = K_c (pi/8) / B: eq. 2.35 at
            // c = 0, where B = pi/8. The series has no lane form: lane by lane.
            ShellStiffness::Kelvin => {
                self.concentrated * FRAC_PI_8 / (self.mu_per_c * c).map(bracket)
            }
        }
    }
}

/// Eq. 2.29's coefficient, p_cr R^2 / (E h^2): 1.21 at nu = 0.3 as printed (the exact
/// 2 / sqrt(3 (1 - 0.3^2)) = 1.2104, rounded; Table III's values carry the rounding), scaled with
/// nu as eq. 2.28 has it. Eq. 2.30's limiting deflection is the same number times h.
pub fn buckling_coefficient(poisson: f64) -> f64 {
    1.21 * ((1.0 - 0.09) / (1.0 - poisson * poisson)).sqrt()
}

/// Classical buckling pressure of a spherical shell under uniform pressure, eq. 2.29, Pa.
pub fn critical_pressure(youngs: f64, gauge: f64, radius: f64, poisson: f64) -> f64 {
    buckling_coefficient(poisson) * youngs * gauge * gauge / (radius * radius)
}

/// The deflection at which the pressure of eq. 2.26 reaches the buckling pressure, eq. 2.30:
/// 1.21 h at nu = 0.3, m.
pub fn limiting_deflection(gauge: f64, poisson: f64) -> f64 {
    buckling_coefficient(poisson) * gauge
}

/// Eq. 2.26: the centre deflection delta = p R^2 / (E h) under a uniform pressure p spread wide
/// enough that psi4' is negligible, m.
pub fn deflection_eq_2_26(pressure: f64, radius: f64, youngs: f64, gauge: f64) -> f64 {
    pressure * radius * radius / (youngs * gauge)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ker(x) from its ascending series (A&S 9.9.12), only to check ker' by differences.
    fn ker(x: f64) -> f64 {
        let q = 0.25 * x * x;
        let (mut ber, mut bei, mut rest) = (0.0, 0.0, 0.0);
        let (mut t, mut psi) = (1.0, -EULER_GAMMA);
        for n in 0..60u32 {
            if n > 0 {
                t *= q / (n * n) as f64;
                psi += 1.0 / n as f64;
            }
            let s = if (n / 2) % 2 == 0 { 1.0 } else { -1.0 };
            if n % 2 == 0 {
                ber += s * t;
                rest += s * psi * t;
            } else {
                bei += s * t;
            }
        }
        -(0.5 * x).ln() * ber + PI / 4.0 * bei + rest
    }

    #[test]
    fn ker_and_its_derivative_match_the_tables() {
        // Abramowitz & Stegun Table 9.12: ker 1 = 0.2867062087, ker' 1 = -0.6946038911.
        assert!((ker(1.0) - 0.286_706_208_7).abs() < 1e-9);
        let kp = -PI / 2.0 * psi4_prime_series(1.0);
        assert!((kp + 0.694_603_891_1).abs() < 1e-9, "{kp}");
        for x in [0.3, 2.0, 4.5, 7.0] {
            let h = 1e-5;
            let numeric = (ker(x + h) - ker(x - h)) / (2.0 * h);
            assert!(
                (-PI / 2.0 * psi4_prime_series(x) - numeric).abs() < 1e-8,
                "x = {x}"
            );
        }
    }

    #[test]
    fn bracket_tends_to_the_point_load_and_membrane_limits() {
        // B -> pi/8 (eq. 2.21) as mu -> 0, without the cancellation of 1/mu^2 - 1/mu^2.
        assert_eq!(bracket(0.0), FRAC_PI_8);
        assert!((bracket(1e-6) - FRAC_PI_8).abs() < 1e-10);
        let direct = |mu: f64| 1.0 / (mu * mu) - FRAC_PI_2 / mu * psi4_prime_series(mu);
        for mu in [0.5, 2.0, 5.0] {
            assert!((bracket(mu) / direct(mu) - 1.0).abs() < 1e-12, "mu = {mu}");
        }
        // B mu^2 -> 1 (eq. 2.25) for large mu.
        assert!((bracket(20.0) * 400.0 - 1.0).abs() < 1e-5);
    }

    #[test]
    fn asymptotic_form_is_close_to_the_series_from_mu_6() {
        // Timoshenko: eq. 2.23 is "sufficiently accurate" above 6. Its error there is under 1 %
        // of psi4', so K jumps by about 3e-4 of itself where the thesis switched.
        let (s, a) = (psi4_prime_series(6.0), psi4_prime_asymptotic(6.0));
        assert!(((a - s) / s).abs() < 0.01, "{s} {a}");
        let jump = bracket(6.0 + 1e-12) / bracket(6.0) - 1.0;
        assert!(jump.abs() < 3e-4 && jump != 0.0, "{jump}");
    }

    #[test]
    fn stiffness_laws_meet_their_limits() {
        // R = 24 in, h = 0.04 in, E = 10.5e6 psi in any consistent units (here inches, psi).
        let (r, h, e, nu) = (24.0, 0.04, 10.5e6, 0.3);
        let eq234 = StiffnessLaw::new(ShellStiffness::Eq234, r, h, e, nu);
        let maxc = StiffnessLaw::new(ShellStiffness::MaxConcentrated, r, h, e, nu);
        let kel = StiffnessLaw::new(ShellStiffness::Kelvin, r, h, e, nu);
        // Eq. 2.35: 4 E h^2 / (sqrt(3 (1 - nu^2)) R).
        let kc = 4.0 * e * h * h / ((3.0f64 * 0.91).sqrt() * r);
        assert!((kel.at(0.0, 0.0) / kc - 1.0).abs() < 1e-14);
        assert_eq!(maxc.at(0.0, 0.0), kc);
        assert_eq!(eq234.at(0.0, 0.0), 0.0);
        // Large c: Kelvin -> eq. 2.33 (mu = 1.818 c / sqrt(R h), eq. 2.24: c = 12 in is mu 22).
        let c = 12.0;
        assert!((kel.at(c, c * c) / eq234.at(c, c * c) - 1.0).abs() < 1e-3);
        assert_eq!(maxc.at(c, c * c), eq234.at(c, c * c));
        for law in [eq234, maxc, kel] {
            assert_eq!(law.at_c2(c * c), law.at(c, c * c));
        }
        // Eq. 2.24's 1.818 for nu = 0.3.
        let mu = kel.mu_per_c * (r * h).sqrt();
        assert!((mu - 1.818).abs() < 5e-4, "{mu}");
    }
}
