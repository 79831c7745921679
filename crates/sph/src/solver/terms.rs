//! The terms of one pair of particles, or of four pairs at once in the lanes of an `F64x4`,
//! for the sweeps of `sweep`: the water-water pairs (both ends), a particle's boundary
//! gathers, and the wall pressure's sums. Each is written once over `Real`, and a lane's terms
//! are added to the sums in the order the one-pair loop adds them, so the lanes change no bit.
//! A lane outside the kernel's support (or past the end of its range) has every term exactly
//! zero, which leaves any sum it is added to as it was (no sum here is ever -0).

use super::state::View;
use super::sweep::{Acc, Consts, PairSums, Particle, Probe};
use crate::kernel::KernelFn;
use splash_models::ode::Real;

/// The terms a particle gathers from one neighbour, or from several in the lanes of `R`.
#[derive(Clone, Copy)]
pub(super) struct Gathered<R> {
    /// ax, az (to subtract), div, diff, sw, hoop, fx, fz, tau (to add).
    terms: [R; 9],
    /// mu, negated (0 outside the support).
    mu: R,
}

/// `R` holding `a[j..]`, as many as it has lanes.
#[inline(always)]
pub(super) fn lanes_of<R: Real>(a: &[f64], j: usize) -> R {
    let mut out = R::splat(0.0);
    for l in 0..R::LANES {
        out.set(l, a[j + l]);
    }
    out
}

/// Which lanes are within the support and among the first `live`.
#[inline(always)]
pub(super) fn live_inside<R: Real>(r2: R, support2: f64, live: usize) -> R::Mask {
    let mut lane = R::splat(0.0);
    for l in 0..R::LANES {
        lane.set(l, l as f64);
    }
    R::and(r2.lt(R::splat(support2)), lane.lt(R::splat(live as f64)))
}

/// What every pair term of particle i with the particles of `v` from `j` on starts from:
/// their positions, velocities and densities, the separation, the distance, the kernel's
/// gradient factor (zero outside the support), the approach rate, and the pressure term with
/// Monaghan's viscosity.
#[derive(Clone, Copy)]
pub(super) struct Near<R: Real> {
    pub(super) x: R,
    pub(super) z: R,
    pub(super) vx: R,
    pub(super) rho: R,
    pub(super) dx: R,
    pub(super) dz: R,
    pub(super) rr: R,
    pub(super) fw: R,
    pub(super) vr: R,
    pub(super) pij: R,
    /// The pair's viscosity mu, negated (0 outside the support).
    pub(super) mu: R,
    pub(super) inside: R::Mask,
}

/// [`Near`] for the particle `i`, against the first `live` lanes from `j`; `None` where none
/// is within the support.
#[inline(always)]
pub(super) fn near<R: Real, K: KernelFn>(
    k: &K,
    c: &Consts,
    i: &Particle,
    v: &View,
    j: usize,
    live: usize,
) -> Option<Near<R>> {
    let splat = R::splat;
    let zero = splat(0.0);
    let (x, z) = (lanes_of::<R>(v.x, j), lanes_of::<R>(v.z, j));
    let dx = splat(i.x) - x;
    let dz = splat(i.z) - z;
    let r2 = dx * dx + dz * dz;
    let inside = live_inside::<R>(r2, c.support2, live);
    if !R::any(inside) {
        return None;
    }
    let rr = r2.sqrt();
    let fw = R::pick(inside, || k.grad_factor(rr), || zero);
    let vx = lanes_of::<R>(v.vx, j);
    let vr = (splat(i.vx) - vx) * dx + (splat(i.vz) - lanes_of::<R>(v.vz, j)) * dz;
    // Monaghan viscosity on approaching pairs only (vr < 0), without a branch and with one
    // division: d = 1 / ((r^2 + eta^2)(rho_i + rho_j)), mu = h vr (rho_i + rho_j) d,
    // Pi = 2 (beta mu - alpha c0) h vr d.
    let vneg = vr.min(zero);
    let rho = lanes_of::<R>(v.rho, j);
    let rho_sum = splat(i.rho) + rho;
    let d = splat(1.0) / ((r2 + c.eta2) * rho_sum);
    let mu = vneg * c.h * rho_sum * d;
    let pij =
        splat(i.pr) + lanes_of::<R>(v.pr, j) + (mu * c.beta - c.alpha_c0) * 2.0 * c.h * vneg * d;
    Some(Near {
        x,
        z,
        vx,
        rho,
        dx,
        dz,
        rr,
        fw,
        vr,
        pij,
        mu: R::pick(inside, || -mu, || zero),
        inside,
    })
}

