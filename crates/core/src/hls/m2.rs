//! M2: a vehicle with a wrench (impedance) interface carries the arm (paper Sec. V-B2, Fig. 5).
//!
//! The vehicle realizes the spacecraft motion physically; the orbital robot's state is read
//! from the measured vehicle pose and twist. Two vehicle maps (`docs/method.md`, § Theorem 2
//! and the general vehicle map):
//! - [`VehicleMap::Paper`]: Theorem 2, eq. (14) (the total wrench of its proof), with
//!   `μ = μ̄` measured, and the arm torques of Theorem 1, eq. (11) with i = 2. It keeps `μ`;
//!   `g_b` follows only when the vehicle-manipulator's connection equals the orbital robot's.
//! - [`VehicleMap::General`] (our extension): inverse dynamics of the vehicle-manipulator at
//!   the orbital robot's model accelerations `(V̇_b*, q̈*)`; keeps `g_b`, `V_b` and `q` for any
//!   vehicle.

use nalgebra::DVector;

use crate::error::{Error, Result};
use crate::hls::facility::VehicleFacility;
use crate::hls::{
    orbital_robot, CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls,
    HlsConfig, Measurement, Method, ObswCommand, OrbitalRobot, OrbitalState, Validator, VehicleMap,
    VehicleMeasurement,
};
use crate::lp::{connection_times, decouple, set_base_twist, shape_bias, LpData};
use crate::maps::{theorem1_vehicle, theorem2_total_wrench, vehicle_gravity};
use crate::model::Model;
use crate::orbital::{Configured, Moving};
use crate::spatial::Force;
use crate::validate::check_facility_command;

/// The M2 modality.
#[derive(Clone, Debug)]
pub struct M2 {
    orb: OrbitalRobot,
    facility: VehicleFacility,
    paper: PaperMap,
    map: VehicleMap,
    validator: Validator,
    cmd: FacilityCommand,
}

impl M2 {
    /// An M2 HLS of `orbital` on the vehicle-manipulator `vm` (floating model: the vehicle body
    /// with its own inertia, carrying the arm), the F/T wrench at `ee_frame`; the map is
    /// `config.vehicle_map`.
    pub fn new(orbital: &Model, vm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        config.check()?;
        let facility = VehicleFacility::new(
            vm,
            orbital,
            ee_frame,
            "the M2 facility (vehicle-manipulator)",
        )?;
        let mut orb = orbital_robot(orbital, vm, ee_frame)?;
        if config.vehicle_map == VehicleMap::Paper {
            orb = orb.with_locked_inertia_derivative();
        }
        Ok(Self {
            paper: PaperMap::new(vm)?,
            validator: config.validator(vm, true),
            map: config.vehicle_map,
            cmd: FacilityCommand::new(orb.nq()),
            facility,
            orb,
        })
    }
}

/// The orbital base state from the measured vehicle (see the module doc).
fn set_orbital_base<'a>(
    orb: Configured<'a>,
    facility: &mut VehicleFacility,
    paper: &mut PaperMap,
    map: VehicleMap,
    m: &Measurement,
    v: &VehicleMeasurement,
) -> Result<Moving<'a>> {
    match map {
        VehicleMap::General => orb.with_base_twist(&v.pose, &v.twist, m.qd),
        VehicleMap::Paper => {
            paper.decouple(facility, m.q, m.qd)?;
            let mu_bar = v.twist + connection_times(&paper.vm_lp, m.qd);
            orb.with_locked_velocity(&v.pose, &mu_bar, m.qd)
        }
    }
}

/// The vehicle-manipulator's own decoupling, for the paper's map.
#[derive(Clone, Debug)]
struct PaperMap {
    vm_lp: LpData,
    /// The joints `(q, q̇)` the configuration terms and `Ṁ̄_b` in `vm_lp` hold, if current.
    at_q: DVector<f64>,
    at_qd: DVector<f64>,
    current: bool,
}

impl PaperMap {
    fn new(vm: &Model) -> Result<Self> {
        Ok(Self {
            vm_lp: LpData::new(vm)?,
            at_q: DVector::zeros(vm.nq()),
            at_qd: DVector::zeros(vm.nq()),
            current: false,
        })
    }

    /// The vehicle-manipulator's `M̄_b`, `Ā_l`, `Λ̄_q`, `J̄`, `Ṁ̄_b` at `(q, q̇)`, unless they
    /// are already those of `(q, q̇)`.
    fn decouple(&mut self, f: &mut VehicleFacility, q: &[f64], qd: &[f64]) -> Result<()> {
        if self.current && self.at_q.as_slice() == q && self.at_qd.as_slice() == qd {
            return Ok(());
        }
        self.current = false;
        decouple(&f.model, &mut f.data, &mut self.vm_lp, q, Some(qd), f.ee)?;
        self.at_q.copy_from_slice(q);
        self.at_qd.copy_from_slice(qd);
        self.current = true;
        Ok(())
    }

    /// Theorem 2 (eq. 14) for the vehicle wrench and Theorem 1 (eq. 11, i = 2) for the arm,
    /// into `cmd`, after `set_orbital_base` decoupled the vehicle-manipulator at `m`.
    fn command(
        &mut self,
        f: &mut VehicleFacility,
        orb_lp: &LpData,
        m: &Measurement,
        c: &ObswCommand,
        v: &VehicleMeasurement,
        cmd: &mut FacilityCommand,
    ) -> Result<()> {
        set_base_twist(&mut self.vm_lp, &v.pose, &v.twist, m.qd);
        shape_bias(&f.model, &mut f.data, &mut self.vm_lp, m.qd);
        let f_bar = theorem2_total_wrench(orb_lp, &self.vm_lp, m.qd, &c.f_b_hat, &m.f_e);
        vehicle_gravity(&f.model, &mut f.data, &v.pose, m.q)?;
        let gravity = f.data.g.as_slice();
        cmd.vehicle_wrench = f_bar + Force::from_slice(&gravity[..6]);
        theorem1_vehicle(
            &self.vm_lp,
            gravity,
            orb_lp.qdd.as_slice(),
            &f_bar,
            &m.f_e,
            cmd.tau.as_mut_slice(),
        );
        Ok(())
    }
}

impl Hls for M2 {
    fn method(&self) -> Method {
        Method::M2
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
        Ok(())
    }

    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        let m = m.get();
        let v = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        let orb = self.orb.configure(m.q)?;
        set_orbital_base(orb, &mut self.facility, &mut self.paper, self.map, m, &v)?;
        Ok(self.orb.state())
    }

    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        let (m, c) = (p.measurement().get(), p.command());
        let v = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        let orb = self.orb.configure(m.q)?;
        let paper = &mut self.paper;
        let orb = set_orbital_base(orb, &mut self.facility, paper, self.map, m, &v)?
            .accelerations(c.tau_hat, &c.f_b_hat, &m.f_e)?;
        let lp = orb.lp();
        match self.map {
            VehicleMap::Paper => {
                let f = &mut self.facility;
                self.paper.command(f, lp, m, c, &v, &mut self.cmd)?;
            }
            VehicleMap::General => {
                self.facility.inverse_dynamics(
                    m,
                    &v,
                    &lp.vdot_b,
                    lp.qdd.as_slice(),
                    &mut self.cmd.vehicle_wrench,
                    self.cmd.tau.as_mut_slice(),
                )?;
            }
        }
        check_facility_command(&self.cmd)?;
        Ok(&self.cmd)
    }
}
