//! Articulated-body algorithm: forward dynamics `a = M⁻¹ (τ − c − g)` in O(n) (eqs. 1-3).
//!
//! Featherstone's three passes in body frames, with gravity as the root acceleration offset.
//! For a floating base, `τ[0..6]` is the wrench applied to the base (force first, in `{B}`)
//! and `a[0..6]` the base acceleration `V̇_b`, solved from the base's articulated inertia.

use crate::algorithms::kinematics::{local_poses, velocities};
use crate::algorithms::{check_q, check_v, gravity_offset};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::spatial::{ArticulatedInertia, Force, Motion, Se3, Vec6};

/// Forward dynamics with gravity; result in `data.ddq`.
pub fn aba(
    model: &Model,
    data: &mut Data,
    base: &Se3,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    check_v(model, "v", v)?;
    check_v(model, "tau", tau)?;
    local_poses(model, data, q);
    velocities(model, data, v);
    articulated_inertias(model, data, v, tau);
    accelerations(model, data, base, tau)
}

/// First and second passes: `I^A`, `p^A`, `U`, `D`, `u` of every body.
fn articulated_inertias(model: &Model, data: &mut Data, v: &[f64], tau: &[f64]) {
    let nb = model.nbodies();
    for i in 0..nb {
        let inertia = &model.inertias()[i];
        data.ia[i] = ArticulatedInertia::from_inertia(inertia);
        data.pa[i] = data.v[i].cross_force(&inertia.apply(&data.v[i])).to_vec6();
        if i > 0 {
            // c = V × S q̇ (four products for an axis rotation).
            let (joint, qd) = (&model.joints()[i], v[model.v_index(i)]);
            data.c[i] =
                model.shapes()[i].add_velocity_product(joint, Motion::zero(), &data.v[i], qd);
        }
    }
    for i in (1..nb).rev() {
        let tau_i = tau[model.v_index(i)];
        let (u, d, uu) = match model.shapes()[i].axis() {
            // S = ±e_{3+k}: U is a column of I^A, D and u single entries.
            Some((k, sign)) => {
                let u: Vec6 = data.ia[i].angular_column(k) * sign;
                (u, data.ia[i].c[(k, k)], tau_i - sign * data.pa[i][3 + k])
            }
            None => {
                let s = model.joints()[i].subspace().to_vec6();
                let u = data.ia[i].mul_vec(&s);
                (u, s.dot(&u), tau_i - s.dot(&data.pa[i]))
            }
        };
        data.u[i] = u;
        data.d[i] = d;
        data.uu[i] = uu;
        // I^a = I^A − U Uᵀ / D and p^a = p^A + I^a c + U u / D.
        let ia = data.ia[i].less_rank_one(&u, d);
        let pa = data.pa[i] + ia.mul_vec(&data.c[i].to_vec6()) + u * (uu / d);
        // The parent receives Ad_{li}^{-T} I^a Ad_{li}⁻¹ and Ad_{li}^{-T} p^a; a fixed root
        // has no use for them (its acceleration is the gravity offset).
        let p = model.parents()[i];
        if p == 0 && !model.is_floating() {
            continue;
        }
        let x = &data.li_m_i[i];
        let moved = model.shapes()[i].act_articulated(x, &ia);
        data.ia[p] += moved;
        data.pa[p] += model.shapes()[i]
            .act_force(x, &Force::from_vec6(&pa))
            .to_vec6();
    }
}

/// Third pass: accelerations from the root out.
fn accelerations(model: &Model, data: &mut Data, base: &Se3, tau: &[f64]) -> Result<()> {
    let offset = gravity_offset(model, base);
    data.a[0] = if model.is_floating() {
        let rhs = Vec6::from_column_slice(&tau[..6]) - data.pa[0];
        let chol = data.ia[0]
            .to_matrix()
            .cholesky()
            .ok_or(Error::NotPositiveDefinite("base articulated inertia"))?;
        Motion::from_vec6(&chol.solve(&rhs))
    } else {
        offset
    };
    for i in 1..model.nbodies() {
        let x = &data.li_m_i[i];
        let ap = model.shapes()[i].act_inv_motion(x, &data.a[model.parents()[i]]) + data.c[i];
        let qdd = (data.uu[i] - data.u[i].dot(&ap.to_vec6())) / data.d[i];
        let s = model.joints()[i].subspace();
        data.a[i] = ap + s * qdd;
        data.ddq[model.v_index(i)] = qdd;
    }
    if model.is_floating() {
        // Back from the gravity-offset acceleration to the true base acceleration.
        let a0 = data.a[0] - offset;
        a0.write_to(&mut data.ddq.as_mut_slice()[..6]);
    }
    Ok(())
}
