//! The plants against physics and against the core's dynamics.
//!
//! - Without friction, gravity and input, each plant conserves its energy (and the free
//!   vehicle-manipulator its momentum map); with gravity and no input the fixed base conserves
//!   kinetic plus potential energy. RK4 at 0.25 ms over 1 s drifts by ~1e-12 relative; the
//!   tolerances are 1e-9.
//! - Each plant's accelerations, recovered by central differences of its own trajectory
//!   (h = 1e-5 s; the residual scales as h², about 8e-7 for the vehicle's 75 m/s² base
//!   acceleration), satisfy the core's recursive Newton-Euler inverse dynamics, an algorithm
//!   independent of the articulated-body and composite-body paths the plants integrate with:
//!   residuals below 1e-5 of the torque scale.

mod common;

use common::lwr4;
use orbhls_core::algorithms::{kinetic_energy, momentum, potential_energy, rnea};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Model, Motion, Root, Se3};
use orbhls_sim::contact::{ContactModel, Environment, Structure};
use orbhls_sim::integrator::Scheme;
use orbhls_sim::plant::{
    perturbed, Actuation, AdmittanceVehicle, Arm, FixedBase, Friction, ImpedanceVehicle,
    ModelErrors, Plant, ServoParams,
};

/// The fixed-step RKMK4 at 4 and 1 sub-steps per period.
const RK4: Scheme = Scheme::Rkmk4 { substeps: 4 };
const RK1: Scheme = Scheme::Rkmk4 { substeps: 1 };

const Q0: [f64; 7] = [0.3, 0.6, -0.4, -1.1, 0.5, 0.7, -0.2];
const QD0: [f64; 7] = [0.8, -0.5, 0.6, 0.7, -1.0, 1.2, 2.0];

fn free_env() -> Environment {
    Environment {
        structure: Structure::None,
        contact: ContactModel {
            stiffness: 0.0,
            damping: 0.0,
            friction: 0.0,
            slip_velocity: 1e-3,
            point: Vec3::zeros(),
        },
        pushes: Vec::new(),
    }
}

fn arm(model: Model) -> Arm {
    let tool = model.frame_id("tool").unwrap();
    let n = model.nq();
    Arm::new(model, tool, Friction::none(n))
}

fn energy(model: &Model, q: &[f64], v: &[f64], base: &Se3) -> f64 {
    let mut d = Data::new(model);
    kinetic_energy(model, &mut d, q, v).unwrap() + potential_energy(model, &mut d, base, q).unwrap()
}

fn advance(p: &mut dyn Plant, steps: usize, dt: f64, cmd: &Actuation) {
    let env = free_env();
    for k in 0..steps {
        p.advance(cmd, &env, k as f64 * dt, dt).unwrap();
    }
}

#[test]
fn fixed_base_conserves_energy_without_friction_and_input() {
    for gravity in [Vec3::zeros(), Vec3::new(0.0, 0.0, -9.81)] {
        let model = lwr4(Root::Fixed).with_gravity(gravity).unwrap();
        let mut p = FixedBase::new(arm(model.clone()), &Q0, &QD0, RK4);
        let e0 = energy(&model, &Q0, &QD0, &Se3::identity());
        advance(&mut p, 1000, 1e-3, &Actuation::new(7, Se3::identity()));
        let e1 = energy(&model, p.q(), p.qd(), &Se3::identity());
        assert!(
            ((e1 - e0) / e0.abs()).abs() < 1e-9,
            "gravity {gravity:?}: energy {e0} -> {e1}"
        );
        assert!((p.q()[0] - Q0[0]).abs() > 0.1, "the arm must move");
    }
}

