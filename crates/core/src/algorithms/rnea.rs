//! Recursive Newton-Euler: inverse dynamics `τ = M(q) a + c(q, v) + g(q)` (paper eqs. 1-3).
//!
//! Forward pass `V̇_i = Ad⁻¹ V̇_λ + S q̈ + V × S q̇`, `F_i = I_i V̇_i − ad_{V_i}ᵀ I_i V_i`;
//! backward pass `τ_i = S_iᵀ F_i`, `F_λ += Ad_{X_i}^{-T} F_i`. Gravity enters as the root
//! acceleration offset `−Rᵀ g`. For a floating base, `a[0..6]` is the base acceleration `V̇_b`
//! and `τ[0..6]` the base wrench (force first, in `{B}`) that produces it.

use crate::algorithms::kinematics::{base_motion, local_poses, velocities};
use crate::algorithms::{check_q, check_v, gravity_offset};
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Motion, Se3};

/// Inverse dynamics with gravity; result in `data.tau`. Updates the parent-relative poses
/// `data.li_m_i`, the twists and the body wrenches, not the root-frame poses. `base` is the root's pose in the
/// world (identity for a fixed base in its usual place).
pub fn rnea(
    model: &Model,
    data: &mut Data,
    base: &Se3,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<()> {
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_v(model, "a", a)?;
    local_poses(model, data, q);
    velocities(model, data, v);
    passes(model, data, v, Some(a), gravity_offset(model, base));
    Ok(())
}

/// [`rnea`] on parent-relative poses already in `data.li_m_i` (lengths checked by the caller).
pub(crate) fn rnea_after_poses(model: &Model, data: &mut Data, base: &Se3, v: &[f64], a: &[f64]) {
    velocities(model, data, v);
    passes(model, data, v, Some(a), gravity_offset(model, base));
}

/// The velocity bias `c(q, v)` alone (no gravity, zero acceleration); result in `data.tau`.
pub fn bias_forces(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    check_q(model, q)?;
    check_v(model, "v", v)?;
    local_poses(model, data, q);
    velocities(model, data, v);
    passes(model, data, v, None, Motion::zero());
    Ok(())
}

/// Generalized gravity `g(q)` (for a floating base, the base wrench too); in `data.tau`.
pub fn generalized_gravity(model: &Model, data: &mut Data, base: &Se3, q: &[f64]) -> Result<()> {
    check_q(model, q)?;
    local_poses(model, data, q);
    for v in data.v.iter_mut() {
        *v = Motion::zero();
    }
    passes_static(model, data, gravity_offset(model, base));
    Ok(())
}

/// RNEA after the pose and twist passes (`data.li_m_i`, `data.v` up to date).
pub(crate) fn passes(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    a: Option<&[f64]>,
    a0_offset: Motion,
) {
    let nb = model.nbodies();
    data.a[0] = a.map_or(Motion::zero(), |a| base_motion(model, a)) + a0_offset;
    data.f[0] = body_wrench(model, data, 0);
    for i in 1..nb {
        let k = model.v_index(i);
        let joint = &model.joints[i];
        let ap = data.li_m_i[i].act_inv_motion(&data.a[model.parents[i]]);
        let qdd = a.map_or(0.0, |a| a[k]);
        data.a[i] = ap + joint.motion(qdd) + joint.velocity_product(&data.v[i], v[k]);
        data.f[i] = body_wrench(model, data, i);
    }
    backward(model, data);
}

/// RNEA with zero velocity and acceleration (gravity only).
fn passes_static(model: &Model, data: &mut Data, a0_offset: Motion) {
    data.a[0] = a0_offset;
    data.f[0] = model.inertias[0].apply(&data.a[0]);
    for i in 1..model.nbodies() {
        data.a[i] = data.li_m_i[i].act_inv_motion(&data.a[model.parents[i]]);
        data.f[i] = model.inertias[i].apply(&data.a[i]);
    }
    backward(model, data);
}

/// `F_i = I_i V̇_i + V_i ×* I_i V_i`.
#[inline]
fn body_wrench(model: &Model, data: &Data, i: usize) -> crate::spatial::Force {
    let inertia = &model.inertias[i];
    inertia.apply(&data.a[i]) + data.v[i].cross_force(&inertia.apply(&data.v[i]))
}

/// Backward pass: joint torques and, for a floating base, the base wrench.
#[inline]
fn backward(model: &Model, data: &mut Data) {
    for i in (1..model.nbodies()).rev() {
        let k = model.v_index(i);
        data.tau[k] = model.joints[i].project(&data.f[i]);
        let fp = data.li_m_i[i].act_force(&data.f[i]);
        data.f[model.parents[i]] += fp;
    }
    if model.is_floating() {
        let f0 = data.f[0];
        f0.write_to(&mut data.tau.as_mut_slice()[..6]);
    }
}
