//! M1: software simulation of the spacecraft with a fixed-base OGFM (paper Sec. V-B1, Fig. 4).
//!
//! The spacecraft state `(g_b, 𝒥)` is integrated from the Euler-Poincaré equation (5) in its
//! inertial form and the reconstruction (8), using only the measured `(q, q̇)` and `F_e`; the
//! arm follows the orbital robot through Theorem 1, eq. (13).

use crate::error::Result;
use crate::hls::facility::FixedFacility;
use crate::hls::orbital::OrbitalSim;
use crate::hls::{
    check_command, check_measurement, check_reset, FacilityCommand, Hls, HlsConfig, Measurement,
    Method, ObswCommand, OrbitalState,
};
use crate::integrate::{integrate_momentum_map, SpacecraftState};
use crate::model::Model;
use crate::spatial::{Motion, Se3};

/// The M1 modality.
#[derive(Clone, Debug)]
pub struct M1 {
    orb: OrbitalSim,
    facility: FixedFacility,
    spacecraft: SpacecraftState,
    config: HlsConfig,
    cmd: FacilityCommand,
}

impl M1 {
    /// An M1 HLS of the floating `orbital` robot on the fixed-base `ogfm`, with the F/T wrench
    /// measured at `ee_frame` (a frame of both models).
    pub fn new(orbital: &Model, ogfm: &Model, ee_frame: &str, config: HlsConfig) -> Result<Self> {
        let facility = FixedFacility::new(ogfm, orbital, ee_frame, "the M1 facility (OGFM)")?;
        let orb = OrbitalSim::new(orbital, ogfm, ee_frame)?;
        Ok(Self {
            facility,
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

impl Hls for M1 {
    fn method(&self) -> Method {
        Method::M1
    }

    fn nq(&self) -> usize {
        self.facility.model.nq()
    }

    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        check_reset(self.nq(), q, qd, g_b, v_b)?;
        self.spacecraft = self.orb.reset_from_twist(q, qd, g_b, v_b)?;
        Ok(())
    }

    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        check_measurement(&self.facility.model, m, self.config.limit_tolerance, false)?;
        self.orb.observe_momentum(&self.spacecraft, m.q, m.qd)?;
        Ok(&self.orb.state)
    }

    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        check_command(self.nq(), c, dt)?;
        self.observe(m)?;
        self.orb.accelerations(m.qd, c, &m.f_e);
        self.facility
            .torques(&self.orb, m, self.cmd.tau.as_mut_slice());
        self.cmd.check_finite()?;
        let w_b = self.orb.base_wrench(c);
        integrate_momentum_map(&mut self.spacecraft, &self.orb.lp.v_b, &w_b, dt);
        self.orb.invalidate();
        Ok(&self.cmd)
    }

    fn state(&self) -> &OrbitalState {
        &self.orb.state
    }
}
