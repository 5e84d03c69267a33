//! Reduced inertia `Λ_q = M_q − M_bqᵀ A_l` (eq. 4, bottom-right block).

use crate::data::Data;
use crate::error::Result;
use crate::linalg::cholesky_in_place;
use crate::lp::LpData;
use crate::model::Model;

/// Fills `lp.lambda_q` (and its Cholesky factor) from `M_q` in `data.m` (rows and columns
/// 6.., as left by the decoupling) and `lp.m_bq`, `lp.a_l`.
pub fn reduced_inertia(model: &Model, data: &Data, lp: &mut LpData) -> Result<()> {
    let n = model.nq();
    let nv = n + 6;
    let m = data.m.as_slice();
    let (m_bq, a_l) = (lp.m_bq.as_slice(), lp.a_l.as_slice());
    // Column-major storage: column c of a 6 x n block is [6c, 6c + 6). Λ_q is symmetric by
    // construction (M_bqᵀ M_b⁻¹ M_bq); the lower triangle is computed and mirrored.
    for c in 0..n {
        let a_c = &a_l[6 * c..6 * c + 6];
        for r in c..n {
            let b_r = &m_bq[6 * r..6 * r + 6];
            let coupling: f64 = b_r.iter().zip(a_c).map(|(b, a)| b * a).sum();
            let s = m[(c + 6) * nv + r + 6] - coupling;
            lp.lambda_q[(r, c)] = s;
            lp.lambda_q[(c, r)] = s;
        }
    }
    lp.lambda_chol.copy_from(&lp.lambda_q);
    cholesky_in_place(&mut lp.lambda_chol, "reduced inertia Λ_q")
}
