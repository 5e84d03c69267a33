//! Example on-board software (OBSW) controllers.
//!
//! Each controller reads the orbital robot's state (from [`Hls::observe`](orbhls_core::hls::Hls),
//! or the reference run's true state) and writes the command `(F̂_b, τ̂)`. Gains are shaped by
//! the robot's inertias so that one bandwidth fits every joint and axis, however small the
//! LWR-4's distal inertias (joint 6 sees about 7e-5 kg m²):
//!
//! - [`JointPd`]: free-floating joint-space PD along a quintic between two configurations,
//!   gain matrices `K_p = ω² Λ_q`, `K_d = 2ζω Λ_q` from the reduced inertia at the start, so
//!   that every mode of the free arm has the bandwidth `ω` (or, `obsw.gains = "diagonal"`,
//!   per-joint gains from the diagonal `Λ_q,ii` alone) (paper Sec. VI-A, Scenario 1);
//! - [`CartesianPd`]: free-floating Cartesian PD through the generalized Jacobian,
//!   `τ̂ = J_gᵀ F`, `Fᵢ = mᵢ (ωᵢ² eᵢ − 2ζωᵢ (V_e − V_d)ᵢ)` per axis, `mᵢ` the inertia felt along
//!   that axis (from the free robot's end-effector mobility, capped) (Sec. VI-B1);
//! - [`FullyActuated`]: a spacecraft pose PD `F̂_b = M_b (K_b e_b − D_b V_b)` and the same
//!   end-effector PD through the manipulator Jacobian, `τ̂ = Jᵀ F` (Sec. VI-B2).
//!
//! The Cartesian controllers add a posture PD in the null space of the task.

mod cartesian;
mod fully_actuated;
mod joint_pd;
mod kinematics;

pub use cartesian::{CartesianGains, CartesianPd};
pub use fully_actuated::FullyActuated;
pub use joint_pd::JointPd;
pub use kinematics::EeKinematics;

use orbhls_core::hls::{ObswCommand, OrbitalState};
use orbhls_core::lp::LpData;
use orbhls_core::Force;

/// The OBSW command buffer `(F̂_b, τ̂)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObswOutput {
    /// Joint torques `τ̂` (N m).
    pub tau_hat: Vec<f64>,
    /// Spacecraft wrench `F̂_b` in `{B}`.
    pub f_b_hat: Force,
}

impl ObswOutput {
    /// A zero command for `n` joints.
    pub fn new(n: usize) -> Self {
        Self {
            tau_hat: vec![0.0; n],
            f_b_hat: Force::zero(),
        }
    }
    /// The core's view of this command.
    pub fn command(&self) -> ObswCommand<'_> {
        ObswCommand {
            tau_hat: &self.tau_hat,
            f_b_hat: self.f_b_hat,
        }
    }
}

/// An on-board controller.
pub trait Obsw {
    /// A short name for logs.
    fn name(&self) -> &'static str;
    /// Writes the command for time `t` and the orbital state `s` into `out`.
    fn command(
        &mut self,
        t: f64,
        s: &OrbitalState,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()>;
    /// As [`Obsw::command`], given `lp`: the decoupled quantities of the same orbital model,
    /// configured at `s.q` (eq. 4), which a controller may read instead of configuring its
    /// own copy of the robot at the same joints (same values, computed once).
    fn command_configured(
        &mut self,
        t: f64,
        s: &OrbitalState,
        lp: &LpData,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()> {
        let _ = lp;
        self.command(t, s, out)
    }
    /// The measured external wrench at the end-effector (in its frame), given before each
    /// command; the examples do not read it, the OBSW link sends it.
    fn external_wrench(&mut self, f_e: &Force) {
        let _ = f_e;
    }
    /// The statistics of the link to a remote OBSW, at the end of a run (none in-process).
    fn link_summary(&mut self) -> Option<crate::link::LinkSummary> {
        None
    }
}

/// The quintic time scaling `s = 10τ³ − 15τ⁴ + 6τ⁵`, `τ = (t − t0)/T` clamped to [0, 1]:
/// returns `(s, ṡ)`.
pub fn quintic(t: f64, t0: f64, duration: f64) -> (f64, f64) {
    let tau = ((t - t0) / duration).clamp(0.0, 1.0);
    let (t2, t3) = (tau * tau, tau * tau * tau);
    let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
    let ds = if (0.0..1.0).contains(&tau) && t >= t0 {
        30.0 * t2 * (1.0 - tau) * (1.0 - tau) / duration
    } else {
        0.0
    };
    (s, ds)
}

/// Bandwidth and damping ratio of an inertia-shaped PD.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shaping {
    /// Bandwidth `ω / 2π` (Hz).
    pub bandwidth_hz: f64,
    /// Damping ratio `ζ`.
    pub damping: f64,
}

impl Shaping {
    /// `(ω², 2ζω)`.
    pub fn gains(&self) -> (f64, f64) {
        let w = 2.0 * std::f64::consts::PI * self.bandwidth_hz;
        (w * w, 2.0 * self.damping * w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_is_smooth_and_reaches_its_end() {
        assert_eq!(quintic(-1.0, 0.0, 2.0), (0.0, 0.0));
        assert_eq!(quintic(3.0, 0.0, 2.0), (1.0, 0.0));
        let (s, ds) = quintic(1.0, 0.0, 2.0);
        assert!((s - 0.5).abs() < 1e-15);
        assert!((ds - 30.0 / 16.0 / 2.0).abs() < 1e-14);
        // ṡ is the derivative of s.
        let h = 1e-6;
        let num = (quintic(0.7 + h, 0.0, 2.0).0 - quintic(0.7 - h, 0.0, 2.0).0) / (2.0 * h);
        assert!((num - quintic(0.7, 0.0, 2.0).1).abs() < 1e-8);
    }
}
