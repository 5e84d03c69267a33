//! Reduced inertia `Λ_q = M_q − M_bqᵀ A_l` (eq. 4, bottom-right block).

use crate::data::Data;
use crate::error::Result;
use crate::linalg::cholesky_in_place;
use crate::lp::LpData;
use crate::model::Model;

/// Fills `lp.lambda_q` (and its Cholesky factor) from `M_q` in `data.m` (rows and columns
/// 6.., as left by the decoupling) and `lp.m_bq`, `lp.a_l`.
pub fn reduced_inertia(model: &Model, data: &Data, lp: &mut LpData) -> Result<()> {
    lp.check(model, data)?;
    let n = model.nq();
    let nv = n + 6;
    let m = data.m.as_slice();
    let (m_bq, a_l) = (lp.m_bq.as_slice(), lp.a_l.as_slice());
    // Column-major storage: column c of a 6 x n block is [6c, 6c + 6). Λ_q is symmetric by
    // construction (M_bqᵀ M_b⁻¹ M_bq); the lower triangle is computed and mirrored.
    let lambda = lp.lambda_q.as_mut_slice();
    for (c, a_c) in a_l.chunks_exact(6).enumerate() {
        let m_c = &m[(c + 6) * nv + 6..(c + 7) * nv];
        for (r, b_r) in m_bq.chunks_exact(6).enumerate().skip(c) {
            let coupling = b_r[0] * a_c[0]
                + b_r[1] * a_c[1]
                + b_r[2] * a_c[2]
                + b_r[3] * a_c[3]
                + b_r[4] * a_c[4]
                + b_r[5] * a_c[5];
            let s = m_c[r] - coupling;
            lambda[r + c * n] = s;
            lambda[c + r * n] = s;
        }
    }
    lp.lambda_chol.copy_from(&lp.lambda_q);
    cholesky_in_place(&mut lp.lambda_chol, "reduced inertia Λ_q")
}
