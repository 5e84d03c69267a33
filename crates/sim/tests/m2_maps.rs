//! Scenario 1 on the impedance vehicle (M2, paper Sec. V-B2) with each of the two vehicle maps,
//! each against the reference orbital robot run with the same OBSW, for the 2 s of arm motion
//! before the push. The 20 kg vehicle body simulates the 105 kg spacecraft, so the two maps
//! must differ (docs/method.md, Theorem 2 and its gap):
//!
//! - the general map makes the vehicle move as the spacecraft would: what is left is the
//!   discretization of the 1 kHz loop (the wrench is held over the period), so the spacecraft
//!   pose error halves when the control period does;
//! - the paper's map (Theorem 2 as printed) leaves the vehicle's own inertia out, so its pose
//!   error is the model gap: it does not shrink with the period and stays far above the
//!   general map's.
//!
//! The sensors are ideal here (no encoder quantization, no noise), so that what remains is
//! the map and the period alone.

mod common;

use common::scenario_path;
use orbhls_core::hls::VehicleMap;
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario;

fn run_map(map: VehicleMap, dt: f64) -> Summary {
    let path = scenario_path("scenario1_impedance.toml");
    let mut c = scenario::load(&path).unwrap().config;
    c.duration = 2.0;
    c.dt = dt;
    c.hls.vehicle_map = map;
    c.sensors.encoder_resolution = 0.0;
    c.sensors.encoder_noise = 0.0;
    c.sensors.ft_force_noise = 0.0;
    c.sensors.ft_torque_noise = 0.0;
    let s = scenario::from_config(&path, c).unwrap();
    run(&s, &RunOptions::default()).unwrap()
}

#[test]
fn the_general_map_converges_with_the_period_and_the_paper_map_keeps_its_gap() {
    let general = [
        run_map(VehicleMap::General, 1e-3),
        run_map(VehicleMap::General, 5e-4),
    ];
    let paper = [
        run_map(VehicleMap::Paper, 1e-3),
        run_map(VehicleMap::Paper, 5e-4),
    ];
    let pos = |s: &Summary| s.tracking_error.base_position_max;
    let rot = |s: &Summary| s.tracking_error.base_rotation_max;
    for (name, s) in [("general", &general), ("paper", &paper)] {
        println!(
            "{name}: position {:e} -> {:e} m, rotation {:e} -> {:e} rad (1 ms -> 0.5 ms)",
            pos(&s[0]),
            pos(&s[1]),
            rot(&s[0]),
            rot(&s[1])
        );
    }
    // Measured, general map: 5.96e-5 -> 3.05e-5 m and 1.64e-3 -> 8.2e-4 rad (ratios 0.51,
    // 0.50: first order in the period).
    for f in [pos, rot] {
        let ratio = f(&general[1]) / f(&general[0]);
        assert!((0.4..0.6).contains(&ratio), "general map: ratio {ratio}");
    }
    assert!(pos(&general[0]) < 1.2e-4 && rot(&general[0]) < 3.3e-3);
    // Measured, paper map: 5.73e-4 -> 6.24e-4 m and 0.0242 -> 0.0242 rad: the model gap.
    for f in [pos, rot] {
        let ratio = f(&paper[1]) / f(&paper[0]);
        assert!(
            ratio > 0.9,
            "paper map: ratio {ratio}, not a discretization error"
        );
    }
    assert!(rot(&paper[1]) > 0.01, "paper map: {:e}", rot(&paper[1]));
    // At 0.5 ms the paper map's errors are 20 and 30 times the general map's.
    assert!(pos(&paper[1]) > 10.0 * pos(&general[1]));
    assert!(rot(&paper[1]) > 10.0 * rot(&general[1]));
}
