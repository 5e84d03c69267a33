//! Total spatial momentum at the root, the locked inertia `M_b` and its derivative `Ṁ_b`.
//!
//! `p = M_b V_b + M_bq q̇ = Σ_i Ad_{g_i}^{-T} I_i V_i` (`docs/method.md` § Locked velocity and block-diagonal inertia (4); the first six rows of `M̂ V`).
//! `M_b = Σ_i Ad_{g_i}^{-T} I_i Ad_{g_i}⁻¹` (composite inertia of the whole robot at `{B}`),
//! and `Ṁ_b = −Σ_k q̇_k (ad_{s_k}ᵀ I^C_k + I^C_k ad_{s_k})` with `s_k` the joint axis and
//! `I^C_k` the composite inertia of the subtree of `k`, both in `{B}`.

use crate::algorithms::crba::composite_inertias;
use crate::algorithms::kinematics::{poses, velocities};
use crate::algorithms::{check_q, check_v};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Force, Mat6};
use crate::validate::check_len;

/// Spatial momentum at the root, in the root frame (force-first layout); also in
/// `data.momentum`. For a fixed base it is the arm's momentum about the base frame.
pub fn momentum(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<Force> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    poses(model, data, q);
    velocities(model, data, v);
    Ok(momentum_after_velocities(model, data))
}

/// `p` after the pose and twist passes.
pub(crate) fn momentum_after_velocities(model: &Model, data: &mut Data) -> Force {
    let mut p = Force::zero();
    for i in 0..model.nbodies() {
        let h = model.inertias()[i].apply(&data.v[i]);
        p += data.o_m_i[i].act_force(&h);
    }
    data.momentum = p;
    p
}

/// Locked inertia `M_b(q)` (6x6, at the root, in the root frame); also in `data.m_b`.
pub fn locked_inertia(model: &Model, data: &mut Data, q: &[f64]) -> Result<Mat6> {
    model.check(data)?;
    check_q(model, q)?;
    poses(model, data, q);
    composite_inertias(model, data);
    Ok(data.m_b)
}

/// `Ṁ_b(q, q̇) = (∂M_b/∂q) q̇` (6x6), computed recursively; also in `data.dm_b` (and `M_b` in
/// `data.m_b`). `qd` holds the joint rates only (length `nq`).
pub fn locked_inertia_derivative(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<Mat6> {
    model.check(data)?;
    check_q(model, q)?;
    check_len("qd", qd, model.nq())?;
    poses(model, data, q);
    composite_inertias(model, data);
    Ok(locked_inertia_derivative_after_composites(model, data, qd))
}

/// `Ṁ_b` after [`composite_inertias`].
pub(crate) fn locked_inertia_derivative_after_composites(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
) -> Mat6 {
    // Ṁ_b = −(X + Xᵀ) with X = Σ_k q̇_k I^C_k ad_{s_k}.
    let mut x = Mat6::zeros();
    for k in 1..model.nbodies() {
        x += data.ycrb[k].mul_ad(&data.s_o[k]) * qd[k - 1];
    }
    let dm = -(x + x.transpose());
    data.dm_b = dm;
    dm
}
