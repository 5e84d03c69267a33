//! The passivity observer and controller on a stiff contact with delay: the end-effector on
//! the admittance vehicle hits the 1e5 N/m client of `stiff_client_vehicle.toml` with the
//! vehicle's set-points 5 RSI cycles (20 ms) late. The observer at the port between the
//! simulated spacecraft and the vehicle sees the energy the vehicle's lag creates; the
//! controller keeps what the port created, after its damping, at zero in every period (while
//! its limit does not bind), and the restitution of the bounces stays the reference's.

mod common;

use common::scenario_path;
use orbhls_core::hls::{Compensation, PassivityState};
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario;

/// The observer of every period of the first 1.45 s (two bounces), and the summary's
/// restitutions of the first two contacts (HLS, reference).
fn run(compensation: Compensation) -> (Vec<PassivityState>, Vec<(f64, f64)>) {
    let mut s = scenario::load(scenario_path("stiff_client_vehicle.toml")).unwrap();
    s.config.duration = 1.45;
    s.config.facility.vehicle.delay_cycles = 5;
    s.config.hls.compensation = compensation;
    s.config.hls.vehicle_delay = 0.020;
    let mut states = Vec::new();
    let summary = Runner::new(&s, &RunOptions::default())
        .unwrap()
        .run_with(|_| {}, |r| states.push(r.passivity.unwrap()))
        .unwrap();
    assert!(summary.faults.is_empty(), "{:?}", summary.faults);
    let e = summary
        .contacts
        .iter()
        .take(2)
        .map(|c| {
            let r = c.reference.as_ref().unwrap();
            (c.hls.restitution.unwrap(), r.restitution.unwrap())
        })
        .collect();
    (states, e)
}

#[test]
fn the_controller_dissipates_what_the_delayed_vehicle_creates_at_its_port() {
    let (free, e_free) = run(Compensation::None);
    let (damped, e_damped) = run(Compensation::Passivity);
    assert_eq!(e_free.len(), 2, "two bounces in the window");
    // Uncompensated, the vehicle's lag creates energy at the port: W_v goes negative.
    let worst_free = free.iter().map(|p| p.port_observed).fold(0.0, f64::min);
    assert!(
        worst_free < -5e-5,
        "uncompensated W_v only reaches {worst_free:e} J"
    );
    assert!(free.iter().all(|p| p.port_damping == 0.0));
    // With the controller, in every period the port's balance after the damping is not below
    // zero, unless the damping hit its limit (`β_max` = 200/s here, or 1/h).
    for (k, p) in damped.iter().enumerate() {
        let limited = p.port_damping >= 200.0;
        assert!(
            p.port_observed >= -1e-12 || limited,
            "period {k}: W_v = {:e} J with damping {} 1/s",
            p.port_observed,
            p.port_damping
        );
    }
    let dissipated = damped.last().unwrap().port_dissipated;
    eprintln!("uncompensated W_v min {worst_free:e} J, dissipated {dissipated:e} J, e {e_free:?} {e_damped:?}");
    assert!(
        dissipated > 1e-5,
        "the controller dissipated {dissipated:e} J"
    );
    // Never more than was created: what it dissipated is what the uncompensated port created,
    // within a fifth (the damping changes the motion that creates it).
    assert!(
        dissipated < 1.2 * -worst_free,
        "dissipated {dissipated:e} J for {:e} J created",
        -worst_free
    );
    // The bounces keep the reference's restitution within 10 %.
    for (i, (hls, reference)) in e_damped.iter().enumerate() {
        let rel = (hls - reference).abs() / reference;
        assert!(rel < 0.1, "bounce {i}: e = {hls} against {reference}");
    }
}
