//! Mechanical connection `A_l = M_b⁻¹ M_bq` (paper Sec. IV-B, after eq. 3).

use crate::error::{Error, Result};
use crate::lp::LpData;
use crate::spatial::Vec6;

/// Factors `M_b` and fills `lp.a_l` from `lp.m_b` and `lp.m_bq`.
pub fn mechanical_connection(lp: &mut LpData) -> Result<()> {
    lp.m_b_chol =
        nalgebra::Cholesky::new(lp.m_b).ok_or(Error::NotPositiveDefinite("locked inertia M_b"))?;
    for c in 0..lp.m_bq.ncols() {
        let x = lp
            .m_b_chol
            .solve(&Vec6::from_column_slice(lp.m_bq.column(c).as_slice()));
        lp.a_l.column_mut(c).copy_from_slice(x.as_slice());
    }
    Ok(())
}
