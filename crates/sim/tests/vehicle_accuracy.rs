//! Scenario 1 on the admittance vehicle (paper Sec. VI-B1, Fig. 11) in closed loop, M3
//! against the baseline P1, each against the reference orbital robot run with the same OBSW:
//!
//! - before the contact, M3's momentum map stays where it started (it is conserved by
//!   construction, Theorem 2 with `F_e = 0`), while P1's drifts (its filtered joint
//!   acceleration lags, docs/method.md, P1);
//! - before the contact both follow the reference's spacecraft pose and twist to the
//!   vehicle's servo lag (they command the same set-points from the same state);
//! - through the contact, M3's momentum gain matches the reference's within 1.5 % on both
//!   axes, which P1 misses on the angular one.

mod common;

use common::scenario_path;
use orbhls_core::hls::Method;
use orbhls_sim::metrics::Summary;
use orbhls_sim::run::{run, RunOptions};
use orbhls_sim::scenario;

fn run_vehicle(method: Method) -> Summary {
    let s = scenario::load(scenario_path("scenario1_vehicle.toml")).unwrap();
    let opts = RunOptions {
        method: Some(method),
        ..RunOptions::default()
    };
    run(&s, &opts).unwrap()
}

/// The relative error of `a` against `b`.
fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn m3_keeps_the_momentum_and_the_contact_gain_p1_does_not() {
    let (m3, p1) = (run_vehicle(Method::M3), run_vehicle(Method::P1));
    let (d3, d1) = (m3.momentum_drift_free, p1.momentum_drift_free);
    println!("drift before contact: M3 {d3:?}, P1 {d1:?}");
    // Measured: 0 for M3 (to the last bit), 0.013 N s and 0.020 N m s for P1.
    assert!(d3.linear < 1e-9 && d3.angular < 1e-9, "M3 {d3:?}");
    assert!(d1.linear > 1e-3 && d1.angular > 1e-3, "P1 {d1:?}");

    // Before the contact: measured 2.1e-4 m, 1.2e-4 rad and 1.1e-4 (M3), 2.1e-4 m,
    // 1.2e-4 rad and 9.0e-5 (P1): the vehicle's 8 Hz servo and its two cycles of delay
    // behind the set-points, the same for both.
    for (name, s) in [("M3", &m3), ("P1", &p1)] {
        let e = s.tracking_error;
        assert!(e.base_position_max < 3e-4, "{name} {e:?}");
        assert!(e.base_rotation_max < 2e-4, "{name} {e:?}");
        assert!(e.base_twist_max < 2e-4, "{name} {e:?}");
        assert_eq!(s.contact.count, 1, "{name}: one contact");
    }

    // Through the contact: measured M3 −0.6 % (linear) and +0.8 % (angular) from the
    // reference's gain, P1 +0.9 % and +2.3 %.
    let r = m3.reference.contact.momentum_gain;
    assert!(
        r.linear > 10.0,
        "the contact must move the spacecraft ({r:?})"
    );
    let (g3, g1) = (m3.contact.momentum_gain, p1.contact.momentum_gain);
    println!("gain: M3 {g3:?}, P1 {g1:?}, reference {r:?}");
    assert!(rel(g3.linear, r.linear) < 0.015, "M3 {g3:?} vs {r:?}");
    assert!(rel(g3.angular, r.angular) < 0.015, "M3 {g3:?} vs {r:?}");
    assert!(
        rel(g1.angular, r.angular) > 0.015,
        "P1 must miss it: {g1:?} vs {r:?}"
    );
}
