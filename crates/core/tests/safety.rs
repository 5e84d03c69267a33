//! The safety supervisor in a running 1 kHz HLS loop on a simulated LWR-4: each fault is
//! injected into the loop, and the test checks the latched, typed fault, the safe command in
//! the same period (gravity hold `g(q) − D q̇` within 1e-12, finite, within the torque
//! limits; zero torque with a non-finite `q`), that the fault stays latched, and that clearing
//! it is refused while the condition persists and succeeds after.

// Index loops compare joint by joint.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{lwr4, orbital_lwr4};
use orbhls_core::algorithms::{aba, crba, generalized_gravity};
use orbhls_core::hls::{
    FacilityCommand, Hls, HlsConfig, Measurement, ObswCommand, VehicleMap, VehicleMeasurement, M1,
    M2, M3,
};
use orbhls_core::safety::{Fault, Quantity, SafetyConfig, Supervisor};
use orbhls_core::spatial::Vec3;
use orbhls_core::{Data, Error, Force, Model, Motion, Se3};

const DT: f64 = 1e-3;
const Q0: [f64; 7] = [0.2, 0.5, -0.3, -1.2, 0.4, 0.8, -0.1];
const Q_GOAL: [f64; 7] = [-0.2, 0.7, 0.0, -1.0, 0.4, 0.8, -0.1];
const KP: [f64; 7] = [20.0, 20.0, 8.0, 8.0, 2.0, 1.0, 0.02];
const KD: [f64; 7] = [4.0, 4.0, 1.5, 1.5, 0.3, 0.1, 0.002];
const DAMPING: [f64; 7] = [3.0, 3.0, 2.0, 2.0, 0.5, 0.1, 0.01];

/// What the test changes in one period before the supervisor sees it.
struct Inputs {
    t: f64,
    dt: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau_hat: Vec<f64>,
}

/// An M1 HLS under the supervisor, its OBSW (joint PD) and a fixed-base LWR-4 plant.
struct Loop {
    plant: Model,
    data: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
    t: f64,
    sup: Supervisor<M1>,
}

struct Outcome {
    cmd: FacilityCommand,
    fault: Option<Fault>,
    new_fault: bool,
    q: Vec<f64>,
    qd: Vec<f64>,
    dt: f64,
}

/// The limits these tests are written for: an inward joint margin, and the torque rate and
/// momentum-jump limits of a real arm at 1 kHz.
fn config() -> SafetyConfig {
    SafetyConfig {
        damping: DAMPING.to_vec(),
        position_margin: 0.05,
        torque_scale: 1.0,
        torque_rate_limit: 1.0e4,
        momentum_jump_tol: 1.0,
        vehicle_speed_limit: 1.0,
        vehicle_angular_speed_limit: 1.0,
        vehicle_setpoint_rate_limit: 2.0,
        vehicle_setpoint_angular_rate_limit: 2.0,
        max_period: 0.01,
        ..SafetyConfig::default()
    }
}

impl Loop {
    fn new(cfg: SafetyConfig) -> Self {
        let orbital = orbital_lwr4();
        let ogfm = lwr4();
        let m1 = M1::new(&orbital, &ogfm, "tool", HlsConfig::default()).unwrap();
        let mut sup = Supervisor::new(m1, &orbital, &ogfm, "tool", cfg).unwrap();
        sup.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
            .unwrap();
        Self {
            data: Data::new(&ogfm),
            plant: ogfm,
            q: Q0.to_vec(),
            qd: vec![0.0; 7],
            t: 0.0,
            sup,
        }
    }

    /// One period: measure, let `inject` change the inputs, observe, OBSW, supervised step,
    /// then the plant advances under the returned command.
    fn tick(&mut self, inject: impl FnOnce(&mut Inputs)) -> Outcome {
        let tau_hat: Vec<f64> = (0..7)
            .map(|i| KP[i] * (Q_GOAL[i] - self.q[i]) - KD[i] * self.qd[i])
            .collect();
        let mut inp = Inputs {
            t: self.t,
            dt: DT,
            q: self.q.clone(),
            qd: self.qd.clone(),
            tau_hat,
        };
        inject(&mut inp);
        let m = Measurement {
            q: &inp.q,
            qd: &inp.qd,
            f_e: Force::zero(),
            vehicle: None,
        };
        let c = ObswCommand {
            tau_hat: &inp.tau_hat,
            f_b_hat: Force::zero(),
        };
        let _ = self.sup.observe(&m);
        let step = self.sup.step_at(inp.t, &m, &c, inp.dt);
        let out = Outcome {
            cmd: step.command.clone(),
            fault: step.fault.cloned(),
            new_fault: step.new_fault,
            q: inp.q.clone(),
            qd: inp.qd.clone(),
            dt: inp.dt,
        };
        self.advance(out.cmd.tau.as_slice());
        out
    }

