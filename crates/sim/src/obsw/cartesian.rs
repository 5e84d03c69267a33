//! Free-floating Cartesian PD through the generalized Jacobian (Yoshida and Nenchev).

use orbhls_core::hls::OrbitalState;
use orbhls_core::spatial::{exp_se3, log_se3, Mat6, Vec3};
use orbhls_core::{Force, Model, Motion, Se3};

use crate::obsw::kinematics::{EeKinematics, TaskJacobian};
use crate::obsw::{quintic, Obsw, ObswOutput, Shaping};

/// Bandwidths of the Cartesian controllers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianGains {
    /// End-effector translation.
    pub translation: Shaping,
    /// End-effector rotation.
    pub rotation: Shaping,
    /// Null-space posture towards the initial configuration.
    pub posture: Shaping,
    /// Largest effective mass a translation gain is scaled with (kg).
    pub max_mass: f64,
    /// Largest effective inertia a rotation gain is scaled with (kg m²).
    pub max_inertia: f64,
}

/// The desired end-effector motion: from its initial pose `g_0`, a quintic along
/// `g_0 exp(s ξ)` to `g_0` translated by `offset` in the inertial frame, orientation kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EeTarget {
    g_start: Se3,
    xi: Motion,
    t_start: f64,
    duration: f64,
}

impl EeTarget {
    /// The target from the initial end-effector pose `g_start` (inertial).
    pub fn new(g_start: Se3, offset: Vec3, t_start: f64, duration: f64) -> Self {
        let goal = Se3::new(g_start.rot, g_start.trans + offset);
        Self {
            g_start,
            xi: log_se3(&g_start.inv_compose(&goal)),
            t_start,
            duration,
        }
    }
    /// The desired pose and its body twist at `t`.
    pub fn at(&self, t: f64) -> (Se3, Motion) {
        let (s, ds) = quintic(t, self.t_start, self.duration);
        (self.g_start.compose(&exp_se3(&(self.xi * s))), self.xi * ds)
    }
}

/// The end-effector wrench `Fᵢ = mᵢ (ωᵢ² eᵢ − 2ζωᵢ (V_e − V_d)ᵢ)` towards `target` at `t`, each
/// axis `i` scaled by `mᵢ = min(1 / Mᵢᵢ, m_max)` with `M` the end-effector mobility: `1 / Mᵢᵢ` is
/// the inertia felt when pushing along that axis alone, so the closed loop's fastest mode stays
/// below `√6 ω` whatever the inertial coupling (the mobility scaled by `1 / Mᵢᵢ` has a unit
/// diagonal); the cap keeps the stiffness finite along directions that move the whole
/// spacecraft (an extended arm).
pub(crate) fn ee_wrench(
    kin: &mut EeKinematics,
    s: &OrbitalState,
    target: &EeTarget,
    gains: &CartesianGains,
    t: f64,
) -> orbhls_core::Result<Force> {
    let g_e = kin.ee_pose(&s.g_b)?;
    let v_e = kin.ee_twist(s);
    let (g_d, v_d) = target.at(t);
    let g_rel = g_e.inv_compose(&g_d);
    let e = log_se3(&g_rel).to_vec6();
    let dv = (v_e - g_rel.act_motion(&v_d)).to_vec6();
    let (kt, dt) = gains.translation.gains();
    let (kr, dr) = gains.rotation.gains();
    let mobility: Mat6 = kin.free_ee_mobility()?;
    let mut f = [0.0; 6];
    for i in 0..6 {
        let (k, d, cap) = if i < 3 {
            (kt, dt, gains.max_mass)
        } else {
            (kr, dr, gains.max_inertia)
        };
        let m = (1.0 / mobility[(i, i)]).min(cap);
        f[i] = m * (k * e[i] - d * dv[i]);
    }
    Ok(Force::from_slice(&f))
}

/// Null-space posture PD towards `q_ref`, shaped by the diagonal of `Λ_q`, added to `tau`.
pub(crate) fn add_posture(
    kin: &mut EeKinematics,
    s: &OrbitalState,
    q_ref: &[f64],
    posture: &Shaping,
    which: TaskJacobian,
    scratch: &mut [f64],
    tau: &mut [f64],
) {
    let (k, d) = posture.gains();
    for i in 0..scratch.len() {
        let l = kin.lp.lambda_q[(i, i)];
        scratch[i] = l * (k * (q_ref[i] - s.q[i]) - d * s.qd[i]);
    }
    kin.project_null(which, scratch);
    for (t, p) in tau.iter_mut().zip(scratch.iter()) {
        *t += p;
    }
}

/// Free-floating Cartesian PD: `τ̂ = J_gᵀ F + N τ_posture`, `F̂_b = 0`, with the end-effector
/// wrench `Fᵢ = mᵢ (ωᵢ² eᵢ − 2ζωᵢ (V_e − V_d)ᵢ)`, `mᵢ` the (capped) inertia felt along axis `i`,
/// and `N` the dynamically consistent null-space projector of `J_g`.
#[derive(Clone, Debug)]
pub struct CartesianPd {
    kin: EeKinematics,
    target: EeTarget,
    gains: CartesianGains,
    q_ref: Vec<f64>,
    scratch: Vec<f64>,
}

impl CartesianPd {
    /// The controller for the floating `orbital` model, starting at `(q0, g_b0)` and moving
    /// its end-effector by `offset` (inertial) over `[t_start, t_start + duration]`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        orbital: &Model,
        ee_frame: &str,
        q0: &[f64],
        g_b0: &Se3,
        offset: Vec3,
        t_start: f64,
        duration: f64,
        gains: CartesianGains,
    ) -> orbhls_core::Result<Self> {
        let (kin, g_e0) = start_kinematics(orbital, ee_frame, q0, g_b0)?;
        Ok(Self {
            kin,
            target: EeTarget::new(g_e0, offset, t_start, duration),
            gains,
            q_ref: q0.to_vec(),
            scratch: vec![0.0; q0.len()],
        })
    }

    /// The desired end-effector motion.
    pub fn target(&self) -> &EeTarget {
        &self.target
    }
}

/// Kinematics buffers and the initial end-effector pose.
pub(crate) fn start_kinematics(
    orbital: &Model,
    ee_frame: &str,
    q0: &[f64],
    g_b0: &Se3,
) -> orbhls_core::Result<(EeKinematics, Se3)> {
    let mut kin = EeKinematics::new(orbital, ee_frame)?;
    orbhls_core::algorithms::forward_kinematics(&kin.model, &mut kin.data, q0)?;
    let g_e0 = kin.ee_pose(g_b0)?;
    Ok((kin, g_e0))
}

impl Obsw for CartesianPd {
    fn name(&self) -> &'static str {
        "cartesian_pd"
    }

    fn command(
        &mut self,
        t: f64,
        s: &OrbitalState,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()> {
        self.kin.update(s)?;
        let f = ee_wrench(&mut self.kin, s, &self.target, &self.gains, t)?;
        out.tau_hat.fill(0.0);
        self.kin
            .add_jt(TaskJacobian::Generalized, &f, &mut out.tau_hat);
        add_posture(
            &mut self.kin,
            s,
            &self.q_ref,
            &self.gains.posture,
            TaskJacobian::Generalized,
            &mut self.scratch,
            &mut out.tau_hat,
        );
        out.f_b_hat = Force::zero();
        Ok(())
    }
}
