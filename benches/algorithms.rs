//! Criterion benchmarks of the recursive algorithms on the KUKA LWR-4, fixed base
//! (`assets/lwr4.urdf`) and floating base (`assets/orbital_lwr4.urdf`).
//! Run: `cargo bench --bench algorithms`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use orbhls::algorithms::*;
use orbhls::{model_from_urdf_file, Data, Model, Root, Se3};

fn model(file: &str, root: Root) -> Model {
    model_from_urdf_file(
        format!("{}/assets/{file}", env!("CARGO_MANIFEST_DIR")),
        root,
    )
    .expect("asset loads")
}

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let mut data = Data::new(model);
    let nv = model.nv();
    let q: Vec<f64> = (0..model.nq()).map(|i| 0.1 + 0.2 * i as f64).collect();
    let v: Vec<f64> = (0..nv).map(|i| 0.3 - 0.05 * i as f64).collect();
    let a: Vec<f64> = (0..nv).map(|i| -0.2 + 0.07 * i as f64).collect();
    let base = Se3::identity();
    let tool = model.frame_id("tool").unwrap();
    let mut g = c.benchmark_group(label);
    g.bench_function("forward_kinematics", |b| {
        b.iter(|| forward_kinematics(model, &mut data, black_box(&q)).unwrap())
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            rnea(
                model,
                &mut data,
                &base,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .unwrap()
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| crba(model, &mut data, black_box(&q)).unwrap())
    });
    g.bench_function("aba", |b| {
        b.iter(|| {
            aba(
                model,
                &mut data,
                &base,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .unwrap()
        })
    });
    g.bench_function("frame_jacobian", |b| {
        b.iter(|| frame_jacobian(model, &mut data, black_box(&q), tool).unwrap())
    });
    g.bench_function("frame_jacobian_time_derivative", |b| {
        b.iter(|| {
            frame_jacobian_time_derivative(model, &mut data, black_box(&q), black_box(&v), tool)
                .unwrap()
        })
    });
    g.bench_function("generalized_gravity", |b| {
        b.iter(|| generalized_gravity(model, &mut data, &base, black_box(&q)).unwrap())
    });
    g.bench_function("momentum", |b| {
        b.iter(|| momentum(model, &mut data, black_box(&q), black_box(&v)).unwrap())
    });
    if model.is_floating() {
        let qd = v[6..].to_vec();
        g.bench_function("locked_inertia_derivative", |b| {
            b.iter(|| {
                locked_inertia_derivative(model, &mut data, black_box(&q), black_box(&qd)).unwrap()
            })
        });
    }
    g.finish();
}

fn algorithms(c: &mut Criterion) {
    bench_model(c, "lwr4_fixed", &model("lwr4.urdf", Root::Fixed));
    bench_model(
        c,
        "lwr4_floating",
        &model("orbital_lwr4.urdf", Root::Floating),
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = algorithms
}
criterion_main!(benches);
