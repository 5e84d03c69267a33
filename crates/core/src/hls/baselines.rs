//! The baselines of Sec. VI, with the same interface as the proposed modalities; only the
//! spacecraft simulation differs from M1 (fixed-base arm, Theorem 1, eq. 13) and M3 (vehicle,
//! the joint rows of the general vehicle map, set-points from the simulated base):
//!
//! - P0: the full Hamel equations (3) with state `(g_b, V_b)` and actuation `[F̂_b; τ̂]`:
//!   `V̇_b` is the orbital robot's model acceleration, so residual torques in `τ̂` (for example
//!   gravity-compensation error) make the spacecraft drift.
//! - P1: only the first row of (3), `M_b V̇_b = F̂_b + J_bᵀ F_e − M_bq q̈̃ − c_b`, with `q̈̃`
//!   from numerically differentiated `q̇` through a first-order [`LowPass`] (cut-off
//!   [`HlsConfig::p1_cutoff_hz`], 10 Hz by default): it injects non-physical momentum.
//!
//! On a position-controlled vehicle ([`Baseline::on_vehicle`], the paper's Fig. 11) the
//! integrated `(g_b, V_b)` is the vehicle's set-point and the arm torques are the joint rows of
//! the vehicle-manipulator's inverse dynamics at `(V̇_b, q̈*)`.

use crate::error::{Error, Result};
use crate::hls::facility::{FixedFacility, VehicleFacility};
use crate::hls::{
    orbital_robot, CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls,
    HlsConfig, LowPass, Measurement, Method, OrbitalRobot, OrbitalState, Validator,
};
use crate::integrate::integrate_base_twist;
use crate::lp::LpData;
use crate::model::Model;
use crate::orbital::Accelerated;
use crate::spatial::{Force, Motion, Se3, Vec6};
use crate::validate::check_facility_command;

/// Which baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaselineKind {
    /// P0: full Hamel equations.
    P0,
    /// P1: first row of the Hamel equations with filtered `q̈̃`.
    P1,
}

/// The facility a baseline drives.
#[derive(Clone, Debug)]
enum Facility {
    Fixed(FixedFacility),
    Vehicle(VehicleFacility),
}

/// A baseline HLS (P0 or P1) on a fixed-base OGFM or a position-controlled vehicle.
#[derive(Clone, Debug)]
pub struct Baseline {
    kind: BaselineKind,
    orb: OrbitalRobot,
    facility: Facility,
    g_b: Se3,
    v_b: Motion,
    validator: Validator,
    cmd: FacilityCommand,
    filter: LowPass,
}

impl Baseline {
    /// A P0 or P1 HLS of `orbital` on the fixed-base `ogfm`.
    pub fn new(
        kind: BaselineKind,
        orbital: &Model,
        ogfm: &Model,
        ee_frame: &str,
        config: HlsConfig,
    ) -> Result<Self> {
        config.check()?;
        let what = "the baseline facility (OGFM)";
        let facility = Facility::Fixed(FixedFacility::new(ogfm, orbital, ee_frame, what)?);
        Self::with_facility(kind, orbital, ogfm, ee_frame, config, facility, false)
    }

    /// A P0 or P1 HLS of `orbital` on the position-controlled vehicle-manipulator `vm` (a
    /// floating model rooted at the vehicle flange), as M3 drives it.
    pub fn on_vehicle(
        kind: BaselineKind,
        orbital: &Model,
        vm: &Model,
        ee_frame: &str,
        config: HlsConfig,
    ) -> Result<Self> {
        config.check()?;
        let what = "the baseline's vehicle (vehicle-manipulator)";
        let facility = Facility::Vehicle(VehicleFacility::new(vm, orbital, ee_frame, what)?);
        Self::with_facility(kind, orbital, vm, ee_frame, config, facility, true)
    }

    fn with_facility(
        kind: BaselineKind,
        orbital: &Model,
        facility_model: &Model,
        ee_frame: &str,
        config: HlsConfig,
        facility: Facility,
        vehicle: bool,
    ) -> Result<Self> {
        let orb = orbital_robot(orbital, facility_model, ee_frame)?;
        let n = orb.nq();
        Ok(Self {
            kind,
            facility,
            g_b: Se3::identity(),
            v_b: Motion::zero(),
            validator: config.validator(facility_model, vehicle),
            cmd: FacilityCommand::new(n),
            filter: LowPass::new(n, config.p1_cutoff_hz),
            orb,
        })
    }

