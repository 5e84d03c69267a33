//! orbhls side of the peer comparison (`benches/peers/run.sh`): the same robots, states
//! (SplitMix64, seed 20261213) and timing loop (median of 31 batches) as the Pinocchio harness,
//! printing `orbhls <name> <median ns>`. Not a criterion benchmark: its numbers are meant to
//! be read next to the peers' from the same run.
//!
//! With `--reference FILE [--gravity G]` it times nothing and instead writes, for every state,
//! the outputs of RNEA, CRBA, ABA, the frame Jacobian and (floating base) the velocity bias,
//! in orbhls's conventions, and the OGFM torques of successive M1 steps, with gravity
//! `(0, 0, -G)` (default 9.81): the peers' harnesses check their own outputs against this
//! file before they time anything.

use std::fmt::Write as _;
use std::hint::black_box;

use orbhls::algorithms::{aba, bias_forces, crba, frame_jacobian, rnea};
use orbhls::hls::{Hls, HlsConfig, Measurement, ObswCommand, M1};
use orbhls::spatial::Vec3;
use orbhls::{model_from_urdf_file, Data, Force, Model, Motion, Root, Se3};

// The states and the timing loop of the dynibo harness, shared so that both are the same.
#[path = "peers/dynibo/src/states.rs"]
mod states;
#[path = "peers/dynibo/src/timing.rs"]
mod timing;

use states::states;
use timing::median_ns;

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
                black_box(&s[i].q),
                &s[i].v,
                &s[i].a,
            )
            .unwrap()
        }),
    );
    report(
        "crba",
        median_ns(n, |i| crba(model, &mut data, black_box(&s[i].q)).unwrap()),
    );
    report(
        "aba",
        median_ns(n, |i| {
            aba(
                model,
                &mut data,
                &base,
                black_box(&s[i].q),
                &s[i].v,
                &s[i].tau,
            )
            .unwrap()
        }),
    );
    report(
        "frame_jacobian",
        median_ns(n, |i| {
            frame_jacobian(model, &mut data, black_box(&s[i].q), tool).unwrap()
        }),
    );
}

/// One reference line: `<label>/<name> <state> <values...>` (matrices column-major), at
/// full precision.
fn reference_line(out: &mut String, label: &str, name: &str, k: usize, values: &[f64]) {
    write!(out, "{label}/{name} {k}").unwrap();
    for x in values {
        write!(out, " {x:e}").unwrap();
    }
    out.push('\n');
}

/// Writes the outputs of every operation on every state of `model` (gravity `(0, 0, -g)`).
fn reference_model(out: &mut String, label: &str, model: &Model, g: f64) {
    let model = model.clone().with_gravity(Vec3::new(0.0, 0.0, -g)).unwrap();
    let s = states(model.nq(), model.base_dofs());
    let mut data = Data::new(&model);
    let tool = model.frame_id("tool").unwrap();
    let base = Se3::identity();
    for (k, states::State { q, v, a, tau }) in s.iter().enumerate() {
        rnea(&model, &mut data, &base, q, v, a).unwrap();
        reference_line(out, label, "rnea", k, data.tau.as_slice());
        crba(&model, &mut data, q).unwrap();
        reference_line(out, label, "crba", k, data.m.as_slice());
        aba(&model, &mut data, &base, q, v, tau).unwrap();
        reference_line(out, label, "aba", k, data.ddq.as_slice());
        frame_jacobian(&model, &mut data, q, tool).unwrap();
        reference_line(out, label, "frame_jacobian", k, data.j.as_slice());
        if model.is_floating() {
            bias_forces(&model, &mut data, q, v).unwrap();
            reference_line(out, label, "bias", k, data.nle.as_slice());
        }
    }
}

/// Writes the OGFM torques of 64 successive M1 steps (one per state, the timed loop's inputs)
/// from a spacecraft at rest at the origin, the OGFM under gravity `(0, 0, -g)`.
fn reference_m1(out: &mut String, floating: &Model, fixed: &Model, g: f64) {
    let fixed = fixed.clone().with_gravity(Vec3::new(0.0, 0.0, -g)).unwrap();
    let mut m1 = M1::new(floating, &fixed, "tool", HlsConfig::default()).unwrap();
    let s = states(7, 0);
    m1.reset(&s[0].q, &s[0].v, &Se3::identity(), &Motion::zero())
        .unwrap();
    let f_e = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros());
    for (k, states::State { q, v: qd, tau, .. }) in s.iter().enumerate() {
        let m = Measurement {
            q,
            qd,
            f_e,
            vehicle: None,
        };
        let c = ObswCommand {
            tau_hat: tau,
            f_b_hat: Force::zero(),
        };
        m1.observe(&m).unwrap();
        let cmd = m1.step(&m, &c, 1e-3).unwrap();
        reference_line(out, "hls", "m1_step", k, cmd.tau.as_slice());
    }
}

fn main() {
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/assets");
    let fixed = model_from_urdf_file(format!("{assets}/lwr4.urdf"), Root::Fixed).unwrap();
    let floating =
        model_from_urdf_file(format!("{assets}/orbital_lwr4.urdf"), Root::Floating).unwrap();
    let args: Vec<String> = std::env::args().collect();
    let value_of = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
    };
    if let Some(path) = value_of("--reference") {
        let g = value_of("--gravity").map_or(9.81, |g| g.parse().expect("--gravity G"));
        let mut out = String::new();
        reference_model(&mut out, "lwr4_fixed", &fixed, g);
        reference_model(&mut out, "lwr4_floating", &floating, g);
        reference_m1(&mut out, &floating, &fixed, g);
        std::fs::write(path, out).expect("writing the reference file");
        return;
    }
    bench_model("lwr4_fixed", &fixed);
    bench_model("lwr4_floating", &floating);
    let mut m1 = M1::new(&floating, &fixed, "tool", HlsConfig::default()).unwrap();
    let s = states(7, 0);
    m1.reset(&s[0].q, &s[0].v, &Se3::identity(), &Motion::zero())
        .unwrap();
    let f_e = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::zeros());
    let ns = median_ns(5000, |i| {
        let m = Measurement {
            q: black_box(&s[i].q),
            qd: &s[i].v,
            f_e,
            vehicle: None,
        };
        let c = ObswCommand {
            tau_hat: &s[i].tau,
            f_b_hat: Force::zero(),
        };
        m1.observe(&m).unwrap();
        black_box(m1.step(&m, &c, 1e-3).unwrap());
    });
    println!("orbhls hls/m1_step {ns:.1}");
}