    /// Semi-implicit Euler with four sub-steps.
    fn advance(&mut self, tau: &[f64]) {
        let h = DT / 4.0;
        for _ in 0..4 {
            aba(
                &self.plant,
                &mut self.data,
                &Se3::identity(),
                &self.q,
                &self.qd,
                tau,
            )
            .unwrap();
            for i in 0..7 {
                self.qd[i] += h * self.data.ddq[i];
                self.q[i] += h * self.qd[i];
            }
        }
        self.t += DT;
    }

    fn run(&mut self, n: usize) {
        for _ in 0..n {
            let o = self.tick(|_| {});
            assert!(
                o.fault.is_none(),
                "nominal run faulted: {}",
                o.fault.unwrap()
            );
        }
    }

    fn measurement_now(&self) -> (Vec<f64>, Vec<f64>) {
        (self.q.clone(), self.qd.clone())
    }
}

/// `g(q) − D q̇` on the fixed-base LWR-4 (non-finite `q̇` entries count as zero), each `D_i`
/// at most `M_ii(q) / (2 dt)` for the control period `dt`.
fn gravity_hold(q: &[f64], qd: &[f64], dt: f64) -> Vec<f64> {
    let model = lwr4();
    let mut data = Data::new(&model);
    generalized_gravity(&model, &mut data, &Se3::identity(), q).unwrap();
    crba(&model, &mut data, q).unwrap();
    (0..7)
        .map(|i| {
            let v = if qd[i].is_finite() { qd[i] } else { 0.0 };
            data.g[i] - DAMPING[i].min(data.m[(i, i)] / (2.0 * dt)) * v
        })
        .collect()
}

/// The safe command is the gravity hold at the measurement, finite and within the limits.
fn assert_gravity_hold(o: &Outcome) {
    let want = gravity_hold(&o.q, &o.qd, o.dt);
    let limits = lwr4().limits().to_vec();
    for i in 0..7 {
        let got = o.cmd.tau[i];
        assert!(got.is_finite());
        assert!(got.abs() <= limits[i].effort);
        assert!(
            (got - want[i]).abs() <= 1e-12,
            "tau[{i}] = {got}, gravity hold {}",
            want[i]
        );
    }
    assert_eq!(o.cmd.vehicle_wrench, Force::zero());
    assert_eq!(o.cmd.vehicle_twist, Motion::zero());
}

fn measurement<'a>(q: &'a [f64], qd: &'a [f64]) -> Measurement<'a> {
    Measurement {
        q,
        qd,
        f_e: Force::zero(),
        vehicle: None,
    }
}

/// Stays latched for a few more nominal periods, still returning the gravity hold.
fn assert_stays_latched(l: &mut Loop, fault: &Fault) {
    for _ in 0..5 {
        let o = l.tick(|_| {});
        // Compared as text: a NaN value is not equal to itself.
        let latched = o.fault.as_ref().map(|f| f.to_string());
        assert_eq!(
            latched,
            Some(fault.to_string()),
            "the fault must stay latched"
        );
        assert!(!o.new_fault);
        assert_gravity_hold(&o);
    }
    assert!(l.sup.observe(&measurement(&l.q, &l.qd)).is_err());
}

fn assert_refused(r: orbhls_core::Result<()>, quantity: &str) {
    match r {
        Err(Error::SafetyFaultPersists { quantity: q, .. }) => {
            assert_eq!(q, quantity)
        }
        other => panic!("clearing must be refused while {quantity} persists, got {other:?}"),
    }
}

