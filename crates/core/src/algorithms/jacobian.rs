//! Frame Jacobians (body, linear rows first) and their time derivative.
//!
//! Column of joint `k` supporting the frame `f`: `J_k = Ad_{g_f⁻¹ g_k} S_k`. For a floating
//! base the first six columns are `J_b = Ad_{g_f⁻¹}` (pose of `f` in `{B}`), so that
//! `V_f = J_b V_b + J q̇` (`docs/method.md` § Conventions). Their derivative is `J̇_k = ad_{(Ad_{g_f⁻¹ g_k} V_k − V_f)} J_k`.

use crate::algorithms::kinematics::{poses, velocities};
use crate::algorithms::{check_q, check_v};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::{Frame, FrameId, Model};
use crate::spatial::{Force, Motion, Se3, Vec3};

/// Body Jacobian of `frame` into `data.j` (6 x nv).
pub fn frame_jacobian(model: &Model, data: &mut Data, q: &[f64], frame: FrameId) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    model.frame(frame)?;
    poses(model, data, q);
    jacobian_from_poses(model, data, frame);
    Ok(())
}

/// Spatial Jacobian of `frame` into `data.j` (6 x nv): the twist of the frame expressed in the
/// root frame at its origin, `V^s = Ad_{g_f} V_f = J_s v`. Its joint columns are the joint axes
/// in the root frame, `J_s,k = Ad_{g_k} S_k`; for a floating base the first six columns are the
/// identity. Equals `Ad_{g_f}` times the body Jacobian of [`frame_jacobian`].
pub fn spatial_frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    let body = model.frame(frame)?.body;
    poses(model, data, q);
    data.j.as_mut_slice().fill(0.0);
    if model.is_floating() {
        for c in 0..6 {
            data.j[(c, c)] = 1.0;
        }
    }
    let mut k = body;
    while k > 0 {
        let s_o = model.shapes()[k].act_subspace(&model.joints()[k], &data.o_m_i[k]);
        s_o.write_to(data.j.column_mut(model.v_index(k)).as_mut_slice());
        k = model.parents()[k];
    }
    Ok(())
}

/// Time derivative of the body Jacobian of `frame` into `data.dj` (and the Jacobian into
/// `data.j`).
pub fn frame_jacobian_time_derivative(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: FrameId,
) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    let fr = model.frame(frame)?;
    poses(model, data, q);
    velocities(model, data, v);
    jacobian_from_poses(model, data, frame);
    let g_f = frame_pose_root(data, fr);
    let v_f = fr.placement.act_inv_motion(&data.v[fr.body]);
    data.dj.as_mut_slice().fill(0.0);
    if model.is_floating() {
        let w = g_f.act_inv_motion(&data.v[0]) - v_f;
        for c in 0..6 {
            let col = Motion::from_slice(data.j.column(c).as_slice());
            w.cross_motion(&col)
                .write_to(data.dj.column_mut(c).as_mut_slice());
        }
    }
    let mut k = fr.body;
    while k > 0 {
        let c = model.v_index(k);
        let w = g_f.act_inv_motion(&data.o_m_i[k].act_motion(&data.v[k])) - v_f;
        let col = Motion::from_slice(data.j.column(c).as_slice());
        w.cross_motion(&col)
            .write_to(data.dj.column_mut(c).as_mut_slice());
        k = model.parents()[k];
    }
    Ok(())
}

#[inline]
fn frame_pose_root(data: &Data, f: &Frame) -> Se3 {
    data.o_m_i[f.body].compose(&f.placement)
}

/// `Jᵀ F` for a wrench `F` at `frame` (in the frame), without forming `J`: the wrench is
/// carried from the frame to the root, `F_λ = Ad_{X_i}^{-T} F_i`, and projected on each
/// supporting joint, `τ_i = S_iᵀ F_i`. Writes the joint part into `tau[..nq]` (zero for joints
/// that do not support the frame; [`Error::Dimension`] if `tau` is shorter than nq) and
/// returns the root part, `J_bᵀ F` (the wrench at the root, in the root frame). Needs the
/// parent-relative poses `data.li_m_i` of any pose pass (forward kinematics, RNEA, ABA,
/// CRBA).
pub fn frame_jacobian_transpose_mul(
    model: &Model,
    data: &Data,
    frame: FrameId,
    f: &Force,
    tau: &mut [f64],
) -> Result<Force> {
    model.check(data)?;
    model.frame(frame)?;
    if tau.len() < model.nq() {
        return Err(Error::Dimension {
            what: "tau",
            expected: model.nq(),
            got: tau.len(),
        });
    }
    Ok(transpose_mul_from_poses(model, data, frame, f, tau))
}

/// [`frame_jacobian_transpose_mul`] for a `frame` of `model`, `data` of `model` and `tau` of
/// length ≥ nq (the callers' invariants).
pub(crate) fn transpose_mul_from_poses(
    model: &Model,
    data: &Data,
    frame: FrameId,
    f: &Force,
    tau: &mut [f64],
) -> Force {
    debug_assert_eq!(frame.model_id(), model.id());
    let fr = &model.frames()[frame.index()];
    tau[..model.nq()].fill(0.0);
    let mut w = fr.placement.act_force(f);
    let mut k = fr.body;
    while k > 0 {
        tau[k - 1] = model.joints()[k].project(&w);
        w = model.shapes()[k].act_force(&data.li_m_i[k], &w);
        k = model.parents()[k];
    }
    w
}

/// Fills `data.j` after the pose pass, for a `frame` of `model`.
pub(crate) fn jacobian_from_poses(model: &Model, data: &mut Data, frame: FrameId) {
    debug_assert_eq!(frame.model_id(), model.id());
    let g_f = frame_pose_root(data, &model.frames()[frame.index()]);
    data.j.as_mut_slice().fill(0.0);
    if model.is_floating() {
        base_columns(&g_f, data.j.as_mut_slice());
    }
    // J_k = Ad_{g_f⁻¹} (Ad_{g_k} S_k): the joint axis in the root frame, then in the frame.
    let mut k = model.frames()[frame.index()].body;
    while k > 0 {
        let s_o = model.shapes()[k].act_subspace(&model.joints()[k], &data.o_m_i[k]);
        let col = g_f.act_inv_motion(&s_o);
        col.write_to(data.j.column_mut(model.v_index(k)).as_mut_slice());
        k = model.parents()[k];
    }
}

/// The base columns `J_b = Ad_{g_f⁻¹} = [[Rᵀ, −Rᵀ p̂], [0, Rᵀ]]` into the first 36 entries of
/// the column-major `j` (6 rows).
#[inline]
fn base_columns(g_f: &Se3, j: &mut [f64]) {
    let rt = g_f.rot.transpose();
    for c in 0..3 {
        let e = Vec3::ith(c, 1.0);
        let lin = rt.column(c);
        // −Rᵀ (p × e_c) = −Rᵀ p̂ e_c
        let ang_lin = -(rt * g_f.trans.cross(&e));
        j[6 * c..6 * c + 3].copy_from_slice(lin.as_slice());
        j[6 * (c + 3)..6 * (c + 3) + 3].copy_from_slice(ang_lin.as_slice());
        j[6 * (c + 3) + 3..6 * (c + 3) + 6].copy_from_slice(lin.as_slice());
    }
}
