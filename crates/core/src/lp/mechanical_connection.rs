//! Mechanical connection `A_l = M_b⁻¹ M_bq` (paper Sec. IV-B, after eq. 3).

use crate::error::{Error, Result};
use crate::lp::locked_inertia_solve::LockedInertiaSolve;
use crate::lp::LpData;
use crate::spatial::Force;

/// Factors `M_b` and fills `lp.a_l` from `lp.m_b` and `lp.m_bq`. `lp.m_b` is read as the
/// spatial inertia it is (`[[m 1, −ĥ], [ĥ, I_o]]`, as [`decouple`](crate::lp::decouple) fills
/// it) and solved through its centre of mass, column by column.
pub fn mechanical_connection(lp: &mut LpData) -> Result<()> {
    lp.m_b_solve =
        LockedInertiaSolve::new(&lp.m_b).ok_or(Error::NotPositiveDefinite("locked inertia M_b"))?;
    let columns = lp.m_bq.as_slice().chunks_exact(6);
    for (b, a) in columns.zip(lp.a_l.as_mut_slice().chunks_exact_mut(6)) {
        let x = lp.m_b_solve.solve_force(&Force::from_slice(b));
        x.write_to(a);
    }
    Ok(())
}