#[test]
fn nominal_loop_never_faults_and_passes_the_hls_command_through() {
    let mut l = Loop::new(config());
    l.run(300);
    assert_eq!(l.sup.fault_count(), 0);
    // The command is the wrapped M1's.
    let orbital = orbital_lwr4();
    let mut m1 = M1::new(&orbital, &lwr4(), "tool", HlsConfig::default()).unwrap();
    m1.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
        .unwrap();
    let mut l2 = Loop::new(config());
    let o = l2.tick(|_| {});
    let m = measurement(&Q0, &[0.0; 7]);
    let tau_hat: Vec<f64> = (0..7).map(|i| KP[i] * (Q_GOAL[i] - Q0[i])).collect();
    let c = ObswCommand {
        tau_hat: &tau_hat,
        f_b_hat: Force::zero(),
    };
    assert_eq!(m1.step(&m, &c, DT).unwrap(), &o.cmd);
}

#[test]
fn nan_in_measured_q_brakes_with_zero_torque() {
    let mut l = Loop::new(config());
    l.run(50);
    let o = l.tick(|i| i.q[2] = f64::NAN);
    assert!(o.new_fault);
    match o.fault.as_ref().unwrap() {
        Fault::NonFinite {
            quantity: Quantity::JointPosition,
            index: 2,
            value,
        } => assert!(value.is_nan()),
        f => panic!("wrong fault {f:?}"),
    }
    assert!(o.cmd.tau.iter().all(|&t| t == 0.0), "brake: zero torque");
    let text = o.fault.as_ref().unwrap().to_string();
    assert!(text.contains("measured joint position") && text.contains("not finite"));
    // Latched: the next periods (finite q) hold against gravity.
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
    let (q, qd) = l.measurement_now();
    let mut bad = q.clone();
    bad[2] = f64::NAN;
    assert_refused(
        l.sup.clear_fault(&measurement(&bad, &qd)),
        "measured joint position",
    );
    assert!(l.sup.fault().is_some());
    l.sup.clear_fault(&measurement(&q, &qd)).unwrap();
    assert!(l.sup.fault().is_none());
    l.run(20);
}

#[test]
fn nan_in_measured_velocity_holds_against_gravity() {
    let mut l = Loop::new(config());
    l.run(50);
    let o = l.tick(|i| i.qd[4] = f64::INFINITY);
    assert!(matches!(
        o.fault,
        Some(Fault::NonFinite {
            quantity: Quantity::JointVelocity,
            index: 4,
            ..
        })
    ));
    assert_gravity_hold(&o);
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
}

#[test]
fn joint_position_beyond_the_margin_latches_and_clears_once_back() {
    let mut l = Loop::new(config());
    l.run(50);
    let upper = lwr4().limits()[1].upper;
    let o = l.tick(|i| i.q[1] = upper - 0.01);
    match o.fault.as_ref().unwrap() {
        Fault::Limit {
            quantity: Quantity::JointPosition,
            index: 1,
            value,
            limit,
        } => {
            assert_eq!(*value, upper - 0.01);
            assert!((limit - (upper - 0.05)).abs() < 1e-15);
        }
        f => panic!("wrong fault {f:?}"),
    }
    assert_gravity_hold(&o);
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
    let (q, qd) = l.measurement_now();
    let mut bad = q.clone();
    bad[1] = upper - 0.01;
    assert_refused(
        l.sup.clear_fault(&measurement(&bad, &qd)),
        "measured joint position",
    );
    l.sup.clear_fault(&measurement(&q, &qd)).unwrap();
    l.run(20);
}

#[test]
fn joint_velocity_beyond_its_limit() {
    let cfg = SafetyConfig {
        velocity_scale: 1.0,
        ..config()
    };
    let mut l = Loop::new(cfg);
    l.run(50);
    let vmax = lwr4().limits()[3].velocity;
    let o = l.tick(|i| i.qd[3] = -vmax - 0.1);
    match o.fault.as_ref().unwrap() {
        Fault::Limit {
            quantity: Quantity::JointVelocity,
            index: 3,
            limit,
            ..
        } => assert_eq!(*limit, -vmax),
        f => panic!("wrong fault {f:?}"),
    }
    assert_gravity_hold(&o);
    let f = o.fault.clone().unwrap();
    assert_stays_latched(&mut l, &f);
    let (q, mut qd) = l.measurement_now();
    qd[3] = -vmax - 0.1;
    assert_refused(
        l.sup.clear_fault(&measurement(&q, &qd)),
        "measured joint velocity",
    );
    qd[3] = 0.0;
    l.sup.clear_fault(&measurement(&q, &qd)).unwrap();
}

