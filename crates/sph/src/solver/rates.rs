//! One force evaluation: every set into cell order, the boundary pressures extrapolated, then
//! the water-water pairs and each particle's boundary terms, reduced to the load on the body.

use super::sweep::{
    Acc, Boundaries, PairSums, Partial, Particle, Probe, bands_par, boundary_terms, wall_pass,
};
use super::{CHUNK, Simulation};
use crate::grid::permute;
use crate::kernel::{CubicSpline, Kernel, KernelFn, Wendland};
use rayon::prelude::*;
use std::f64::consts::PI;

impl Simulation {
    /// Sort, extrapolate the wall pressures, and evaluate accelerations and density rates at
    /// the current positions.
    pub(super) fn rates(&mut self) {
        match self.kernel {
            Kernel::WendlandC2 => self.rates_with(Wendland::new(self.h)),
            Kernel::CubicSpline => self.rates_with(CubicSpline::new(self.h)),
        }
    }

    /// [`Simulation::rates`] with one kernel, monomorphised so that the kernel is chosen once
    /// per evaluation, not once per pair.
    fn rates_with<K: KernelFn>(&mut self, k: K) {
        self.sort_fluid();
        self.equation_of_state();
        self.mirror_ghosts();
        self.sort_body();
        self.extrapolate_boundaries(&k);
        let mu_pairs = self.water_pairs(&k);
        self.gather_boundaries(&k);
        self.reduce_partials(mu_pairs);
    }

    /// Fluid into cell order, so that the particles of each cell are one contiguous range.
    fn sort_fluid(&mut self) {
        let grid = &self.grid;
        let (perm, scratch) = (&mut self.perm, &mut self.scratch);
        let f = &mut self.fluid;
        self.fluid_cells.sort(grid, &f.a.x, &f.a.z, perm);
        for v in [
            &mut f.a.x,
            &mut f.a.z,
            &mut f.a.vx,
            &mut f.a.vz,
            &mut f.a.rho,
            &mut f.mass,
            &mut f.drho,
        ] {
            permute(v, perm, scratch);
        }
    }

    /// The water's pressure and plane mass, which every sweep reads, from its density.
    fn equation_of_state(&mut self) {
        let c = self.consts;
        let f = &mut self.fluid;
        let eos = self.eos;
        let p_floor = self.min_pressure;
        for i in 0..f.a.x.len() {
            let rho = f.a.rho[i];
            let p = eos.pressure(rho).max(p_floor);
            let m = if c.axisym {
                f.mass[i] / f.a.x[i].max(c.r_min)
            } else {
                f.mass[i]
            };
            f.a.p[i] = p;
            f.a.pr[i] = p / (rho * rho);
            f.a.m[i] = m;
            f.a.vol[i] = m / rho;
        }
    }

    /// Mirror the water within a support of the axis across it, as neighbour-only ghosts, in
    /// cell order.
    fn mirror_ghosts(&mut self) {
        let c = self.consts;
        let grid = &self.grid;
        let (perm, scratch) = (&mut self.perm, &mut self.scratch);
        let f = &self.fluid;
        let support = c.support2.sqrt();
        self.ghosts.clear();
        if c.axisym {
            let (a, g) = (&f.a, &mut self.ghosts);
            for i in 0..a.x.len() {
                if a.x[i] < support {
                    g.x.push(-a.x[i]);
                    g.z.push(a.z[i]);
                    g.vx.push(-a.vx[i]);
                    g.vz.push(a.vz[i]);
                    g.rho.push(a.rho[i]);
                    g.p.push(a.p[i]);
                    g.pr.push(a.pr[i]);
                    g.m.push(a.m[i]);
                    g.vol.push(a.vol[i]);
                }
            }
        }
        if self.ghosts.len() > 0 {
            self.ghost_cells
                .sort(grid, &self.ghosts.x, &self.ghosts.z, perm);
            self.ghosts.permute(perm, scratch);
        } else {
            self.ghost_cells.clear(grid);
        }
    }

    /// The body's particles, moved by the last step, into cell order.
    fn sort_body(&mut self) {
        let grid = &self.grid;
        let (perm, scratch, scratch_u) = (&mut self.perm, &mut self.scratch, &mut self.scratch_u);
        if self.body_set.a.len() > 0 {
            self.body_set.sort(grid, perm, scratch, scratch_u);
        } else {
            self.body_set.cells.clear(grid);
        }
    }

