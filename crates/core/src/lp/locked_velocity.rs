//! Locked velocity and momentum: `μ = M_b⁻¹ p = V_b + A_l q̇`, `𝒥 = Ad_{g_b}^{-T} p` (Sec. IV-B).

use crate::lp::LpData;
use crate::spatial::{Force, Motion, Se3};

/// From the momentum map `𝒥` (inertial) and the base pose: `p = Ad_{g_b}ᵀ 𝒥`, `μ = M_b⁻¹ p`,
/// `V_b = μ − A_l q̇` (eq. 8). Needs `decouple` at the current `q`.
pub fn set_momentum_map(lp: &mut LpData, g_b: &Se3, momentum_map: &Force, qd: &[f64]) {
    lp.momentum_map = *momentum_map;
    lp.p = g_b.act_inv_force(momentum_map);
    lp.mu = Motion::from_vec6(&lp.solve_m_b(&lp.p.to_vec6()));
    lp.v_b = lp.mu - connection_times(lp, qd);
}

/// From the base twist: `μ = V_b + A_l q̇`, `p = M_b μ`, `𝒥 = Ad_{g_b}^{-T} p`.
pub fn set_base_twist(lp: &mut LpData, g_b: &Se3, v_b: &Motion, qd: &[f64]) {
    lp.v_b = *v_b;
    lp.mu = *v_b + connection_times(lp, qd);
    lp.p = Force::from_vec6(&(lp.m_b * lp.mu.to_vec6()));
    lp.momentum_map = g_b.act_force(&lp.p);
}

/// `A_l q̇` as a twist (needs `decouple` at the current `q`).
#[inline]
pub fn connection_times(lp: &LpData, qd: &[f64]) -> Motion {
    let mut x = [0.0; 6];
    for (c, qdc) in qd.iter().enumerate() {
        for (r, xr) in x.iter_mut().enumerate() {
            *xr += lp.a_l[(r, c)] * qdc;
        }
    }
    Motion::from_slice(&x)
}

/// From the locked velocity: `p = M_b μ`, `V_b = μ − A_l q̇`, `𝒥 = Ad_{g_b}^{-T} p`.
pub fn set_locked_velocity(lp: &mut LpData, g_b: &Se3, mu: &Motion, qd: &[f64]) {
    lp.mu = *mu;
    lp.v_b = *mu - connection_times(lp, qd);
    lp.p = Force::from_vec6(&(lp.m_b * mu.to_vec6()));
    lp.momentum_map = g_b.act_force(&lp.p);
}
