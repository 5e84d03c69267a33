//! `/safety/state` (`orbhls.SafetyState`), with every `/tf`: what the safety supervisor saw
//! since the last message (the periods after it up to this one), for a plot beside the 3D
//! scene. Whether the run went on, held (an arm link's reading was missed, so the facility got
//! the safe command) or has stopped at a fault (then one last message at the fault's time),
//! and how much of its limit the measured joint velocity and the commanded joint torque used
//! at most: the largest `|q̇ᵢ| / q̇ᵢ,max` and `|τᵢ| / τᵢ,max` over the joints and those
//! periods, with the supervisor's limits (the URDF's velocities and efforts scaled by
//! `safety.velocity_scale` and `safety.torque_scale`). A usage above 1 is a fault.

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

/// The supervisor's joint limits, and what the periods since the last message used of them.
#[derive(Clone, Debug)]
pub struct SafetyGauge {
    velocity: Vec<f64>,
    effort: Vec<f64>,
    /// Periods since the last message.
    periods: u32,
    held: bool,
    qd: (u32, f64),
    tau: (u32, f64),
}

impl SafetyGauge {
    /// The limits the supervisor of scenario `s` checks.
    pub fn of(s: &Scenario) -> Self {
        let safety = &s.config.safety;
        Self {
            velocity: safety.velocity_limits(&s.facility).as_slice().to_vec(),
            effort: safety.torque_limits(&s.facility).as_slice().to_vec(),
            periods: 0,
            held: false,
            qd: (0, 0.0),
            tau: (0, 0.0),
        }
    }

    /// Takes in a period: its measured `qd`, its commanded `tau`, whether its reading was
    /// `missed`.
    pub(crate) fn observe(&mut self, qd: &[f64], tau: &[f64], missed: bool) {
        if self.periods == 0 {
            (self.held, self.qd, self.tau) = (false, (0, 0.0), (0, 0.0));
        }
        self.periods += 1;
        self.held |= missed;
        self.qd = larger(self.qd, largest(qd, &self.velocity));
        self.tau = larger(self.tau, largest(tau, &self.effort));
    }

    /// The message at `t` of the periods taken in since the last one (running or holding),
    /// or with `stopped` the run's last: stopped, with the usages of the last periods.
    pub(crate) fn message(&mut self, t: f64, stopped: bool) -> Orbhls<SafetyState> {
        let state = match (stopped, self.held) {
            (true, _) => STOPPED,
            (false, true) => HOLDING,
            (false, false) => RUNNING,
        };
        self.periods = 0;
        Orbhls(SafetyState {
            t,
            state,
            qd_usage: self.qd.1 as f32,
            qd_joint: self.qd.0,
            tau_usage: self.tau.1 as f32,
            tau_joint: self.tau.0,
        })
    }
}

/// The larger of two usages (NaN wins).
fn larger(a: (u32, f64), b: (u32, f64)) -> (u32, f64) {
    if a.1.is_nan() || !(b.1.is_nan() || b.1 > a.1) {
        a
    } else {
        b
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
        assert_eq!(larger((0, 0.5), (3, 0.7)), (3, 0.7));
        assert_eq!(larger((0, 0.5), (3, 0.2)), (0, 0.5));
        assert!(larger((0, 0.5), (3, f64::NAN)).1.is_nan());
        assert!(larger((0, f64::NAN), (3, 0.9)).1.is_nan());
    }
}
