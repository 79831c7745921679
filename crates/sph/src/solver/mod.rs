//! The weakly-compressible SPH solver: particle state, the pair sweeps, the time step and the
//! rigid body's two-way coupling.
//!
//! Discretisation (2-D operators in the plane; in an axisymmetric scene in the meridian plane
//! with the cylindrical terms added):
//! - momentum: dv_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij + g, with
//!   Monaghan's artificial viscosity Pi_ij (Challa eq. 20-21, constant c0);
//! - continuity: drho_i/dt = rho_i sum_j V_j (v_i - v_j) . grad_i W_ij + delta-SPH diffusion
//!   (Molteni & Colagrossi 2009) with the hydrostatic density difference removed (Fourtakas et
//!   al. 2019), and, axisymmetric, the hoop term -rho_i <v_r/r>_i;
//! - equation of state (Tait or Challa eq. 6) with an artificial sound speed c0, and a floor
//!   on the pressure (`SphParams::min_pressure_pa`, zero by default: no tension).
//!
//! Boundaries (walls and body) are fixed layers of dummy particles whose pressure is
//! extrapolated from the fluid each step (Adami, Hu & Adams 2012):
//! p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf.
//! Chosen over dynamic boundary particles (Crespo et al. 2007), whose own continuity equation
//! makes them push the water away only once it is compressed against them: the gap of about
//! 1.5 h that opens under a body fattens it by about two particle spacings, at the default 20
//! particles across the wetted half-width a 10 % wider footprint and 20 % more added mass in
//! 2-D. Chosen over mirrored ghosts because mirroring needs a tangent plane, which the keel of
//! a wedge, the nose of a cone or the corners of a tank do not have; the extrapolation needs
//! only neighbours. Its cost is one extra sweep over the boundary particles. A wall pushes but
//! never pulls: its pressure is clamped at zero, and so is the water's own share of the pair
//! term with a wall (otherwise water climbs the walls where the kernel is truncated, and a
//! particle under suction is drawn into the wall).
//!
//! Axisymmetry: a particle is a ring of conserved mass 2 pi mu_i (mu_i the mass per radian);
//! its mass in the meridian plane is m_i = mu_i / r_i, so its area m_i / rho_i follows the
//! planar divergence when rho obeys the cylindrical continuity equation. Particles within a
//! support of the axis are mirrored to r < 0 as neighbour-only ghosts, and the tank floor and
//! the body extend to r < 0 the same way. The hoop term v_r/r is a kernel average over the
//! water, normalised by the kernel sum over water *and* walls: next to a wall the planar
//! divergence only sees the water's side of the kernel, and a hoop term taken in full there
//! is an unbalanced expansion that the water can only answer by flowing into the wall (it
//! did, through the flank of a sphere); taken per particle instead of averaged, the first
//! column off the axis goes unstable in an odd-even mode within 0.3 s of hydrostatics.
//!
//! Time integration: kick-drift-kick velocity Verlet with one force evaluation per step; the
//! density is predicted with the old rate and corrected with the trapezoidal mean of old and
//! new. Time step (Challa eq. 22 with the viscous and force conditions of Monaghan 1992):
//! dt = C_CFL min(h / (c0 + |v|max + 0.6 (alpha c0 + beta mu_max)), sqrt(h / |a|max)).
//!
//! Performance and determinism: struct-of-arrays particle state, re-sorted into cell order by
//! a counting sort every step. Water-water pairs are evaluated once and added to both ends,
//! over bands of grid rows (even bands in parallel, then odd bands; a band's partners are at
//! most REACH rows above it, so bands of one parity never share a particle); the boundary
//! terms are gathered per particle over fixed chunks of 256 particles, and the per-chunk sums
//! (the force on the body) are reduced in chunk order. The bands and chunks depend on the grid
//! and the particle count, never on the thread count, so a run is bit-identical on any number
//! of threads. The pair terms (`terms`) are computed four neighbours at a time in SIMD lanes
//! and added in the one-at-a-time order, so the lanes change no bit either. Every buffer is
//! allocated once, at set-up.

mod rates;
mod setup;
mod state;
mod step;
mod sweep;
mod terms;

pub use state::{BodyState, SurfacePoint};

use crate::eos::EosEval;
use crate::grid::{CellList, Grid, REACH};
use crate::kernel::{CubicSpline, Kernel, KernelFn, Wendland};
use state::{Arrays, BoundarySet, FluidSet, Rigid};
use sweep::{Consts, Partial};

