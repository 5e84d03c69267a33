//! Free-floating joint-space PD along a quintic between two configurations.

use orbhls_core::hls::OrbitalState;
use orbhls_core::Force;

use crate::obsw::{quintic, Obsw, ObswOutput, Shaping};

/// Joint PD `τ̂ = K_p (q_d − q) + K_d (q̇_d − q̇)`, `F̂_b = 0`, with `q_d` the quintic from
/// `q_start` to `q_goal` over `[t_start, t_start + duration]`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPd {
    q_start: Vec<f64>,
    q_goal: Vec<f64>,
    t_start: f64,
    duration: f64,
    kp: Vec<f64>,
    kd: Vec<f64>,
}

impl JointPd {
    /// A PD with explicit per-joint gains.
    pub fn new(
        q_start: &[f64],
        q_goal: &[f64],
        t_start: f64,
        duration: f64,
        kp: Vec<f64>,
        kd: Vec<f64>,
    ) -> Self {
        Self {
            q_start: q_start.to_vec(),
            q_goal: q_goal.to_vec(),
            t_start,
            duration,
            kp,
            kd,
        }
    }

    /// Per-joint gains `k_p,i = ω² Λ_ii`, `k_d,i = 2ζω Λ_ii` from the diagonal of a reduced
    /// inertia `Λ_q`.
    pub fn shaped_gains(lambda_diag: &[f64], shaping: &Shaping) -> (Vec<f64>, Vec<f64>) {
        let (k, d) = shaping.gains();
        (
            lambda_diag.iter().map(|l| k * l).collect(),
            lambda_diag.iter().map(|l| d * l).collect(),
        )
    }

    /// The proportional gains.
    pub fn kp(&self) -> &[f64] {
        &self.kp
    }
}

impl Obsw for JointPd {
    fn name(&self) -> &'static str {
        "joint_pd"
    }

    fn command(
        &mut self,
        t: f64,
        s: &OrbitalState,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()> {
        let (sc, ds) = quintic(t, self.t_start, self.duration);
        for i in 0..self.kp.len() {
            let dq = self.q_goal[i] - self.q_start[i];
            let (qd_des, v_des) = (self.q_start[i] + sc * dq, ds * dq);
            out.tau_hat[i] = self.kp[i] * (qd_des - s.q[i]) + self.kd[i] * (v_des - s.qd[i]);
        }
        out.f_b_hat = Force::zero();
        Ok(())
    }
}
