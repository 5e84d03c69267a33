//! M2: a vehicle with a wrench (impedance) interface carries the arm (paper Sec. V-B2, Fig. 5).
//!
//! The vehicle realizes the spacecraft motion physically; the orbital robot's state is read
//! from the measured vehicle pose and twist. Two vehicle maps:
//! - [`VehicleMap::Paper`]: Theorem 2, eq. (14) (total wrench from its proof, NOTES.md), with
//!   `μ = μ̄` measured, and the arm torques of Theorem 1, eq. (11) with i = 2. It keeps `μ`;
//!   `g_b` follows only when the vehicle-manipulator's connection equals the orbital robot's.
//! - [`VehicleMap::General`] (our extension, NOTES.md): inverse dynamics of the
//!   vehicle-manipulator at the orbital robot's model accelerations `(V̇_b*, q̈*)`; keeps
//!   `g_b`, `V_b` and `q` for any vehicle.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{Error, Result};
use crate::hls::orbital::OrbitalSim;
use crate::hls::{
    check_command, check_measurement, check_reset, stack, FacilityCommand, Hls, HlsConfig,
    Measurement, Method, ObswCommand, OrbitalState, VehicleMap, VehicleMeasurement,
};
use crate::lp::{
    connection_times, decouple, set_base_twist, set_locked_velocity, shape_bias, LpData,
};
use crate::maps::{general_vehicle_map, theorem1_vehicle, theorem2_total_wrench, vehicle_gravity};
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Motion, Se3};

/// The M2 modality.
#[derive(Clone, Debug)]
pub struct M2 {
    orb: OrbitalSim,
    vm: Model,
    vm_data: Data,
    vm_lp: LpData,
    vm_ee: FrameId,
    config: HlsConfig,
    cmd: FacilityCommand,
    v_full: DVector<f64>,
    a_full: DVector<f64>,
}

impl M2 {
    /// An M2 HLS of `orbital` on the vehicle-manipulator `vm` (floating model: the vehicle body
    /// with its own inertia, carrying the arm), the F/T wrench at `ee_frame`; the map is
    /// `config.vehicle_map`.
    pub fn new(orbital: &Model, vm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        if !vm.is_floating() {
            return Err(Error::NeedsFloatingBase(
                "the M2 facility (vehicle-manipulator)",
            ));
        }
        let mut orb = OrbitalSim::new(orbital, vm, ee_frame)?;
        orb.needs_dm_b = config.vehicle_map == VehicleMap::Paper;
        Ok(Self {
            vm_ee: vm.frame_id(ee_frame)?,
            vm_data: Data::new(vm),
            vm_lp: LpData::new(vm)?,
            v_full: DVector::zeros(vm.nv()),
            a_full: DVector::zeros(vm.nv()),
            vm: vm.clone(),
            config,
            cmd: FacilityCommand::new(orb.model.nq()),
            orb,
        })
    }

    /// The orbital base state from the measured vehicle (see the module doc).
    fn set_orbital_base(&mut self, q: &[f64], qd: &[f64], v: &VehicleMeasurement) -> Result<()> {
        match self.config.vehicle_map {
            VehicleMap::General => set_base_twist(&mut self.orb.lp, &v.pose, &v.twist, qd),
            VehicleMap::Paper => {
                decouple(
                    &self.vm,
                    &mut self.vm_data,
                    &mut self.vm_lp,
                    q,
                    Some(qd),
                    self.vm_ee,
                )?;
                let mu_bar = v.twist + connection_times(&self.vm_lp, qd);
                set_locked_velocity(&mut self.orb.lp, &v.pose, &mu_bar, qd);
            }
        }
        Ok(())
    }

    fn paper_map(
        &mut self,
        m: &Measurement,
        c: &ObswCommand,
        v: &VehicleMeasurement,
    ) -> Result<()> {
        set_base_twist(&mut self.vm_lp, &v.pose, &v.twist, m.qd);
        shape_bias(&self.vm, &mut self.vm_data, &mut self.vm_lp, m.qd);
        let f_bar = theorem2_total_wrench(&self.orb.lp, &self.vm_lp, m.qd, &c.f_b_hat, &m.f_e);
        vehicle_gravity(&self.vm, &mut self.vm_data, &v.pose, m.q)?;
        let gravity = self.vm_data.g.as_slice();
        self.cmd.vehicle_wrench = f_bar + Force::from_slice(&gravity[..6]);
        let qdd = self.orb.lp.qdd.as_slice();
        theorem1_vehicle(
            &self.vm_lp,
            gravity,
            qdd,
            &f_bar,
            &m.f_e,
            self.cmd.tau.as_mut_slice(),
        );
        Ok(())
    }

    fn general_map(&mut self, m: &Measurement, v: &VehicleMeasurement) -> Result<()> {
        let lp = &self.orb.lp;
        stack(&mut self.v_full, &v.twist, m.qd);
        stack(&mut self.a_full, &lp.vdot_b, lp.qdd.as_slice());
        general_vehicle_map(
            &self.vm,
            &mut self.vm_data,
            &v.pose,
            m.q,
            self.v_full.as_slice(),
            self.a_full.as_slice(),
            &m.f_e,
            self.vm_ee,
            &mut self.cmd.vehicle_wrench,
            self.cmd.tau.as_mut_slice(),
        )
    }
}

impl Hls for M2 {
    fn method(&self) -> Method {
        Method::M2
    }

    fn nq(&self) -> usize {
        self.vm.nq()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        check_reset(self.nq(), q, qd, g_b, v_b)?;
        self.orb.reset_from_twist(q, qd, g_b, v_b)?;
        Ok(())
    }

    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        check_measurement(&self.vm, m, self.config.limit_tolerance, true)?;
        let v = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        if self.orb.decouple_at(m.q, m.qd, m.vehicle.as_ref())? {
            if let Err(e) = self.set_orbital_base(m.q, m.qd, &v) {
                self.orb.invalidate();
                return Err(e);
            }
            self.orb.snapshot(&v.pose, m.q, m.qd);
        }
        Ok(&self.orb.state)
    }

    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        check_command(self.nq(), c, dt)?;
        self.observe(m)?;
        let v = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        self.orb.accelerations(m.qd, c, &m.f_e);
        match self.config.vehicle_map {
            VehicleMap::Paper => self.paper_map(m, c, &v)?,
            VehicleMap::General => self.general_map(m, &v)?,
        }
        self.cmd.check_finite()?;
        self.orb.invalidate();
        Ok(&self.cmd)
    }

    fn state(&self) -> &OrbitalState {
        &self.orb.state
    }
}