#[test]
fn impedance_vehicle_conserves_energy_and_momentum_map_in_free_fall() {
    let model = lwr4(Root::Floating).with_gravity(Vec3::zeros()).unwrap();
    let vehicle = orbhls_core::Inertia::from_com(
        20.0,
        Vec3::new(0.0, 0.0, -0.15),
        orbhls_core::spatial::Mat3::from_diagonal(&Vec3::new(0.4, 0.5, 0.3)),
    );
    let root = model.inertias()[0] + vehicle;
    let mut edit = model.edit();
    edit.set_inertia(0, root).unwrap();
    let model = edit.build().unwrap();
    let g0 = Se3::from_xyz_rpy([0.1, -0.2, 1.0], [0.2, -0.1, 0.4]);
    let v0 = Motion::new(Vec3::new(0.05, -0.02, 0.01), Vec3::new(0.1, 0.2, -0.1));
    let mut p = ImpedanceVehicle::new(arm(model.clone()), g0, &v0, &Q0, &QD0, RK4);
    let state = |p: &ImpedanceVehicle| {
        let b = p.base().unwrap();
        let mut v = b.twist.to_vec6().as_slice().to_vec();
        v.extend_from_slice(p.qd());
        let mut d = Data::new(&model);
        let e = kinetic_energy(&model, &mut d, p.q(), &v).unwrap();
        let j = b
            .pose
            .act_force(&momentum(&model, &mut d, p.q(), &v).unwrap());
        (e, j)
    };
    let (e0, j0) = state(&p);
    advance(&mut p, 1000, 1e-3, &Actuation::new(7, g0));
    let (e1, j1) = state(&p);
    assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} -> {e1}");
    let dj = (j1.to_vec6() - j0.to_vec6()).norm() / j0.to_vec6().norm();
    assert!(dj < 1e-9, "momentum map drift {dj:e}");
    let moved = (p.base().unwrap().pose.trans - g0.trans).norm();
    assert!(moved > 0.02, "the vehicle must move ({moved})");
}

fn servo(delay_cycles: usize, period: f64) -> ServoParams {
    ServoParams {
        bandwidth_hz: 5.0,
        damping: 0.8,
        interface_period: period,
        delay_cycles,
        workspace_min: Vec3::repeat(-10.0),
        workspace_max: Vec3::repeat(10.0),
        max_linear_speed: 10.0,
        max_angular_speed: 10.0,
    }
}

#[test]
fn admittance_vehicle_holding_still_leaves_the_arm_conservative() {
    let model = lwr4(Root::Floating).with_gravity(Vec3::zeros()).unwrap();
    let g0 = Se3::from_xyz_rpy([0.0, 0.0, 1.2], [0.0, 0.0, 0.5]);
    let mut p = AdmittanceVehicle::new(arm(model.clone()), servo(2, 4e-3), g0, &Q0, &QD0, RK4);
    let mut v = vec![0.0; 6];
    v.extend_from_slice(&QD0);
    let e0 = energy(&model, &Q0, &v, &g0);
    advance(&mut p, 1000, 1e-3, &Actuation::new(7, g0));
    let b = p.base().unwrap();
    assert_eq!(
        b.pose, g0,
        "a stiff vehicle holding its set-point does not move"
    );
    let mut v1 = vec![0.0; 6];
    v1.extend_from_slice(p.qd());
    let e1 = energy(&model, p.q(), &v1, &g0);
    assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} -> {e1}");
}

/// Samples `(g, V, q, q̇)` of a plant at `t = k h`.
fn trajectory(
    p: &mut dyn Plant,
    cmd: &Actuation,
    h: f64,
    n: usize,
) -> Vec<(Se3, Motion, Vec<f64>, Vec<f64>)> {
    let env = free_env();
    let mut out = Vec::new();
    for k in 0..n {
        let b = p.base().unwrap_or_default();
        out.push((b.pose, b.twist, p.q().to_vec(), p.qd().to_vec()));
        p.advance(cmd, &env, k as f64 * h, h).unwrap();
    }
    out
}

