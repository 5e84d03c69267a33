//! Scenario 1 on the fixed-base LWR-4 (paper Sec. VI-A), from the runs themselves:
//!
//! - M1 keeps the momentum map before the first contact: its drift is at least 100 times
//!   smaller than P1's (the paper's Fig. 8), and P1's is not negligible (> 1 mN s);
//! - P0 drifts more than P1; on an exact, frictionless plant it barely drifts (delays and
//!   noise only), and the scenario's gravity-compensation error alone makes it drift more than
//!   10 times as much (the residual torques the OBSW applies at rest, Sec. VI);
//! - M1 follows the reference orbital robot (spacecraft pose within 0.1 mm and 0.1 mrad,
//!   which P1 misses; joints within 0.015 rad despite the plant's model errors and friction),
//!   and its momentum gain from the pushes matches the reference's within 1 % (the F/T
//!   threshold and delay cut the edges of the pushes).
//!
//! The runs stop at 12 s, after both pushes.

mod common;

use common::scenario_path;
use orbhls_core::hls::Method;
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario::{self, ScenarioConfig};

fn run_with(method: Method, edit: impl Fn(&mut ScenarioConfig)) -> Summary {
    let path = scenario_path("scenario1_lwr4.toml");
    let mut config = scenario::load(&path).unwrap().config;
    config.duration = 12.0;
    edit(&mut config);
    let s = scenario::from_config(&path, config).unwrap();
    let opts = RunOptions {
        method: Some(method),
        ..RunOptions::default()
    };
    run(&s, &opts).unwrap()
}

#[test]
fn m1_keeps_momentum_p1_and_p0_do_not() {
    let (m1, p1, p0) = (
        run_with(Method::M1, |_| {}).momentum_drift_free,
        run_with(Method::P1, |_| {}).momentum_drift_free,
        run_with(Method::P0, |_| {}).momentum_drift_free,
    );
    println!("drift before contact (N s, N m s): M1 {m1:?}, P1 {p1:?}, P0 {p0:?}");
    assert!(p1.linear > 1e-3 && p1.angular > 1e-3, "P1 drift {p1:?}");
    assert!(100.0 * m1.linear <= p1.linear, "M1 {m1:?} vs P1 {p1:?}");
    assert!(100.0 * m1.angular <= p1.angular, "M1 {m1:?} vs P1 {p1:?}");
    assert!(
        p0.linear > p1.linear && p0.angular > p1.angular,
        "P0 {p0:?} vs P1 {p1:?}"
    );
}

#[test]
fn p0_drifts_from_the_gravity_compensation_error() {
    // An exact, frictionless plant, and the same plant with only the scenario's
    // gravity-compensation error.
    let exact = |c: &mut ScenarioConfig| {
        c.facility.errors.gravity = 0.0;
        c.facility.errors.mass = 0.0;
        c.facility.errors.com = 0.0;
        c.facility.errors.inertia = 0.0;
        c.facility.friction.viscous.fill(0.0);
        c.facility.friction.coulomb.fill(0.0);
    };
    let p0_exact = run_with(Method::P0, exact).momentum_drift_free;
    let p0_gravity = run_with(Method::P0, |c| {
        let g = c.facility.errors.gravity;
        assert!(g > 0.0, "the scenario has a gravity-compensation error");
        exact(c);
        c.facility.errors.gravity = g;
    })
    .momentum_drift_free;
    println!("P0 drift: exact plant {p0_exact:?}, gravity error only {p0_gravity:?}");
    assert!(
        p0_gravity.linear > 10.0 * p0_exact.linear,
        "{p0_gravity:?} vs {p0_exact:?}"
    );
    assert!(
        p0_gravity.angular > 10.0 * p0_exact.angular,
        "{p0_gravity:?} vs {p0_exact:?}"
    );
}

#[test]
fn m1_follows_the_reference_and_gains_the_pushes_momentum() {
    let m1 = run_with(Method::M1, |_| {});
    let p1 = run_with(Method::P1, |_| {});
    let (e, b) = (m1.tracking_error, p1.tracking_error);
    println!("tracking M1 {e:?}\n         P1 {b:?}");
    // The spacecraft's pose: M1 computes it from the measured joints through the
    // Lagrange-Poincaré maps, so its error is the sensors' noise and the loop's delay
    // (measured 5.3e-5 m and 5.5e-5 rad); P1 integrates the spacecraft with a filtered,
    // lagging joint acceleration (docs/method.md, P1), and its error grows with the momentum
    // that lag creates (measured 2.3e-4 m, 2.7e-4 rad).
    let pose = 1e-4;
    assert!(
        e.base_position_max < pose && e.base_rotation_max < pose,
        "{e:?}"
    );
    assert!(
        b.base_position_max > pose && b.base_rotation_max > pose,
        "P1 must miss what M1 meets: {b:?}"
    );
    // The joints: both methods close the same joint loop through the real arm, so the error
    // is the plant's model errors and friction, shared (measured 7.3e-3 and 7.0e-3 rad).
    assert!(e.q_max < 0.015 && b.q_max < 0.015, "{e:?} {b:?}");
    assert_eq!(m1.contact.first_s, Some(8.0));
    assert_eq!(m1.contact.count, 2);
    let (g, r) = (m1.contact.momentum_gain, m1.reference.contact.momentum_gain);
    assert!(
        r.linear > 0.5,
        "the pushes must move the spacecraft ({r:?})"
    );
    // The F/T threshold and delay cut the edges of the pushes: measured 0.13 % (linear) and
    // 0.05 % (angular) less than the reference's gain.
    assert!(
        (g.linear / r.linear - 1.0).abs() < 0.01,
        "gain {g:?} vs reference {r:?}"
    );
    assert!(
        (g.angular / r.angular - 1.0).abs() < 0.01,
        "gain {g:?} vs reference {r:?}"
    );
}
