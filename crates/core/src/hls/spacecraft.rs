//! The simulated spacecraft of the momentum-consistent modalities (M1, M3): the orbital robot
//! and its state `(g_b, 𝒥)`, integrated from (5) and (8).

use crate::error::Result;
use crate::hls::{CheckedReset, Measurement};
use crate::integrate::SpacecraftState;
use crate::orbital::{Moving, OrbitalRobot};

/// The orbital robot with the simulated `(g_b, 𝒥)`.
#[derive(Clone, Debug)]
pub(crate) struct MomentumSpacecraft {
    pub orb: OrbitalRobot,
    pub state: SpacecraftState,
}

impl MomentumSpacecraft {
    pub fn new(orb: OrbitalRobot) -> Self {
        Self {
            orb,
            state: SpacecraftState::default(),
        }
    }

    /// Assumption 1: `(g_b, 𝒥)` of the orbital robot at the initial joints and base twist.
    pub fn reset(&mut self, r: &CheckedReset) -> Result<()> {
        let moving = self
            .orb
            .configure(r.q)?
            .with_base_twist(r.g_b, r.v_b, r.qd)?;
        self.state = SpacecraftState {
            g_b: *r.g_b,
            momentum_map: moving.lp().momentum_map,
        };
        Ok(())
    }

    /// The orbital robot at the measured joints with the simulated `(g_b, 𝒥)`:
    /// `V_b = M_b⁻¹ Ad_{g_b}ᵀ 𝒥 − A_l q̇` (eq. 8).
    pub fn at(&mut self, m: &Measurement) -> Result<Moving<'_>> {
        let s = &self.state;
        self.orb
            .configure(m.q)?
            .with_momentum_map(&s.g_b, &s.momentum_map, m.qd)
    }
}