/// Joint-row residual of the inverse dynamics at the middle sample, relative to the torque
/// scale `max(1, |τ|)`.
fn rnea_residual(
    model: &Model,
    s: &[(Se3, Motion, Vec<f64>, Vec<f64>)],
    h: f64,
    tau: &[f64],
    floating: bool,
) -> f64 {
    let (a, m, b) = (&s[0], &s[1], &s[2]);
    let nb = if floating { 6 } else { 0 };
    let mut v = Vec::new();
    let mut acc = Vec::new();
    if floating {
        v.extend_from_slice(m.1.to_vec6().as_slice());
        acc.extend_from_slice(((b.1.to_vec6() - a.1.to_vec6()) / (2.0 * h)).as_slice());
    }
    v.extend_from_slice(&m.3);
    acc.extend((0..7).map(|i| (b.3[i] - a.3[i]) / (2.0 * h)));
    let mut d = Data::new(model);
    rnea(model, &mut d, &m.0, &m.2, &v, &acc).unwrap();
    let scale = tau.iter().fold(1.0f64, |s, t| s.max(t.abs()));
    (0..7)
        .map(|i| (d.tau[nb + i] - tau[i]).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn fixed_base_accelerations_satisfy_inverse_dynamics() {
    let model = perturbed(
        &lwr4(Root::Fixed),
        &ModelErrors {
            mass: 0.1,
            com: 0.1,
            inertia: 0.2,
            gravity: 0.01,
        },
    )
    .unwrap();
    let mut p = FixedBase::new(arm(model.clone()), &Q0, &QD0, RK1);
    let mut cmd = Actuation::new(7, Se3::identity());
    cmd.tau = vec![5.0, -20.0, 3.0, 8.0, -1.0, 0.5, 0.05];
    let s = trajectory(&mut p, &cmd, 1e-5, 3);
    let r = rnea_residual(&model, &s, 1e-5, &cmd.tau, false);
    assert!(r < 1e-5, "residual {r:e}");
}

#[test]
fn admittance_arm_feels_the_imposed_base_motion() {
    let model = lwr4(Root::Floating);
    let g0 = Se3::from_xyz_rpy([0.0, 0.0, 1.2], [0.1, 0.0, 0.5]);
    // One set-point sample at t = 0, 0.2 m and 0.3 rad away: the vehicle accelerates hard.
    let mut p = AdmittanceVehicle::new(arm(model.clone()), servo(0, 10.0), g0, &Q0, &QD0, RK1);
    let mut cmd = Actuation::new(7, Se3::from_xyz_rpy([0.2, -0.1, 1.3], [0.4, -0.2, 0.8]));
    cmd.tau = vec![1.0, -15.0, 0.5, 6.0, -0.5, 0.2, 0.01];
    let env = free_env();
    for k in 0..50 {
        p.advance(&cmd, &env, k as f64 * 1e-3, 1e-3).unwrap();
    }
    let h = 1e-5;
    let s = trajectory(&mut p, &cmd, h, 3);
    let vdot = (s[2].1.to_vec6() - s[0].1.to_vec6()).norm() / (2.0 * h);
    assert!(vdot > 1.0, "the base must accelerate ({vdot})");
    let r = rnea_residual(&model, &s, h, &cmd.tau, true);
    assert!(r < 1e-5, "residual {r:e}");
}

#[test]
fn torque_limits_saturate_and_are_counted() {
    let model = lwr4(Root::Fixed);
    let limit = model.limits()[6].effort;
    assert_eq!(limit, 30.0, "joint 6's limit in lwr4.urdf");
    let mut p = FixedBase::new(arm(model.clone()), &Q0, &[0.0; 7], RK1);
    let mut at_limit = FixedBase::new(arm(model), &Q0, &[0.0; 7], RK1);
    let env = free_env();
    for (sign, k) in [(1.0, 0), (-1.0, 1)] {
        let t = k as f64 * 1e-4;
        let mut cmd = Actuation::new(7, Se3::identity());
        cmd.tau[6] = sign * 1000.0;
        p.advance(&cmd, &env, t, 1e-4).unwrap();
        assert_eq!(p.stats().torque_saturated, k + 1);
        // The plant moved exactly as under the limit itself: the command was clamped to it.
        cmd.tau[6] = sign * limit;
        at_limit.advance(&cmd, &env, t, 1e-4).unwrap();
        assert_eq!(
            at_limit.stats().torque_saturated,
            0,
            "the limit is not beyond it"
        );
        assert_eq!((p.q(), p.qd()), (at_limit.q(), at_limit.qd()));
    }
    let mut cmd = Actuation::new(7, Se3::identity());
    cmd.tau[6] = 29.0;
    p.advance(&cmd, &env, 2e-4, 1e-4).unwrap();
    assert_eq!(
        p.stats().torque_saturated,
        2,
        "below the limit: not counted"
    );
}
