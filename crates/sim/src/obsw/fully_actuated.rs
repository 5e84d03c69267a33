//! A fully-actuated controller regulating the spacecraft pose and the end-effector pose.

use orbhls_core::hls::OrbitalState;
use orbhls_core::spatial::{log_se3, Vec3};
use orbhls_core::{Force, Model, Motion, Se3};

use crate::obsw::cartesian::{add_posture, ee_wrench, start_kinematics, EeTarget};
use crate::obsw::kinematics::{EeKinematics, TaskJacobian};
use crate::obsw::{CartesianGains, Obsw, ObswOutput, Shaping};

/// `F̂_b = M_b (K_b log(g_b⁻¹ g_b,0) − D_b V_b)` holds the spacecraft at its initial pose;
/// `τ̂ = Jᵀ F + N τ_posture` moves the end-effector, `F` the axis-scaled PD wrench of the
/// free-floating Cartesian PD.
#[derive(Clone, Debug)]
pub struct FullyActuated {
    kin: EeKinematics,
    target: EeTarget,
    gains: CartesianGains,
    base: Shaping,
    g_b_ref: Se3,
    q_ref: Vec<f64>,
    scratch: Vec<f64>,
}

impl FullyActuated {
    /// The controller for the floating `orbital` model, starting at `(q0, g_b0)`.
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
        base: Shaping,
    ) -> orbhls_core::Result<Self> {
        let (kin, g_e0) = start_kinematics(orbital, ee_frame, q0, g_b0)?;
        Ok(Self {
            kin,
            target: EeTarget::new(g_e0, offset, t_start, duration),
            gains,
            base,
            g_b_ref: *g_b0,
            q_ref: q0.to_vec(),
            scratch: vec![0.0; q0.len()],
        })
    }

    /// The spacecraft wrench of the base PD.
    fn base_wrench(&self, s: &OrbitalState) -> Force {
        let e = log_se3(&s.g_b.inv_compose(&self.g_b_ref));
        let (k, d) = self.base.gains();
        let a: Motion = e * k - s.v_b * d;
        Force::from_vec6(&(self.kin.m_b() * a.to_vec6()))
    }
}

impl Obsw for FullyActuated {
    fn name(&self) -> &'static str {
        "fully_actuated"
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
            .add_jt(TaskJacobian::Manipulator, &f, &mut out.tau_hat);
        add_posture(
            &mut self.kin,
            s,
            &self.q_ref,
            &self.gains.posture,
            TaskJacobian::Manipulator,
            &mut self.scratch,
            &mut out.tau_hat,
        );
        out.f_b_hat = self.base_wrench(s);
        Ok(())
    }
}
