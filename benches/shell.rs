//! `shell-2dof` on one core at the default tolerance, t_end 15 ms: Bingman's drop-test shells
//! (R = 24 in, E = 10.5e6 psi, h 0.032-0.080 in, 15-60 lb, 5-30 ft/s); and each model again
//! with the crew's dynamic response (`[crew]` at its defaults: the integration followed on
//! to 0.18 s past the peak), named `-crew`; and each model that batches again through
//! `run_batch` (four runs at a time in SIMD lanes), named `-batched`.

use criterion::{Criterion, criterion_group, criterion_main};
use splash_models::shell::cases::drop_test_shells;
use splash_models::{CrewSettings, Model, Shell};

mod common;
use common::{time_batches, time_runs};

fn shell(c: &mut Criterion) {
    let mut g = c.benchmark_group("shell");
    let cases = drop_test_shells(240);
    let crew = Some(CrewSettings::default());
    for (model, suffix) in [
        (Shell::CENTRE_OF_GRAVITY, ""),
        (Shell::LOWER_SURFACE, ""),
        (Shell::CENTRE_OF_GRAVITY.with_crew(crew), "-crew"),
        (Shell::LOWER_SURFACE.with_crew(crew), "-crew"),
    ] {
        let name = format!("{}{suffix}", model.name());
        assert!(
            cases.iter().all(|c| model.run(c).is_ok()),
            "{name}: every case must run"
        );
        time_runs(&mut g, &name, &model, &cases);
        if model.batch() > 1 {
            time_batches(&mut g, &name, &model, &cases);
        }
    }
    g.finish();
}

criterion_group!(benches, shell);
criterion_main!(benches);
