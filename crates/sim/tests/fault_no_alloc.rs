//! Proves with a counting global allocator that configured `[[fault]]` injections keep the
//! control period allocation-free: every kind, on the facility it applies to, is scheduled
//! late in the run, and the periods before it (which already take the runner's corrupting
//! path: the reading is copied into the supervisor's input) allocate nothing; then the
//! injected period latches a fault.

mod common;
// The counting allocator of the workspace's own allocation tests.
#[path = "../../core/tests/counting_alloc/mod.rs"]
mod counting_alloc;

use common::scenario_path;
use counting_alloc::{allocations, Counting};
use orbhls_core::hls::Method;
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario;
use orbhls_sim::scenario::config::{FaultInjection, FaultKind};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn periods_with_fault_injections_do_not_allocate() {
    let cases = [
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::NanMeasurement,
            0,
            0.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::PositionOffset,
            0,
            3.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::P0,
            FaultKind::VelocityOffset,
            0,
            3.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::TorqueSpike,
            0,
            5000.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::P1,
            FaultKind::TorqueStep,
            0,
            500.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::NanCommand,
            0,
            0.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::StaleTimestamp,
            0,
            0.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::OutOfOrderTimestamp,
            0,
            0.0,
        ),
        (
            "scenario1_lwr4.toml",
            Method::M1,
            FaultKind::LatePeriod,
            0,
            0.01,
        ),
        (
            "scenario1_vehicle.toml",
            Method::M3,
            FaultKind::VehiclePositionOffset,
            2,
            5.0e3,
        ),
        (
            "scenario1_vehicle.toml",
            Method::M3,
            FaultKind::VehicleTwistOffset,
            0,
            3.0,
        ),
        (
            "scenario1_vehicle.toml",
            Method::M3,
            FaultKind::WrenchSpike,
            1,
            1.0e7,
        ),
        (
            "scenario1_impedance.toml",
            Method::M2,
            FaultKind::VehicleTwistOffset,
            3,
            1.0,
        ),
    ];
    for (name, method, kind, axis, value) in cases {
        let path = scenario_path(name);
        let mut config = scenario::load(&path).unwrap().config;
        config.faults = vec![FaultInjection {
            kind,
            t: 0.3,
            joint: 0,
            axis,
            value,
        }];
        let s = scenario::from_config(&path, config).unwrap();
        let opts = RunOptions {
            method: Some(method),
            ..RunOptions::default()
        };
        let mut runner = Runner::new(&s, &opts).unwrap();
        // The first period fills the command delay line.
        runner.step(0).unwrap();
        let n = allocations(|| {
            for k in 1..300 {
                assert!(
                    !runner.step(k).unwrap(),
                    "{kind:?}: fault before its period"
                );
            }
        });
        assert_eq!(n, 0, "{name} with {kind:?}: {n} allocations");
        assert!(
            runner.step(300).unwrap(),
            "{kind:?} latches a fault in its period"
        );
    }
}
