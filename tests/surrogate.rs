//! `splash surrogate fit` and the `sph-surrogate` model end to end, with a cheap stand-in for
//! SPH: rigid-wagner as the model fitted to, over rigid-vk, on a 2-D wedge swept in velocity
//! and weight, so the surrogate's predictions can be checked against the model it learned at
//! points it never saw. (The real use, `--model sph`, differs only in the runs' cost.)

use splash_output::{Column, read_columns};
use std::path::{Path, PathBuf};
use std::process::Command;

fn splash(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_splash"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: &std::process::Output) -> String {
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "{text}");
    text
}

fn f64s(path: &Path, name: &str) -> Vec<Option<f64>> {
    match read_columns(path, &[name]).unwrap().remove(0) {
        Column::F64(v) => v,
        c => panic!("{name}: {c:?}"),
    }
}

const BODY: &str = "[body]\nshape = \"wedge\"\ndeadrise = \"20 deg\"\nlength = \"1 m\"\n";

fn study(dir: &Path, name: &str, models: &str, design: &str, extra: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "name = \"{name}\"\nseed = 2\nmodels = [{models}]\n{BODY}{design}\n[parameters]\n\
             velocity = {{ min = \"2 m/s\", max = \"6 m/s\" }}\nweight = {{ min = \"40 kg\", max = \"80 kg\" }}\n{extra}"
        ),
    )
    .unwrap();
    path
}

#[test]
fn a_fitted_surrogate_predicts_its_model_between_the_training_points() {
    let dir = std::env::temp_dir().join(format!("splash-surrogate-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.to_str().unwrap();
    let train = study(
        &dir,
        "train",
        "\"rigid-wagner\", \"rigid-vk\"",
        "[design]\nkind = \"lhs\"\nsamples = 60",
        "",
    );
    ok(&splash(&[
        "run",
        train.to_str().unwrap(),
        "--out",
        out,
        "--quiet",
    ]));
    let fit = dir.join("fit.toml");
    let said = ok(&splash(&[
        "surrogate",
        "fit",
        dir.join("train/runs.parquet").to_str().unwrap(),
        "--model",
        "rigid-wagner",
        "--out",
        fit.to_str().unwrap(),
    ]));
    assert!(said.contains("leave-one-out error"), "{said}");
    let text = std::fs::read_to_string(&fit).unwrap();
    assert!(text.contains("shape = \"wedge\"") && text.contains("column = \"velocity_m_s\""));

    // New points (another seed and design) through the surrogate and the model it learned.
    let check = study(
        &dir,
        "check",
        "\"sph-surrogate\", \"rigid-wagner\"",
        "[design]\nkind = \"mc\"\nsamples = 40",
        "[surrogate]\nfile = \"fit.toml\"\n",
    );
    ok(&splash(&[
        "run",
        check.to_str().unwrap(),
        "--out",
        out,
        "--quiet",
    ]));
    let runs = dir.join("check/runs.parquet");
    let peak = f64s(&runs, "peak_g");
    let worst = peak
        .chunks(2)
        .map(|p| (p[0].unwrap() / p[1].unwrap()).ln().abs())
        .fold(0.0, f64::max);
    // The wedge's Wagner/von Karman ratio is a constant (pi/2)^2 for a constant-velocity
    // entry and varies gently with the mass ratio in a drop: a low-degree fit holds it to 1 %.
    assert!(worst < 0.01, "worst log error {worst}");
    assert!(worst > 0.0);

    // Outside the training box: invalid rows that say why, the batch going on.
    let outside = study(
        &dir,
        "outside",
        "\"sph-surrogate\"",
        "[design]\nkind = \"grid\"",
        "[surrogate]\nfile = \"fit.toml\"\n",
    );
    let t = std::fs::read_to_string(&outside).unwrap().replace(
        "velocity = { min = \"2 m/s\", max = \"6 m/s\" }\nweight = { min = \"40 kg\", max = \"80 kg\" }",
        "velocity = { levels = [\"4 m/s\", \"9 m/s\"] }\nweight = \"60 kg\"",
    );
    std::fs::write(&outside, t).unwrap();
    let o = splash(&["run", outside.to_str().unwrap(), "--out", out, "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    let cols = read_columns(&dir.join("outside/runs.parquet"), &["status", "message"]).unwrap();
    let (status, message) = (cols[0].as_text(), cols[1].as_text());
    assert_eq!(status, ["ok", "invalid"]);
    assert!(message[1].contains("velocity_m_s = 9") && message[1].contains("training range"));

    // A runs table without the base model cannot be fitted: bad input, named.
    let o = splash(&[
        "surrogate",
        "fit",
        dir.join("outside/runs.parquet").to_str().unwrap(),
        "--model",
        "rigid-wagner",
        "--out",
        dir.join("nope.toml").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("rigid-vk"));
    assert!(!dir.join("nope.toml").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scaling_measures_every_thread_count_and_draws_the_speedup() {
    let dir = std::env::temp_dir().join(format!("splash-scaling-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let s = study(
        &dir,
        "scale",
        "\"rigid-vk\"",
        "[design]\nkind = \"lhs\"\nsamples = 20000",
        "",
    );
    let said = ok(&splash(&[
        "scaling",
        s.to_str().unwrap(),
        "--threads",
        "1,2",
        "--repeat",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]));
    assert!(said.contains("efficiency"), "{said}");
    let table = dir.join("scale/scaling.parquet");
    let threads = read_columns(&table, &["threads"]).unwrap()[0].as_f64();
    assert_eq!(threads, [1.0, 2.0]);
    let speedup = f64s(&table, "speedup");
    let efficiency = f64s(&table, "efficiency");
    assert_eq!(speedup[0], Some(1.0));
    assert!((efficiency[1].unwrap() - speedup[1].unwrap() / 2.0).abs() < 1e-12);
    // The machine's ceiling, measured with independent processes: 1 at one thread, and the
    // efficiency is given as a fraction of it.
    let (ceiling, of_ceiling) = (f64s(&table, "ceiling"), f64s(&table, "of_ceiling"));
    assert_eq!(ceiling[0], Some(1.0));
    assert!(
        ceiling[1].unwrap() > 0.0 && ceiling[1].unwrap() < 2.0,
        "{ceiling:?}"
    );
    assert!((of_ceiling[1].unwrap() - efficiency[1].unwrap() / ceiling[1].unwrap()).abs() < 1e-12);
    assert!(said.contains("ceiling"), "{said}");
    assert!(
        std::fs::metadata(dir.join("scale/scaling.png"))
            .unwrap()
            .len()
            > 10_000
    );
    // The scratch runs are gone; only the table and the figure stay.
    assert!(!dir.join("scale/.scaling").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
