//! The P1 baseline on a position-controlled (admittance) vehicle, to compare with M3 as in the
//! paper's Fig. 11. The core's [`Baseline`](orbhls_core::hls::Baseline) drives a fixed-base
//! facility only; this is the same spacecraft simulation (the first row of the Hamel equations
//! (3) with `q̈̃` from differentiated, 10 Hz low-passed joint velocities) whose `(g_b, V_b)`
//! is sent to the vehicle as its set-point, the arm torques being the joint rows of the
//! vehicle-manipulator's inverse dynamics at `(V̇_b, q̈*)`, as in M3.

use nalgebra::DVector;
use orbhls_core::error::{check_finite, check_len};
use orbhls_core::hls::{
    FacilityCommand, Hls, HlsConfig, Measurement, Method, ObswCommand, OrbitalState,
};
use orbhls_core::integrate::integrate_base_twist;
use orbhls_core::lp::{decouple, model_accelerations, set_base_twist, shape_bias, LpData};
use orbhls_core::maps::general_vehicle_map;
use orbhls_core::spatial::{Vec3, Vec6};
use orbhls_core::{Data, Error, Force, FrameId, Model, Motion, Result, Se3};

use crate::sensors::low_pass_gain;

/// P1 on an admittance vehicle.
#[derive(Clone, Debug)]
pub struct P1Vehicle {
    orb: Model,
    orb_data: Data,
    lp: LpData,
    orb_ee: FrameId,
    vm: Model,
    vm_data: Data,
    vm_ee: FrameId,
    config: HlsConfig,
    g_b: Se3,
    v_b: Motion,
    cmd: FacilityCommand,
    state: OrbitalState,
    prev_qd: Vec<f64>,
    qdd_filtered: Vec<f64>,
    qdd_next: Vec<f64>,
    v_full: Vec<f64>,
    a_full: Vec<f64>,
}

impl P1Vehicle {
    /// P1 for `orbital` on the vehicle-manipulator `vm` (floating, rooted at the flange), the
    /// F/T wrench at `ee_frame`.
    pub fn new(orbital: &Model, vm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        if !vm.is_floating() || !orbital.is_floating() {
            return Err(Error::NeedsFloatingBase("P1 on a vehicle"));
        }
        if orbital.nq() != vm.nq() {
            return Err(Error::ModelMismatch("different joint counts"));
        }
        let orb = orbital.clone().with_gravity(Vec3::zeros())?;
        let n = orb.nq();
        Ok(Self {
            orb_ee: orb.frame_id(ee_frame)?,
            orb_data: Data::new(&orb),
            lp: LpData::new(&orb)?,
            vm_ee: vm.frame_id(ee_frame)?,
            vm_data: Data::new(vm),
            vm: vm.clone(),
            config,
            g_b: Se3::identity(),
            v_b: Motion::zero(),
            cmd: FacilityCommand {
                tau: DVector::zeros(n),
                vehicle_wrench: Force::zero(),
                vehicle_pose: Se3::identity(),
                vehicle_twist: Motion::zero(),
            },
            state: OrbitalState {
                g_b: Se3::identity(),
                v_b: Motion::zero(),
                mu: Motion::zero(),
                momentum_map: Force::zero(),
                q: DVector::zeros(n),
                qd: DVector::zeros(n),
            },
            prev_qd: vec![0.0; n],
            qdd_filtered: vec![0.0; n],
            qdd_next: vec![0.0; n],
            v_full: vec![0.0; n + 6],
            a_full: vec![0.0; n + 6],
            orb,
        })
    }

    fn check(&self, m: &Measurement) -> Result<()> {
        let n = self.orb.nq();
        check_len("q", m.q, n)?;
        check_len("qd", m.qd, n)?;
        check_finite("q", m.q)?;
        check_finite("qd", m.qd)?;
        let tol = self.config.limit_tolerance;
        for (i, (&q, l)) in m.q.iter().zip(self.vm.limits()).enumerate() {
            if q < l.lower - tol || q > l.upper + tol {
                return Err(Error::JointLimit {
                    index: i,
                    value: q,
                    lower: l.lower,
                    upper: l.upper,
                });
            }
        }
        Ok(())
    }

