//! Water entry of a Splash body from a design point (`splash_models::Case`): size the scene
//! from the problem's own scales, run it, and read the loads through a zero-phase filter.
//!
//! Sizing. Everything scales with the wetted half-width (2-D) or radius (axisymmetric) the
//! run reaches, so that is the reference length c_ref: the Wagner-widened footprint
//! kappa r_vK(y_stop) at the depth y_stop where von Karman's added mass reaches
//! `stop_mass_ratio` times the body mass (or the depth at t_end, if sooner). By then the
//! impact peak has passed for every convex keel: in momentum theory it comes at m*/M = 1/5
//! (wedge), 2/7 (cone) or below 1/4 (sphere, cylinder). The run's window ends there, which
//! keeps a coarse run to seconds; `stop_mass_ratio = None` runs the whole [0, t_end].
//! Particle spacing dx = c_ref / resolution, or finer where the von Karman impact peak comes
//! at a depth under two such spacings (`peak_depth_resolution`); the tank is
//! `tank_half_width` c_ref to each side and `tank_depth` c_ref below the deepest keel
//! position. A wedge (and a cone without a base) is cut off at a half-beam of 1.5 c_ref
//! unless `half_beam_m` says otherwise. In 2-D the body is a uniform lamina of the modelled
//! section (its moment of inertia follows), pitched about its centroid; the tank is centred
//! under the keel. The sound speed is 10 x the fastest flow by default, the largest of V0,
//! sqrt(2 g D) (D the water depth) and Wagner's contact-line speed kappa V0 dr/dy at the von
//! Karman peak depth (two spacings in where the load peaks at contact), capped at the case's
//! water sound speed: see [`crate::params::SoundSpeed`] for why.
//!
//! Time zero of every output is first contact (the keel starts `start_gap` dx above the
//! water, at the speed that makes it arrive at V0).
//!
//! Reported acceleration is the water's force over the mass, F_z / M: what an accelerometer
//! on the body reads (zero in free fall, as in Challa's records) and what the rigid models
//! compute (they have no gravity).

use crate::error::SphError;
use crate::filter::{Uniform, lowpass};
use crate::geometry::Section;
use crate::params::{SoundSpeed, SphParams};
use crate::scene::{BodySpec, FluidBlock, Geometry, Motion, Scene, Tank};
use crate::solver::Simulation;
use splash_models::body::Footprints;
use splash_models::rigid::{RigidProblem, Theory, rigid_peaks};
use splash_models::{Body, Case, G0, SolverSettings, SphSettings};
use std::f64::consts::{FRAC_PI_2, PI};

/// How the body moves through the water.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EntryMotion {
    /// Dropped: it touches the water at the case's velocity and then moves under gravity and
    /// the water's force and moment. Default.
    #[default]
    FreeDrop,
    /// Driven down at the case's velocity throughout (validation against constant-velocity
    /// theory); the mass is then not needed and no acceleration is reported.
    ConstantVelocity,
}

