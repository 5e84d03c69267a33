//! M3: a position-controlled (admittance) vehicle carries the arm (paper Sec. V-B3, Fig. 6).
//!
//! With the admittance's virtual inertia chosen as `M̂_b`, eq. (16) in (9) reduces to the
//! orbital robot's own Euler-Poincaré equation (5): the HLS integrates `(g_b, 𝒥)` from (5) and
//! (8) exactly as M1 and commands `(g_b, V_b)` to the vehicle. The arm torques follow
//! Theorem 1 (eq. 11, i = 2) in its inverse-dynamics form: the bottom rows of the
//! vehicle-manipulator's inverse dynamics at the measured vehicle motion and the orbital
//! robot's accelerations, minus `J̄ᵀ F_e`. With identical arms this is the paper's
//! `τ_2 = −τ_2d + τ̂` (`docs/method.md`, § Modalities and baselines).

use crate::error::{Error, Result};
use crate::hls::facility::VehicleFacility;
use crate::hls::spacecraft::MomentumSpacecraft;
use crate::hls::{
    orbital_robot, CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls,
    HlsConfig, Method, OrbitalState, Validator,
};
use crate::integrate::{integrate_momentum_map, SpacecraftState};
use crate::model::Model;
use crate::spatial::Force;
use crate::validate::check_facility_command;

/// The M3 modality.
#[derive(Clone, Debug)]
pub struct M3 {
    sim: MomentumSpacecraft,
    facility: VehicleFacility,
    validator: Validator,
    cmd: FacilityCommand,
}

impl M3 {
    /// An M3 HLS of `orbital` on the vehicle-manipulator `vm` (a floating model whose root is
    /// the vehicle flange `{B}` carrying the arm), with the F/T wrench at `ee_frame`.
    pub fn new(orbital: &Model, vm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        config.check()?;
        let facility = VehicleFacility::new(vm, ee_frame, "the M3 facility (vehicle-manipulator)")?;
        let orb = orbital_robot(orbital, vm, ee_frame)?;
        Ok(Self {
            validator: config.validator(vm, true),
            facility,
            cmd: FacilityCommand::new(orb.nq()),
            sim: MomentumSpacecraft::new(orb),
        })
    }

    /// The simulated spacecraft state `(g_b, 𝒥)` (already advanced by the last step).
    pub fn spacecraft(&self) -> &SpacecraftState {
        &self.sim.state
    }
}

impl Hls for M3 {
    fn method(&self) -> Method {
        Method::M3
    }

    fn validator(&self) -> &Validator {
        &self.validator
    }

    fn state(&self) -> &OrbitalState {
        self.sim.orb.state()
    }

    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()> {
        self.sim.reset(&r)?;
        self.cmd.vehicle_pose = *r.g_b;
        self.cmd.vehicle_twist = *r.v_b;
        Ok(())
    }

    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        self.sim.at(m.get())?;
        Ok(self.sim.orb.state())
    }

    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        let (m, c, dt) = (p.measurement().get(), p.command(), p.dt());
        let vehicle = m.vehicle.ok_or(Error::Missing("vehicle pose and twist"))?;
        let orb = self
            .sim
            .at(m)?
            .accelerations(c.tau_hat, &c.f_b_hat, &m.f_e)?;
        let lp = orb.lp();
        let mut unused = Force::zero();
        self.facility.inverse_dynamics(
            m,
            &vehicle,
            &lp.vdot_b,
            lp.qdd.as_slice(),
            &mut unused,
            self.cmd.tau.as_mut_slice(),
        )?;
        let (v_b, vdot_b, w_b) = (lp.v_b, lp.vdot_b, orb.base_wrench(&c.f_b_hat));
        let mut next = self.sim.state;
        integrate_momentum_map(&mut next, &v_b, &w_b, dt);
        self.cmd.vehicle_pose = next.g_b;
        self.cmd.vehicle_twist = v_b + vdot_b * dt;
        check_facility_command(&self.cmd)?;
        self.sim.state = next;
        Ok(&self.cmd)
    }
}
