//! Time histories (`Model::history`) agree with the records of the same runs: a history is
//! what `splash history` draws, so its curve must peak where the record says.
//!
//! Bingman's thesis case (Bingman 1967, *Water Impact Loads on Structures*, Appendix B):
//! sphere R = 2 ft, W = 30 lb, h = 0.04 in, E = 10.5e6 psi, V0 = 20 ft/s.

mod common;

use splash_models::{Case, Model, Rigid, Shell, SolverSettings};

fn thesis_case() -> Case {
    common::thesis_shell(0.04, 20.0)
}

#[test]
fn every_physical_model_of_this_crate_has_a_history_that_peaks_as_its_record_says() {
    let case = thesis_case();
    // The models are built with the default settings, so their window is the default one.
    let t_end_s = SolverSettings::DEFAULT.t_end_s;
    let models: [&dyn Model; 4] = [
        &Rigid::VON_KARMAN,
        &Rigid::WAGNER,
        &Shell::CENTRE_OF_GRAVITY,
        &Shell::LOWER_SURFACE,
    ];
    assert_eq!(
        models.map(|m| m.name()),
        ["rigid-vk", "rigid-wagner", "shell-2dof", "shell-2dof-wet"]
    );
    for model in models {
        let name = model.name();
        let record = model.run(&case).unwrap();
        let history = model.history(&case, 4001).unwrap().expect("a history");
        assert_eq!(history.len(), 4001, "{name}");
        assert_eq!(history[0].t_s, 0.0, "{name} starts at contact");
        assert!(
            (history.last().unwrap().t_s - t_end_s).abs() < 1e-9 * t_end_s,
            "{name} ends at t_end"
        );
        assert!(
            history.windows(2).all(|w| w[1].t_s > w[0].t_s),
            "{name}: time increases"
        );
        let peak = record.peak_g.unwrap();
        let (i, sampled) = history.iter().map(|s| s.accel_g).enumerate().fold(
            (0, f64::NEG_INFINITY),
            |b, (i, a)| if a > b.1 { (i, a) } else { b },
        );
        // 4,000 intervals sample a peak of width ~1 ms to well under 0.1 %; never above it.
        assert!(
            sampled <= peak * (1.0 + 1e-9),
            "{name}: sampled {sampled} above peak {peak}"
        );
        assert!(
            sampled > peak * (1.0 - 1e-3),
            "{name}: sampled {sampled} vs peak {peak}"
        );
        let t_peak = record.t_peak_s.unwrap();
        assert!(
            (history[i].t_s - t_peak).abs() < 2.0 * t_end_s / 4000.0,
            "{name}"
        );
        // Velocity falls from V0; depth grows.
        assert!(
            (history[0].velocity_m_s - case.velocity_m_s).abs() < 1e-9,
            "{name}"
        );
        assert!(
            history.windows(2).all(|w| w[1].depth_m >= w[0].depth_m),
            "{name}"
        );
        let shell = name.starts_with("shell");
        assert_eq!(history[10].deflection_m.is_some(), shell, "{name}");
        if shell {
            // The shell's oscillation rides on the rigid body's deceleration (Fig. 12).
            let r = history[i].rigid_accel_g.unwrap();
            assert!(
                r > 0.0 && r < peak,
                "{name}: rigid {r} g under the flexible peak {peak} g"
            );
        }
        let max_pressure = history
            .iter()
            .filter_map(|s| s.pressure_pa)
            .fold(0.0, f64::max);
        assert!(max_pressure > 0.0, "{name}");
    }
}