/// Parameters of a water-entry run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EntryParams {
    /// The solver's numerical parameters.
    pub sph: SphParams,
    /// Particles across the reference half-width c_ref, dimensionless. Default 20
    /// ([`SphSettings::resolution`]; a 2-D run in a second or two on one core).
    pub resolution: f64,
    /// Particles across the depth of the von Karman impact peak, at least: the spacing is the
    /// smaller of c_ref / resolution and y_peak / this, dimensionless. Default 2. Only light
    /// round bodies are finer for it, and cost more: Bingman's 30 lb, 4 ft sphere at 20 ft/s
    /// (peak at 8 mm) takes 18 s instead of 3 s on one core, and gives 71.6 g (68.6 g at twice
    /// the resolution; rigid-vk 56.9, rigid-wagner 85.7) instead of 76.3; at 10 ft/s, where
    /// Bingman measured 18.1 g, 17.8 g (results/validation/sph.md, section 4a).
    pub peak_depth_resolution: f64,
    /// Tank half-width (2-D) or radius (axisymmetric) in units of c_ref. Default 4: the
    /// disturbance of a body decays like (c/x)^2, so the walls change the load by ~1 %.
    pub tank_half_width: f64,
    /// Water depth below the deepest keel position, in units of c_ref. Default 3.
    pub tank_depth: f64,
    /// End the window when von Karman's added mass reaches this multiple of the body mass;
    /// `None` runs to `solver.t_end_s`. Default `Some(1.0)`. Unused at constant velocity.
    pub stop_mass_ratio: Option<f64>,
    /// Cut-off of the zero-phase Butterworth low-pass the loads are read through, Hz.
    /// Default 1000 ([`SphSettings::filter_cutoff_hz`], Challa's filter).
    pub filter_cutoff_hz: f64,
    /// Height of the keel above the water at the start, in particle spacings. Default 0.5.
    pub start_gap: f64,
    /// Free drop or constant velocity. Default free drop.
    pub motion: EntryMotion,
    /// Half-beam of a wedge, or base radius of a cone that has none, m. Default `None`:
    /// 1.5 c_ref.
    pub half_beam_m: Option<f64>,
    /// The study's `[solver]`: its `t_end_s` bounds the run, its `rtol` the rigid-body
    /// quadratures that size the tank. Default [`SolverSettings::DEFAULT`].
    pub solver: SolverSettings,
}

impl EntryParams {
    /// These parameters with a study's settings in place of theirs: resolution, filter
    /// cut-off, and the sound-speed factor where the sound speed is automatic (a fixed one
    /// stays fixed).
    pub fn with_settings(self, s: &SphSettings) -> EntryParams {
        let mut sph = self.sph;
        if let SoundSpeed::Auto { factor } = &mut sph.sound_speed {
            *factor = s.sound_speed_factor;
        }
        EntryParams {
            sph,
            resolution: s.resolution,
            filter_cutoff_hz: s.filter_cutoff_hz,
            ..self
        }
    }
}

impl Default for EntryParams {
    fn default() -> EntryParams {
        // The study-settable three are stated once, in `SphSettings::default` (the sound-speed
        // factor through `SoundSpeed::default`).
        let s = SphSettings::default();
        EntryParams {
            sph: SphParams::default(),
            resolution: s.resolution,
            peak_depth_resolution: 2.0,
            tank_half_width: 4.0,
            tank_depth: 3.0,
            stop_mass_ratio: Some(1.0),
            filter_cutoff_hz: s.filter_cutoff_hz,
            start_gap: 0.5,
            motion: EntryMotion::FreeDrop,
            half_beam_m: None,
            solver: SolverSettings::DEFAULT,
        }
    }
}

/// Per-step history of a run (struct of arrays, one entry per step).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Time after first contact (negative before), s.
    pub t_s: Vec<f64>,
    /// Depth of the initial keel point below the undisturbed surface, m.
    pub depth_m: Vec<f64>,
    /// Downward velocity of the centre of mass, m/s.
    pub velocity_m_s: Vec<f64>,
    /// Upward water force, N (2-D: per unit length times the body length).
    pub force_n: Vec<f64>,
    /// Horizontal water force, N (2-D; zero axisymmetric).
    pub force_x_n: Vec<f64>,
    /// Water moment about the centre of mass, N m (2-D; zero axisymmetric).
    pub moment_n_m: Vec<f64>,
    /// Largest pressure on the wetted body surface, Pa.
    pub pressure_pa: Vec<f64>,
    /// Half the horizontal extent of the wetted surface (2-D), or its radius (axisymmetric), m.
    pub wetted_half_width_m: Vec<f64>,
    /// Rotation from the initial pitch, deg.
    pub rotation_deg: Vec<f64>,
}

/// The outputs of one run, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EntrySummary {
    /// Largest filtered water deceleration F_z / M over the window, g0 (free drop only).
    pub peak_g: Option<f64>,
    /// First local maximum of the filtered deceleration above half its largest value, g0.
    pub first_peak_g: Option<f64>,
    /// Time of `peak_g` after first contact (of the peak force at constant velocity), s.
    pub t_peak_s: f64,
    /// Largest filtered upward water force, N.
    pub peak_force_n: f64,
    /// Largest filtered pressure on the wetted body surface, Pa.
    pub peak_pressure_pa: f64,
    /// Force over the wetted area at the time of the peak, Pa.
    pub pressure_at_peak_pa: Option<f64>,
}

