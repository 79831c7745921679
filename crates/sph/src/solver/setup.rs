//! Setting up a simulation from a [`Scene`]: the scene checked, the water, wall and body
//! particles laid on the dx lattice, every buffer allocated, and the first rates evaluated.

use super::state::{Arrays, BodyState, BoundarySet, FluidSet, Rigid};
use super::sweep::{Consts, PairSums, Partial};
use super::{BAND_ROWS, CHUNK, Simulation};
use crate::eos::EosEval;
use crate::error::SphError;
use crate::geometry::LayerPoint;
use crate::grid::{CellList, Grid};
use crate::params::SphParams;
use crate::scene::{BodySpec, Geometry, Motion, Scene, Tank};

fn invalid(msg: impl Into<String>) -> SphError {
    SphError::Invalid(msg.into())
}

/// The lengths every layout step derives from the particle spacing.
#[derive(Clone, Copy, Debug)]
struct Spacing {
    /// Particle spacing, m.
    dx: f64,
    /// Smoothing length, m.
    h: f64,
    /// Kernel support 2h, m.
    support: f64,
    /// Boundary layers, enough to fill a support behind every wall.
    n_layers: usize,
    /// Their thickness, n_layers dx, m.
    margin: f64,
    /// Axisymmetric scene: no left wall, the body may extend to r < 0.
    axisym: bool,
}

impl Simulation {
    /// Set up a scene: fill the blocks of water on the dx lattice with hydrostatic density,
    /// lay the wall and body particles, and evaluate the first rates.
    pub fn new(scene: &Scene, params: &SphParams) -> Result<Simulation, SphError> {
        check_scene(scene, params)?;
        let dx = scene.dx;
        let axisym = scene.geometry == Geometry::Axisymmetric;
        let tank = scene.tank;
        let h = params.h_over_dx * dx;
        let support = 2.0 * h;
        let n_layers = (support / dx - 1e-9).ceil() as usize;
        let margin = n_layers as f64 * dx;
        let sp = Spacing {
            dx,
            h,
            support,
            n_layers,
            margin,
            axisym,
        };
        let (eos, consts) = pair_constants(scene, params, &sp)?;
        let fluid = fill_water(scene, &eos, &sp)?;
        let n = fluid.a.len();
        let walls = lay_walls(&tank, &sp);
        let (body_set, body, z_top) = place_body(scene, &sp)?;

        let grid = Grid::new(
            tank.x_min - margin - dx,
            tank.x_max + margin + dx,
            tank.z_bottom - margin - dx,
            z_top + support,
            support,
        );
        let n_chunks = n.div_ceil(CHUNK);
        let mut sim = Simulation {
            axisym,
            dx,
            h,
            kernel: params.kernel,
            eos,
            consts,
            cfl: params.cfl,
            min_dt_ratio: params.min_dt_ratio,
            min_pressure: params.min_pressure_pa,
            grid,
            x_lo: if axisym {
                f64::NEG_INFINITY
            } else {
                tank.x_min - margin
            },
            x_hi: tank.x_max + margin,
            z_lo: tank.z_bottom - margin,
            fluid,
            fluid_cells: CellList::new(),
            ghosts: Arrays::default(),
            ghost_cells: CellList::new(),
            walls,
            body_set,
            body,
            t: 0.0,
            dt0: None,
            last_dt: 0.0,
            steps: 0,
            v_max: 0.0,
            a_max: 0.0,
            mu_max: 0.0,
            perm: Vec::with_capacity(n),
            scratch: Vec::with_capacity(n),
            scratch_u: Vec::new(),
            partials: vec![Partial::default(); n_chunks],
            bands: [Vec::new(), Vec::new()],
        };
        sim.split_bands();
        sim.fluid.pair.resize(n, PairSums::default());
        let (grid, perm, scratch, scratch_u) = (
            &sim.grid,
            &mut sim.perm,
            &mut sim.scratch,
            &mut sim.scratch_u,
        );
        sim.walls.sort(grid, perm, scratch, scratch_u);
        if axisym {
            sim.reserve_ghosts(support);
        }
        sim.first_rates();
        Ok(sim)
    }

    /// The grid rows split into the bands of the symmetric water-water sweep, alternately
    /// even and odd, so that the bands of one parity can run in parallel.
    fn split_bands(&mut self) {
        let rows = self.grid.rows();
        for (b, r0) in (0..rows).step_by(BAND_ROWS).enumerate() {
            self.bands[b % 2].push((r0, (r0 + BAND_ROWS).min(rows)));
        }
    }