#[test]
fn torque_spike_beyond_the_effort_limit() {
    let mut l = Loop::new(config());
    l.run(50);
    let o = l.tick(|i| i.tau_hat[0] = 5000.0);
    match o.fault.as_ref().unwrap() {
        Fault::Limit {
            quantity: Quantity::Torque,
            index: 0,
            value,
            limit,
        } => {
            assert!(*value > 200.0);
            assert_eq!(*limit, 200.0);
        }
        f => panic!("wrong fault {f:?}"),
    }
    assert_gravity_hold(&o);
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
    // The measurement is fine: clearing succeeds, and the nominal loop resumes.
    let (q, qd) = l.measurement_now();
    l.sup.clear_fault(&measurement(&q, &qd)).unwrap();
    l.run(20);
}

#[test]
fn torque_rate_beyond_its_limit() {
    let mut l = Loop::new(config());
    l.run(50);
    // +30 N m in one period on joint 2 (effort 100 N m): through the M1 map the commanded
    // torques jump by more than 10 N m in 1 ms, beyond 1e4 N m/s.
    let o = l.tick(|i| i.tau_hat[2] += 30.0);
    match o.fault.as_ref().unwrap() {
        Fault::Limit {
            quantity: Quantity::TorqueRate,
            value,
            limit,
            ..
        } => {
            assert!(value.abs() > 1e4);
            assert_eq!(limit.abs(), 1e4);
        }
        f => panic!("wrong fault {f:?}"),
    }
    assert_gravity_hold(&o);
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
}

#[test]
fn watchdog_on_a_long_control_period() {
    let mut l = Loop::new(config());
    l.run(50);
    let o = l.tick(|i| i.dt = 0.05);
    assert_eq!(
        o.fault,
        Some(Fault::Limit {
            quantity: Quantity::Period,
            index: 0,
            value: 0.05,
            limit: 0.01
        })
    );
    assert_gravity_hold(&o);
    // A gap between timestamps is caught too.
    let mut l = Loop::new(config());
    l.run(50);
    let o = l.tick(|i| i.t += 0.02);
    match o.fault.as_ref().unwrap() {
        Fault::Limit {
            quantity: Quantity::Period,
            value,
            ..
        } => assert!((value - 0.021).abs() < 1e-9),
        f => panic!("wrong fault {f:?}"),
    }
    assert_gravity_hold(&o);
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
}

#[test]
fn stale_and_out_of_order_timestamps() {
    let mut l = Loop::new(config());
    l.run(50);
    let last = l.t - DT;
    let o = l.tick(|i| i.t = last);
    assert_eq!(
        o.fault,
        Some(Fault::Stale {
            t: last,
            previous: last
        })
    );
    assert!(o.fault.as_ref().unwrap().to_string().contains("stale"));
    assert_gravity_hold(&o);
    assert_stays_latched(&mut l, o.fault.as_ref().unwrap());
    let (q, qd) = l.measurement_now();
    assert_refused(
        l.sup.clear_fault_at(last, &measurement(&q, &qd)),
        "measurement timestamp",
    );
    l.sup.clear_fault_at(l.t, &measurement(&q, &qd)).unwrap();
    l.run(10);

    let mut l = Loop::new(config());
    l.run(50);
    let back = l.t - 3.0 * DT;
    let o = l.tick(|i| i.t = back);
    assert!(matches!(o.fault, Some(Fault::OutOfOrder { t, .. }) if t == back));
    assert_gravity_hold(&o);
    let (q, qd) = l.measurement_now();
    assert_refused(
        l.sup.clear_fault_at(back, &measurement(&q, &qd)),
        "measurement timestamp",
    );
    l.sup.clear_fault_at(l.t, &measurement(&q, &qd)).unwrap();
}

#[test]
fn nan_in_the_obsw_command_and_wrong_lengths() {
    let mut l = Loop::new(config());
    l.run(20);
    let o = l.tick(|i| i.tau_hat[6] = f64::NAN);
    assert!(matches!(
        o.fault,
        Some(Fault::NonFinite {
            quantity: Quantity::ObswTorque,
            index: 6,
            ..
        })
    ));
    assert_gravity_hold(&o);
    let mut l = Loop::new(config());
    l.run(20);
    let o = l.tick(|i| {
        i.q.pop();
    });
    assert_eq!(
        o.fault,
        Some(Fault::Dimension {
            quantity: Quantity::JointPosition,
            expected: 7,
            got: 6
        })
    );
    assert!(o.cmd.tau.iter().all(|&t| t == 0.0));
}

