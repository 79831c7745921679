//! The pair sweeps: the water-water pairs over bands of rows, each pair once, the boundary
//! terms gathered per particle, and the extrapolated pressure of the wall and body particles.

use super::CHUNK;
use super::state::{BoundarySet, View};
use super::terms::{Gathered, Own, Pairs, add_wall_terms, wall_terms};
use crate::eos::EosEval;
use crate::grid::{Grid, REACH, Stencil};
use crate::kernel::KernelFn;
use rayon::prelude::*;
use splash_models::ode::{F64x4, Real};
use std::ops::Range;

/// Water-water pair sums of one particle, accumulated from both ends of each pair.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PairSums {
    pub(super) ax: f64,
    pub(super) az: f64,
    pub(super) div: f64,
    pub(super) diff: f64,
    pub(super) sw: f64,
    pub(super) hoop: f64,
}

/// The constants of the pair terms, derived once at set-up.
#[derive(Clone, Copy, Debug)]
pub(super) struct Consts {
    pub(super) h: f64,
    pub(super) support2: f64,
    pub(super) eta2: f64,
    pub(super) alpha_c0: f64,
    pub(super) beta: f64,
    /// 2 delta h c0.
    pub(super) diffusion: f64,
    /// rho0 g / c0^2: the hydrostatic density gradient per metre of height.
    pub(super) kh: f64,
    pub(super) g: f64,
    pub(super) axisym: bool,
    /// dx/20: keeps 1/r (plane mass mu/r, hoop term v_r r/(r^2 + r_min^2)) finite for a
    /// particle on the axis without touching any other.
    pub(super) r_min: f64,
}

/// The sums of one water particle over a gather: its rates, its share of the load on the
/// body, and its largest artificial-viscosity mu (for the time step).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Acc {
    pub(super) ax: f64,
    pub(super) az: f64,
    pub(super) div: f64,
    pub(super) diff: f64,
    pub(super) fx: f64,
    pub(super) fz: f64,
    pub(super) tau: f64,
    pub(super) mu_max: f64,
    pub(super) sw: f64,
    pub(super) hoop: f64,
}

/// One chunk's share of the load on the body and of the largest mu, kept per chunk so that
/// they are reduced in chunk order.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Partial {
    pub(super) fx: f64,
    pub(super) fz: f64,
    pub(super) tau: f64,
    pub(super) mu_max: f64,
}

/// Where a particle is, how it moves, and its density and pressure: what every pair term
/// reads of the particle `i` it is summed for.
#[derive(Clone, Copy)]
pub(super) struct Particle {
    pub(super) x: f64,
    pub(super) z: f64,
    pub(super) vx: f64,
    pub(super) vz: f64,
    pub(super) rho: f64,
    pub(super) pr: f64,
}

/// The particle `i` of a sweep.
#[derive(Clone, Copy)]
pub(super) struct Probe {
    pub(super) at: Particle,
    /// Mass the body's reaction is weighted with: m_i (planar) or 2 pi mu_i (ring).
    pub(super) big_m: f64,
}

/// Sum the pair terms of particle `pi` over the neighbours of one set (axis ghosts, walls,
/// body; the water-water pairs go through [`band_sweep`]).
///
/// Each range is re-sliced from every array first, so the inner loop indexes slices of one
/// known length and carries no bounds checks.
#[inline(always)]
fn sweep<K: KernelFn, const DIFFUSE: bool, const REACT: bool>(
    k: &K,
    c: &Consts,
    pi: &Probe,
    v: &View,
    ranges: [Range<usize>; 2 * REACH + 1],
    centre: [f64; 2],
    acc: &mut Acc,
) {
    for r in ranges {
        let (start, n) = (r.start, r.len());
        // Four neighbours at a time in lanes, as `band_sweep` takes its pairs (the same bits).
        for (q, live, wide) in groups(start, n, v.x.len()) {
            if !wide {
                let g = Gathered::<f64>::of::<K, DIFFUSE, REACT>(k, c, pi, v, start + q, 1, centre);
                if let Some(g) = g {
                    g.add_to::<DIFFUSE, REACT>(c, acc);
                }
                continue;
            }
            let g =
                Gathered::<F64x4>::of::<K, DIFFUSE, REACT>(k, c, pi, v, start + q, live, centre);
            if let Some(g) = g {
                for l in 0..live {
                    g.lane(l).add_to::<DIFFUSE, REACT>(c, acc);
                }
            }
        }
    }
}