impl<R: Real> Gathered<R> {
    /// The terms of `pi` with the particles of `v` from `j` on (the first `live` lanes);
    /// `None` where none of those is within the support. A lane outside it has every term
    /// zero.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn of<K: KernelFn, const DIFFUSE: bool, const REACT: bool>(
        k: &K,
        c: &Consts,
        pi: &Probe,
        v: &View,
        j: usize,
        live: usize,
        centre: [f64; 2],
    ) -> Option<Gathered<R>> {
        let zero = R::splat(0.0);
        let n = near::<R, K>(k, c, &pi.at, v, j, live)?;
        let sm = lanes_of::<R>(v.m, j) * n.pij * n.fw;
        let vol = lanes_of::<R>(v.vol, j);
        let mut terms = [
            sm * n.dx,
            sm * n.dz,
            vol * n.vr * n.fw,
            zero,
            zero,
            zero,
            zero,
            zero,
            zero,
        ];
        if DIFFUSE {
            terms[3] = vol * (n.rho - pi.at.rho - n.dz * c.kh) * n.fw;
        }
        if c.axisym {
            let w = vol * R::pick(n.inside, || k.w(n.rr), || zero);
            terms[4] = w;
            if DIFFUSE {
                terms[5] = w * n.vx * n.x / (n.x * n.x + c.r_min * c.r_min);
            }
        }
        if REACT {
            let fx = sm * pi.big_m * n.dx;
            let fz = sm * pi.big_m * n.dz;
            terms[6] = fx;
            terms[7] = fz;
            terms[8] = (n.x - centre[0]) * fz - (n.z - centre[1]) * fx;
        }
        Some(Gathered { terms, mu: n.mu })
    }

    /// Lane `l` alone.
    #[inline(always)]
    pub(super) fn lane(&self, l: usize) -> Gathered<f64> {
        Gathered {
            terms: self.terms.map(|v| v.lane(l)),
            mu: self.mu.lane(l),
        }
    }
}

impl Gathered<f64> {
    /// Into the particle's sums, in the order they were always added.
    #[inline(always)]
    pub(super) fn add_to<const DIFFUSE: bool, const REACT: bool>(&self, c: &Consts, acc: &mut Acc) {
        let t = &self.terms;
        acc.mu_max = acc.mu_max.max(self.mu);
        acc.ax -= t[0];
        acc.az -= t[1];
        acc.div += t[2];
        if DIFFUSE {
            acc.diff += t[3];
        }
        if c.axisym {
            acc.sw += t[4];
            if DIFFUSE {
                acc.hoop += t[5];
            }
        }
        if REACT {
            acc.fx += t[6];
            acc.fz += t[7];
            acc.tau += t[8];
        }
    }
}

/// The particle `i` of a band sweep, as the pair terms read it.
#[derive(Clone, Copy)]
pub(super) struct Own {
    pub(super) at: Particle,
    pub(super) m: f64,
    pub(super) vol: f64,
    /// The hoop term's v_r r / (r^2 + r_min^2) (axisymmetric runs).
    pub(super) u: f64,
}

/// The terms of the water-water pairs (i, j) for one j, or for several in the lanes of `R`:
/// what each end of each pair gets.
#[derive(Clone, Copy)]
pub(super) struct Pairs<R, const AXI: bool> {
    /// Into i's sums: m_j g dx, m_j g dz, vol_j vr fw, vol_j dd, and the hoop terms.
    s: [R; 6],
    /// Into j's sums: m_i g dx, m_i g dz, vol_i vr fw, vol_i dd, and the hoop terms.
    t: [R; 6],
    /// The pair's artificial-viscosity mu, negated (0 outside the support).
    mu: R,
}

