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
    for r in 0..n {
        for c in 0..n {
            let mut s = data.m[(r + 6, c + 6)];
            for k in 0..6 {
                s -= lp.m_bq[(k, r)] * lp.a_l[(k, c)];
            }
            lp.lambda_q[(r, c)] = s;
        }
    }
    // Exactly symmetric: average the two triangles.
    for r in 0..n {
        for c in r + 1..n {
            let s = 0.5 * (lp.lambda_q[(r, c)] + lp.lambda_q[(c, r)]);
            lp.lambda_q[(r, c)] = s;
            lp.lambda_q[(c, r)] = s;
        }
    }
    lp.lambda_chol.copy_from(&lp.lambda_q);
    cholesky_in_place(&mut lp.lambda_chol, "reduced inertia Λ_q")
}
