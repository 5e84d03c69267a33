//! Residuals of the Lagrange-Poincaré equations, for checking a trajectory.

use crate::lp::LpData;
use crate::spatial::Force;

/// Residual of the Euler-Poincaré equation (5):
/// `ṗ − ad_{V_b}ᵀ p − F̂_b − J_bᵀ F_e` (zero on a true trajectory), with `V_b = μ − A_l q̇`.
/// Needs the base state set (`set_momentum_map` or `set_base_twist`).
pub fn euler_poincare_residual(lp: &LpData, p_dot: &Force, f_b_hat: &Force, f_e: &Force) -> Force {
    let jbt_fe = Force::from_vec6(&(lp.j_b.transpose() * f_e.to_vec6()));
    *p_dot - lp.v_b.ad_transpose(&lp.p) - *f_b_hat - jbt_fe
}

/// Residual of the shape equation (7), `Λ_q q̈ + b_q − τ̂ + A_lᵀ F̂_b − J_gᵀ F_e`, into `out`.
/// Needs `decouple` and `shape_bias`.
pub fn shape_residual(
    lp: &LpData,
    qdd: &[f64],
    tau_hat: &[f64],
    f_b_hat: &Force,
    f_e: &Force,
    out: &mut [f64],
) {
    let n = lp.b_q.len();
    let fb = f_b_hat.to_vec6();
    let fe = f_e.to_vec6();
    for i in 0..n {
        let mut s = lp.b_q[i] - tau_hat[i];
        for c in 0..n {
            s += lp.lambda_q[(i, c)] * qdd[c];
        }
        for k in 0..6 {
            s += lp.a_l[(k, i)] * fb[k] - lp.j_g[(k, i)] * fe[k];
        }
        out[i] = s;
    }
}