/// An HLS whose momentum map is corrupted once (a state upset): the supervisor sees a jump
/// that no wrench explains.
struct Upset {
    inner: M1,
    at: usize,
    k: usize,
    state: orbhls_core::hls::OrbitalState,
}

impl Hls for Upset {
    fn method(&self) -> orbhls_core::hls::Method {
        self.inner.method()
    }
    fn validator(&self) -> &orbhls_core::hls::Validator {
        self.inner.validator()
    }
    fn reset_checked(&mut self, r: orbhls_core::hls::CheckedReset<'_>) -> orbhls_core::Result<()> {
        self.inner.reset_checked(r)
    }
    fn observe_checked(
        &mut self,
        m: orbhls_core::hls::CheckedMeasurement<'_>,
    ) -> orbhls_core::Result<&orbhls_core::hls::OrbitalState> {
        self.state = self.inner.observe_checked(m)?.clone();
        if self.k >= self.at {
            self.state.momentum_map.lin.x += 2.0;
        }
        Ok(&self.state)
    }
    fn step_checked(
        &mut self,
        p: orbhls_core::hls::CheckedPeriod<'_>,
    ) -> orbhls_core::Result<&FacilityCommand> {
        self.observe_checked(p.measurement())?;
        self.k += 1;
        self.inner.step_checked(p)
    }
    fn state(&self) -> &orbhls_core::hls::OrbitalState {
        &self.state
    }
}

#[test]
fn momentum_map_jump_beyond_the_applied_wrench() {
    let orbital = orbital_lwr4();
    let ogfm = lwr4();
    let m1 = M1::new(&orbital, &ogfm, "tool", HlsConfig::default()).unwrap();
    let state = m1.state().clone();
    let upset = Upset {
        inner: m1,
        at: 30,
        k: 0,
        state,
    };
    let mut sup = Supervisor::new(upset, &orbital, &ogfm, "tool", config()).unwrap();
    sup.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
        .unwrap();
    let qd = [0.05, -0.02, 0.03, 0.01, 0.0, 0.02, 0.0];
    let f_e = Force::new(Vec3::new(2.0, -1.0, 3.0), Vec3::new(0.1, 0.0, 0.0));
    let f_b = Force::new(Vec3::new(0.5, 0.0, 0.0), Vec3::new(0.0, 0.1, 0.0));
    let tau = [1.0; 7];
    let mut q = Q0.to_vec();
    for k in 0..40 {
        let m = Measurement {
            q: &q,
            qd: &qd,
            f_e,
            vehicle: None,
        };
        let c = ObswCommand {
            tau_hat: &tau,
            f_b_hat: f_b,
        };
        let step = sup.step_at(k as f64 * DT, &m, &c, DT);
        if k < 30 {
            // With a wrench applied the momentum map changes, and the check explains it.
            assert!(step.fault.is_none(), "k = {k}: {:?}", step.fault);
        } else {
            match step.fault.unwrap() {
                Fault::Limit {
                    quantity: Quantity::MomentumJump,
                    value,
                    limit,
                    ..
                } => {
                    assert!((value - 2.0).abs() < 1e-6, "jump {value}");
                    assert_eq!(*limit, 1.0);
                }
                f => panic!("wrong fault {f:?}"),
            }
            assert_eq!(k, 30);
            let want = gravity_hold(&q, &qd, DT);
            for i in 0..7 {
                assert!((step.command.tau[i] - want[i]).abs() <= 1e-12);
            }
            break;
        }
        for i in 0..7 {
            q[i] += qd[i] * DT;
        }
    }
    assert!(sup.fault().is_some());
}

fn vehicle_supervisor_m3(cfg: SafetyConfig) -> (Supervisor<M3>, Model) {
    let orbital = orbital_lwr4();
    let vm = orbital_lwr4();
    let m3 = M3::new(&orbital, &vm, "tool", HlsConfig::default()).unwrap();
    let mut sup = Supervisor::new(m3, &orbital, &vm, "tool", cfg).unwrap();
    sup.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
        .unwrap();
    (sup, vm)
}

