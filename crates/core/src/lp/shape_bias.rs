//! Shape bias `b_q = Γ_q ξ = c_q − A_lᵀ c_b` (eq. 7; `docs/method.md` § Shape dynamics (7) and reconstruction (8)), from the velocity bias
//! `c = [c_b; c_q]` of the floating robot (RNEA with zero acceleration, no gravity).

use crate::algorithms::rnea::bias_after_poses;
use crate::data::Data;
use crate::lp::LpData;
use crate::model::Model;
use crate::spatial::Force;

/// Fills `lp.c_b`, `lp.c_q`, `lp.b_q` at `V = [lp.v_b; qd]`, after `decouple` (which left
/// the poses in `data`).
pub fn shape_bias(model: &Model, data: &mut Data, lp: &mut LpData, qd: &[f64]) {
    debug_assert!(lp.check(model, data).is_ok(), "data or lp of another model");
    let n = model.nq();
    lp.v_b.write_to(&mut lp.v_full.as_mut_slice()[..6]);
    lp.v_full.as_mut_slice()[6..].copy_from_slice(qd);
    bias_after_poses(model, data, lp.v_full.as_slice());
    lp.c_b = Force::from_slice(&data.nle.as_slice()[..6]);
    let cb = lp.c_b.to_vec6();
    for i in 0..n {
        let cq = data.nle[6 + i];
        lp.c_q[i] = cq;
        let mut s = cq;
        for k in 0..6 {
            s -= lp.a_l[(k, i)] * cb[k];
        }
        lp.b_q[i] = s;
    }
}
