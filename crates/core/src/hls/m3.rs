//! M3: a position-controlled (admittance) vehicle carries the arm (paper Sec. V-B3, Fig. 6).
//!
//! With the admittance's virtual inertia chosen as `M̂_b`, eq. (16) in (9) reduces to the
//! orbital robot's own Euler-Poincaré equation (5): the HLS integrates `(g_b, 𝒥)` from (5) and
//! (8) exactly as M1 and commands `(g_b, V_b)` to the vehicle. The arm torques follow
//! Theorem 1 (eq. 11, i = 2) in its inverse-dynamics form: the bottom rows of the
//! vehicle-manipulator's inverse dynamics at the measured vehicle motion and the orbital
//! robot's accelerations, minus `J̄ᵀ F_e`. With identical arms this is the paper's
//! `τ_2 = −τ_2d + τ̂`.

use nalgebra::DVector;

use crate::data::Data;
use crate::error::{Error, Result};
use crate::hls::orbital::OrbitalSim;
use crate::hls::{
    check_command, check_measurement, check_reset, stack, FacilityCommand, Hls, HlsConfig,
    Measurement, Method, ObswCommand, OrbitalState,
};
use crate::integrate::{integrate_momentum_map, SpacecraftState};
use crate::maps::general_vehicle_map;
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Motion, Se3};

/// The M3 modality.
#[derive(Clone, Debug)]
pub struct M3 {
    orb: OrbitalSim,
    vm: Model,
    vm_data: Data,
    vm_ee: FrameId,
    spacecraft: SpacecraftState,
    config: HlsConfig,
    cmd: FacilityCommand,
    v_full: DVector<f64>,
    a_full: DVector<f64>,
}

impl M3 {
    /// An M3 HLS of `orbital` on the vehicle-manipulator `vm` (a floating model whose root is
    /// the vehicle flange `{B}` carrying the arm), with the F/T wrench at `ee_frame`.
    pub fn new(orbital: &Model, vm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        if !vm.is_floating() {
            return Err(Error::NeedsFloatingBase(
                "the M3 facility (vehicle-manipulator)",
            ));
        }
        let orb = OrbitalSim::new(orbital, vm, ee_frame)?;
        Ok(Self {
            vm_ee: vm.frame_id(ee_frame)?,
            vm_data: Data::new(vm),
            v_full: DVector::zeros(vm.nv()),
            a_full: DVector::zeros(vm.nv()),
            vm: vm.clone(),
            spacecraft: SpacecraftState::default(),
            config,
            cmd: FacilityCommand::new(orb.model.nq()),
            orb,
        })
    }

    /// The simulated spacecraft state `(g_b, 𝒥)` (already advanced by the last step).
    pub fn spacecraft(&self) -> &SpacecraftState {
        &self.spacecraft
    }
}

impl Hls for M3 {
    fn method(&self) -> Method {
        Method::M3
    }

    fn nq(&self) -> usize {
        self.vm.nq()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        check_reset(self.nq(), q, qd, g_b, v_b)?;
        self.spacecraft = self.orb.reset_from_twist(q, qd, g_b, v_b)?;
        self.cmd.vehicle_pose = *g_b;
        self.cmd.vehicle_twist = *v_b;
        Ok(())
    }

    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        check_measurement(&self.vm, m, self.config.limit_tolerance, true)?;
        self.orb.observe_momentum(&self.spacecraft, m.q, m.qd)?;
        Ok(&self.orb.state)
    }

    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        check_command(self.nq(), c, dt)?;
        self.observe(m)?;
        let vehicle = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        self.orb.accelerations(m.qd, c, &m.f_e);
        let lp = &self.orb.lp;
        stack(&mut self.v_full, &vehicle.twist, m.qd);
        stack(&mut self.a_full, &lp.vdot_b, lp.qdd.as_slice());
        let mut unused = Force::zero();
        general_vehicle_map(
            &self.vm,
            &mut self.vm_data,
            &vehicle.pose,
            m.q,
            self.v_full.as_slice(),
            self.a_full.as_slice(),
            &m.f_e,
            self.vm_ee,
            &mut unused,
            self.cmd.tau.as_mut_slice(),
        )?;
        let mut next = self.spacecraft;
        let w_b = self.orb.base_wrench(c);
        integrate_momentum_map(&mut next, &lp.v_b, &w_b, dt);
        self.cmd.vehicle_pose = next.g_b;
        self.cmd.vehicle_twist = lp.v_b + lp.vdot_b * dt;
        self.cmd.check_finite()?;
        self.spacecraft = next;
        self.orb.invalidate();
        Ok(&self.cmd)
    }

    fn state(&self) -> &OrbitalState {
        &self.orb.state
    }
}