/// The particles `start..start + n` of arrays `len` long in groups: `(q, live, wide)`, q the
/// group's offset from `start`; four at a time in lanes (`wide`, a last group of `live` fewer
/// with its other lanes shut), one at a time only where four would read past the arrays' end.
#[inline(always)]
fn groups(start: usize, n: usize, len: usize) -> impl Iterator<Item = (usize, usize, bool)> {
    let mut q = 0;
    std::iter::from_fn(move || {
        (q < n).then(|| {
            let wide = start + q + 4 <= len;
            let live = if wide { (n - q).min(4) } else { 1 };
            let group = (q, live, wide);
            q += live;
            group
        })
    })
}

/// The neighbour sets a water particle gathers its boundary terms from, once the water-water
/// sweep has given it its pair sums.
#[derive(Clone, Copy)]
pub(super) struct Boundaries<'a> {
    /// Mirror images of the water near the axis (none in a planar scene).
    pub(super) ghosts: View<'a>,
    pub(super) walls: View<'a>,
    pub(super) body: View<'a>,
    /// The body's centre of mass, which its torque is taken about, m.
    pub(super) centre: [f64; 2],
    /// Kernel support 2h: only water this close to the axis has ghost neighbours, m.
    pub(super) support: f64,
}

/// Add the terms of one water particle with the axis ghosts, the walls and the body to the
/// water-water sums already in `acc`.
#[inline]
pub(super) fn boundary_terms<K: KernelFn>(
    k: &K,
    c: &Consts,
    grid: &Grid,
    b: &Boundaries,
    pi: &Probe,
    acc: &mut Acc,
) {
    let st = grid.stencil(pi.at.x, pi.at.z);
    if c.axisym && pi.at.x < b.support {
        sweep::<K, true, false>(
            k,
            c,
            pi,
            &b.ghosts,
            b.ghosts.cells.ranges(&st),
            b.centre,
            acc,
        );
    }
    // A wall pushes but never pulls: with the fluid's own tension in the pair term a particle
    // under suction (behind a decelerating body, near the axis) is drawn into the wall and
    // through it.
    let pw = Probe {
        at: Particle {
            pr: pi.at.pr.max(0.0),
            ..pi.at
        },
        ..*pi
    };
    sweep::<K, false, false>(
        k,
        c,
        &pw,
        &b.walls,
        b.walls.cells.ranges(&st),
        b.centre,
        acc,
    );
    sweep::<K, false, true>(k, c, &pw, &b.body, b.body.cells.ranges(&st), b.centre, acc);
}

/// The water-water pair terms of the particles of one band of rows, each pair once, added to
/// both ends (Newton's third law: half the pair arithmetic of a gather). `acc` holds the
/// particles from index `offset` on, as far as the band's partners reach (REACH rows above it).
/// Returns the largest artificial-viscosity mu of the band.
fn band_sweep<K: KernelFn, const AXI: bool>(
    k: &K,
    c: &Consts,
    grid: &Grid,
    v: &View,
    rows: (usize, usize),
    acc: &mut [PairSums],
    offset: usize,
) -> f64 {
    let cells = v.cells;
    let (lo, hi) = (cells.row_start(grid, rows.0), cells.row_start(grid, rows.1));
    let r_min2 = c.r_min * c.r_min;
    let mut mu_max = 0.0f64;
    for i in lo..hi {
        let (xi, zi, vxi, vzi) = (v.x[i], v.z[i], v.vx[i], v.vz[i]);
        let (rhoi, pri, mi, voli) = (v.rho[i], v.pr[i], v.m[i], v.vol[i]);
        let ui = if AXI {
            vxi * xi / (xi * xi + r_min2)
        } else {
            0.0
        };
        let mut s = PairSums::default();
        if AXI {
            // The kernel average of the hoop term includes the particle itself (its weight is
            // the largest); the gradient terms of the pair with itself vanish.
            let w0 = voli * k.w(0.0);
            s.sw = w0;
            s.hoop = w0 * ui;
        }
        let me = Own {
            at: Particle {
                x: xi,
                z: zi,
                vx: vxi,
                vz: vzi,
                rho: rhoi,
                pr: pri,
            },
            m: mi,
            vol: voli,
            u: ui,
        };
        for r in cells.forward(grid, i, xi, zi) {
            let (start, n) = (r.start, r.len());
            let out = &mut acc[start - offset..start - offset + n];
            // Four pairs at a time in lanes (a last group of fewer with its other lanes shut,
            // one by one only at the end of the arrays): the same operations per pair and the
            // same order of accumulation as one by one, so the same bits.
            for (q, live, wide) in groups(start, n, v.x.len()) {
                if !wide {
                    if let Some(pair) = Pairs::<f64, AXI>::of(k, c, &me, v, start + q, 1, r_min2) {
                        pair.add_to(&mut s, &mut out[q], &mut mu_max);
                    }
                    continue;
                }
                let lanes = Pairs::<F64x4, AXI>::of(k, c, &me, v, start + q, live, r_min2);
                if let Some(lanes) = lanes {
                    for l in 0..live {
                        lanes.lane(l).add_to(&mut s, &mut out[q + l], &mut mu_max);
                    }
                }
            }
        }
        let t = &mut acc[i - offset];
        t.ax += s.ax;
        t.az += s.az;
        t.div += s.div;
        t.diff += s.diff;
        t.sw += s.sw;
        t.hoop += s.hoop;
    }
    mu_max
}

