//! Mechanical connection `A_l = M_b⁻¹ M_bq` (paper Sec. IV-B, after eq. 3).

use crate::error::{Error, Result};
use crate::lp::LpData;

/// Factors `M_b` and fills `lp.a_l` from `lp.m_b` and `lp.m_bq`.
pub fn mechanical_connection(lp: &mut LpData) -> Result<()> {
    lp.m_b_chol =
        nalgebra::Cholesky::new(lp.m_b).ok_or(Error::NotPositiveDefinite("locked inertia M_b"))?;
    lp.a_l.copy_from(&lp.m_bq);
    lp.m_b_chol.solve_mut(&mut lp.a_l);
    Ok(())
}
