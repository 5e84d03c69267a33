//! The facility plants: what the HLS commands and the sensors read.
//!
//! - [`FixedBase`]: the LWR-4 on a fixed base under gravity, joint-torque interface.
//! - [`AdmittanceVehicle`]: the LWR-4 on the flange of a position-controlled industrial robot
//!   that tracks pose set-points through its interface (rate, delay) and a second-order servo
//!   lag, within a workspace box and speed limits; the arm feels the imposed base motion.
//! - [`ImpedanceVehicle`]: the LWR-4 on a rigid vehicle body driven by a wrench command (one
//!   floating multibody, forward dynamics by the articulated-body algorithm).
//!
//! Each plant holds its *true* arm, which differs from the HLS's model by [`ModelErrors`], and
//! joint friction and torque limits that the HLS does not model. Every plant is integrated on
//! SE(3) × Rᵐ by its [`Scheme`](crate::integrator::Scheme) (the error-controlled pair by
//! default, or RKMK4 with a fixed number of sub-steps), the command held over the control
//! period and the environment's wrench evaluated at every stage.

mod admittance;
mod arm;
mod fixed;
mod impedance;

pub use admittance::{AdmittanceVehicle, ServoParams};
pub use arm::{perturbed, Arm, Friction, ModelErrors};
pub use fixed::FixedBase;
pub use impedance::ImpedanceVehicle;

use orbhls_core::{Force, Motion, Se3};

use crate::contact::{ContactStatus, Environment};
use crate::error::Result;
use crate::integrator::IntegratorStats;

/// What a facility receives in one control period (the HLS's facility command).
#[derive(Clone, Debug, PartialEq)]
pub struct Actuation {
    /// Arm joint torques (N m), before the plant's torque limits.
    pub tau: Vec<f64>,
    /// Impedance vehicle: the wrench on the vehicle body (in `{B}`).
    pub vehicle_wrench: Force,
    /// Admittance vehicle: the pose set-point of the flange `{B}` in the lab.
    pub vehicle_pose: Se3,
    /// Admittance vehicle: the body-twist set-point.
    pub vehicle_twist: Motion,
}

impl Actuation {
    /// A zero command for `n` joints at the vehicle pose `pose`.
    pub fn new(n: usize, pose: Se3) -> Self {
        Self {
            tau: vec![0.0; n],
            vehicle_wrench: Force::zero(),
            vehicle_pose: pose,
            vehicle_twist: Motion::zero(),
        }
    }
    /// Copies the HLS's command in place (no allocation).
    pub fn copy_from_command(&mut self, c: &orbhls_core::hls::FacilityCommand) {
        self.tau.copy_from_slice(c.tau.as_slice());
        self.vehicle_wrench = c.vehicle_wrench;
        self.vehicle_pose = c.vehicle_pose;
        self.vehicle_twist = c.vehicle_twist;
    }
    /// Copies another actuation in place.
    pub fn copy_from(&mut self, o: &Actuation) {
        self.tau.copy_from_slice(&o.tau);
        self.vehicle_wrench = o.vehicle_wrench;
        self.vehicle_pose = o.vehicle_pose;
        self.vehicle_twist = o.vehicle_twist;
    }
}

/// The pose and body twist of a moving facility base (the vehicle flange `{B}`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BaseState {
    /// Pose in the lab.
    pub pose: Se3,
    /// Body twist.
    pub twist: Motion,
}

/// Counters of the limits a plant hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PlantStats {
    /// Control periods in which a joint torque was saturated.
    pub torque_saturated: usize,
    /// Control periods in which the vehicle hit its workspace or speed limits.
    pub vehicle_limited: usize,
}

/// A simulated facility.
pub trait Plant {
    /// Number of arm joints.
    fn nq(&self) -> usize;
    /// True joint positions.
    fn q(&self) -> &[f64];
    /// True joint velocities.
    fn qd(&self) -> &[f64];
    /// The vehicle's true pose and twist; `None` for a fixed base.
    fn base(&self) -> Option<BaseState>;
    /// Pose of the tool frame in the lab at the current state.
    fn tool_pose(&mut self) -> orbhls_core::Result<Se3>;
    /// The environment's wrench at the tool (tool frame) at the current state and time `t`.
    fn external_wrench(&mut self, env: &Environment, t: f64) -> (Force, ContactStatus);
    /// Advances by one control period `dt` from `t` under the command `cmd`.
    fn advance(&mut self, cmd: &Actuation, env: &Environment, t: f64, dt: f64) -> Result<()>;
    /// The limits hit so far.
    fn stats(&self) -> PlantStats;
    /// The work of the environment's wrench on the arm since the start (J), `∫ F_e · V_e dt`
    /// by the integrator's quadrature of the power at its stages.
    fn contact_work(&self) -> f64;
    /// The integration work so far (evaluations of the dynamics, steps).
    fn integrator_stats(&self) -> IntegratorStats;
}
