//! Scenario 1 on the fixed-base LWR-4 with its reference run, 2 s of simulated time (the
//! start of the joint motion), integrated by the adaptive pair (the default) and by RKMK4 at
//! the scenario's 4 sub-steps, side by side. One iteration is a whole run from the loaded
//! scenario. Run: `cargo bench --bench integration`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario::{self, config::IntegratorKind};

fn scenario1(c: &mut Criterion) {
    let path = format!(
        "{}/assets/scenarios/scenario1_lwr4.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut group = c.benchmark_group("scenario1_2s");
    group.sample_size(10);
    for (name, kind) in [
        ("adaptive", IntegratorKind::Adaptive),
        ("rkmk4", IntegratorKind::Rkmk4),
    ] {
        let mut config = scenario::load(&path).expect("scenario 1 loads").config;
        config.duration = 2.0;
        config.integrator = kind;
        let s = scenario::from_config(path.as_ref(), config).expect("scenario 1 checks");
        let opts = RunOptions {
            deterministic: true,
            ..RunOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| black_box(run(black_box(&s), &opts).expect("the run succeeds")))
        });
    }
    group.finish();
}

criterion_group!(benches, scenario1);
criterion_main!(benches);
