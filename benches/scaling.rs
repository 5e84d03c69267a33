//! Scaling of the recursive algorithms with the number of joints: serial chains and binary
//! trees of 7, 14, 28 and 56 revolute joints, fixed and floating base, with seeded random
//! link inertias, joint axes and placements.
//!
//! Run: `cargo bench --bench scaling`, then `python3 scripts/plot_scaling.py` for the log-log
//! plot and the fitted slopes (`docs/scaling.md`). Results land in
//! `target/criterion/scaling_<algorithm>/<topology>_<base>/<joints>/`.
//!
//! The time measured is the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`, on 64-bit Linux;
//! wall-clock time elsewhere): on a shared machine it leaves out the time spent waiting for a
//! core, which would otherwise bend the slopes.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Bencher, BenchmarkId, Criterion};
use orbhls::algorithms::{aba, crba, frame_jacobian, rnea};
use orbhls::spatial::{exp_so3, Mat3, Vec3};
use orbhls::{Data, Inertia, JointKind, JointLimits, Model, ModelBuilder, Root, Se3};

/// Joint counts of the study.
const SIZES: [usize; 4] = [7, 14, 28, 56];

// The thread's CPU clock, shared with examples/batch_throughput.rs.
#[path = "common/thread_cpu_time.rs"]
mod thread_cpu_time;

use thread_cpu_time::thread_cpu_time;

/// Times `f` by the thread's CPU time (wall-clock time where that is not available).
fn cpu_iter<T>(b: &mut Bencher<'_>, mut f: impl FnMut() -> T) {
    b.iter_custom(|iters| {
        let (wall, cpu) = (Instant::now(), thread_cpu_time());
        for _ in 0..iters {
            black_box(f());
        }
        match (cpu, thread_cpu_time()) {
            (Some(start), Some(end)) => end.saturating_sub(start),
            _ => wall.elapsed(),
        }
    })
}

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn vec3(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
    fn rotation(&mut self) -> Mat3 {
        exp_so3(&self.vec3(-3.0, 3.0))
    }
    /// A physically consistent inertia: principal moments of a solid ellipsoid.
    fn inertia(&mut self) -> Inertia {
        let m = self.uniform(0.5, 5.0);
        let (a, b, c) = (
            self.uniform(0.05, 0.3),
            self.uniform(0.05, 0.3),
            self.uniform(0.05, 0.3),
        );
        let d = Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 5.0);
        let r = self.rotation();
        Inertia::from_com(
            m,
            self.vec3(-0.1, 0.1),
            r * Mat3::from_diagonal(&d) * r.transpose(),
        )
    }
}

/// How the joints are connected.
#[derive(Clone, Copy)]
enum Topology {
    /// Link `i` hangs from link `i - 1`: depth `n`.
    Chain,
    /// Link `i` hangs from link `i / 2` (heap order), link 1 from the root: depth about
    /// `log2 n`.
    Tree,
}

impl Topology {
    fn name(self) -> &'static str {
        match self {
            Topology::Chain => "chain",
            Topology::Tree => "tree",
        }
    }
    fn parent(self, i: usize) -> usize {
        match self {
            Topology::Chain => i - 1,
            Topology::Tree => i / 2,
        }
    }
}

/// `n` revolute joints about random axes, each link placed 0.1-0.3 m from its parent's
/// joint with a random orientation; a frame `ee` on the last link (the deepest for a chain,
/// a leaf for a tree).
fn model(topology: Topology, n: usize, root: Root, seed: u64) -> Model {
    let mut rng = Rng(seed);
    let root_inertia = match root {
        Root::Floating => rng.inertia(),
        Root::Fixed => Inertia::zero(),
    };
    let mut b = ModelBuilder::new("synthetic", "l0", root, root_inertia).expect("root");
    for i in 1..=n {
        let axis = rng.vec3(-1.0, 1.0) + Vec3::z();
        let origin = Se3::new(
            rng.rotation(),
            Vec3::new(0.0, 0.0, rng.uniform(0.1, 0.3)) + rng.vec3(-0.05, 0.05),
        );
        b.add_joint(
            &format!("l{}", topology.parent(i)),
            &format!("j{i}"),
            JointKind::Revolute { axis },
            origin,
            &format!("l{i}"),
            rng.inertia(),
            JointLimits::default(),
        )
        .expect("joint");
    }
    b.add_frame(&format!("l{n}"), "ee", Se3::identity())
        .expect("frame");
    b.build().expect("model")
}

fn bench_model(c: &mut Criterion, topology: Topology, root: Root) {
    let base_name = match root {
        Root::Fixed => "fixed",
        Root::Floating => "floating",
    };
    let id = format!("{}_{base_name}", topology.name());
    for (s, &n) in SIZES.iter().enumerate() {
        let m = model(topology, n, root, 0x5CA1_1AB1 + s as u64);
        let mut data = Data::new(&m);
        let mut rng = Rng(42 + n as u64);
        let nv = m.nv();
        let q: Vec<f64> = (0..m.nq()).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let v: Vec<f64> = (0..nv).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let a: Vec<f64> = (0..nv).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let base = Se3::identity();
        let ee = m.frame_id("ee").expect("ee");
        let param = BenchmarkId::new(&id, n);
        c.benchmark_group("scaling_rnea")
            .bench_with_input(param.clone(), &n, |b, _| {
                cpu_iter(b, || {
                    rnea(
                        &m,
                        &mut data,
                        &base,
                        black_box(&q),
                        black_box(&v),
                        black_box(&a),
                    )
                    .expect("rnea")
                })
            });
        c.benchmark_group("scaling_crba")
            .bench_with_input(param.clone(), &n, |b, _| {
                cpu_iter(b, || crba(&m, &mut data, black_box(&q)).expect("crba"))
            });
        c.benchmark_group("scaling_aba")
            .bench_with_input(param.clone(), &n, |b, _| {
                cpu_iter(b, || {
                    aba(
                        &m,
                        &mut data,
                        &base,
                        black_box(&q),
                        black_box(&v),
                        black_box(&a),
                    )
                    .expect("aba")
                })
            });
        c.benchmark_group("scaling_frame_jacobian")
            .bench_with_input(param, &n, |b, _| {
                cpu_iter(b, || {
                    frame_jacobian(&m, &mut data, black_box(&q), ee).expect("jacobian")
                })
            });
    }
}

fn scaling(c: &mut Criterion) {
    for topology in [Topology::Chain, Topology::Tree] {
        for root in [Root::Fixed, Root::Floating] {
            bench_model(c, topology, root);
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = scaling
}
criterion_main!(benches);
