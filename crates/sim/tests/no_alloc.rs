//! Proves with a counting global allocator that a control period of every shipped scenario
//! (sensing, observe, the OBSW, the HLS step, the plant's integration, the reference run and
//! the metrics) allocates nothing once the run is built; without a log, as in a real-time loop.

mod common;
// The counting allocator of the workspace's own allocation tests.
#[path = "../../core/tests/counting_alloc/mod.rs"]
mod counting_alloc;

use common::scenario_path;
use counting_alloc::{allocations, Counting};
use orbhls_core::hls::Method;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_control_period_does_not_allocate() {
    let cases = [
        ("scenario1_lwr4.toml", Method::M1),
        ("scenario1_lwr4.toml", Method::P0),
        ("scenario1_lwr4.toml", Method::P1),
        ("scenario1_vehicle.toml", Method::M3),
        ("scenario1_vehicle.toml", Method::P1),
        ("scenario2_vehicle.toml", Method::M3),
        ("scenario1_impedance.toml", Method::M2),
    ];
    for (name, method) in cases {
        let s = scenario::load(scenario_path(name)).unwrap();
        let opts = RunOptions {
            method: Some(method),
            ..RunOptions::default()
        };
        let mut runner = Runner::new(&s, &opts).unwrap();
        // The first period fills the command delay line.
        runner.step(0).unwrap();
        let n = allocations(|| {
            for k in 1..400 {
                runner.step(k).unwrap();
            }
        });
        assert_eq!(n, 0, "{name} with {}: {n} allocations", method.name());
    }
}
