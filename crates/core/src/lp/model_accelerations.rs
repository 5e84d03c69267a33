//! The orbital robot's model accelerations (NOTES.md, Theorem 1 and the general map):
//! `q̈* = Λ_q⁻¹ (τ̂ − A_lᵀ F̂_b + J_gᵀ F_e − b_q)` (eq. 7) and
//! `V̇_b* = M_b⁻¹ (F̂_b + J_bᵀ F_e − M_bq q̈* − c_b)` (eq. 3, first row).

use crate::linalg::cholesky_solve_in_place;
use crate::lp::LpData;
use crate::spatial::{Force, Motion, Vec6};

/// Fills `lp.qdd` and `lp.vdot_b` for the OBSW command `(F̂_b, τ̂)` and the external wrench
/// `F_e` at the decoupling frame (in that frame), after `decouple` and `shape_bias`.
pub fn model_accelerations(lp: &mut LpData, tau_hat: &[f64], f_b_hat: &Force, f_e: &Force) {
    let n = lp.qdd.len();
    let fb = f_b_hat.to_vec6();
    let fe = f_e.to_vec6();
    for i in 0..n {
        let mut s = tau_hat[i] - lp.b_q[i];
        for k in 0..6 {
            s += -lp.a_l[(k, i)] * fb[k] + lp.j_g[(k, i)] * fe[k];
        }
        lp.qdd[i] = s;
    }
    cholesky_solve_in_place(&lp.lambda_chol, lp.qdd.as_mut_slice());
    let mut rhs: Vec6 = fb + lp.j_b.transpose() * fe - lp.c_b.to_vec6();
    for c in 0..n {
        for r in 0..6 {
            rhs[r] -= lp.m_bq[(r, c)] * lp.qdd[c];
        }
    }
    lp.vdot_b = Motion::from_vec6(&lp.solve_m_b(&rhs));
}
