//! Forward kinematics: poses, body twists and body accelerations of every body and frame.
//!
//! `g_i = g_λ(i) ∘ X_T(i) ∘ exp(S_i q_i)`, `V_i = Ad_{X_i}⁻¹ V_λ(i) + S_i q̇_i`,
//! `V̇_i = Ad_{X_i}⁻¹ V̇_λ(i) + S_i q̈_i + V_i × S_i q̇_i` (body frames).

use crate::algorithms::{check_q, check_v};
use crate::data::Data;
use crate::error::Result;
use crate::model::{FrameId, Model};
use crate::spatial::{Motion, Se3};

/// Poses of every body in the root frame (`data.li_m_i`, `data.o_m_i`).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    poses(model, data, q);
    Ok(())
}

/// Poses and body twists (`data.v`); for a floating base `v[0..6]` is the base twist.
pub fn forward_kinematics_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    poses(model, data, q);
    velocities(model, data, v);
    Ok(())
}

/// Poses, body twists and body accelerations (`data.a`, gravity not included).
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_v(model, "a", a)?;
    poses(model, data, q);
    velocities(model, data, v);
    data.a[0] = base_motion(model, a);
    for i in 1..model.nbodies() {
        let k = model.v_index(i);
        let s = model.joints()[i].subspace();
        let ap = model.shapes()[i].act_inv_motion(&data.li_m_i[i], &data.a[model.parents()[i]]);
        data.a[i] = ap + s * a[k] + data.v[i].cross_motion(&(s * v[k]));
    }
    Ok(())
}

/// The base twist (or acceleration) `v[0..6]` for a floating base, zero for a fixed one.
#[inline]
pub(crate) fn base_motion(model: &Model, v: &[f64]) -> Motion {
    if model.is_floating() {
        Motion::from_slice(&v[..6])
    } else {
        Motion::zero()
    }
}

/// Pose pass without checks (lengths checked by the caller).
#[inline]
pub(crate) fn poses(model: &Model, data: &mut Data, q: &[f64]) {
    data.o_m_i[0] = Se3::identity();
    for i in 1..model.nbodies() {
        // Parents come before their children: `g` is final when body `i` is reached.
        let (done, rest) = data.o_m_i.split_at_mut(i);
        let g = &done[model.parents()[i]];
        let (li, oi) = match model.shapes()[i].pose_and_compose(&model.placements()[i], q[i - 1], g)
        {
            Some(poses) => poses,
            None => {
                let li = model.joint_pose(i, q[i - 1]);
                (li, g.compose(&li))
            }
        };
        data.li_m_i[i] = li;
        rest[0] = oi;
    }
}

/// Parent-relative poses only (`data.li_m_i`): all that RNEA and ABA need.
#[inline]
pub(crate) fn local_poses(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 1..model.nbodies() {
        data.li_m_i[i] = model.joint_pose(i, q[i - 1]);
    }
}

/// Twist pass without checks, after [`poses`].
#[inline]
pub(crate) fn velocities(model: &Model, data: &mut Data, v: &[f64]) {
    data.v[0] = base_motion(model, v);
    for i in 1..model.nbodies() {
        let shape = model.shapes()[i];
        let vp = shape.act_inv_motion(&data.li_m_i[i], &data.v[model.parents()[i]]);
        data.v[i] = shape.add_motion(&model.joints()[i], vp, v[model.v_index(i)]);
    }
}

/// Poses of every named frame in the root frame (`data.o_m_f`), after forward kinematics.
pub fn update_frames(model: &Model, data: &mut Data) -> Result<()> {
    model.check(data)?;
    for (k, f) in model.frames().iter().enumerate() {
        data.o_m_f[k] = data.o_m_i[f.body].compose(&f.placement);
    }
    Ok(())
}

/// Pose of a frame in the root frame, after forward kinematics.
#[inline]
pub fn frame_pose(model: &Model, data: &Data, frame: FrameId) -> Result<Se3> {
    model.check(data)?;
    let f = model.frame(frame)?;
    Ok(data.o_m_i[f.body].compose(&f.placement))
}

/// Body twist of a frame (in the frame), after [`forward_kinematics_velocity`].
#[inline]
pub fn frame_twist(model: &Model, data: &Data, frame: FrameId) -> Result<Motion> {
    model.check(data)?;
    let f = model.frame(frame)?;
    Ok(f.placement.act_inv_motion(&data.v[f.body]))
}

/// Body acceleration of a frame (in the frame), after [`forward_kinematics_acceleration`].
#[inline]
pub fn frame_acceleration(model: &Model, data: &Data, frame: FrameId) -> Result<Motion> {
    model.check(data)?;
    let f = model.frame(frame)?;
    Ok(f.placement.act_inv_motion(&data.a[f.body]))
}
