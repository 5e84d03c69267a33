//! The actuation maps between the orbital robot and the facility (paper Sec. V-A).
//!
//! - Theorem 1, fixed-base OGFM (eq. 13): `τ_1 = ID_ogfm(q, q̇, q̈*) − J_1ᵀ F_e`.
//! - Theorem 1, vehicle-manipulator (eq. 11 with i = 2, through eq. 10):
//!   `τ_2 = Λ̄_q q̈* + b̄_q + Ā_lᵀ F̄ − τ_2d − J_2ᵀ F_e`.
//! - Theorem 2 (eq. 14, in the form of its proof, `docs/method.md` § Theorem 2 in proof form): the total vehicle wrench
//!   `F̄ = d/dt(M̄_b μ) − ad_{(μ − Ā_l q̇)}ᵀ M̄_b μ − J̄_bᵀ F_e`, `μ̇ = M̂_b⁻¹ (ṗ − Ṁ̂_b μ)`.
//! - The general vehicle map (our extension, `docs/method.md` § The general vehicle map): inverse dynamics of the
//!   vehicle-manipulator at the orbital robot's model accelerations,
//!   `[F̄_cmd; τ_2] = ID_vm(g_b, q, V̄, [V̇_b*; q̈*]) − J̄ᵀ F_e`, which keeps `g_b`, `V_b` and `q`
//!   for any vehicle and arm.
//!
//! The external wrench `F_e` is given at the decoupling frame `{E}`, in `{E}`.

use crate::algorithms::jacobian::transpose_mul_from_poses;
use crate::algorithms::kinematics::local_poses;
use crate::algorithms::rnea;
use crate::algorithms::rnea::rnea_with_wrench_after_poses;
use crate::data::Data;
use crate::error::Result;
use crate::lp::LpData;
use crate::model::{FrameId, Model};
use crate::spatial::{Force, Se3, Vec6};
use crate::validate::check_len;

/// Theorem 1 for a fixed-base OGFM, eq. (13), into `tau` (length n): the facility's inverse
/// dynamics with gravity at the orbital robot's `q̈*`, minus the measured wrench it feels.
#[allow(clippy::too_many_arguments)]
pub fn theorem1_fixed(
    ogfm: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd_star: &[f64],
    f_e: &Force,
    frame: FrameId,
    tau: &mut [f64],
) -> Result<()> {
    ogfm.check(data)?;
    ogfm.frame(frame)?;
    check_len("q", q, ogfm.nq())?;
    check_len("qd", qd, ogfm.nq())?;
    check_len("qdd_star", qdd_star, ogfm.nq())?;
    check_len("tau", tau, ogfm.nq())?;
    local_poses(ogfm, data, q);
    theorem1_fixed_after_poses(ogfm, data, qd, qdd_star, f_e, frame, tau);
    Ok(())
}

/// [`theorem1_fixed`] on the parent-relative poses already in `data.li_m_i` (an HLS whose
/// facility arm has the orbital arm's kinematics reuses the orbital robot's poses), for
/// `data` and `frame` of `ogfm` and lengths checked by the caller.
pub(crate) fn theorem1_fixed_after_poses(
    ogfm: &Model,
    data: &mut Data,
    qd: &[f64],
    qdd_star: &[f64],
    f_e: &Force,
    frame: FrameId,
    tau: &mut [f64],
) {
    rnea_with_wrench_after_poses(ogfm, data, qd, qdd_star, frame, f_e);
    tau.copy_from_slice(data.tau.as_slice());
}

/// Theorem 1 for the vehicle-manipulator, eq. (11) with i = 2, into `tau`:
/// `τ_2 = Λ̄_q q̈* + b̄_q + Ā_lᵀ F̄ + ḡ_q − J_2ᵀ F_e`, where `F̄` is the total vehicle wrench
/// (actuation plus lumped, gravity included) and `−τ_2d = ḡ_q` the arm's gravity torques.
/// `vm_lp` must hold the vehicle-manipulator's decoupling and shape bias at the measured state,
/// and `gravity` its generalized gravity (`vm_data.g` after [`vehicle_gravity`]).
pub fn theorem1_vehicle(
    vm_lp: &LpData,
    gravity: &[f64],
    qdd_star: &[f64],
    f_bar: &Force,
    f_e: &Force,
    tau: &mut [f64],
) {
    let n = tau.len();
    let fb = f_bar.to_vec6();
    let fe = f_e.to_vec6();
    for i in 0..n {
        let mut s = vm_lp.b_q[i] + gravity[6 + i];
        for c in 0..n {
            s += vm_lp.lambda_q[(i, c)] * qdd_star[c];
        }
        for k in 0..6 {
            s += vm_lp.a_l[(k, i)] * fb[k] - vm_lp.j_g[(k, i)] * fe[k];
        }
        tau[i] = s;
    }
}

