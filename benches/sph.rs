//! `splash-sph` throughput on one core: particle-steps per second on the 2-D dam break of
//! PySPH's `dam_break_2d` (a 1 m x 2 m column in a 4 m x 4 m tank, dx = 0.03 m), the baseline
//! `benches/baselines/pysph_dam_break.py` runs. Each iteration takes STEPS steps from the
//! same state, the collapsing column at T = t sqrt(2 g / a) = 1.5 (the surge running along the
//! floor), so every iteration does the same work; elements are water particle-steps (the
//! boundary particles are extra, as in PySPH's count of fluid particles).

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use splash_sph::{Scene, Simulation, SphParams};
use std::hint::black_box;

const STEPS: u64 = 100;

fn dam_break(c: &mut Criterion) {
    // One worker, and the steps run on it (`install`): the solver's parallel loops then run
    // where they run in a sweep, inside the pool, instead of being handed from criterion's
    // thread to the worker and back several times a step (a thread wake-up each, which cost a
    // quarter of the time measured from outside the pool).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let scene = Scene::dam_break(1.0, 4.0, 4.0, 0.03);
    let start = pool.install(|| {
        let mut sim = Simulation::new(&scene, &SphParams::default()).expect("dam break");
        sim.run_until(1.5 / (2.0f64 * 9.81).sqrt())
            .expect("dam break to T = 1.5");
        sim
    });
    let mut g = c.benchmark_group("sph");
    g.sample_size(20);
    g.throughput(Throughput::Elements(start.fluid_count() as u64 * STEPS));
    g.bench_function("dam_break_2d/dx-0.03/one-thread", |b| {
        b.iter_batched(
            || start.clone(),
            |mut sim| {
                pool.install(|| {
                    for _ in 0..STEPS {
                        sim.step().expect("dam break step");
                    }
                    black_box(sim.time())
                })
            },
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, dam_break);
criterion_main!(benches);
