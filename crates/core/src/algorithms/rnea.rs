//! Recursive Newton-Euler: inverse dynamics `τ = M(q) a + c(q, v) + g(q)` (paper eqs. 1-3).
//!
//! Forward pass `V̇_i = Ad⁻¹ V̇_λ + S q̈ + V × S q̇`, `F_i = I_i V̇_i − ad_{V_i}ᵀ I_i V_i`;
//! backward pass `τ_i = S_iᵀ F_i`, `F_λ += Ad_{X_i}^{-T} F_i`. Gravity enters as the root
//! acceleration offset `−Rᵀ g`. For a floating base, `a[0..6]` is the base acceleration `V̇_b`
//! and `τ[0..6]` the base wrench (force first, in `{B}`) that produces it.

use nalgebra::DVector;

use crate::algorithms::kinematics::{base_motion, local_poses};
use crate::algorithms::{check_q, check_v, gravity_offset};
use crate::data::Data;
use crate::error::Result;
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Inertia, Motion, Se3};

/// Inverse dynamics with gravity; result in `data.tau`. Updates the parent-relative poses
/// `data.li_m_i`, the twists and the body wrenches, not the root-frame poses. `base` is the
/// root's pose in the world (identity for a fixed base in its usual place).
pub fn rnea(
    model: &Model,
    data: &mut Data,
    base: &Se3,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_v(model, "a", a)?;
    local_poses(model, data, q);
    forward(model, data, v, Some(a), gravity_offset(model, base));
    backward(model, &mut data.f, &data.li_m_i, &mut data.tau);
    Ok(())
}

/// The velocity bias `c(q, v)` alone (no gravity, zero acceleration); result in `data.nle`.
pub fn bias_forces(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    local_poses(model, data, q);
    bias_after_poses(model, data, v);
    Ok(())
}

/// Generalized gravity `g(q)` (for a floating base, the base wrench too); result in `data.g`.
pub fn generalized_gravity(model: &Model, data: &mut Data, base: &Se3, q: &[f64]) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    local_poses(model, data, q);
    for v in data.v.iter_mut() {
        *v = Motion::zero();
    }
    passes_static(model, data, gravity_offset(model, base));
    Ok(())
}

/// [`rnea`] on the parent-relative poses already in `data.li_m_i` (lengths checked by the
/// caller, `frame` a frame of `model`), with an external wrench `f_e` acting on the robot at
/// `frame` (in that frame): `τ = M a + c + g − Jᵀ F_e` into `data.tau`, the wrench entering
/// the backward pass instead of a separate Jacobian-transpose walk (paper eq. 13 for the
/// facility arm).
pub(crate) fn rnea_with_wrench_after_poses(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    a: &[f64],
    frame: FrameId,
    f_e: &Force,
) {
    debug_assert_eq!(frame.model_id(), model.id());
    forward(
        model,
        data,
        v,
        Some(a),
        gravity_offset(model, &Se3::identity()),
    );
    let fr = &model.frames()[frame.index()];
    let w = fr.placement.act_force(f_e);
    data.f[fr.body] -= w;
    backward(model, &mut data.f, &data.li_m_i, &mut data.tau);
}

/// The velocity bias `c(q, v)` into `data.nle`, after the pose pass (`data.li_m_i` up to
/// date, lengths checked by the caller).
pub(crate) fn bias_after_poses(model: &Model, data: &mut Data, v: &[f64]) {
    forward(model, data, v, None, Motion::zero());
    backward(model, &mut data.f, &data.li_m_i, &mut data.nle);
}

/// The forward pass: twists, accelerations and body wrenches of every body.
fn forward(model: &Model, data: &mut Data, v: &[f64], a: Option<&[f64]>, a0_offset: Motion) {
    let (parents, shapes, joints) = (model.parents(), model.shapes(), model.joints());
    let inertias = model.inertias();
    data.v[0] = base_motion(model, v);
    data.a[0] = a.map_or(Motion::zero(), |a| base_motion(model, a)) + a0_offset;
    // A fixed root's wrench is the base reaction, which no output needs.
    data.f[0] = if model.is_floating() {
        body_wrench(&inertias[0], &data.v[0], &data.a[0])
    } else {
        Force::zero()
    };
    for i in 1..model.nbodies() {
        let (p, k) = (parents[i], model.v_index(i));
        let (shape, joint, x) = (shapes[i], &joints[i], &data.li_m_i[i]);
        let qdd = a.map_or(0.0, |a| a[k]);
        let vi = shape.add_motion(joint, shape.act_inv_motion(x, &data.v[p]), v[k]);
        let ai = shape.add_motion(joint, shape.act_inv_motion(x, &data.a[p]), qdd);
        let ai = shape.add_velocity_product(joint, ai, &vi, v[k]);
        data.f[i] = body_wrench(&inertias[i], &vi, &ai);
        data.v[i] = vi;
        data.a[i] = ai;
    }
}

/// RNEA with zero velocity and acceleration (gravity only), into `data.g`.
fn passes_static(model: &Model, data: &mut Data, a0_offset: Motion) {
    let (parents, shapes, inertias) = (model.parents(), model.shapes(), model.inertias());
    data.a[0] = a0_offset;
    data.f[0] = inertias[0].apply(&data.a[0]);
    for i in 1..model.nbodies() {
        data.a[i] = shapes[i].act_inv_motion(&data.li_m_i[i], &data.a[parents[i]]);
        data.f[i] = inertias[i].apply(&data.a[i]);
    }
    backward(model, &mut data.f, &data.li_m_i, &mut data.g);
}

/// `F_i = I_i V̇_i + V_i ×* I_i V_i`.
#[inline]
fn body_wrench(inertia: &Inertia, v: &Motion, a: &Motion) -> Force {
    inertia.apply(a) + v.cross_force(&inertia.apply(v))
}

/// Backward pass on the body wrenches `f` and the poses `li_m_i`: joint forces and, for a
/// floating base, the base wrench, into `out`.
#[inline]
fn backward(model: &Model, f: &mut [Force], li_m_i: &[Se3], out: &mut DVector<f64>) {
    let (parents, shapes, joints) = (model.parents(), model.shapes(), model.joints());
    for i in (1..model.nbodies()).rev() {
        let k = model.v_index(i);
        out[k] = shapes[i].project(&joints[i], &f[i]);
        let p = parents[i];
        if p > 0 || model.is_floating() {
            let fp = shapes[i].act_force(&li_m_i[i], &f[i]);
            f[p] += fp;
        }
    }
    if model.is_floating() {
        let f0 = f[0];
        f0.write_to(&mut out.as_mut_slice()[..6]);
    }
}