/// Generalized gravity of the vehicle-manipulator at the measured vehicle pose, into
/// `data.g` (`[Ḡ_b; ḡ_q]`: the wrench and torques that hold it against gravity, so that the
/// lumped gravity terms are `F̄_bd = −Ḡ_b`, `τ_2d = −ḡ_q`).
pub fn vehicle_gravity(vm: &Model, data: &mut Data, g_vehicle: &Se3, q: &[f64]) -> Result<()> {
    crate::algorithms::generalized_gravity(vm, data, g_vehicle, q)
}

/// Theorem 2 (eq. 14 through its proof): the total vehicle wrench `F̄` that makes the
/// vehicle-manipulator's locked velocity follow the orbital robot's, `μ̄ ≡ μ`.
/// `orb` holds the orbital decoupling with `μ`, `p`, `V_b`, `Ṁ̂_b` and the projected external
/// wrench `J_bᵀ F_e` (from the model accelerations) set; `vm` the
/// vehicle-manipulator's with `M̄_b`, `Ṁ̄_b`, `Ā_l`, `J̄_b`. The actuation to command is
/// `F̄ − F̄_bd = F̄ + Ḡ_b`.
pub fn theorem2_total_wrench(
    orb: &LpData,
    vm: &LpData,
    qd: &[f64],
    f_b_hat: &Force,
    f_e: &Force,
) -> Force {
    let fe = f_e.to_vec6();
    // ṗ from the Euler-Poincaré equation (5) of the orbital robot.
    let p_dot = orb.v_b.ad_transpose(&orb.p).to_vec6() + f_b_hat.to_vec6() + orb.jt_fe_b.to_vec6();
    let mu = orb.mu.to_vec6();
    let mu_dot: Vec6 = orb.solve_m_b(&(p_dot - orb.dm_b * mu));
    let mb_mu = crate::spatial::Force::from_vec6(&(vm.m_b * mu));
    let v_bar = orb.mu - crate::lp::connection_times(vm, qd);
    let f = vm.dm_b * mu + vm.m_b * mu_dot
        - v_bar.ad_transpose(&mb_mu).to_vec6()
        - vm.j_b.transpose() * fe;
    Force::from_vec6(&f)
}

/// The general vehicle map: `[F̄_cmd; τ_2] = ID_vm(g_b, q, V̄, a*) − J̄ᵀ F_e` with gravity, where
/// `v = [V̄_b; q̇]` is the measured vehicle-manipulator velocity and `a* = [V̇_b*; q̈*]` the
/// orbital robot's model accelerations. Writes the vehicle wrench and the arm torques (`tau`
/// of length n); the inverse dynamics is left in `data.tau`.
#[allow(clippy::too_many_arguments)]
pub fn general_vehicle_map(
    vm: &Model,
    data: &mut Data,
    g_vehicle: &Se3,
    q: &[f64],
    v: &[f64],
    a_star: &[f64],
    f_e: &Force,
    frame: FrameId,
    wrench: &mut Force,
    tau: &mut [f64],
) -> Result<()> {
    rnea(vm, data, g_vehicle, q, v, a_star)?;
    vm.frame(frame)?;
    check_len("tau", tau, vm.nq())?;
    let jb_fe = transpose_mul_from_poses(vm, data, frame, f_e, tau);
    for (i, t) in tau.iter_mut().enumerate() {
        *t = data.tau[6 + i] - *t;
    }
    *wrench = Force::from_slice(&data.tau.as_slice()[..6]) - jb_fe;
    Ok(())
}