/// Particles per parallel task. Fixed (not derived from the thread count) so that the order of
/// every reduction, and hence every result, is the same on any number of threads.
const CHUNK: usize = 256;

/// Rows of cells per band of the symmetric water-water sweep (at least REACH, so that bands of
/// one parity never write to the same particles).
const BAND_ROWS: usize = 2 * REACH;

/// A running weakly-compressible SPH simulation of a [`Scene`](crate::scene::Scene).
#[derive(Clone, Debug)]
pub struct Simulation {
    axisym: bool,
    dx: f64,
    h: f64,
    kernel: Kernel,
    eos: EosEval,
    consts: Consts,
    cfl: f64,
    min_dt_ratio: f64,
    min_pressure: f64,
    grid: Grid,
    x_lo: f64,
    x_hi: f64,
    z_lo: f64,
    fluid: FluidSet,
    fluid_cells: CellList,
    ghosts: Arrays,
    ghost_cells: CellList,
    walls: BoundarySet,
    body_set: BoundarySet,
    body: Option<Rigid>,
    t: f64,
    dt0: Option<f64>,
    last_dt: f64,
    steps: u64,
    v_max: f64,
    a_max: f64,
    mu_max: f64,
    perm: Vec<u32>,
    scratch: Vec<f64>,
    scratch_u: Vec<u32>,
    partials: Vec<Partial>,
    /// Row ranges of the bands of the symmetric sweep, even-numbered and odd-numbered.
    bands: [Vec<(usize, usize)>; 2],
}

impl Simulation {
    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The last step, s (0 before the first).
    pub fn last_dt(&self) -> f64 {
        self.last_dt
    }

    /// Particle spacing dx, m.
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// Smoothing length h, m.
    pub fn smoothing_length(&self) -> f64 {
        self.h
    }

    /// The artificial sound speed c0 in use, m/s.
    pub fn sound_speed(&self) -> f64 {
        self.eos.c0()
    }

    /// Number of water particles.
    pub fn fluid_count(&self) -> usize {
        self.fluid.a.len()
    }

    /// Number of wall and body particles.
    pub fn boundary_count(&self) -> usize {
        self.walls.a.len() + self.body_set.a.len()
    }

    /// Water particle positions (x, z), m. The order changes every step (cell order).
    pub fn fluid_positions(&self) -> (&[f64], &[f64]) {
        (&self.fluid.a.x, &self.fluid.a.z)
    }

    /// Water particle velocities (vx, vz), m/s, in the order of [`Simulation::fluid_positions`].
    pub fn fluid_velocities(&self) -> (&[f64], &[f64]) {
        (&self.fluid.a.vx, &self.fluid.a.vz)
    }

    /// Water particle pressures of the last force evaluation, Pa.
    pub fn fluid_pressures(&self) -> &[f64] {
        &self.fluid.a.p
    }

    /// The body's state after the last step.
    pub fn body_state(&self) -> Option<BodyState> {
        self.body.map(|b| b.state)
    }

    /// The outermost layer of the body's particles.
    pub fn body_surface(&self) -> impl Iterator<Item = SurfacePoint> + '_ {
        let b = &self.body_set;
        (0..b.a.len())
            .filter(|&i| b.layer[i] == 0)
            .map(|i| SurfacePoint {
                x: b.a.x[i],
                z: b.a.z[i],
                pressure: b.a.p[i],
                wetness: b.wet[i],
            })
    }

    /// Pressure of the water at (x, z) by Shepard interpolation, sum p V W / sum V W, Pa;
    /// `None` where no water is within a support.
    pub fn pressure_at(&self, x: f64, z: f64) -> Option<f64> {
        match self.kernel {
            Kernel::WendlandC2 => self.probe(Wendland::new(self.h), x, z),
            Kernel::CubicSpline => self.probe(CubicSpline::new(self.h), x, z),
        }
    }

    fn probe<K: KernelFn>(&self, k: K, x: f64, z: f64) -> Option<f64> {
        let v = self.fluid.a.view(&self.fluid_cells);
        let (mut sw, mut swp) = (0.0, 0.0);
        for set in [v, self.ghosts.view(&self.ghost_cells)] {
            for r in set.cells.ranges(&self.grid.stencil(x, z)) {
                for j in r {
                    let d2 = (x - set.x[j]).powi(2) + (z - set.z[j]).powi(2);
                    if d2 < self.consts.support2 {
                        let w = set.vol[j] * k.w(d2.sqrt());
                        sw += w;
                        swp += w * set.p[j];
                    }
                }
            }
        }
        (sw > 0.0).then(|| swp / sw)
    }
}