/// A finished run: history, filtered loads, summary and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct EntryRun {
    /// Per-step history.
    pub series: Series,
    /// Filtered upward water force, N, on a uniform grid (time after contact).
    pub force_filtered: Uniform,
    /// Filtered deceleration F_z / M, g0 (free drop only).
    pub accel_filtered_g: Option<Uniform>,
    /// The outputs.
    pub summary: EntrySummary,
    /// Particle spacing, m.
    pub dx: f64,
    /// Reference half-width c_ref, m.
    pub c_ref: f64,
    /// Simulated window after contact, s.
    pub window_s: f64,
    /// The tank's first acoustic echo after contact ([`EntryPlan::echo_s`]), s: the peaks are
    /// read over [0, min(window, echo)].
    pub echo_s: f64,
    /// Water particles.
    pub fluid_particles: usize,
    /// Wall and body particles.
    pub boundary_particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Artificial sound speed, m/s.
    pub sound_speed_m_s: f64,
}

fn invalid(msg: impl Into<String>) -> SphError {
    SphError::Invalid(msg.into())
}

/// The scene of a water entry and the timing around it.
#[derive(Clone, Debug)]
pub struct EntryPlan {
    /// The scene.
    pub scene: Scene,
    /// Time of first contact after the start, s.
    pub t_contact: f64,
    /// Window after contact, s.
    pub window_s: f64,
    /// First return of the contact's pressure wave from the tank floor or walls after
    /// contact, 2 min(depth, half-width) / c0, s: the loads are read up to it.
    pub echo_s: f64,
    /// Reference half-width, m.
    pub c_ref: f64,
    /// Length multiplying per-unit-length loads (2-D), 1 otherwise, m.
    pub length_m: f64,
    /// Total body mass, kg (free drop).
    pub mass_kg: Option<f64>,
    /// Height of the centre of mass at the start, m.
    pub z0: f64,
    /// Artificial sound speed c0 of the run, m/s: the `SoundSpeed` rule applied to the largest
    /// flow speed of the entry (see [`crate::params::SoundSpeed`]).
    pub sound_speed_m_s: f64,
}

fn check_positive(name: &str, v: f64) -> Result<(), SphError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(format!("{name} = {v} must be positive")))
    }
}

/// Points along a circular arc of radius `r` centred at (0, r) from the bottom (polar angle
/// 0) to polar angle `phi_end`, at most `spacing` apart: the right half of a spherical nose.
fn nose_arc(r: f64, phi_end: f64, spacing: f64) -> Vec<[f64; 2]> {
    let n = ((r * phi_end / spacing).ceil() as usize).max(2);
    (0..=n)
        .map(|i| {
            let phi = phi_end * i as f64 / n as f64;
            [r * phi.sin(), r * (1.0 - phi.cos())]
        })
        .collect()
}

/// More water particles than this is a setup error, not a run (about 10 GB of state).
const MAX_PARTICLES: f64 = 5e7;