    /// P1's base acceleration: `M_b⁻¹ (F̂_b + J_bᵀ F_e − M_bq q̈̃ − c_b)` with the filtered `q̈̃`.
    fn base_acceleration(&mut self, qd: &[f64], c: &ObswCommand, f_e: &Force, dt: f64) -> Motion {
        let a = low_pass_gain(self.config.p1_cutoff_hz, dt);
        for i in 0..qd.len() {
            let raw = (qd[i] - self.prev_qd[i]) / dt;
            self.qdd_next[i] = self.qdd_filtered[i] + a * (raw - self.qdd_filtered[i]);
        }
        let lp = &self.lp;
        let mut rhs: Vec6 =
            c.f_b_hat.to_vec6() + lp.j_b.transpose() * f_e.to_vec6() - lp.c_b.to_vec6();
        for (k, qdd) in self.qdd_next.iter().enumerate() {
            for r in 0..6 {
                rhs[r] -= lp.m_bq[(r, k)] * qdd;
            }
        }
        Motion::from_vec6(&lp.solve_m_b(&rhs))
    }
}

impl Hls for P1Vehicle {
    fn method(&self) -> Method {
        Method::P1
    }

    fn nq(&self) -> usize {
        self.orb.nq()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        check_len("q", q, self.nq())?;
        check_len("qd", qd, self.nq())?;
        self.g_b = *g_b;
        self.v_b = *v_b;
        self.prev_qd.copy_from_slice(qd);
        self.qdd_filtered.fill(0.0);
        self.cmd.vehicle_pose = *g_b;
        self.cmd.vehicle_twist = *v_b;
        let m = Measurement {
            q,
            qd,
            f_e: Force::zero(),
            vehicle: None,
        };
        self.observe(&m).map(|_| ())
    }

    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        self.check(m)?;
        decouple(
            &self.orb,
            &mut self.orb_data,
            &mut self.lp,
            m.q,
            None,
            self.orb_ee,
        )?;
        set_base_twist(&mut self.lp, &self.g_b, &self.v_b, m.qd);
        let s = &mut self.state;
        s.g_b = self.g_b;
        s.v_b = self.lp.v_b;
        s.mu = self.lp.mu;
        s.momentum_map = self.lp.momentum_map;
        s.q.copy_from_slice(m.q);
        s.qd.copy_from_slice(m.qd);
        Ok(&self.state)
    }

    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        check_len("tau_hat", c.tau_hat, self.nq())?;
        check_finite("tau_hat", c.tau_hat)?;
        let vehicle = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        self.observe(m)?;
        shape_bias(&self.orb, &mut self.orb_data, &mut self.lp, m.qd);
        model_accelerations(&mut self.lp, c.tau_hat, &c.f_b_hat, &m.f_e);
        let vdot = self.base_acceleration(m.qd, c, &m.f_e, dt);
        vehicle.twist.write_to(&mut self.v_full[..6]);
        self.v_full[6..].copy_from_slice(m.qd);
        vdot.write_to(&mut self.a_full[..6]);
        self.a_full[6..].copy_from_slice(self.lp.qdd.as_slice());
        let mut unused = Force::zero();
        general_vehicle_map(
            &self.vm,
            &mut self.vm_data,
            &vehicle.pose,
            m.q,
            &self.v_full,
            &self.a_full,
            &m.f_e,
            self.vm_ee,
            &mut unused,
            self.cmd.tau.as_mut_slice(),
        )?;
        check_finite("facility command tau", self.cmd.tau.as_slice())?;
        let (mut g_b, mut v_b) = (self.g_b, self.v_b);
        integrate_base_twist(&mut g_b, &mut v_b, &vdot, dt);
        if !(g_b.is_finite() && v_b.is_finite()) {
            return Err(Error::NonFinite {
                what: "vehicle set-point",
                index: 0,
            });
        }
        (self.g_b, self.v_b) = (g_b, v_b);
        self.cmd.vehicle_pose = self.g_b;
        self.cmd.vehicle_twist = self.v_b;
        self.qdd_filtered.copy_from_slice(&self.qdd_next);
        self.prev_qd.copy_from_slice(m.qd);
        Ok(&self.cmd)
    }

    fn state(&self) -> &OrbitalState {
        &self.state
    }
}