    /// The pressure of the wall and body particles, extrapolated from the water around them.
    fn extrapolate_boundaries<K: KernelFn>(&mut self, k: &K) {
        let c = self.consts;
        let eos = self.eos;
        let grid = &self.grid;
        let fv = self.fluid.a.view(&self.fluid_cells);
        let gv = self.ghosts.view(&self.ghost_cells);
        wall_pass(k, &c, &eos, grid, &mut self.walls, fv, gv);
        wall_pass(k, &c, &eos, grid, &mut self.body_set, fv, gv);
    }

    /// Water-water pairs, each once: even bands, then odd bands. The split into bands is a
    /// property of the grid, not of the thread count, so neither is the order of any sum.
    /// Returns the largest artificial-viscosity mu of the pairs.
    fn water_pairs<K: KernelFn>(&mut self, k: &K) -> f64 {
        let c = self.consts;
        let grid = &self.grid;
        let f = &mut self.fluid;
        f.pair.iter_mut().for_each(|p| *p = PairSums::default());
        let fv = f.a.view(&self.fluid_cells);
        let mut mu_pairs = 0.0f64;
        for bands in &self.bands {
            mu_pairs = mu_pairs.max(if c.axisym {
                bands_par::<K, true>(k, &c, grid, &fv, bands, &mut f.pair, 0)
            } else {
                bands_par::<K, false>(k, &c, grid, &fv, bands, &mut f.pair, 0)
            });
        }
        mu_pairs
    }

    /// Each water particle gathers from the axis ghosts, the walls and the body, which
    /// completes its rates; its share of the load on the body goes into its chunk's partial.
    fn gather_boundaries<K: KernelFn>(&mut self, k: &K) {
        let c = self.consts;
        let grid = &self.grid;
        let b = Boundaries {
            ghosts: self.ghosts.view(&self.ghost_cells),
            walls: self.walls.a.view(&self.walls.cells),
            body: self.body_set.a.view(&self.body_set.cells),
            centre: self.body.map_or([0.0, 0.0], |b| b.state.position),
            support: c.support2.sqrt(),
        };
        let f = &mut self.fluid;
        let (a, mass, pair) = (&f.a, &f.mass, &f.pair);
        f.ax.par_chunks_mut(CHUNK)
            .zip(f.az.par_chunks_mut(CHUNK))
            .zip(f.drho_new.par_chunks_mut(CHUNK))
            .zip(self.partials.par_iter_mut())
            .enumerate()
            .for_each(|(ci, (((ax, az), dr), part))| {
                let base = ci * CHUNK;
                let mut p = Partial::default();
                for o in 0..ax.len() {
                    let i = base + o;
                    let pi = Probe {
                        at: Particle {
                            x: a.x[i],
                            z: a.z[i],
                            vx: a.vx[i],
                            vz: a.vz[i],
                            rho: a.rho[i],
                            pr: a.pr[i],
                        },
                        big_m: if c.axisym {
                            2.0 * PI * mass[i]
                        } else {
                            mass[i]
                        },
                    };
                    let ps = pair[i];
                    let mut acc = Acc {
                        ax: ps.ax,
                        az: ps.az,
                        div: ps.div,
                        diff: ps.diff,
                        sw: ps.sw,
                        hoop: ps.hoop,
                        ..Acc::default()
                    };
                    boundary_terms(k, &c, grid, &b, &pi, &mut acc);
                    ax[o] = acc.ax;
                    az[o] = acc.az - c.g;
                    let mut d = pi.at.rho * acc.div - c.diffusion * acc.diff;
                    if c.axisym && acc.sw > 0.0 {
                        d -= pi.at.rho * acc.hoop / acc.sw;
                    }
                    dr[o] = d;
                    p.fx += acc.fx;
                    p.fz += acc.fz;
                    p.tau += acc.tau;
                    p.mu_max = p.mu_max.max(acc.mu_max);
                }
                *part = p;
            });
    }

    /// The load on the body and the largest mu, from the chunks' partial sums. Reduced in
    /// chunk order: the same sum on any number of threads.
    fn reduce_partials(&mut self, mu_pairs: f64) {
        let c = self.consts;
        let (mut fx, mut fz, mut tau, mut mu) = (0.0, 0.0, 0.0, mu_pairs);
        for p in &self.partials {
            fx += p.fx;
            fz += p.fz;
            tau += p.tau;
            mu = mu.max(p.mu_max);
        }
        self.mu_max = mu;
        if let Some(b) = &mut self.body {
            b.state.force = if c.axisym { [0.0, fz] } else { [fx, fz] };
            b.state.torque = if c.axisym { 0.0 } else { tau };
        }
    }
}
