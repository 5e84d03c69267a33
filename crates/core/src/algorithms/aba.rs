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
use crate::spatial::{Force, Mat6, Motion, Se3, Vec6};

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
        data.ia[i] = inertia.to_matrix();
        data.pa[i] = data.v[i].cross_force(&inertia.apply(&data.v[i])).to_vec6();
        if i > 0 {
            let s = model.joints()[i].subspace();
            data.c[i] = data.v[i].cross_motion(&(s * v[model.v_index(i)]));
        }
    }
    for i in (1..nb).rev() {
        let tau_i = tau[model.v_index(i)];
        let (u, d, uu) = match model.shapes()[i].axis() {
            // S = ±e_{3+k}: U is a column of I^A, D and u single entries.
            Some((k, sign)) => {
                let col = 3 + k;
                let u: Vec6 = data.ia[i].column(col) * sign;
                (u, data.ia[i][(col, col)], tau_i - sign * data.pa[i][col])
            }
            None => {
                let s = model.joints()[i].subspace().to_vec6();
                let u = data.ia[i] * s;
                (u, s.dot(&u), tau_i - s.dot(&data.pa[i]))
            }
        };
        data.u[i] = u;
        data.d[i] = d;
        data.uu[i] = uu;
        let ia = articulated_less_joint(&data.ia[i], &u, d);
        let pa = data.pa[i] + ia * data.c[i].to_vec6() + u * (uu / d);
        // The parent receives Ad_{li}^{-T} I^a Ad_{li}⁻¹ and Ad_{li}^{-T} p^a.
        let p = model.parents()[i];
        data.ia[p] += model.shapes()[i].act_inertia_matrix(&data.li_m_i[i], &ia);
        let x = &data.li_m_i[i];
        data.pa[p] += model.shapes()[i]
            .act_force(x, &Force::from_vec6(&pa))
            .to_vec6();
    }
}

/// `I^a = I^A − U Uᵀ / D`, by entries, each rounded as `(U_r U_c) / D`.
#[inline(always)]
fn articulated_less_joint(ia: &Mat6, u: &Vec6, d: f64) -> Mat6 {
    let mut out = *ia;
    for c in 0..6 {
        for r in 0..6 {
            out[(r, c)] -= u[r] * u[c] / d;
        }
    }
    out
}

/// Third pass: accelerations from the root out.
fn accelerations(model: &Model, data: &mut Data, base: &Se3, tau: &[f64]) -> Result<()> {
    let offset = gravity_offset(model, base);
    data.a[0] = if model.is_floating() {
        let rhs = Vec6::from_column_slice(&tau[..6]) - data.pa[0];
        let chol = data.ia[0]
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
