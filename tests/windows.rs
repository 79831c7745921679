//! A peak is never cut off by the time window and reported as valid: without `t_end` every
//! model integrates until its deceleration has passed its peak, and a study's own `t_end`
//! that ends before a peak makes the run `truncated`, with what to raise.
//!
//! The case is `studies/crew-5g.toml` (a pitched capsule, where a 15 ms window ends before
//! the peak of a third of the landings) on fewer points.

mod common;
use common::root;

use splash_core::{Model, RunError, Status};
use splash_runner::run_guarded;
use splash_study::Study;

/// crew-5g on 400 points, with its `[solver]` replaced by `solver`.
fn crew(solver: &str) -> Study {
    let text = std::fs::read_to_string(root().join("studies/crew-5g.toml")).unwrap();
    let head = text.split("[solver]").next().unwrap();
    let text = head
        .replace("samples = 20000", "samples = 400")
        .replace("batch = 2500", "batch = 100")
        + solver;
    Study::from_toml_str(&text, &root().join("studies")).unwrap()
}

/// Every run of `study`: (point, model index, outcome).
fn runs(study: &Study) -> Vec<(u64, usize, Result<splash_core::Record, RunError>)> {
    let models: Vec<&dyn Model> = study.built_models().iter().map(|m| &**m).collect();
    (0..study.n_points())
        .flat_map(|i| {
            let case = study.point(i);
            models
                .iter()
                .enumerate()
                .map(|(m, model)| (i, m, run_guarded(*model, &case)))
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn without_t_end_every_peak_is_inside_the_window_and_matches_a_long_one() {
    let auto = runs(&crew(""));
    let long = runs(&crew("[solver]\nt_end = \"150 ms\"\n"));
    let mut extended = 0;
    for ((i, m, a), (_, _, l)) in auto.iter().zip(&long) {
        let a = a
            .as_ref()
            .unwrap_or_else(|e| panic!("point {i} model {m}: {e}"));
        let l = l.as_ref().unwrap();
        let (pa, pl) = (a.peak_g.unwrap(), l.peak_g.unwrap());
        // The same peak as a window ten times longer than any of these needs, to the
        // quadrature's tolerance.
        assert!(
            (pa - pl).abs() <= 1e-7 * pl,
            "point {i} model {m}: peak_g {pa} with the automatic window, {pl} over 150 ms"
        );
        // A maximum is flat: its place is known to about the square root of its value's
        // tolerance.
        let (t, tl) = (a.t_peak_s.unwrap(), l.t_peak_s.unwrap());
        assert!(
            (t - tl).abs() <= 1e-4 * t,
            "point {i}: t_peak {t} against {tl}"
        );
        extended += usize::from(t > 0.015);
    }
    // Not vacuous: many of these peaks come after the first window (15 ms).
    assert!(
        extended > auto.len() / 10,
        "{extended} of {} peaks after 15 ms",
        auto.len()
    );
}

#[test]
fn a_t_end_before_the_peak_makes_the_run_truncated_with_what_to_raise() {
    let fixed = runs(&crew("[solver]\nt_end = \"15 ms\"\n"));
    let long = runs(&crew("[solver]\nt_end = \"150 ms\"\n"));
    let mut truncated = 0;
    for ((i, _, f), (_, _, l)) in fixed.iter().zip(&long) {
        let t_peak = l.as_ref().unwrap().t_peak_s.unwrap();
        match f {
            Ok(r) => {
                assert!(
                    t_peak < 0.015,
                    "point {i}: ok, but its peak is at {t_peak} s"
                );
                assert!(r.t_peak_s.unwrap() < 0.015);
            }
            Err(e) => {
                assert_eq!(e.status(), Status::Truncated, "point {i}: {e}");
                let text = e.to_string();
                assert!(
                    text.contains("t_end = 15 ms") && text.contains("raise [solver] t_end"),
                    "{text}"
                );
                truncated += 1;
            }
        }
    }
    assert!(truncated > 0, "the 15 ms window cuts some peaks off");
}

#[test]
fn the_automatic_window_stops_at_its_cap_as_truncated() {
    // A 5 ms cap is shorter than most of these peaks.
    let capped = runs(&crew("[solver]\nt_max = \"5 ms\"\n"));
    let e = capped
        .iter()
        .find_map(|(_, _, r)| r.as_ref().err())
        .expect("some peaks come after 5 ms");
    assert_eq!(e.status(), Status::Truncated);
    assert!(e.to_string().contains("raise [solver] t_max"), "{e}");
}

#[test]
fn check_says_which_window_each_model_uses() {
    let auto = crew("");
    let w = auto.windows();
    assert_eq!(w.len(), 2);
    assert!(w[0].1.starts_with("automatic: 15 ms"), "{:?}", w);
    assert!(w[0].1.contains("t_max = 1000 ms"), "{:?}", w);
    let fixed = crew("[solver]\nt_end = \"150 ms\"\n");
    assert!(fixed.windows()[1].1.starts_with("t_end = 150 ms, fixed"));
}

/// A run's time history is drawn over the window its outputs came from: its largest
/// deceleration is the record's peak_g, however long the window had to grow (drop 3 of the
/// thesis peaks at 29 ms, after the first 15 ms window).
#[test]
fn a_history_covers_the_window_its_peak_came_from() {
    let study = Study::from_path(&root().join("studies/bingman-drop-tests.toml")).unwrap();
    let mut extended = 0;
    for (name, model) in study.models().iter().zip(study.built_models()) {
        for i in 0..study.n_points() {
            let case = study.point(i);
            let record = model.run(&case).unwrap();
            let history = model.history(&case, 4001).unwrap().unwrap();
            let (peak, t_peak) = (record.peak_g.unwrap(), record.t_peak_s.unwrap());
            let end = history.last().unwrap().t_s;
            assert!(
                end >= t_peak,
                "{name} point {i}: history ends at {end} s, peak at {t_peak} s"
            );
            let drawn = history.iter().map(|s| s.accel_g).fold(f64::MIN, f64::max);
            assert!(
                (drawn - peak).abs() <= 0.01 * peak,
                "{name} point {i}: the history's largest {drawn} g against peak_g {peak} g"
            );
            extended += usize::from(t_peak > 0.015);
        }
    }
    assert!(extended > 0, "some peak comes after the first window");
}
