//! Free-floating joint-space PD along a quintic between two configurations.

use nalgebra::{DMatrix, DVector};
use orbhls_core::hls::OrbitalState;
use orbhls_core::lp::LpData;
use orbhls_core::{Force, Model, OrbitalRobot};

use crate::obsw::{quintic, Obsw, ObswOutput, Shaping};

/// Joint PD `τ̂ = K_p (q_d − q) + K_d (q̇_d − q̇)`, `F̂_b = 0`, with `q_d` the quintic from
/// `q_start` to `q_goal` over `[t_start, t_start + duration]` and `K_p`, `K_d` gain matrices
/// (per-joint gains are the diagonal case), constant or scheduled by the reduced inertia at
/// the state's joints.
#[derive(Clone, Debug)]
pub struct JointPd {
    q_start: Vec<f64>,
    q_goal: Vec<f64>,
    t_start: f64,
    duration: f64,
    kp: DMatrix<f64>,
    kd: DMatrix<f64>,
    e: DVector<f64>,
    ed: DVector<f64>,
    schedule: Option<Schedule>,
}

/// `K_p = ω² Λ_q(q)`, `K_d = 2ζω Λ_q(q)` at the state's joints.
#[derive(Clone, Debug)]
struct Schedule {
    robot: OrbitalRobot,
    shaping: Shaping,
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
        let (kp, kd) = (DVector::from_vec(kp), DVector::from_vec(kd));
        Self::with_matrices(
            q_start,
            q_goal,
            t_start,
            duration,
            DMatrix::from_diagonal(&kp),
            DMatrix::from_diagonal(&kd),
        )
    }

    /// A PD with gain matrices `K_p`, `K_d` (`n × n`).
    pub fn with_matrices(
        q_start: &[f64],
        q_goal: &[f64],
        t_start: f64,
        duration: f64,
        kp: DMatrix<f64>,
        kd: DMatrix<f64>,
    ) -> Self {
        let n = q_start.len();
        Self {
            q_start: q_start.to_vec(),
            q_goal: q_goal.to_vec(),
            t_start,
            duration,
            kp,
            kd,
            e: DVector::zeros(n),
            ed: DVector::zeros(n),
            schedule: None,
        }
    }

    /// A PD whose gains `K_p = ω² Λ_q(q)`, `K_d = 2ζω Λ_q(q)` follow the reduced inertia of
    /// the floating `orbital` robot at the state's joints, re-evaluated every period (no
    /// allocation): the free arm's closed loop `ë + 2ζω ė + ω² e = 0` holds at every
    /// configuration, to first order in the error.
    pub fn scheduled(
        orbital: &Model,
        ee_frame: &str,
        q_start: &[f64],
        q_goal: &[f64],
        t_start: f64,
        duration: f64,
        shaping: Shaping,
    ) -> orbhls_core::Result<Self> {
        let mut robot = OrbitalRobot::new(orbital, ee_frame)?;
        let (kp, kd) =
            Self::shaped_gain_matrices(robot.configure(q_start)?.lp().lambda_q(), &shaping);
        let mut pd = Self::with_matrices(q_start, q_goal, t_start, duration, kp, kd);
        pd.schedule = Some(Schedule { robot, shaping });
        Ok(pd)
    }

    /// Whether the gains follow the reduced inertia at the state's joints.
    pub fn is_scheduled(&self) -> bool {
        self.schedule.is_some()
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

    /// Gain matrices `K_p = ω² Λ_q`, `K_d = 2ζω Λ_q` from the full reduced inertia: the free
    /// orbital arm's closed loop `q̈ = Λ_q⁻¹ (K_p e + K_d ė)` is then `ë + 2ζω ė + ω² e = 0`
    /// in every direction (at the configuration of `Λ_q`).
    pub fn shaped_gain_matrices(
        lambda_q: &DMatrix<f64>,
        shaping: &Shaping,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let (k, d) = shaping.gains();
        (lambda_q * k, lambda_q * d)
    }

    /// The proportional gain matrix `K_p` (of the last period, when scheduled).
    pub fn kp(&self) -> &DMatrix<f64> {
        &self.kp
    }

    /// The derivative gain matrix `K_d` (of the last period, when scheduled).
    pub fn kd(&self) -> &DMatrix<f64> {
        &self.kd
    }
}

impl JointPd {
    /// The PD law with the current gains.
    fn pd(&mut self, t: f64, s: &OrbitalState, out: &mut ObswOutput) {
        let (sc, ds) = quintic(t, self.t_start, self.duration);
        let n = self.q_start.len();
        for i in 0..n {
            let dq = self.q_goal[i] - self.q_start[i];
            let (qd_des, v_des) = (self.q_start[i] + sc * dq, ds * dq);
            self.e[i] = qd_des - s.q[i];
            self.ed[i] = v_des - s.qd[i];
        }
        for i in 0..n {
            let mut tau = 0.0;
            for j in 0..n {
                tau += self.kp[(i, j)] * self.e[j] + self.kd[(i, j)] * self.ed[j];
            }
            out.tau_hat[i] = tau;
        }
        out.f_b_hat = Force::zero();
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
        if let Some(sch) = self.schedule.as_mut() {
            let c = sch.robot.configure(s.q.as_slice())?;
            schedule_gains(&mut self.kp, &mut self.kd, c.lp().lambda_q(), &sch.shaping);
        }
        self.pd(t, s, out);
        Ok(())
    }

    fn command_configured(
        &mut self,
        t: f64,
        s: &OrbitalState,
        lp: &LpData,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()> {
        if let Some(sch) = self.schedule.as_ref() {
            schedule_gains(&mut self.kp, &mut self.kd, lp.lambda_q(), &sch.shaping);
        }
        self.pd(t, s, out);
        Ok(())
    }
}

/// The scheduled gains `K_p = ω² Λ_q`, `K_d = 2ζω Λ_q` from the reduced inertia `Λ_q` at the
/// state's joints, written in place.
fn schedule_gains(
    kp: &mut DMatrix<f64>,
    kd: &mut DMatrix<f64>,
    lambda_q: &DMatrix<f64>,
    shaping: &Shaping,
) {
    let (k, d) = shaping.gains();
    kp.zip_apply(lambda_q, |g, l| *g = k * l);
    kd.zip_apply(lambda_q, |g, l| *g = d * l);
}
