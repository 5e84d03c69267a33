//! The orbital robot's model accelerations (`docs/method.md` § Model accelerations; Theorem 1 and the general map):
//! `q̈* = Λ_q⁻¹ (τ̂ − A_lᵀ F̂_b + J_gᵀ F_e − b_q)` (eq. 7) and
//! `V̇_b* = M_b⁻¹ (F̂_b + J_bᵀ F_e − M_bq q̈* − c_b)` (eq. 3, first row).

use crate::algorithms::jacobian::transpose_mul_from_poses;
use crate::data::Data;
use crate::linalg::cholesky_solve_in_place;
use crate::lp::LpData;
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Motion, Vec6};

/// Fills `lp.qdd` and `lp.vdot_b` for the OBSW command `(F̂_b, τ̂)` and the external wrench
/// `F_e` at the decoupling frame (in that frame), after `decouple` and `shape_bias`.
pub fn model_accelerations(lp: &mut LpData, tau_hat: &[f64], f_b_hat: &Force, f_e: &Force) {
    let fe = f_e.to_vec6();
    lp.jt_fe_b = Force::from_vec6(&(lp.j_b.transpose() * fe));
    for i in 0..lp.jgt_fe.len() {
        lp.jgt_fe[i] = (0..6).map(|k| lp.j_g[(k, i)] * fe[k]).sum();
    }
    accelerations_from_projected(lp, tau_hat, f_b_hat);
}

/// Sets `lp.jt_fe_b = J_bᵀ F_e` and `lp.jgt_fe = J_gᵀ F_e` for a wrench at `frame` without
/// the Jacobians (a walk from the frame to the root on the poses left by the decoupling), then
/// the model accelerations as [`model_accelerations`] does. `frame` is a frame of `model`.
pub(crate) fn project_external_wrench(
    model: &Model,
    data: &Data,
    lp: &mut LpData,
    frame: FrameId,
    f_e: &Force,
    tau_hat: &[f64],
    f_b_hat: &Force,
) {
    lp.jt_fe_b = transpose_mul_from_poses(model, data, frame, f_e, lp.jgt_fe.as_mut_slice());
    let eb = lp.jt_fe_b.to_vec6();
    for i in 0..lp.jgt_fe.len() {
        lp.jgt_fe[i] -= (0..6).map(|k| lp.a_l[(k, i)] * eb[k]).sum::<f64>();
    }
    accelerations_from_projected(lp, tau_hat, f_b_hat);
}

/// `q̈*`, `V̇_b*` from the projected external wrench.
fn accelerations_from_projected(lp: &mut LpData, tau_hat: &[f64], f_b_hat: &Force) {
    let n = lp.qdd.len();
    let fb = f_b_hat.to_vec6();
    for i in 0..n {
        let mut s = tau_hat[i] - lp.b_q[i] + lp.jgt_fe[i];
        for k in 0..6 {
            s -= lp.a_l[(k, i)] * fb[k];
        }
        lp.qdd[i] = s;
    }
    cholesky_solve_in_place(&lp.lambda_chol, lp.qdd.as_mut_slice());
    let mut rhs: Vec6 = fb + lp.jt_fe_b.to_vec6() - lp.c_b.to_vec6();
    for c in 0..n {
        for r in 0..6 {
            rhs[r] -= lp.m_bq[(r, c)] * lp.qdd[c];
        }
    }
    lp.vdot_b = Motion::from_vec6(&lp.solve_m_b(&rhs));
}