    /// The simulated spacecraft pose and body twist (already advanced by the last step).
    pub fn base(&self) -> (Se3, Motion) {
        (self.g_b, self.v_b)
    }
}

/// P1's base acceleration `M_b⁻¹ (F̂_b + J_bᵀ F_e − c_b − M_bq q̈̃)` from the first row of (3).
fn p1_base_acceleration(orb: &Accelerated, f_b_hat: &Force, qdd_filtered: &[f64]) -> Motion {
    let lp = orb.lp();
    let mut rhs: Vec6 = orb.base_wrench(f_b_hat).to_vec6() - lp.c_b.to_vec6();
    for (k, qdd) in qdd_filtered.iter().enumerate() {
        for r in 0..6 {
            rhs[r] -= lp.m_bq[(r, k)] * qdd;
        }
    }
    Motion::from_vec6(&lp.solve_m_b(&rhs))
}

impl Baseline {
    /// The facility command at the measurement with the spacecraft acceleration `vdot_b`.
    fn facility_command(
        facility: &mut Facility,
        orb: &Accelerated,
        m: &Measurement,
        vdot_b: &Motion,
        cmd: &mut FacilityCommand,
    ) -> Result<()> {
        match facility {
            Facility::Fixed(f) => f.torques(
                orb.data(),
                m,
                orb.lp().qdd().as_slice(),
                cmd.tau.as_mut_slice(),
            ),
            Facility::Vehicle(f) => {
                let v = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
                let qdd = orb.lp().qdd.as_slice();
                let mut unused = Force::zero();
                f.inverse_dynamics(m, &v, vdot_b, qdd, &mut unused, cmd.tau.as_mut_slice())?;
            }
        }
        Ok(())
    }
}

impl Hls for Baseline {
    fn method(&self) -> Method {
        match self.kind {
            BaselineKind::P0 => Method::P0,
            BaselineKind::P1 => Method::P1,
        }
    }

    fn validator(&self) -> &Validator {
        &self.validator
    }

    fn state(&self) -> &OrbitalState {
        self.orb.state()
    }

    fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        self.orb.last_configuration()
    }

    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()> {
        self.orb
            .configure(r.q)?
            .with_base_twist(r.g_b, r.v_b, r.qd)?;
        self.g_b = *r.g_b;
        self.v_b = *r.v_b;
        self.filter.reset(r.qd);
        if let Facility::Vehicle(_) = self.facility {
            self.cmd.vehicle_pose = *r.g_b;
            self.cmd.vehicle_twist = *r.v_b;
        }
        Ok(())
    }

    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        let m = m.get();
        self.orb
            .configure(m.q)?
            .with_base_twist(&self.g_b, &self.v_b, m.qd)?;
        Ok(self.orb.state())
    }

    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        let (m, c, dt) = (p.measurement().get(), p.command(), p.dt());
        let orb = self
            .orb
            .configure(m.q)?
            .with_base_twist(&self.g_b, &self.v_b, m.qd)?
            .accelerations(c.tau_hat, &c.f_b_hat, &m.f_e)?;
        let vdot_b = match self.kind {
            BaselineKind::P0 => orb.lp().vdot_b,
            BaselineKind::P1 => {
                let qdd = self.filter.peek(m.qd, dt);
                p1_base_acceleration(&orb, &c.f_b_hat, qdd)
            }
        };
        if !vdot_b.is_finite() {
            return Err(Error::NonFinite {
                what: "baseline base acceleration",
                index: 0,
            });
        }
        Self::facility_command(&mut self.facility, &orb, m, &vdot_b, &mut self.cmd)?;
        let (mut g_b, mut v_b) = (self.g_b, self.v_b);
        integrate_base_twist(&mut g_b, &mut v_b, &vdot_b, dt);
        if let Facility::Vehicle(_) = self.facility {
            self.cmd.vehicle_pose = g_b;
            self.cmd.vehicle_twist = v_b;
        }
        check_facility_command(&self.cmd)?;
        if !(g_b.is_finite() && v_b.is_finite()) {
            return Err(Error::NonFinite {
                what: "baseline base state",
                index: 0,
            });
        }
        (self.g_b, self.v_b) = (g_b, v_b);
        if self.kind == BaselineKind::P1 {
            self.filter.commit(m.qd);
        }
        Ok(&self.cmd)
    }
}
