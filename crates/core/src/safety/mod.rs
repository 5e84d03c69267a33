//! Safety supervision of an HLS that commands a real facility robot.
//!
//! [`Supervisor`] wraps any [`Hls`](crate::hls::Hls) modality and is itself one. Each period it checks
//! the inputs (timestamps, the control period, NaN/∞, measured joint positions and velocities
//! against the URDF limits with margins, the measured vehicle pose against a workspace box and
//! its speed), runs the wrapped step, and checks its output (NaN/∞, joint torques against the
//! URDF effort limits, their rate of change, the vehicle set-points against the workspace, a
//! speed limit and a linear and an angular rate limit) and the momentum map `𝒥`: its change
//! over one period beyond what the wrench on the spacecraft explains,
//! `|𝒥_k − 𝒥_{k−1} − Ad_{g_mid}^{-T}(F̂_b + J_bᵀ F_e) dt| > tol` (6-vector norm, with the
//! wrapped modality's `g_b`, `V_b` and the midpoint `g_mid = g_b exp(dt V_b / 2)` of the
//! momentum-consistent integrator, [`integrate_momentum_map`](crate::integrate::integrate_momentum_map):
//! the discrete update of eq. (5), `docs/method.md` § The momentum-jump check of the safety
//! supervisor).
//!
//! On the first violation the supervisor latches a typed [`Fault`] and returns a safe command
//! in the same period, and every later period until the fault is cleared:
//! - the arm holds against gravity with damping, `τ = g(q) − D q̇`, computed on the
//!   facility's model (the fixed-base arm, or the vehicle-manipulator at the measured vehicle
//!   pose) and clamped to the torque limits; with a non-finite `q` (or one of the wrong
//!   length) the torque is zero (the arm's brakes hold it);
//! - a vehicle facility gets the last valid measured vehicle pose as its set-point, with zero
//!   twist; a wrench-controlled vehicle (M2) gets the gravity wrench of the
//!   vehicle-manipulator minus a damping wrench on the measured twist.
//!
//! [`Supervisor::clear_fault`] (or [`Hls::reset`](crate::hls::Hls::reset)) clears the fault only when the condition
//! has gone: it re-checks the current measurement and returns
//! [`Error::SafetyFaultPersists`](crate::Error::SafetyFaultPersists) naming the condition otherwise.
//!
//! Nothing allocates after construction, and no input makes the supervisor panic.

mod checks;
mod config;
mod fault;
mod hold;
mod supervisor;

pub use config::{SafetyConfig, DEFAULT_DAMPING};
pub use fault::Fault;
pub use supervisor::{Step, Supervisor};

pub use crate::validate::Quantity;
