//! Criterion benchmarks of one control period of each HLS modality on the KUKA LWR-4
//! (orbital robot `assets/orbital_lwr4.urdf`; fixed-base OGFM `assets/lwr4.urdf`; the
//! vehicle-manipulator is the same arm on the 105 kg body). One iteration is `observe`
//! followed by `step`, the whole per-period cost, at joint positions that alternate between
//! two nearby measurements (so that every period decouples anew, as on a facility). Run: `cargo bench --bench hls`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use orbhls::hls::{
    Baseline, BaselineKind, Hls, HlsConfig, Measurement, ObswCommand, VehicleMap,
    VehicleMeasurement, M1, M2, M3,
};
use orbhls::spatial::Vec3;
use orbhls::{model_from_urdf_file, Force, Model, Motion, Root, Se3};

fn model(file: &str, root: Root) -> Model {
    model_from_urdf_file(
        format!("{}/assets/{file}", env!("CARGO_MANIFEST_DIR")),
        root,
    )
    .expect("asset loads")
}

fn hls_steps(c: &mut Criterion) {
    let orbital = model("orbital_lwr4.urdf", Root::Floating);
    let ogfm = model("lwr4.urdf", Root::Fixed);
    let vm = orbital.clone();
    let cfg = HlsConfig::default();
    let paper = HlsConfig {
        vehicle_map: VehicleMap::Paper,
        ..cfg
    };
    let all: Vec<(&str, Box<dyn Hls>)> = vec![
        (
            "m1",
            Box::new(M1::new(&orbital, &ogfm, "tool", cfg).unwrap()),
        ),
        (
            "m2_general",
            Box::new(M2::new(&orbital, &vm, "tool", cfg).unwrap()),
        ),
        (
            "m2_paper",
            Box::new(M2::new(&orbital, &vm, "tool", paper).unwrap()),
        ),
        ("m3", Box::new(M3::new(&orbital, &vm, "tool", cfg).unwrap())),
        (
            "p0",
            Box::new(Baseline::new(BaselineKind::P0, &orbital, &ogfm, "tool", cfg).unwrap()),
        ),
        (
            "p1",
            Box::new(Baseline::new(BaselineKind::P1, &orbital, &ogfm, "tool", cfg).unwrap()),
        ),
    ];
    let q = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    let qd = [0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.05];
    let tau = [0.5; 7];
    let vehicle = VehicleMeasurement {
        pose: Se3::identity(),
        twist: Motion::new(Vec3::new(0.01, 0.0, 0.0), Vec3::zeros()),
    };
    let q_next = [0.2001, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    let m = Measurement {
        q: &q,
        qd: &qd,
        f_e: Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros()),
        vehicle: Some(vehicle),
    };
    let m_next = Measurement { q: &q_next, ..m };
    let cmd = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    let mut g = c.benchmark_group("hls_step_lwr4");
    for (name, mut hls) in all {
        hls.reset(&q, &qd, &Se3::identity(), &Motion::zero())
            .unwrap();
        let mut k = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                let m = [&m, &m_next][k % 2];
                hls.observe(black_box(m)).unwrap();
                black_box(hls.step(black_box(m), black_box(&cmd), 1e-3).unwrap());
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = hls_steps
}
criterion_main!(benches);
