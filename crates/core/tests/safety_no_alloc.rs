//! Proves with a counting global allocator that the safety supervisor allocates nothing after
//! construction: nominal periods, the period a fault is latched, latched periods with the safe
//! command, refused and accepted clears, for the fixed-base arm (M1) and the vehicles (M2, M3).

mod common;
mod counting_alloc;

use counting_alloc::{allocations, Counting};

use orbhls_core::hls::{Hls, HlsConfig, Measurement, ObswCommand, VehicleMeasurement, M1, M2, M3};
use orbhls_core::safety::{SafetyConfig, Supervisor};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Force, Model, Motion, Se3};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn exercise<H: Hls>(sup: &mut Supervisor<H>, vehicle: bool) -> usize {
    let q = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    let qd = [0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.05];
    let mut bad_q = q;
    bad_q[3] = f64::NAN;
    let tau = [0.5; 7];
    let v = vehicle.then_some(VehicleMeasurement {
        pose: Se3::identity(),
        twist: Motion::new(Vec3::new(0.01, 0.0, 0.0), Vec3::zeros()),
    });
    let f_e = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.1, 0.0, 0.0));
    let m = Measurement {
        q: &q,
        qd: &qd,
        f_e,
        vehicle: v,
    };
    let bad = Measurement { q: &bad_q, ..m };
    let c = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    sup.reset(&q, &qd, &Se3::identity(), &Motion::zero())
        .unwrap();
    allocations(|| {
        for k in 0..10 {
            let _ = sup.observe(&m);
            assert!(sup.step_at(k as f64 * 1e-3, &m, &c, 1e-3).fault.is_none());
        }
        // A fault (NaN), latched periods, a stale timestamp, a long period.
        assert!(sup.observe(&bad).is_err());
        assert!(sup.step_at(0.010, &bad, &c, 1e-3).fault.is_some());
        for k in 0..5 {
            assert!(sup
                .step_at(0.011 + k as f64 * 1e-3, &m, &c, 1e-3)
                .fault
                .is_some());
        }
        assert!(sup.clear_fault(&bad).is_err());
        sup.clear_fault(&m).unwrap();
        assert!(sup.step_at(0.02, &m, &c, 1e-3).fault.is_none());
        assert!(sup.step_at(0.02, &m, &c, 1e-3).fault.is_some());
        sup.clear_fault_at(0.021, &m).unwrap();
        assert!(sup
            .step(&m, &c, 1.0)
            .unwrap()
            .tau
            .iter()
            .all(|t| t.is_finite()));
        assert!(sup.fault().is_some());
        let _ = sup.fault().map(|f| (f.quantity(), f.value(), f.limit()));
    })
}

#[test]
fn supervisor_allocates_nothing_after_construction() {
    let orbital = common::orbital_lwr4();
    let ogfm = common::lwr4();
    let vm: Model = common::orbital_lwr4();
    let cfg = HlsConfig::default();
    let safety = SafetyConfig::default();
    let mut m1 = Supervisor::new(
        M1::new(&orbital, &ogfm, "tool", cfg).unwrap(),
        &orbital,
        &ogfm,
        "tool",
        safety.clone(),
    )
    .unwrap();
    let mut m2 = Supervisor::new(
        M2::new(&orbital, &vm, "tool", cfg).unwrap(),
        &orbital,
        &vm,
        "tool",
        safety.clone(),
    )
    .unwrap();
    let mut m3 = Supervisor::new(
        M3::new(&orbital, &vm, "tool", cfg).unwrap(),
        &orbital,
        &vm,
        "tool",
        safety,
    )
    .unwrap();
    // The counter itself works.
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);
    assert_eq!(exercise(&mut m1, false), 0, "M1");
    assert_eq!(exercise(&mut m2, true), 0, "M2");
    assert_eq!(exercise(&mut m3, true), 0, "M3");
}
