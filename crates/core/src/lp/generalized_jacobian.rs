//! Generalized Jacobian `J_g = J − J_b A_l` (eq. 4).

use nalgebra::DMatrix;

use crate::lp::LpData;

/// Splits the frame Jacobian `[J_b J]` (6 x (6 + n), from `jacobian_from_poses`) into
/// `lp.j_b`, `lp.j` and fills `lp.j_g`.
pub fn generalized_jacobian(lp: &mut LpData, full: &DMatrix<f64>) {
    let n = lp.j.ncols();
    lp.j_b.copy_from(&full.fixed_view::<6, 6>(0, 0));
    for c in 0..n {
        for r in 0..6 {
            let jrc = full[(r, c + 6)];
            lp.j[(r, c)] = jrc;
            let mut s = jrc;
            for k in 0..6 {
                s -= lp.j_b[(r, k)] * lp.a_l[(k, c)];
            }
            lp.j_g[(r, c)] = s;
        }
    }
}
