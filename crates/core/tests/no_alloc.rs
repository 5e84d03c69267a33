//! Proves with a counting global allocator that the algorithms allocate nothing once `Data`
//! is built (fixed and floating LWR-4), and that returning an error does not allocate either.

mod common;
mod counting_alloc;

use counting_alloc::{allocations, Counting};

use orbhls_core::algorithms::*;
use orbhls_core::hls::{
    Baseline, BaselineKind, Compensation, Hls, HlsConfig, Measurement, ObswCommand, VehicleMap,
    VehicleMeasurement, M1, M2, M3,
};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Error, Force, FrameId, Model, Motion, Se3};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Every algorithm on `model` at `(q, v, a)`; `alien` holds a workspace and a frame of another
/// model, both refused.
fn run_all(
    model: &Model,
    data: &mut Data,
    alien: (&mut Data, FrameId),
    q: &[f64],
    v: &[f64],
    a: &[f64],
) {
    let base = Se3::identity();
    let tool = model.frame_id("tool").unwrap();
    forward_kinematics(model, data, q).unwrap();
    forward_kinematics_velocity(model, data, q, v).unwrap();
    forward_kinematics_acceleration(model, data, q, v, a).unwrap();
    update_frames(model, data).unwrap();
    frame_pose(model, data, tool).unwrap();
    frame_twist(model, data, tool).unwrap();
    frame_acceleration(model, data, tool).unwrap();
    frame_jacobian(model, data, q, tool).unwrap();
    frame_jacobian_time_derivative(model, data, q, v, tool).unwrap();
    rnea(model, data, &base, q, v, a).unwrap();
    bias_forces(model, data, q, v).unwrap();
    generalized_gravity(model, data, &base, q).unwrap();
    crba(model, data, q).unwrap();
    aba(model, data, &base, q, v, a).unwrap();
    momentum(model, data, q, v).unwrap();
    kinetic_energy(model, data, q, v).unwrap();
    potential_energy(model, data, &base, q).unwrap();
    if model.is_floating() {
        locked_inertia(model, data, q).unwrap();
        locked_inertia_derivative(model, data, q, &v[6..]).unwrap();
    }
    // Errors are returned without allocating.
    assert!(rnea(model, data, &base, &q[1..], v, a).is_err());
    assert_eq!(
        rnea(model, alien.0, &base, q, v, a),
        Err(Error::DataMismatch)
    );
    assert!(matches!(
        frame_pose(model, data, alien.1),
        Err(Error::ForeignFrame(_))
    ));
}

#[test]
fn algorithms_allocate_nothing_after_data_is_built() {
    let models = [common::lwr4(), common::orbital_lwr4()];
    for (k, model) in models.iter().enumerate() {
        let mut data = Data::new(model);
        let other = &models[1 - k];
        let mut other_data = Data::new(other);
        let foreign = other.frame_id("tool").unwrap();
        let q = vec![0.3; model.nq()];
        let v = vec![0.2; model.nv()];
        let a = vec![-0.1; model.nv()];
        // The counter itself works: a Vec allocates.
        assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);
        let alien = (&mut other_data, foreign);
        let n = allocations(|| run_all(model, &mut data, alien, &q, &v, &a));
        assert_eq!(n, 0, "{}: {n} allocations in the algorithms", model.name());
    }
}

#[test]
fn every_hls_step_allocates_nothing_after_construction() {
    let orbital = common::orbital_lwr4();
    let ogfm = common::lwr4();
    let vm = common::orbital_lwr4();
    let cfg = HlsConfig::default();
    let paper = HlsConfig {
        vehicle_map: VehicleMap::Paper,
        ..cfg
    };
    // The delay compensation, both parts, over 3 periods of loop delay.
    let both = HlsConfig {
        compensation: Compensation::Both,
        loop_delay: 3,
        vehicle_delay: 0.008,
        ..cfg
    };
    let mut all: Vec<Box<dyn Hls>> = vec![
        Box::new(M1::new(&orbital, &ogfm, "tool", cfg).unwrap()),
        Box::new(M2::new(&orbital, &vm, "tool", cfg).unwrap()),
        Box::new(M2::new(&orbital, &vm, "tool", paper).unwrap()),
        Box::new(M3::new(&orbital, &vm, "tool", cfg).unwrap()),
        Box::new(M1::new(&orbital, &ogfm, "tool", both).unwrap()),
        Box::new(M3::new(&orbital, &vm, "tool", both).unwrap()),
        Box::new(Baseline::new(BaselineKind::P0, &orbital, &ogfm, "tool", cfg).unwrap()),
        Box::new(Baseline::new(BaselineKind::P1, &orbital, &ogfm, "tool", cfg).unwrap()),
        Box::new(Baseline::on_vehicle(BaselineKind::P1, &orbital, &vm, "tool", cfg).unwrap()),
    ];
    let q = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
    let qd = [0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.05];
    let tau = [0.5; 7];
    let vehicle = VehicleMeasurement {
        pose: Se3::identity(),
        twist: Motion::new(Vec3::new(0.01, 0.0, 0.0), Vec3::zeros()),
    };
    let f_e = Force::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.1, 0.0, 0.0));
    let m = Measurement {
        q: &q,
        qd: &qd,
        f_e,
        vehicle: Some(vehicle),
    };
    let c = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::new(Vec3::new(0.1, 0.0, 0.0), Vec3::zeros()),
    };
    for hls in all.iter_mut() {
        hls.reset(&q, &qd, &Se3::identity(), &Motion::zero())
            .unwrap();
        let n = allocations(|| {
            for _ in 0..10 {
                hls.observe(&m).unwrap();
                hls.step(&m, &c, 1e-3).unwrap();
            }
            // Errors do not allocate either.
            assert!(hls.step(&m, &c, -1.0).is_err());
        });
        assert_eq!(n, 0, "{:?}: {n} allocations in observe/step", hls.method());
    }
}