/// Build the scene of a water entry.
pub fn plan_entry(case: &Case, p: &EntryParams) -> Result<EntryPlan, SphError> {
    check_positive("resolution", p.resolution)?;
    check_positive("peak_depth_resolution", p.peak_depth_resolution)?;
    check_positive("tank_half_width", p.tank_half_width)?;
    check_positive("tank_depth", p.tank_depth)?;
    check_positive("filter_cutoff_hz", p.filter_cutoff_hz)?;
    if !(p.start_gap.is_finite() && p.start_gap >= 0.0) {
        return Err(invalid(format!(
            "start_gap = {} must be zero or positive",
            p.start_gap
        )));
    }
    if let Some(r) = p.stop_mass_ratio {
        check_positive("stop_mass_ratio", r)?;
    }
    if let Some(b) = p.half_beam_m {
        check_positive("half_beam_m", b)?;
    }
    let v0 = case.velocity_m_s;
    check_positive("velocity", v0)?;
    let t_end = p.solver.t_end_s;
    check_positive("t_end", t_end)?;
    let rho = case.water.density_kg_m3;
    check_positive("water density", rho)?;
    check_positive("water sound speed", case.water.sound_speed_m_s)?;
    let planar = case.body.is_planar();
    if !planar && case.pitch_deg != 0.0 {
        return Err(invalid(format!(
            "the axisymmetric SPH needs zero pitch ({} deg given): a pitched {} is not a body \
             of revolution about the vertical; pitched entry is modelled in 2-D (wedge, cylinder)",
            case.pitch_deg,
            case.body.shape_name()
        )));
    }
    if !(case.pitch_deg.is_finite() && case.pitch_deg.abs() < 90.0) {
        return Err(invalid(format!(
            "pitch {} deg is outside (-90, 90) deg",
            case.pitch_deg
        )));
    }
    let mass = match p.motion {
        EntryMotion::FreeDrop => {
            let m = case.mass_kg.ok_or_else(|| {
                invalid("a free drop needs the body's weight (parameters.weight)")
            })?;
            check_positive("mass", m)?;
            Some(m)
        }
        EntryMotion::ConstantVelocity => case.mass_kg,
    };
    let length = match case.body {
        Body::Wedge { length_m, .. } | Body::Cylinder { length_m, .. } => {
            check_positive("length", length_m)?;
            length_m
        }
        _ => 1.0,
    };

    // Scales from the unpitched body: momentum theory needs a pitch below the deadrise, the
    // SPH does not, and the scales hardly depend on it.
    let fp = Footprints::new(&case.body, 0.0, v0 * t_end).map_err(invalid)?;
    let kappa = match (fp.sharp_keel(), planar) {
        (true, false) => 4.0 / PI,
        (true, true) => FRAC_PI_2,
        (false, false) => 1.5f64.sqrt(),
        (false, true) => 2f64.sqrt(),
    };
    let (y_stop, window, y_peak, t_peak_vk) = match (p.motion, mass) {
        (EntryMotion::FreeDrop, Some(m)) => {
            let mut c0 = case.clone();
            c0.pitch_deg = 0.0;
            c0.mass_kg = Some(m);
            let vk = RigidProblem::new(&c0, Theory::VonKarman, &p.solver)
                .map_err(|e| invalid(e.to_string()))?;
            let y_end = vk
                .depth_at_end()
                .map_err(|e| invalid(format!("sizing quadrature failed: {e}")))?;
            let y_stop = match p.stop_mass_ratio {
                Some(r) if vk.mu(y_end).0 > r => {
                    let (mut lo, mut hi) = (0.0, y_end);
                    for _ in 0..100 {
                        let mid = 0.5 * (lo + hi);
                        if vk.mu(mid).0 > r { hi = mid } else { lo = mid }
                    }
                    hi
                }
                _ => y_end,
            };
            let t = vk
                .time_between(0.0, y_stop)
                .map_err(|e| invalid(format!("sizing quadrature failed: {e}")))?;
            let (first, best) = rigid_peaks(&vk, y_stop);
            let y_peak = first.unwrap_or(best).y;
            let t_peak = vk
                .time_between(0.0, y_peak)
                .map_err(|e| invalid(format!("sizing quadrature failed: {e}")))?;
            (y_stop, t.min(t_end), y_peak, t_peak)
        }
        _ => (v0 * t_end, t_end, 0.0, 0.0),
    };
    let c_ref = kappa * fp.at(y_stop).r;
    if !(c_ref.is_finite() && c_ref > 0.0) {
        return Err(invalid(format!(
            "the body wets no width within the window (depth {y_stop} m): nothing to resolve"
        )));
    }
    // A light round body peaks within a few millimetres of first contact (Bingman's sphere at
    // 8 mm, 3 % of its window's depth): with less than a particle spacing of penetration the
    // keel looks flat to the kernel and the peak comes out a quarter high, so the spacing is
    // also held to a fraction of the von Karman peak's depth. (A cylinder's peak is at contact,
    // depth 0: no constraint.)
    let mut dx = c_ref / p.resolution;
    if y_peak > 0.01 * y_stop {
        dx = dx.min(y_peak / p.peak_depth_resolution);
    }
    // The fastest water of an entry is not the body: it is the spray root, which runs out
    // along the body at Wagner's contact-line speed dc/dt = kappa V0 dr/dy (a 20 deg wedge
    // 4.3 V0, a cylinder V0 sqrt(R/y)), read at the depth of the von Karman impact peak of a
    // free drop (so a refinement study keeps one sound speed), or, where the load is largest
    // at contact (a cylinder, any body at constant velocity), two spacings in: the shallowest
    // depth the particles resolve.
    let y_ref = if y_peak > 0.0 { y_peak } else { 2.0 * dx };
    let edge_speed = kappa * v0 * fp.at(y_ref).slope;
    let beam = p.half_beam_m.unwrap_or(1.5 * c_ref);
    let arc = 0.125 * dx;

    // Body section, keel at the origin before centring.
    let section = match case.body {
        Body::Sphere { radius_m } | Body::Cylinder { radius_m, .. } => {
            Section::circle(radius_m, arc).map_err(invalid)?
        }
        Body::Capsule {
            radius_m,
            base_radius_m,
        } => {
            if !(base_radius_m > 0.0 && base_radius_m < radius_m) {
                return Err(invalid("a capsule's base radius must be in (0, R)"));
            }
            Section::revolution(&nose_arc(radius_m, (base_radius_m / radius_m).asin(), arc))
                .map_err(invalid)?
        }
        Body::Cone {
            deadrise_rad,
            nose_radius_m,
            base_radius_m,
        } => {
            let (sb, cb) = deadrise_rad.sin_cos();
            let r_t = nose_radius_m * sb;
            let y_t = nose_radius_m * (1.0 - cb);
            let rb = base_radius_m.unwrap_or(beam.max(r_t + 2.0 * dx));
            let mut right = if nose_radius_m > 0.0 {
                nose_arc(nose_radius_m, deadrise_rad, arc)
            } else {
                vec![[0.0, 0.0]]
            };
            right.push([rb, y_t + (rb - r_t) * deadrise_rad.tan()]);
            Section::revolution(&right).map_err(invalid)?
        }
        Body::Profile { ref points } => {
            let right: Vec<[f64; 2]> = points.iter().map(|&(z, r)| [r, z]).collect();
            Section::revolution(&right).map_err(invalid)?
        }
        Body::Wedge { deadrise_rad, .. } => {
            let top = beam * deadrise_rad.tan();
            Section::new(vec![[0.0, 0.0], [beam, top], [-beam, top]]).map_err(invalid)?
        }
    };
    let centroid = section.centroid();
    let (area, polar) = (section.area(), section.polar_moment());
    // Centre the section on its centroid (on the axis, for a body of revolution), then pitch
    // it; the tank is centred under the keel.
    let mut local = section.translated([-centroid[0], -centroid[1]]);
    if planar {
        local = local.rotated(case.pitch_deg.to_radians());
    }
    let keel_x = if planar {
        local
            .vertices()
            .iter()
            .min_by(|a, b| a[1].total_cmp(&b[1]))
            .map_or(0.0, |v| v[0])
    } else {
        0.0
    };
    let gap = p.start_gap * dx;
    let z0 = gap - local.z_min();
    let snap = |v: f64| (v / dx).ceil() * dx;
    let g = G0;
    let c0_for = |depth: f64| {
        let column_speed = (2.0 * g * depth).sqrt();
        let flow_speed = v0.max(edge_speed).max(column_speed);
        match p.sph.sound_speed {
            // Never above the real water's: the artificial sound speed only has to make the
            // water stiff enough, and real water is as stiff as it gets.
            SoundSpeed::Auto { factor } => (factor * flow_speed).min(case.water.sound_speed_m_s),
            SoundSpeed::Fixed { m_s } => m_s,
        }
    };
    // The contact's pressure wave comes back from the tank's floor and walls after
    // 2 L / c0; from then on the tank, not open water, shapes the load. A slow, heavy slam
    // (a 60 kg/m hull section at 3-5 m/s: von Karman's peak at 9-15 ms) would meet its echo
    // before its peak in the tank sized for the flow alone, so the floor and walls are moved
    // out until the echo returns after 1.5 x von Karman's peak time (the later theory's).
    let mut half_width = snap(p.tank_half_width * c_ref);
    let mut depth = snap(y_stop + p.tank_depth * c_ref);
    let mut sound_speed_m_s = c0_for(depth);
    for _ in 0..8 {
        let reach = 0.75 * sound_speed_m_s * t_peak_vk;
        if depth >= reach && half_width >= reach {
            break;
        }
        depth = snap(depth.max(reach));
        half_width = snap(half_width.max(reach));
        sound_speed_m_s = c0_for(depth);
    }
    let echo_s = 2.0 * depth.min(half_width) / sound_speed_m_s;
    let count = (if planar { 2.0 } else { 1.0 }) * half_width * depth / (dx * dx);
    if count > MAX_PARTICLES {
        return Err(invalid(format!(
            "the tank would hold {count:.2e} particles (dx = {dx:.3e} m), more than {MAX_PARTICLES:.0e}: \
             lower the resolution"
        )));
    }
    let (x_min, x_max) = if planar {
        (-half_width, half_width)
    } else {
        (0.0, half_width)
    };
    let (v_start, t_contact) = match p.motion {
        EntryMotion::FreeDrop => {
            let vs = (v0 * v0 - 2.0 * g * gap).max(0.0).sqrt();
            (vs, ((vs * vs + 2.0 * g * gap).sqrt() - vs) / g)
        }
        EntryMotion::ConstantVelocity => (v0, gap / v0),
    };
    let motion = match (p.motion, mass) {
        (EntryMotion::FreeDrop, Some(m)) => {
            let per_length = m / length;
            Motion::Free {
                mass: per_length,
                // A uniform body filling the modelled section.
                inertia: per_length * polar / area,
            }
        }
        _ => Motion::Prescribed,
    };
    let scene = Scene {
        geometry: if planar {
            Geometry::Planar
        } else {
            Geometry::Axisymmetric
        },
        dx,
        rho0: rho,
        gravity: g,
        tank: Tank {
            x_min,
            x_max,
            z_bottom: -depth,
            wall_top: 0.5 * depth,
        },
        fluid: vec![FluidBlock {
            x_min,
            x_max,
            z_min: -depth,
            z_max: 0.0,
        }],
        body: Some(BodySpec {
            section: local.translated([-keel_x, 0.0]),
            position: [0.0, z0],
            velocity: [0.0, -v_start],
            angular_velocity: 0.0,
            motion,
        }),
    };
    Ok(EntryPlan {
        scene,
        t_contact,
        window_s: window,
        echo_s,
        c_ref,
        length_m: length,
        mass_kg: mass.filter(|_| p.motion == EntryMotion::FreeDrop),
        z0,
        sound_speed_m_s,
    })
}