    /// Ghost buffers sized once, for twice the band of water that starts near the axis, so
    /// that the steps do not allocate.
    fn reserve_ghosts(&mut self, support: f64) {
        let band = 2 * self.fluid.a.x.iter().filter(|&&x| x < support).count();
        for v in [
            &mut self.ghosts.x,
            &mut self.ghosts.z,
            &mut self.ghosts.vx,
            &mut self.ghosts.vz,
            &mut self.ghosts.rho,
            &mut self.ghosts.p,
            &mut self.ghosts.pr,
            &mut self.ghosts.m,
            &mut self.ghosts.vol,
        ] {
            v.reserve(band);
        }
    }

    /// The first force evaluation, so that the first half-kick has accelerations and density
    /// rates, and the first step its stability limits.
    fn first_rates(&mut self) {
        self.update_body_particles();
        self.rates();
        self.apply_body_force();
        self.fluid.drho.copy_from_slice(&self.fluid.drho_new);
        self.measure_maxima();
    }
}

/// The parameters and the scene's spacing, density, gravity and tank, checked before anything
/// is derived from them.
fn check_scene(scene: &Scene, params: &SphParams) -> Result<(), SphError> {
    params.validate().map_err(invalid)?;
    let dx = scene.dx;
    if !(dx.is_finite() && dx > 0.0) {
        return Err(invalid(format!("particle spacing {dx} m must be positive")));
    }
    if !(scene.rho0.is_finite() && scene.rho0 > 0.0) {
        return Err(invalid(format!(
            "density {} kg/m^3 must be positive",
            scene.rho0
        )));
    }
    if !(scene.gravity.is_finite() && scene.gravity >= 0.0) {
        return Err(invalid(format!(
            "gravity {} m/s^2 must be zero or positive",
            scene.gravity
        )));
    }
    let axisym = scene.geometry == Geometry::Axisymmetric;
    let tank = scene.tank;
    if !(tank.x_max > tank.x_min + 2.0 * dx && tank.wall_top > tank.z_bottom) {
        return Err(invalid(
            "the tank must be wider than two particles and have walls",
        ));
    }
    if axisym && tank.x_min != 0.0 {
        return Err(invalid(
            "an axisymmetric tank starts at the axis, x_min = 0",
        ));
    }
    Ok(())
}

/// The sound speed, the equation of state and the constants of the pair terms, fixed for the
/// whole run so that the sweeps never recompute them.
fn pair_constants(
    scene: &Scene,
    params: &SphParams,
    sp: &Spacing,
) -> Result<(EosEval, Consts), SphError> {
    let (dx, h, support) = (sp.dx, sp.h, sp.support);
    let v_ref = scene.reference_speed();
    let c0 = params.sound_speed.resolve(v_ref);
    if !(c0.is_finite() && c0 > 0.0) {
        return Err(invalid(format!(
            "sound speed {c0} m/s: the automatic rule needs a moving body or a column of water"
        )));
    }
    let eos = EosEval::new(params.eos, scene.rho0, c0);
    let consts = Consts {
        h,
        support2: support * support,
        eta2: 0.01 * h * h,
        alpha_c0: params.alpha * c0,
        beta: params.beta,
        diffusion: 2.0 * params.delta * h * c0,
        kh: scene.rho0 * scene.gravity / (c0 * c0),
        g: scene.gravity,
        axisym: sp.axisym,
        r_min: 0.05 * dx,
    };
    Ok((eos, consts))
}

/// Fluid on the lattice, hydrostatic from each block's own surface, so that still water
/// starts at rest.
fn fill_water(scene: &Scene, eos: &EosEval, sp: &Spacing) -> Result<FluidSet, SphError> {
    let (dx, axisym, tank) = (sp.dx, sp.axisym, scene.tank);
    let mut fluid = FluidSet::default();
    for b in &scene.fluid {
        if !(b.x_min >= tank.x_min - 1e-12
            && b.x_max <= tank.x_max + 1e-12
            && b.z_min >= tank.z_bottom - 1e-12
            && b.x_max > b.x_min
            && b.z_max > b.z_min)
        {
            return Err(invalid(format!(
                "a block of water {b:?} is not inside the tank"
            )));
        }
        let nx = ((b.x_max - b.x_min) / dx).round() as usize;
        let nz = ((b.z_max - b.z_min) / dx).round() as usize;
        for j in 0..nz {
            let z = b.z_min + (j as f64 + 0.5) * dx;
            let rho = eos.density(scene.rho0 * scene.gravity * (b.z_max - z));
            for i in 0..nx {
                let x = b.x_min + (i as f64 + 0.5) * dx;
                let a = &mut fluid.a;
                a.x.push(x);
                a.z.push(z);
                a.vx.push(0.0);
                a.vz.push(0.0);
                a.rho.push(rho);
                fluid.mass.push(if axisym {
                    rho * dx * dx * x
                } else {
                    rho * dx * dx
                });
            }
        }
    }
    let n = fluid.a.len();
    if n == 0 {
        return Err(invalid("the scene has no water"));
    }
    for v in [
        &mut fluid.a.p,
        &mut fluid.a.pr,
        &mut fluid.a.m,
        &mut fluid.a.vol,
    ] {
        v.resize(n, 0.0);
    }
    for v in [
        &mut fluid.drho,
        &mut fluid.drho_new,
        &mut fluid.ax,
        &mut fluid.az,
    ] {
        v.resize(n, 0.0);
    }
    Ok(fluid)
}