/// `band_sweep` over bands of one parity in parallel: the bands are split in halves, and the
/// accumulator slice with them at the first particle of the right half's first band, which no
/// band on the left reaches (same-parity bands are a whole band apart, at least REACH rows).
pub(super) fn bands_par<K: KernelFn, const AXI: bool>(
    k: &K,
    c: &Consts,
    grid: &Grid,
    v: &View,
    bands: &[(usize, usize)],
    acc: &mut [PairSums],
    offset: usize,
) -> f64 {
    match bands.len() {
        0 => 0.0,
        1 => band_sweep::<K, AXI>(k, c, grid, v, bands[0], acc, offset),
        n => {
            let mid = n / 2;
            let split = v.cells.row_start(grid, bands[mid].0) - offset;
            let (left, right) = acc.split_at_mut(split);
            let (a, b) = rayon::join(
                || bands_par::<K, AXI>(k, c, grid, v, &bands[..mid], left, offset),
                || bands_par::<K, AXI>(k, c, grid, v, &bands[mid..], right, offset + split),
            );
            a.max(b)
        }
    }
}

/// Extrapolated wall pressure sums of one boundary particle over one fluid set:
/// (sum W, sum W p, sum W rho dx, sum W rho dz, sum V W).
#[inline(always)]
fn wall_sums<K: KernelFn>(
    k: &K,
    c: &Consts,
    x: f64,
    z: f64,
    v: &View,
    st: &Stencil,
    s: &mut [f64; 5],
) {
    for r in v.cells.ranges(st) {
        // Four neighbours at a time in lanes, as `band_sweep` takes its pairs (the same bits).
        let (start, n) = (r.start, r.len());
        for (q, live, wide) in groups(start, n, v.x.len()) {
            if !wide {
                if let Some(t) = wall_terms::<K, f64>(k, c, x, z, v, start + q, 1) {
                    add_wall_terms(s, &t);
                }
                continue;
            }
            if let Some(t) = wall_terms::<K, F64x4>(k, c, x, z, v, start + q, live) {
                for l in 0..live {
                    add_wall_terms(s, &t.map(|v| v.lane(l)));
                }
            }
        }
    }
}

/// Extrapolate the pressure of every particle of a boundary set from the water around it.
pub(super) fn wall_pass<K: KernelFn>(
    k: &K,
    c: &Consts,
    eos: &EosEval,
    grid: &Grid,
    set: &mut BoundarySet,
    fv: View,
    gv: View,
) {
    let n = set.a.len();
    if n == 0 {
        return;
    }
    let a = &mut set.a;
    let (x, z, wall_ax, wall_az) = (&a.x, &a.z, &set.ax, &set.az);
    let dx2 = a.vol[0];
    a.p.par_chunks_mut(CHUNK)
        .zip(a.rho.par_chunks_mut(CHUNK))
        .zip(a.pr.par_chunks_mut(CHUNK))
        .zip(a.m.par_chunks_mut(CHUNK))
        .zip(set.wet.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(ci, ((((p, rho), pr), m), wet))| {
            let base = ci * CHUNK;
            for o in 0..p.len() {
                let i = base + o;
                let mut s = [0.0; 5];
                let st = grid.stencil(x[i], z[i]);
                wall_sums(k, c, x[i], z[i], &fv, &st, &mut s);
                if c.axisym && x[i] < c.support2.sqrt() {
                    wall_sums(k, c, x[i], z[i], &gv, &st, &mut s);
                }
                let pw = if s[0] > 0.0 {
                    ((s[1] - wall_ax[i] * s[2] + (-c.g - wall_az[i]) * s[3]) / s[0]).max(0.0)
                } else {
                    0.0
                };
                let r = eos.density(pw);
                p[o] = pw;
                rho[o] = r;
                pr[o] = pw / (r * r);
                m[o] = r * dx2;
                wet[o] = s[4];
            }
        });
}
