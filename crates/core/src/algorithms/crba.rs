//! Composite-rigid-body algorithm: the joint-space inertia `M(q)` (eq. 1) or, for a floating
//! base, `M̂(q) = [[M_b, M_bq], [M_bqᵀ, M_q]]` (eq. 3), all at `{B}`.
//!
//! In the root frame: composite inertias `I^C_i = Σ_{k ∈ subtree(i)} I_k`, then
//! `M_{ji} = s_jᵀ I^C_i s_i` for `j` supporting `i`, and `M_bq[:, i] = I^C_i s_i`,
//! `M_b = I^C_0` (the locked inertia).

use crate::algorithms::check_q;
use crate::algorithms::kinematics::poses;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;

/// Joint-space inertia into `data.m` (and the locked inertia into `data.m_b`).
pub fn crba(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    model.check(data)?;
    check_q(model, q)?;
    poses(model, data, q);
    composite_inertias(model, data);
    fill_mass_matrix(model, data);
    Ok(())
}

/// Root-frame joint axes `data.s_o`, composite inertias `data.ycrb` and `data.m_b`, after
/// the pose pass.
pub(crate) fn composite_inertias(model: &Model, data: &mut Data) {
    let nb = model.nbodies();
    data.ycrb[0] = model.inertias()[0];
    for i in 1..nb {
        data.ycrb[i] = model.inertias()[i].transformed(&data.o_m_i[i]);
        data.s_o[i] = model.shapes()[i].act_subspace(&model.joints()[i], &data.o_m_i[i]);
    }
    for i in (1..nb).rev() {
        let yi = data.ycrb[i];
        data.ycrb[model.parents()[i]] += yi;
    }
    data.m_b = data.ycrb[0].to_matrix();
}

/// Fills `data.m` from the composite inertias.
pub(crate) fn fill_mass_matrix(model: &Model, data: &mut Data) {
    let floating = model.is_floating();
    let nv = model.nv();
    let m = data.m.as_mut_slice(); // column-major: M(r, c) = m[r + c nv]
    m.fill(0.0);
    if floating {
        for c in 0..6 {
            for r in 0..6 {
                m[r + c * nv] = data.m_b[(r, c)];
            }
        }
    }
    for i in 1..model.nbodies() {
        let col = model.v_index(i);
        let f = data.ycrb[i].apply(&data.s_o[i]);
        let mut k = i;
        while k > 0 {
            let row = model.v_index(k);
            let mij = data.s_o[k].dot(&f);
            m[row + col * nv] = mij;
            m[col + row * nv] = mij;
            k = model.parents()[k];
        }
        if floating {
            let fv = f.to_vec6();
            for r in 0..6 {
                m[r + col * nv] = fv[r];
                m[col + r * nv] = fv[r];
            }
        }
    }
}
