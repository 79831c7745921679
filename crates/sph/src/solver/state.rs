//! The particle state as structures of arrays: the water, the boundary sets (walls, body),
//! the rigid body, and the slices the pair sweeps read.

use super::sweep::PairSums;
use crate::grid::{CellList, Grid, permute};
use crate::scene::Motion;

/// The fields every neighbour set exposes to the pair sweeps.
#[derive(Clone, Debug, Default)]
pub(super) struct Arrays {
    pub(super) x: Vec<f64>,
    pub(super) z: Vec<f64>,
    pub(super) vx: Vec<f64>,
    pub(super) vz: Vec<f64>,
    pub(super) rho: Vec<f64>,
    pub(super) p: Vec<f64>,
    /// p / rho^2.
    pub(super) pr: Vec<f64>,
    /// Mass in the plane of the sweep (per unit length, or per radian over r), kg/m.
    pub(super) m: Vec<f64>,
    /// Area in the plane of the sweep, m^2.
    pub(super) vol: Vec<f64>,
}

impl Arrays {
    pub(super) fn len(&self) -> usize {
        self.x.len()
    }

    /// Every per-particle array, so that clearing and reordering cannot miss one.
    fn columns(&mut self) -> [&mut Vec<f64>; 9] {
        [
            &mut self.x,
            &mut self.z,
            &mut self.vx,
            &mut self.vz,
            &mut self.rho,
            &mut self.p,
            &mut self.pr,
            &mut self.m,
            &mut self.vol,
        ]
    }

    pub(super) fn clear(&mut self) {
        for v in self.columns() {
            v.clear();
        }
    }

    pub(super) fn permute(&mut self, perm: &[u32], scratch: &mut Vec<f64>) {
        for v in self.columns() {
            permute(v, perm, scratch);
        }
    }

    pub(super) fn view<'a>(&'a self, cells: &'a CellList) -> View<'a> {
        View {
            x: &self.x,
            z: &self.z,
            vx: &self.vx,
            vz: &self.vz,
            rho: &self.rho,
            p: &self.p,
            pr: &self.pr,
            m: &self.m,
            vol: &self.vol,
            cells,
        }
    }
}

/// One neighbour set's columns, borrowed for a sweep, with the cell list they are sorted by.
#[derive(Clone, Copy)]
pub(super) struct View<'a> {
    pub(super) x: &'a [f64],
    pub(super) z: &'a [f64],
    pub(super) vx: &'a [f64],
    pub(super) vz: &'a [f64],
    pub(super) rho: &'a [f64],
    pub(super) p: &'a [f64],
    pub(super) pr: &'a [f64],
    pub(super) m: &'a [f64],
    pub(super) vol: &'a [f64],
    pub(super) cells: &'a CellList,
}

/// The water particles.
#[derive(Clone, Debug, Default)]
pub(super) struct FluidSet {
    pub(super) a: Arrays,
    pub(super) pair: Vec<PairSums>,
    /// Conserved mass: per unit length (planar) or per radian (axisymmetric), kg/m or kg.
    pub(super) mass: Vec<f64>,
    pub(super) drho: Vec<f64>,
    pub(super) drho_new: Vec<f64>,
    pub(super) ax: Vec<f64>,
    pub(super) az: Vec<f64>,
}

/// Wall or body particles.
#[derive(Clone, Debug, Default)]
pub(super) struct BoundarySet {
    pub(super) a: Arrays,
    /// Acceleration of the particle (for the extrapolated pressure), m/s^2.
    pub(super) ax: Vec<f64>,
    pub(super) az: Vec<f64>,
    /// Shepard volume sum of fluid around the particle, sum_f V_f W: 0 dry, ~0.5 wet.
    pub(super) wet: Vec<f64>,
    /// Body-frame position (body particles), m.
    pub(super) lx: Vec<f64>,
    pub(super) lz: Vec<f64>,
    pub(super) layer: Vec<u32>,
    pub(super) cells: CellList,
}

impl BoundarySet {
    pub(super) fn push(&mut self, x: f64, z: f64, layer: u32, area: f64) {
        let a = &mut self.a;
        a.x.push(x);
        a.z.push(z);
        a.vx.push(0.0);
        a.vz.push(0.0);
        a.rho.push(0.0);
        a.p.push(0.0);
        a.pr.push(0.0);
        a.m.push(0.0);
        a.vol.push(area);
        self.ax.push(0.0);
        self.az.push(0.0);
        self.wet.push(0.0);
        self.lx.push(x);
        self.lz.push(z);
        self.layer.push(layer);
    }

    pub(super) fn sort(
        &mut self,
        grid: &Grid,
        perm: &mut Vec<u32>,
        scratch: &mut Vec<f64>,
        scratch_u: &mut Vec<u32>,
    ) {
        self.cells.sort(grid, &self.a.x, &self.a.z, perm);
        self.a.permute(perm, scratch);
        for v in [
            &mut self.ax,
            &mut self.az,
            &mut self.wet,
            &mut self.lx,
            &mut self.lz,
        ] {
            permute(v, perm, scratch);
        }
        permute(&mut self.layer, perm, scratch_u);
    }
}

/// The rigid body's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Centre of mass, m.
    pub position: [f64; 2],
    /// Velocity of the centre of mass, m/s.
    pub velocity: [f64; 2],
    /// Acceleration of the centre of mass (water and gravity), m/s^2.
    pub acceleration: [f64; 2],
    /// Rotation from the initial attitude, rad, counter-clockwise.
    pub angle: f64,
    /// Angular velocity, rad/s.
    pub angular_velocity: f64,
    /// Force of the water on the body, N (per unit length in a planar scene, N/m).
    pub force: [f64; 2],
    /// Moment of the water about the centre of mass, N m (per unit length, planar).
    pub torque: f64,
}

/// The rigid body: how it moves, its public state, and the angular acceleration the
/// half-kicks need.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rigid {
    pub(super) motion: Motion,
    pub(super) state: BodyState,
    pub(super) angular_acceleration: f64,
}

/// One point of the body's outermost particle layer, as the last force evaluation saw it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Position, m.
    pub x: f64,
    /// Height, m.
    pub z: f64,
    /// Water pressure at the wall, Pa.
    pub pressure: f64,
    /// Shepard volume sum of water around the point (0 dry; about 0.5 under water, half the
    /// support being inside the body).
    pub wetness: f64,
}
