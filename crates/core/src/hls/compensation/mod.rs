//! Compensation of the facility's delays (`docs/method.md` § Delay compensation), selected per
//! HLS by [`HlsConfig::compensation`](crate::hls::HlsConfig::compensation):
//!
//! - [`Predictor`]: the measured joints are propagated over the known loop delay with the
//!   accelerations the HLS itself commanded, so that the maps act on the state the facility
//!   will be in when the command reaches it;
//! - [`Passivity`]: an energy observer over the orbital robot's power balance and a variable
//!   joint damping that dissipates exactly the energy the loop created (time-domain passivity,
//!   Hannaford and Ryu; De Stefano et al., IEEE T-RO 36(1), 2020).
//!
//! Neither changes the simulated momentum map in free motion: the predictor only moves the
//! joints the maps see, and the damping is a joint torque, internal to the orbital robot.

mod passivity;
mod predictor;

pub use passivity::{Passivity, PassivityState};
pub use predictor::Predictor;

use crate::error::{Error, Result};
use crate::hls::HlsConfig;

/// The delay compensation of an HLS.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Compensation {
    /// The measurements enter the maps as they are.
    #[default]
    None,
    /// The measured joints are predicted over the known loop delay.
    Prediction,
    /// The time-domain passivity observer and controller.
    Passivity,
    /// Prediction, then passivity.
    Both,
}

impl Compensation {
    /// Lower-case name (`"none"`, `"prediction"`, `"passivity"`, `"both"`).
    pub fn name(&self) -> &'static str {
        match self {
            Compensation::None => "none",
            Compensation::Prediction => "prediction",
            Compensation::Passivity => "passivity",
            Compensation::Both => "both",
        }
    }
    /// Parses a name.
    pub fn parse(s: &str) -> Option<Compensation> {
        match s.to_ascii_lowercase().as_str() {
            "none" => Some(Compensation::None),
            "prediction" => Some(Compensation::Prediction),
            "passivity" => Some(Compensation::Passivity),
            "both" => Some(Compensation::Both),
            _ => None,
        }
    }
    /// Whether the predictor runs.
    pub fn predicts(&self) -> bool {
        matches!(self, Compensation::Prediction | Compensation::Both)
    }
    /// Whether the passivity observer and controller run.
    pub fn passive(&self) -> bool {
        matches!(self, Compensation::Passivity | Compensation::Both)
    }
}

/// The longest loop delay the predictor accepts (control periods).
pub const MAX_LOOP_DELAY: usize = 1000;

/// Checks the compensation parameters of an HLS configuration.
pub(crate) fn check(loop_delay: usize, max_damping: f64, vehicle_delay: f64) -> Result<()> {
    if loop_delay > MAX_LOOP_DELAY {
        return Err(Error::OutOfRange {
            what: "loop_delay",
            value: loop_delay as f64,
            reason: "must be at most 1000 control periods",
        });
    }
    if !(max_damping.is_finite() && max_damping >= 0.0) {
        return Err(Error::OutOfRange {
            what: "max_damping",
            value: max_damping,
            reason: "must be finite and non-negative (1/s)",
        });
    }
    if !(vehicle_delay.is_finite() && vehicle_delay >= 0.0) {
        return Err(Error::OutOfRange {
            what: "vehicle_delay",
            value: vehicle_delay,
            reason: "must be finite and non-negative (s)",
        });
    }
    Ok(())
}

/// The predictor and the passivity observer of a momentum-consistent HLS (M1, M3).
#[derive(Clone, Debug)]
pub(crate) struct Compensator {
    pub predictor: Predictor,
    pub passivity: Passivity,
}

impl Compensator {
    /// The compensation of `config` for `n` joints (the observer always runs).
    pub fn new(n: usize, config: &HlsConfig) -> Self {
        let c = config.compensation;
        let delay = if c.predicts() { config.loop_delay } else { 0 };
        // Under prediction the damping shows in the predicted joints at once.
        let pending = if c.predicts() { 0 } else { config.loop_delay };
        Self {
            predictor: Predictor::new(n, delay),
            passivity: Passivity::new(n, c.passive(), config.max_damping, pending),
        }
    }

    /// Forgets the past (a reset of the HLS).
    pub fn reset(&mut self) {
        self.predictor.reset();
        self.passivity.reset();
    }
}