/// `g(q) − D q̇` (joint rows) of the vehicle-manipulator at the vehicle pose.
fn vehicle_gravity(vm: &Model, pose: &Se3, q: &[f64], qd: &[f64]) -> (Vec<f64>, Force) {
    let mut data = Data::new(vm);
    generalized_gravity(vm, &mut data, pose, q).unwrap();
    let tau = (0..7).map(|i| data.g[6 + i] - DAMPING[i] * qd[i]).collect();
    (tau, Force::from_slice(&data.g.as_slice()[..6]))
}

#[test]
fn vehicle_leaving_its_workspace_holds_the_last_valid_pose() {
    let cfg = SafetyConfig {
        workspace_min: [-0.5, -0.5, -0.5],
        workspace_max: [0.5, 0.5, 0.5],
        ..config()
    };
    let (mut sup, vm) = vehicle_supervisor_m3(cfg);
    let qd = [0.0; 7];
    let tau = [0.0; 7];
    let c = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    let last_valid = Se3::from_translation(Vec3::new(0.3, 0.0, 0.0));
    for (k, x) in [0.1, 0.2, 0.3, 0.6].iter().enumerate() {
        let pose = Se3::from_translation(Vec3::new(*x, 0.0, 0.0));
        let m = Measurement {
            q: &Q0,
            qd: &qd,
            f_e: Force::zero(),
            vehicle: Some(VehicleMeasurement {
                pose,
                twist: Motion::zero(),
            }),
        };
        let step = sup.step_at(k as f64 * DT, &m, &c, DT);
        if *x < 0.5 {
            assert!(step.fault.is_none(), "{:?}", step.fault);
        } else {
            assert_eq!(
                step.fault,
                Some(&Fault::Limit {
                    quantity: Quantity::VehiclePosition,
                    index: 0,
                    value: 0.6,
                    limit: 0.5
                })
            );
            assert_eq!(step.command.vehicle_pose, last_valid);
            assert_eq!(step.command.vehicle_twist, Motion::zero());
            let (want, _) = vehicle_gravity(&vm, &pose, &Q0, &qd);
            for i in 0..7 {
                assert!((step.command.tau[i] - want[i]).abs() <= 1e-12);
            }
            let m_bad = m;
            assert_refused(sup.clear_fault(&m_bad), "measured vehicle position");
            let back = Measurement {
                vehicle: Some(VehicleMeasurement {
                    pose: last_valid,
                    twist: Motion::zero(),
                }),
                ..m
            };
            sup.clear_fault(&back).unwrap();
        }
    }
}

#[test]
fn vehicle_setpoint_speed_and_measured_speed() {
    let (mut sup, _) = vehicle_supervisor_m3(config());
    let qd = [0.0; 7];
    let tau = [0.0; 7];
    // A large spacecraft force: the commanded vehicle twist grows past 1 m/s.
    let c = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::new(Vec3::new(2.0e5, 0.0, 0.0), Vec3::zeros()),
    };
    let m = Measurement {
        q: &Q0,
        qd: &qd,
        f_e: Force::zero(),
        vehicle: Some(VehicleMeasurement {
            pose: Se3::identity(),
            twist: Motion::zero(),
        }),
    };
    let step = sup.step_at(0.0, &m, &c, DT);
    match step.fault {
        Some(Fault::Limit {
            quantity: Quantity::VehicleSetpointSpeed,
            value,
            limit,
            ..
        }) => {
            assert!(*value > 1.0);
            assert_eq!(*limit, 1.0);
        }
        f => panic!("wrong fault {f:?}"),
    }
    assert_eq!(step.command.vehicle_twist, Motion::zero());
    assert_eq!(step.command.vehicle_pose, Se3::identity());

    let (mut sup, _) = vehicle_supervisor_m3(config());
    let fast = Measurement {
        vehicle: Some(VehicleMeasurement {
            pose: Se3::identity(),
            twist: Motion::new(Vec3::zeros(), Vec3::new(0.0, 0.0, 1.5)),
        }),
        ..m
    };
    let c0 = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    let step = sup.step_at(0.0, &fast, &c0, DT);
    assert!(matches!(
        step.fault,
        Some(Fault::Limit {
            quantity: Quantity::VehicleAngularSpeed,
            ..
        })
    ));
}