impl<R: Real, const AXI: bool> Pairs<R, AXI> {
    /// The terms with the particles from `j` on (as many as `R` has lanes, of which the
    /// first `live` count); `None` where none of those is within the support. A lane outside
    /// the support has every term zero, which leaves every sum it is added to as it was (no
    /// sum is -0).
    #[inline(always)]
    pub(super) fn of<K: KernelFn>(
        k: &K,
        c: &Consts,
        me: &Own,
        v: &View,
        j: usize,
        live: usize,
        r_min2: f64,
    ) -> Option<Pairs<R, AXI>> {
        let at = |a: &[f64]| lanes_of::<R>(a, j);
        let zero = R::splat(0.0);
        let n = near::<R, K>(k, c, &me.at, v, j, live)?;
        let g = n.pij * n.fw;
        let (gx, gz) = (g * n.dx, g * n.dz);
        let (m, vol) = (at(v.m), at(v.vol));
        let vrf = n.vr * n.fw;
        let dd = (n.rho - me.at.rho - n.dz * c.kh) * n.fw;
        let (mut s, mut t) = (
            [m * gx, m * gz, vol * vrf, vol * dd, zero, zero],
            [gx * me.m, gz * me.m, vrf * me.vol, dd * me.vol, zero, zero],
        );
        if AXI {
            let w = R::pick(n.inside, || k.w(n.rr), || zero);
            let uj = n.vx * n.x / (n.x * n.x + r_min2);
            s[4] = vol * w;
            t[4] = w * me.vol;
            s[5] = vol * w * uj;
            t[5] = w * me.vol * me.u;
        }
        Some(Pairs { s, t, mu: n.mu })
    }

    /// Lane `l` alone.
    #[inline(always)]
    pub(super) fn lane(&self, l: usize) -> Pairs<f64, AXI> {
        Pairs {
            s: self.s.map(|v| v.lane(l)),
            t: self.t.map(|v| v.lane(l)),
            mu: self.mu.lane(l),
        }
    }
}

impl<const AXI: bool> Pairs<f64, AXI> {
    /// Into i's sums `s` and j's `t`, in the order the terms were always added.
    #[inline(always)]
    pub(super) fn add_to(&self, s: &mut PairSums, t: &mut PairSums, mu_max: &mut f64) {
        *mu_max = mu_max.max(self.mu);
        s.ax -= self.s[0];
        s.az -= self.s[1];
        t.ax += self.t[0];
        t.az += self.t[1];
        s.div += self.s[2];
        t.div += self.t[2];
        s.diff += self.s[3];
        t.diff -= self.t[3];
        if AXI {
            s.sw += self.s[4];
            t.sw += self.t[4];
            s.hoop += self.s[5];
            t.hoop += self.t[5];
        }
    }
}

/// The terms of `wall_sums` from the particles of `v` from `j` on (the first `live` lanes of
/// `R`): W, W p, W rho dx, W rho dz; `None` where none of them is within the support (a lane
/// outside it has every term zero).
#[inline(always)]
pub(super) fn wall_terms<K: KernelFn, R: Real>(
    k: &K,
    c: &Consts,
    x: f64,
    z: f64,
    v: &View,
    j: usize,
    live: usize,
) -> Option<[R; 4]> {
    let dx = R::splat(x) - lanes_of::<R>(v.x, j);
    let dz = R::splat(z) - lanes_of::<R>(v.z, j);
    let r2 = dx * dx + dz * dz;
    let inside = live_inside::<R>(r2, c.support2, live);
    if !R::any(inside) {
        return None;
    }
    let w0 = R::pick(inside, || k.w(r2.sqrt()), || R::splat(0.0));
    let w = lanes_of::<R>(v.vol, j) * w0;
    let rw = lanes_of::<R>(v.rho, j) * w;
    Some([w, w * lanes_of::<R>(v.p, j), rw * dx, rw * dz])
}

/// One neighbour's `wall_terms` into the sums, in the order they were always added.
#[inline(always)]
pub(super) fn add_wall_terms(s: &mut [f64; 5], t: &[f64; 4]) {
    s[0] += t[0];
    s[1] += t[1];
    s[2] += t[2];
    s[3] += t[3];
    s[4] += t[0];
}
