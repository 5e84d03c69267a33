//! `/safety/state` (`orbhls.SafetyState`), with every `/tf`: what the safety supervisor sees,
//! for a plot beside the 3D scene. Whether the run goes on, holds (the arm link's reading of
//! the period was missed, so the facility got the safe command) or has stopped at a fault
//! (then one last message at the fault's time), and how much of its limit the measured joint
//! velocity and the commanded joint torque use: the largest `|q̇ᵢ| / q̇ᵢ,max` and
//! `|τᵢ| / τᵢ,max` over the joints, with the supervisor's limits (the URDF's velocities and
//! efforts scaled by `safety.velocity_scale` and `safety.torque_scale`). A usage above 1 is a
//! fault.

use foxglove::Encode;

use super::messages::Orbhls;
use crate::scenario::Scenario;

/// The channel of the supervisor's state.
pub const SAFETY_STATE_TOPIC: &str = "/safety/state";

/// The run goes on.
pub const RUNNING: u32 = 0;
/// The period's reading was missed: the facility got the safe command.
pub const HOLDING: u32 = 1;
/// The supervisor stopped the run at a fault.
pub const STOPPED: u32 = 2;

/// `/safety/state`.
#[derive(Encode)]
pub struct SafetyState {
    t: f64,
    /// [`RUNNING`], [`HOLDING`] or [`STOPPED`].
    state: u32,
    /// The largest `|q̇ᵢ| / q̇ᵢ,max` of the measured joint velocities.
    qd_usage: f32,
    /// Its joint.
    qd_joint: u32,
    /// The largest `|τᵢ| / τᵢ,max` of the commanded joint torques.
    tau_usage: f32,
    /// Its joint.
    tau_joint: u32,
}

/// The supervisor's joint limits, to measure the state against.
#[derive(Clone, Debug)]
pub struct SafetyGauge {
    velocity: Vec<f64>,
    effort: Vec<f64>,
}

impl SafetyGauge {
    /// The limits the supervisor of scenario `s` checks.
    pub fn of(s: &Scenario) -> Self {
        let safety = &s.config.safety;
        let limits = s.facility.limits();
        Self {
            velocity: limits
                .iter()
                .map(|l| l.velocity * safety.velocity_scale)
                .collect(),
            effort: limits
                .iter()
                .map(|l| l.effort * safety.torque_scale)
                .collect(),
        }
    }

    /// The state at `t` from the measured `qd` and the commanded `tau`.
    pub(crate) fn state(&self, t: f64, state: u32, qd: &[f64], tau: &[f64]) -> Orbhls<SafetyState> {
        let (qd_joint, qd_usage) = largest(qd, &self.velocity);
        let (tau_joint, tau_usage) = largest(tau, &self.effort);
        Orbhls(SafetyState {
            t,
            state,
            qd_usage: qd_usage as f32,
            qd_joint,
            tau_usage: tau_usage as f32,
            tau_joint,
        })
    }
}

/// The joint of the largest `|xᵢ| / limitᵢ`, and that ratio (NaN wins: it is a fault too).
fn largest(x: &[f64], limit: &[f64]) -> (u32, f64) {
    let mut best = (0, 0.0);
    for (i, (x, l)) in x.iter().zip(limit).enumerate() {
        let u = x.abs() / l;
        if u.is_nan() || u > best.1 {
            best = (i as u32, u);
            if u.is_nan() {
                break;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_usage_and_its_joint() {
        let limit = [2.0, 1.0, 4.0];
        assert_eq!(largest(&[1.0, -0.9, 3.0], &limit), (1, 0.9));
        assert_eq!(largest(&[0.0, 0.0, 0.0], &limit), (0, 0.0));
        let (i, u) = largest(&[1.0, f64::NAN, 3.0], &limit);
        assert!(i == 1 && u.is_nan());
    }
}