/// The angle of `R_aᵀ R_b` over `dt`, computed apart from the supervisor.
fn turn_rate(a: &Se3, b: &Se3, dt: f64) -> f64 {
    let r = a.rot.transpose() * b.rot;
    let cos = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let sin = 0.5
        * Vec3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        )
        .norm();
    sin.atan2(cos) / dt
}

/// A spacecraft moment (or force) spins (or pushes) the simulated spacecraft, so the vehicle
/// pose set-point of M3 turns (or moves) faster each period; with rate limits tighter than the
/// speed limits, the rate check is the one that latches. The fault's value is the rate an
/// unsupervised twin M3 commands in the same period; the safe command holds the last valid
/// measured pose with zero twist and the gravity hold on the joints.
#[test]
fn vehicle_setpoint_linear_and_angular_rate() {
    let cases = [
        (
            Force::new(Vec3::zeros(), Vec3::new(0.0, 0.0, 400.0)),
            Quantity::VehicleSetpointAngularRate,
        ),
        (
            Force::new(Vec3::new(0.0, 3000.0, 0.0), Vec3::zeros()),
            Quantity::VehicleSetpointRate,
        ),
    ];
    for (f_b_hat, quantity) in cases {
        let cfg = SafetyConfig {
            vehicle_setpoint_rate_limit: 0.2,
            vehicle_setpoint_angular_rate_limit: 0.3,
            ..config()
        };
        let (mut sup, vm) = vehicle_supervisor_m3(cfg);
        let orbital = orbital_lwr4();
        let mut twin = M3::new(&orbital, &vm, "tool", HlsConfig::default()).unwrap();
        twin.reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
            .unwrap();
        let (qd, tau) = ([0.0; 7], [0.0; 7]);
        let c = ObswCommand {
            tau_hat: &tau,
            f_b_hat,
        };
        let pose = Se3::from_translation(Vec3::new(0.0, 0.0, 0.1));
        let m = Measurement {
            q: &Q0,
            qd: &qd,
            f_e: Force::zero(),
            vehicle: Some(VehicleMeasurement {
                pose,
                twist: Motion::zero(),
            }),
        };
        let mut prev = Se3::identity();
        let mut latched = None;
        for k in 0..2000 {
            let _ = sup.observe(&m);
            twin.observe(&m).unwrap();
            let want = twin.step(&m, &c, DT).unwrap().clone();
            let step = sup.step_at(k as f64 * DT, &m, &c, DT);
            if let Some(f) = step.fault {
                assert!(step.new_fault);
                latched = Some((k, f.clone(), step.command.clone(), want, prev));
                break;
            }
            assert_eq!(step.command.vehicle_pose, want.vehicle_pose);
            prev = want.vehicle_pose;
        }
        let (k, f, cmd, want, prev) = latched.expect("the rate check must latch");
        assert!(k > 1, "{quantity:?} latched in period {k}");
        let (rate, limit) = match quantity {
            Quantity::VehicleSetpointRate => {
                ((want.vehicle_pose.trans - prev.trans).norm() / DT, 0.2)
            }
            _ => (turn_rate(&prev, &want.vehicle_pose, DT), 0.3),
        };
        match f {
            Fault::Limit {
                quantity: q,
                index: 0,
                value,
                limit: l,
            } => {
                assert_eq!((q, l), (quantity, limit));
                assert!(value > limit);
                assert!((value - rate).abs() <= 1e-9 * rate, "{value} vs {rate}");
            }
            other => panic!("wrong fault {other:?}"),
        }
        // The set-point twist was within its speed limit: the rate check caught it.
        assert!(want.vehicle_twist.lin.norm() < 1.0 && want.vehicle_twist.ang.norm() < 1.0);
        assert_eq!(cmd.vehicle_pose, pose);
        assert_eq!(cmd.vehicle_twist, Motion::zero());
        let (hold, _) = vehicle_gravity(&vm, &pose, &Q0, &qd);
        for i in 0..7 {
            assert!((cmd.tau[i] - hold[i]).abs() <= 1e-12);
        }
        assert!(f.to_string().contains(quantity.name()), "{f}");
    }
}

