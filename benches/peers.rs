//! orbhls side of the peer comparison (`benches/peers/run.sh`): the same robots, states
//! (SplitMix64, seed 20261213) and timing loop (median of 31 batches) as the Pinocchio harness,
//! printing `orbhls <name> <median ns>`. Not a criterion benchmark: its numbers are meant to
//! be read next to the peers' from the same run.

use std::hint::black_box;
use std::time::Instant;

use orbhls::algorithms::{aba, crba, frame_jacobian, rnea};
use orbhls::hls::{Hls, HlsConfig, Measurement, ObswCommand, M1};
use orbhls::spatial::Vec3;
use orbhls::{model_from_urdf_file, Data, Force, Model, Motion, Root, Se3};

const STATES: usize = 64;
const BATCHES: usize = 31;

struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// q in [-1, 1], v and a in [-1, 1], tau in [-5, 5], base entries first (as the C++ harness).
fn states(nq: usize, nb: usize) -> Vec<[Vec<f64>; 4]> {
    let mut rng = SplitMix(20261213);
    (0..STATES)
        .map(|_| {
            let q = (0..nq).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let v = (0..nq + nb).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let a = (0..nq + nb).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let tau = (0..nq + nb).map(|_| rng.uniform(-5.0, 5.0)).collect();
            [q, v, a, tau]
        })
        .collect()
}

fn median_ns(per_batch: usize, mut f: impl FnMut(usize)) -> f64 {
    for i in 0..per_batch {
        f(i % STATES);
    }
    let mut t: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t0 = Instant::now();
            for i in 0..per_batch {
                f(i % STATES);
            }
            t0.elapsed().as_nanos() as f64 / per_batch as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[BATCHES / 2]
}

fn bench_model(label: &str, model: &Model) {
    let s = states(model.nq(), model.base_dofs());
    let mut data = Data::new(model);
    let tool = model.frame_id("tool").unwrap();
    let base = Se3::identity();
    let n = 20000;
    let report = |name: &str, ns: f64| println!("orbhls {label}/{name} {ns:.1}");
    report(
        "rnea",
        median_ns(n, |i| {
            rnea(
                model,
                &mut data,
                &base,
                black_box(&s[i][0]),
                &s[i][1],
                &s[i][2],
            )
            .unwrap()
        }),
    );
    report(
        "crba",
        median_ns(n, |i| crba(model, &mut data, black_box(&s[i][0])).unwrap()),
    );
    report(
        "aba",
        median_ns(n, |i| {
            aba(
                model,
                &mut data,
                &base,
                black_box(&s[i][0]),
                &s[i][1],
                &s[i][3],
            )
            .unwrap()
        }),
    );
    report(
        "frame_jacobian",
        median_ns(n, |i| {
            frame_jacobian(model, &mut data, black_box(&s[i][0]), tool).unwrap()
        }),
    );
}

fn main() {
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");
    let fixed = model_from_urdf_file(format!("{assets}/lwr4.urdf"), Root::Fixed).unwrap();
    let floating =
        model_from_urdf_file(format!("{assets}/orbital_lwr4.urdf"), Root::Floating).unwrap();
    bench_model("lwr4_fixed", &fixed);
    bench_model("lwr4_floating", &floating);
    let mut m1 = M1::new(&floating, &fixed, "tool", HlsConfig::default()).unwrap();
    let s = states(7, 0);
    m1.reset(&s[0][0], &s[0][1], &Se3::identity(), &Motion::zero())
        .unwrap();
    let f_e = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros());
    let ns = median_ns(5000, |i| {
        let m = Measurement {
            q: black_box(&s[i][0]),
            qd: &s[i][1],
            f_e,
            vehicle: None,
        };
        let c = ObswCommand {
            tau_hat: &s[i][3],
            f_b_hat: Force::zero(),
        };
        m1.observe(&m).unwrap();
        black_box(m1.step(&m, &c, 1e-3).unwrap());
    });
    println!("orbhls hls/m1_step {ns:.1}");
}
