//! dynibo side of the peer comparison (benches/peers/run.sh): the same robots, states
//! (SplitMix64, seed 20261213) and timing loop (median of 31 batches) as the orbhls and
//! Pinocchio harnesses, printing `dynibo <name> <median ns>`. Before timing, every operation
//! is checked against the outputs orbhls writes for the same states; a disagreement beyond
//! 1e-9 relative stops the run.
//!
//! Usage: orbhls-peer-dynibo LWR4.urdf ORBITAL_LWR4.urdf ORBHLS_REFERENCE.txt

mod arm;
mod check;
mod convert;
mod m1;
mod states;
mod timing;

use std::hint::black_box;
use std::process::ExitCode;

use nalgebra::Vector6;

use crate::arm::{Arm, FixedArm, FloatingArm};
use crate::check::{check, check_m1, Reference};
use crate::m1::M1Dynibo;
use crate::states::states;
use crate::timing::median_ns;

fn bench_model(label: &str, arm: &mut impl Arm) {
    let n = 20000;
    let report = |name: &str, ns: f64| println!("dynibo {label}/{name} {ns:.1}");
    report("rnea", median_ns(n, |i| arm.rnea(i)));
    report("crba", median_ns(n, |i| arm.crba(i)));
    report("aba", median_ns(n, |i| arm.aba(i)));
    report("frame_jacobian", median_ns(n, |i| arm.frame_jacobian(i)));
}

fn run(args: &[String]) -> Result<(), String> {
    let [_, fixed_urdf, floating_urdf, reference] = args else {
        return Err(
            "usage: orbhls-peer-dynibo LWR4.urdf ORBITAL_LWR4.urdf ORBHLS_REFERENCE.txt".into(),
        );
    };
    let err = |e: dynibo::Error| e.to_string();
    let mut fixed = FixedArm::new(fixed_urdf).map_err(err)?;
    let mut floating = FloatingArm::new(floating_urdf).map_err(err)?;
    let reference = Reference::read(reference)?;
    check("lwr4_fixed", &mut fixed, &reference)?;
    check("lwr4_floating", &mut floating, &reference)?;
    check_m1(
        &mut M1Dynibo::new(floating_urdf, fixed_urdf).map_err(err)?,
        &reference,
    )?;

    bench_model("lwr4_fixed", &mut fixed);
    bench_model("lwr4_floating", &mut floating);
    let mut m1 = M1Dynibo::new(floating_urdf, fixed_urdf).map_err(err)?;
    let s = states(7, 0);
    let fe = Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 0.0);
    let ns = median_ns(5000, |i| {
        let tau = m1
            .step(black_box(&s[i].q), &s[i].v, &s[i].tau, &fe, 1e-3)
            .unwrap();
        black_box(tau);
    });
    println!("dynibo hls/m1_step {ns:.1}");
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("orbhls-peer-dynibo: {e}");
            ExitCode::FAILURE
        }
    }
}