#[test]
fn wrench_vehicle_hold_is_gravity_minus_damping() {
    let orbital = orbital_lwr4();
    let vm = orbital_lwr4();
    let m2 = M2::new(
        &orbital,
        &vm,
        "tool",
        HlsConfig {
            vehicle_map: VehicleMap::General,
            ..HlsConfig::default()
        },
    )
    .unwrap();
    let mut sup = Supervisor::new(m2, &orbital, &vm, "tool", config()).unwrap();
    let pose = Se3::from_translation(Vec3::new(0.1, 0.2, 0.0));
    sup.reset(&Q0, &[0.0; 7], &pose, &Motion::zero()).unwrap();
    let qd = [0.01; 7];
    let tau = [0.0; 7];
    let twist = Motion::new(Vec3::new(0.02, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.01));
    let m = Measurement {
        q: &Q0,
        qd: &qd,
        f_e: Force::zero(),
        vehicle: Some(VehicleMeasurement { pose, twist }),
    };
    let c = ObswCommand {
        tau_hat: &tau,
        f_b_hat: Force::zero(),
    };
    assert!(sup.step_at(0.0, &m, &c, DT).fault.is_none());
    // A glitch in the measured twist: the momentum map jumps with no wrench to explain it.
    let glitch = Measurement {
        vehicle: Some(VehicleMeasurement {
            pose,
            twist: Motion::new(Vec3::new(0.5, 0.0, 0.0), Vec3::zeros()),
        }),
        ..m
    };
    let step = sup.step_at(DT, &glitch, &c, DT);
    assert!(matches!(
        step.fault,
        Some(Fault::Limit {
            quantity: Quantity::MomentumJump,
            ..
        })
    ));
    let (want, g_b) = vehicle_gravity(&vm, &pose, &Q0, &qd);
    for i in 0..7 {
        assert!((step.command.tau[i] - want[i]).abs() <= 1e-12);
    }
    let w = g_b - Force::new(Vec3::new(0.5, 0.0, 0.0) * 200.0, Vec3::zeros());
    assert!((step.command.vehicle_wrench.to_vec6() - w.to_vec6()).norm() < 1e-12);
    assert_eq!(step.command.vehicle_pose, pose);
}

#[test]
fn reset_refuses_an_unsafe_state_and_clears_a_safe_one() {
    let mut l = Loop::new(config());
    l.run(10);
    l.tick(|i| i.q[0] = f64::NAN);
    assert!(l.sup.fault().is_some());
    let mut q = Q0;
    q[5] = 10.0;
    assert_refused(
        l.sup
            .reset(&q, &[0.0; 7], &Se3::identity(), &Motion::zero()),
        "measured joint position",
    );
    assert!(l.sup.fault().is_some());
    l.sup
        .reset(&Q0, &[0.0; 7], &Se3::identity(), &Motion::zero())
        .unwrap();
    assert!(l.sup.fault().is_none());
}

#[test]
fn invalid_configurations_are_refused() {
    let orbital = orbital_lwr4();
    let ogfm = lwr4();
    let m1 = || M1::new(&orbital, &ogfm, "tool", HlsConfig::default()).unwrap();
    for cfg in [
        SafetyConfig {
            damping: vec![1.0; 3],
            ..SafetyConfig::default()
        },
        SafetyConfig {
            max_period: 0.0,
            ..SafetyConfig::default()
        },
        SafetyConfig {
            torque_scale: f64::NAN,
            ..SafetyConfig::default()
        },
        SafetyConfig {
            vehicle_setpoint_angular_rate_limit: -1.0,
            ..SafetyConfig::default()
        },
        SafetyConfig {
            workspace_min: [1.0, 0.0, 0.0],
            workspace_max: [0.0, 0.0, 0.0],
            ..SafetyConfig::default()
        },
    ] {
        assert!(Supervisor::new(m1(), &orbital, &ogfm, "tool", cfg).is_err());
    }
    assert!(Supervisor::new(m1(), &orbital, &ogfm, "nope", SafetyConfig::default()).is_err());
}

#[test]
fn fault_sentences_name_quantity_value_and_limit() {
    let f = Fault::Limit {
        quantity: Quantity::Torque,
        index: 3,
        value: 250.0,
        limit: 200.0,
    };
    assert_eq!(
        f.to_string(),
        "commanded joint torque [3] (tau) = 250 N m is beyond its limit 200 N m"
    );
    assert_eq!(f.quantity().name(), "tau");
    assert_eq!((f.index(), f.value(), f.limit()), (Some(3), 250.0, 200.0));
}
