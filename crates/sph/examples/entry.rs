//! The `sph` model at its default (coarse) parameters on a few drops, beside the rigid
//! models, with the wall time of each run on one thread.
//!
//! `cargo run --release -p splash-sph --example entry`

use splash_models::rigid::{Theory, run_rigid};
use splash_models::{Body, Case, Model};
use splash_sph::SphModel;
use splash_sph::entry::{EntryParams, simulate_entry};
use std::time::Instant;

fn main() {
    let drops = [
        (
            "wedge 20 deg, 50 kg/m, 5 m/s (2-D)",
            Body::Wedge {
                deadrise_rad: 20f64.to_radians(),
                length_m: 1.0,
            },
            5.0,
            50.0,
            0.0,
        ),
        (
            "wedge 20 deg, pitch 10 deg (2-D)",
            Body::Wedge {
                deadrise_rad: 20f64.to_radians(),
                length_m: 1.0,
            },
            5.0,
            50.0,
            10.0,
        ),
        (
            "cylinder R 0.1 m, 20 kg/m, 5 m/s (2-D)",
            Body::Cylinder {
                radius_m: 0.1,
                length_m: 1.0,
            },
            5.0,
            20.0,
            0.0,
        ),
        (
            "sphere R 0.1 m, 2 kg, 5 m/s (axisymmetric)",
            Body::Sphere { radius_m: 0.1 },
            5.0,
            2.0,
            0.0,
        ),
        (
            "Bingman sphere R 2 ft, 30 lb, 20 ft/s (axisymmetric)",
            Body::Sphere { radius_m: 0.6096 },
            6.096,
            13.608,
            0.0,
        ),
        (
            "Challa cone, 2.03 kg, 9.8 m/s (axisymmetric)",
            Body::Cone {
                deadrise_rad: 67.5f64.to_radians(),
                nose_radius_m: 0.0848,
                base_radius_m: Some(0.169_25),
            },
            9.8,
            2.03,
            0.0,
        ),
    ];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    pool.install(|| {
        for (name, body, v0, mass, pitch) in drops {
            let mut case = Case::new(body, v0);
            case.mass_kg = Some(mass);
            case.pitch_deg = pitch;
            let start = Instant::now();
            let record = SphModel::default().run(&case);
            let wall = start.elapsed().as_secs_f64();
            let run = simulate_entry(&case, &EntryParams::default()).expect("run");
            let rigid = |t| {
                let mut c = case.clone();
                c.pitch_deg = 0.0;
                run_rigid(&c, t, &splash_models::SolverSettings::DEFAULT)
                    .ok()
                    .and_then(|r| r.peak_g)
            };
            match record {
                Ok(r) => println!(
                    "{name}: peak {:.2} g at {:.2} ms, {:.0} N, surface {:.0} kPa | rigid-vk {:.2} g, \
                     rigid-wagner {:.2} g (unpitched) | {} + {} particles, {} steps, {wall:.2} s",
                    r.peak_g.unwrap_or(f64::NAN),
                    1e3 * r.t_peak_s.unwrap_or(f64::NAN),
                    r.peak_force_n.unwrap_or(f64::NAN),
                    1e-3 * r.peak_pressure_pa.unwrap_or(f64::NAN),
                    rigid(Theory::VonKarman).unwrap_or(f64::NAN),
                    rigid(Theory::Wagner).unwrap_or(f64::NAN),
                    run.fluid_particles,
                    run.boundary_particles,
                    run.steps,
                ),
                Err(e) => println!("{name}: {} ({e})", e.status()),
            }
        }
    });
}