/// Walls: `n_layers` layers behind the floor and each side wall, corners filled, so that the
/// water next to a wall or in a corner sees a full support; the floor of an axisymmetric tank
/// continues to r < 0 as the mirror image.
fn lay_walls(tank: &Tank, sp: &Spacing) -> BoundarySet {
    let (dx, n_layers, margin) = (sp.dx, sp.n_layers, sp.margin);
    let mut walls = BoundarySet::default();
    let area = dx * dx;
    let nxw = ((tank.x_max - tank.x_min) / dx).round() as usize;
    let nzw = ((tank.wall_top - tank.z_bottom) / dx).round() as usize;
    for k in 0..n_layers {
        let z = tank.z_bottom - (k as f64 + 0.5) * dx;
        for i in 0..nxw + 2 * n_layers {
            let x = tank.x_min - margin + (i as f64 + 0.5) * dx;
            walls.push(x, z, k as u32, area);
        }
        for j in 0..nzw {
            let z = tank.z_bottom + (j as f64 + 0.5) * dx;
            if !sp.axisym {
                walls.push(tank.x_min - (k as f64 + 0.5) * dx, z, k as u32, area);
            }
            walls.push(tank.x_max + (k as f64 + 0.5) * dx, z, k as u32, area);
        }
    }
    walls
}

/// The body's particles and its rigid state, if the scene has a body; and the top of the
/// grid, which must reach above the body as well as the walls.
fn place_body(scene: &Scene, sp: &Spacing) -> Result<(BoundarySet, Option<Rigid>, f64), SphError> {
    let (dx, margin, axisym, tank) = (sp.dx, sp.margin, sp.axisym, scene.tank);
    let mut body_set = BoundarySet::default();
    let mut body = None;
    let mut z_top = tank.wall_top;
    if let Some(spec) = &scene.body {
        let (motion, state) = (
            spec.motion,
            BodyState {
                position: spec.position,
                velocity: spec.velocity,
                acceleration: [0.0, 0.0],
                angle: 0.0,
                angular_velocity: spec.angular_velocity,
                force: [0.0, 0.0],
                torque: 0.0,
            },
        );
        check_body(spec, axisym)?;
        let placed = spec.section.translated(spec.position);
        let (bx0, bx1) = placed.x_range();
        // (The left edge of an axisymmetric body is its mirror image across the axis.)
        let left_clear = axisym || bx0 > tank.x_min + dx;
        if placed.z_min() <= tank.z_bottom + margin || !left_clear || bx1 >= tank.x_max - dx {
            return Err(invalid("the body does not fit inside the tank"));
        }
        z_top = z_top.max(placed.z_max() + margin);
        let area = dx * dx;
        let pts: Vec<LayerPoint> = spec.section.boundary_layers(dx, sp.n_layers);
        for p in pts {
            // Axisymmetric: the part of the section at r < -support never meets water.
            if axisym && p.pos[0] < -(sp.support + dx) {
                continue;
            }
            body_set.push(p.pos[0], p.pos[1], p.layer, area);
        }
        body = Some(Rigid {
            motion,
            state,
            angular_acceleration: 0.0,
        });
    }
    Ok((body_set, body, z_top))
}

/// A free body's mass and moment of inertia, and an axisymmetric body's place on the axis,
/// checked before its particles are laid.
fn check_body(spec: &BodySpec, axisym: bool) -> Result<(), SphError> {
    if let Motion::Free { mass, inertia } = spec.motion {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(invalid(format!("body mass {mass} must be positive")));
        }
        if !axisym && (!inertia.is_finite() || inertia <= 0.0) {
            return Err(invalid(format!(
                "body moment of inertia {inertia} must be positive"
            )));
        }
    }
    if axisym
        && (spec.position[0] != 0.0 || spec.velocity[0] != 0.0 || spec.angular_velocity != 0.0)
    {
        return Err(invalid(
            "an axisymmetric body must sit on the axis and move along it",
        ));
    }
    Ok(())
}
