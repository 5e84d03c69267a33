//! M1: software simulation of the spacecraft with a fixed-base OGFM (paper Sec. V-B1, Fig. 4).
//!
//! The spacecraft state `(g_b, 𝒥)` is integrated from the Euler-Poincaré equation (5) in its
//! inertial form and the reconstruction (8), using only the measured `(q, q̇)` and `F_e`; the
//! arm follows the orbital robot through Theorem 1, eq. (13).

use crate::error::Result;
use crate::hls::compensation::Compensator;
use crate::hls::facility::FixedFacility;
use crate::hls::spacecraft::MomentumSpacecraft;
use crate::hls::{
    orbital_robot, CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls,
    HlsConfig, Method, OrbitalState, PassivityState, Validator,
};
use crate::integrate::{integrate_momentum_map, SpacecraftState};
use crate::lp::LpData;
use crate::model::Model;
use crate::validate::check_facility_command;

/// The M1 modality.
#[derive(Clone, Debug)]
pub struct M1 {
    sim: MomentumSpacecraft,
    facility: FixedFacility,
    validator: Validator,
    comp: Compensator,
    cmd: FacilityCommand,
}

impl M1 {
    /// An M1 HLS of the floating `orbital` robot on the fixed-base `ogfm`, with the F/T wrench
    /// measured at `ee_frame` (a frame of both models).
    pub fn new(orbital: &Model, ogfm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        config.check()?;
        let facility = FixedFacility::new(ogfm, orbital, ee_frame, "the M1 facility (OGFM)")?;
        let orb = orbital_robot(orbital, ogfm, ee_frame)?;
        Ok(Self {
            validator: config.validator(ogfm, false),
            facility,
            comp: Compensator::new(orb.nq(), &config),
            cmd: FacilityCommand::new(orb.nq()),
            sim: MomentumSpacecraft::new(orb),
        })
    }

    /// The simulated spacecraft state `(g_b, 𝒥)` (already advanced by the last step).
    pub fn spacecraft(&self) -> &SpacecraftState {
        &self.sim.state
    }
}

impl Hls for M1 {
    fn method(&self) -> Method {
        Method::M1
    }

    fn validator(&self) -> &Validator {
        &self.validator
    }

    fn state(&self) -> &OrbitalState {
        self.sim.orb.state()
    }

    fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        self.sim.orb.last_configuration()
    }

    fn passivity(&self) -> Option<&PassivityState> {
        Some(self.comp.passivity.state())
    }

    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()> {
        self.sim.reset(&r)?;
        self.comp.reset();
        Ok(())
    }

    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        let m = self.comp.predictor.measurement(m.get());
        self.sim.at(&m)?;
        Ok(self.sim.orb.state())
    }

    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        let (c, dt) = (p.command(), p.dt());
        let m = self.comp.predictor.measurement(p.measurement().get());
        let orb = self
            .sim
            .at(&m)?
            .accelerations(c.tau_hat, &c.f_b_hat, &m.f_e)?;
        let qdd = self.comp.passivity.update(&orb, m.q, m.qd, dt);
        let tau = self.cmd.tau.as_mut_slice();
        self.facility.torques(orb.data(), &m, qdd, tau);
        check_facility_command(&self.cmd)?;
        let (v_b, w_b) = (orb.lp().v_b, orb.base_wrench(&c.f_b_hat));
        integrate_momentum_map(&mut self.sim.state, &v_b, &w_b, dt);
        self.comp.passivity.commit(m.q, c, dt);
        self.comp.predictor.record(self.comp.passivity.qdd(), dt);
        Ok(&self.cmd)
    }
}