/// A surface point is wetted when it holds at least this Shepard volume of water, sum V W:
/// the outermost layer of a submerged flat wall holds about 0.25 (the water begins half a
/// spacing beyond it), a dry one 0.
const WET: f64 = 0.1;

/// Run a water entry and read its loads.
pub fn simulate_entry(case: &Case, p: &EntryParams) -> Result<EntryRun, SphError> {
    let plan = plan_entry(case, p)?;
    let sph = SphParams {
        sound_speed: SoundSpeed::Fixed {
            m_s: plan.sound_speed_m_s,
        },
        ..p.sph
    };
    let mut sim = Simulation::new(&plan.scene, &sph)?;
    // A free drop stops at the tank's first echo: what follows is the tank's, not the sea's.
    let read_s = match p.motion {
        EntryMotion::FreeDrop => plan.window_s.min(plan.echo_s),
        EntryMotion::ConstantVelocity => plan.window_s,
    };
    let t_stop = plan.t_contact + read_s;
    let planar = plan.scene.geometry == Geometry::Planar;
    let l = plan.length_m;
    let gap = p.start_gap * plan.scene.dx;
    let mut s = Series::default();
    let record = |sim: &Simulation, s: &mut Series| {
        let b = sim.body_state().expect("an entry scene has a body");
        s.t_s.push(sim.time() - plan.t_contact);
        s.depth_m.push(-(gap + b.position[1] - plan.z0));
        s.velocity_m_s.push(-b.velocity[1]);
        s.force_n.push(b.force[1] * l);
        s.force_x_n.push(b.force[0] * l);
        s.moment_n_m.push(b.torque * l);
        let (mut pmax, mut lo, mut hi) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
        // Only wetted points: a point with one water particle at the edge of its support
        // extrapolates that particle's pressure alone.
        for q in sim.body_surface().filter(|q| q.wetness >= WET) {
            pmax = pmax.max(q.pressure);
            lo = lo.min(q.x);
            hi = hi.max(q.x);
        }
        s.pressure_pa.push(pmax);
        let width = if hi < lo {
            0.0
        } else if planar {
            0.5 * (hi - lo)
        } else {
            hi.max(0.0)
        };
        s.wetted_half_width_m.push(width);
        s.rotation_deg.push(b.angle.to_degrees());
    };
    record(&sim, &mut s);
    while sim.time() < t_stop {
        sim.step()?;
        record(&sim, &mut s);
    }

    let fc = p.filter_cutoff_hz;
    let force_f = lowpass(&s.t_s, &s.force_n, fc);
    let pressure_f = lowpass(&s.t_s, &s.pressure_pa, fc);
    // Samples from first contact to the tank's first echo (the window's end at the latest).
    let after = |u: &Uniform| {
        let from = (0..u.y.len()).find(|&i| u.time(i) >= 0.0).unwrap_or(0);
        let to = (from..u.y.len())
            .find(|&i| u.time(i) > plan.echo_s)
            .unwrap_or(u.y.len());
        from..to.max(from + 1).min(u.y.len())
    };
    let argmax = |u: &Uniform| {
        after(u)
            .max_by(|&a, &b| u.y[a].total_cmp(&u.y[b]))
            .unwrap_or(0)
    };
    let accel_f = plan.mass_kg.map(|m| {
        let a: Vec<f64> = s.force_n.iter().map(|f| f / (m * G0)).collect();
        lowpass(&s.t_s, &a, fc)
    });
    let (i_peak, peak_force, peak_g, first_peak_g) = match &accel_f {
        Some(a) => {
            let i = argmax(a);
            let peak = a.y[i];
            let first = after(a)
                .filter(|&k| k > 0 && k + 1 < a.y.len())
                .find(|&k| a.y[k] >= 0.5 * peak && a.y[k] >= a.y[k - 1] && a.y[k] > a.y[k + 1])
                .map_or(peak, |k| a.y[k]);
            let f = argmax(&force_f);
            (i, force_f.y[f], Some(peak), Some(first))
        }
        None => {
            let i = argmax(&force_f);
            (i, force_f.y[i], None, None)
        }
    };
    let t_peak = force_f.time(i_peak);
    // Wetted width at the peak, from the nearest recorded step.
    let k = s.t_s.partition_point(|&t| t < t_peak).min(s.t_s.len() - 1);
    let c = s.wetted_half_width_m[k];
    let area = if planar { 2.0 * c * l } else { PI * c * c };
    let summary = EntrySummary {
        peak_g,
        first_peak_g,
        t_peak_s: t_peak,
        peak_force_n: peak_force,
        peak_pressure_pa: pressure_f.y[argmax(&pressure_f)],
        pressure_at_peak_pa: (area > 0.0).then(|| force_f.y[i_peak] / area),
    };
    Ok(EntryRun {
        series: s,
        force_filtered: force_f,
        accel_filtered_g: accel_f,
        summary,
        dx: plan.scene.dx,
        c_ref: plan.c_ref,
        window_s: plan.window_s,
        echo_s: plan.echo_s,
        fluid_particles: sim.fluid_count(),
        boundary_particles: sim.boundary_count(),
        steps: sim.steps(),
        sound_speed_m_s: sim.sound_speed(),
    })
}
