//! Internal identities of the recursive algorithms on random trees (1 to 16 bodies, random
//! axes, inertias and joint types, fixed and floating roots), with proptest:
//! - CRBA symmetric positive definite, its columns equal to RNEA at unit accelerations minus
//!   RNEA at zero acceleration (1e-10 relative);
//! - ABA(RNEA(a)) = a (1e-9 relative);
//! - frame Jacobians and their derivative against central finite differences (1e-8), the
//!   spatial Jacobian against `Ad_{g_f}` times the body one (1e-12), and the
//!   Jacobian-free `Jᵀ F` against the Jacobian (1e-12);
//! - `Ṁ_b` against a central finite difference of `M_b` along q̇ (1e-8);
//! - momentum map and energy conserved when a free-floating robot is integrated with no forces
//!   (RKMK4, 1 ms steps, 0.3 s; 1e-10 relative).

mod common;

use common::{assert_close, random_model, rows, Rng};
use nalgebra::DMatrix;
use orbhls_core::algorithms::*;
use orbhls_core::linalg::cholesky_in_place;
use orbhls_core::spatial::{exp_se3, log_se3};
use orbhls_core::{Data, Model, Motion, Se3};
use proptest::prelude::*;

fn state(model: &Model, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Se3) {
    let mut rng = Rng(seed ^ 0x5EED);
    let q = rng.vec(model.nq(), -3.0, 3.0);
    let v = rng.vec(model.nv(), -1.0, 1.0);
    let a = rng.vec(model.nv(), -2.0, 2.0);
    (q, v, a, rng.pose())
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 48,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn crba_is_spd_and_matches_rnea_columns(seed in any::<u64>(), n in 1usize..=16, floating in any::<bool>()) {
        let model = random_model(seed, n, floating);
        let mut data = Data::new(&model);
        let (q, v, _, base) = state(&model, seed);
        crba(&model, &mut data, &q).unwrap();
        let m = data.m.clone();
        let mut l = m.clone();
        prop_assert!(cholesky_in_place(&mut l, "M").is_ok(), "M not positive definite");
        let nv = model.nv();
        rnea(&model, &mut data, &base, &q, &v, &vec![0.0; nv]).unwrap();
        let bias = data.tau.clone();
        // The mass matrix by RNEA's columns, an independent path: CRBA fills one triangle and
        // mirrors it, so its symmetry is checked here, on RNEA's, and both triangles of
        // CRBA's against RNEA's.
        let mut h = nalgebra::DMatrix::zeros(nv, nv);
        for j in 0..nv {
            let mut e = vec![0.0; nv];
            e[j] = 1.0;
            rnea(&model, &mut data, &base, &q, &v, &e).unwrap();
            for i in 0..nv {
                h[(i, j)] = data.tau[i] - bias[i];
            }
        }
        assert_close("RNEA's mass matrix is symmetric", &rows(&h), &rows(&h.transpose()), 1e-10);
        assert_close("M = RNEA's", &rows(&m), &rows(&h), 1e-10);
    }

    #[test]
    fn aba_inverts_rnea(seed in any::<u64>(), n in 1usize..=16, floating in any::<bool>()) {
        let model = random_model(seed, n, floating);
        let mut data = Data::new(&model);
        let (q, v, a, base) = state(&model, seed);
        rnea(&model, &mut data, &base, &q, &v, &a).unwrap();
        let tau = data.tau.clone();
        aba(&model, &mut data, &base, &q, &v, tau.as_slice()).unwrap();
        assert_close("aba(rnea(a))", data.ddq.as_slice(), &a, 1e-9);
    }

    #[test]
    fn jacobians_match_finite_differences(seed in any::<u64>(), n in 1usize..=16, floating in any::<bool>()) {
        let model = random_model(seed, n, floating);
        let mut data = Data::new(&model);
        let (q, v, _, _) = state(&model, seed);
        let ee = model.frame_id("ee").unwrap();
        frame_jacobian_time_derivative(&model, &mut data, &q, &v, ee).unwrap();
        let (j, dj) = (data.j.clone(), data.dj.clone());
        let nb = model.base_dofs();
        let eps = 1e-6;
        let world_pose = |data: &mut Data, s: f64| {
            let qs: Vec<f64> = (0..model.nq()).map(|i| q[i] + s * v[nb + i]).collect();
            forward_kinematics(&model, data, &qs).unwrap();
            let base = if floating { exp_se3(&(Motion::from_slice(&v[..6]) * s)) } else { Se3::identity() };
            base.compose(&frame_pose(&model, data, ee).unwrap())
        };
        let g0 = world_pose(&mut data, 0.0);
        let gp = world_pose(&mut data, eps);
        let gm = world_pose(&mut data, -eps);
        let fd = (log_se3(&g0.inv_compose(&gp)) - log_se3(&g0.inv_compose(&gm))) * (0.5 / eps);
        let jv: Vec<f64> = (0..6).map(|r| (0..model.nv()).map(|c| j[(r, c)] * v[c]).sum()).collect();
        assert_close("J v vs FD of poses", &jv, fd.to_vec6().as_slice(), 1e-8);
        let jac_at = |data: &mut Data, s: f64| -> DMatrix<f64> {
            let qs: Vec<f64> = (0..model.nq()).map(|i| q[i] + s * v[nb + i]).collect();
            frame_jacobian(&model, data, &qs, ee).unwrap();
            data.j.clone()
        };
        let fd_dj = (jac_at(&mut data, eps) - jac_at(&mut data, -eps)) * (0.5 / eps);
        assert_close("dJ vs FD of J", &rows(&dj), &rows(&fd_dj), 1e-8);
        // The spatial Jacobian is Ad_{g_f} times the body one.
        spatial_frame_jacobian(&model, &mut data, &q, ee).unwrap();
        let js = data.j.clone();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let ad = frame_pose(&model, &data, ee).unwrap().ad_matrix();
        let want = nalgebra::DMatrix::from_fn(6, model.nv(), |r, c| (0..6).map(|k| ad[(r, k)] * j[(k, c)]).sum());
        assert_close("J_s = Ad J_b", &rows(&js), &rows(&want), 1e-12);
    }

    #[test]
    fn jacobian_transpose_walk_equals_jacobian_transpose(seed in any::<u64>(), n in 1usize..=16, floating in any::<bool>()) {
        let model = random_model(seed, n, floating);
        let mut data = Data::new(&model);
        let (q, _, _, _) = state(&model, seed);
        let ee = model.frame_id("ee").unwrap();
        let f = orbhls_core::Force::from_slice(&Rng(seed).vec(6, -2.0, 2.0));
        frame_jacobian(&model, &mut data, &q, ee).unwrap();
        let fv = f.to_vec6();
        let want: Vec<f64> = (0..model.nv()).map(|c| (0..6).map(|r| data.j[(r, c)] * fv[r]).sum()).collect();
        let mut tau = vec![0.0; model.nq()];
        let root = frame_jacobian_transpose_mul(&model, &data, ee, &f, &mut tau).unwrap();
        let mut got = if floating { root.to_vec6().as_slice().to_vec() } else { vec![] };
        got.extend_from_slice(&tau);
        assert_close("Jᵀ F by a walk", &got, &want, 1e-12);
    }

    #[test]
    fn locked_inertia_derivative_matches_finite_difference(seed in any::<u64>(), n in 1usize..=16) {
        let model = random_model(seed, n, true);
        let mut data = Data::new(&model);
        let (q, v, _, _) = state(&model, seed);
        let qd = &v[6..];
        let dm = locked_inertia_derivative(&model, &mut data, &q, qd).unwrap();
        // Fourth-order central difference along q̇ (Richardson): truncation O(h⁴), rounding
        // O(ε/h): below 1e-10 relative on 20 000 random trees at h = 1e-3 (the second-order
        // difference at h = 1e-6 exceeded 1e-8 about once in 3 000).
        let h = 1e-3;
        let mut at = |s: f64| {
            let shifted: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + s * h * b).collect();
            locked_inertia(&model, &mut data, &shifted).unwrap()
        };
        let fd = ((at(1.0) - at(-1.0)) * 8.0 - (at(2.0) - at(-2.0))) * (1.0 / (12.0 * h));
        assert_close("dM_b", dm.as_slice(), fd.as_slice(), 1e-9);
        crba(&model, &mut data, &q).unwrap();
        let top: Vec<f64> = (0..6).flat_map(|c| (0..6).map(move |r| (r, c))).map(|(r, c)| data.m[(r, c)]).collect();
        assert_close("M_b = M[:6,:6]", locked_inertia(&model, &mut data, &q).unwrap().as_slice(), &top, 1e-14);
    }

    #[test]
    fn free_floating_robot_conserves_momentum_and_energy(seed in any::<u64>(), n in 1usize..=8) {
        let model = random_model(seed, n, true).with_gravity(Default::default()).unwrap();
        let mut data = Data::new(&model);
        let (q0, v0, _, g0) = state(&model, seed);
        let invariants = |data: &mut Data, g: &Se3, q: &[f64], v: &[f64]| {
            let p = momentum(&model, data, q, v).unwrap();
            let mut out = g.act_force(&p).to_vec6().as_slice().to_vec();
            out.push(kinetic_energy(&model, data, q, v).unwrap());
            out
        };
        let start = invariants(&mut data, &g0, &q0, &v0);
        let (mut g, mut q, mut v) = (g0, q0, v0);
        for _ in 0..300 {
            rkmk4_step(&model, &mut data, &mut g, &mut q, &mut v, 1e-3);
        }
        assert_close("momentum map and energy", &invariants(&mut data, &g, &q, &v), &start, 1e-10);
    }
}

/// `(dt)·(q̇, V̇)` from ABA with no applied forces.
fn derivative(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> (Vec<f64>, Vec<f64>) {
    aba(model, data, &Se3::identity(), q, v, &vec![0.0; model.nv()]).unwrap();
    (v[6..].to_vec(), data.ddq.as_slice().to_vec())
}

/// `ξ̇ = dexp⁻¹_{−ξ} V ≈ V + ½ [ξ, V] + 1/12 [ξ, [ξ, V]]` for `g = g₀ exp(ξ)`, `ġ = g V^`
/// (enough for fourth order).
fn dexp_inv(xi: &Motion, v: &Motion) -> Motion {
    let b = xi.cross_motion(v);
    *v + b * 0.5 + xi.cross_motion(&b) * (1.0 / 12.0)
}

/// One Runge-Kutta-Munthe-Kaas (RK4) step on SE(3) x R^n x R^nv.
fn rkmk4_step(
    model: &Model,
    data: &mut Data,
    g: &mut Se3,
    q: &mut Vec<f64>,
    v: &mut Vec<f64>,
    dt: f64,
) {
    let axpy = |x: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        x.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    let mut xi = Motion::zero();
    let (mut qs, mut vs) = (q.clone(), v.clone());
    let weights = [1.0, 2.0, 2.0, 1.0];
    let steps = [0.5, 0.5, 1.0];
    let (mut sum_xi, mut sum_q, mut sum_v) =
        (Motion::zero(), vec![0.0; q.len()], vec![0.0; v.len()]);
    for stage in 0..4 {
        let kxi = dexp_inv(&xi, &Motion::from_slice(&vs[..6]));
        let (kq, kv) = derivative(model, data, &qs, &vs);
        sum_xi += kxi * weights[stage];
        sum_q = axpy(&sum_q, &kq, weights[stage]);
        sum_v = axpy(&sum_v, &kv, weights[stage]);
        if stage < 3 {
            let h = steps[stage] * dt;
            xi = kxi * h;
            qs = axpy(q, &kq, h);
            vs = axpy(v, &kv, h);
        }
    }
    *g = g.compose(&exp_se3(&(sum_xi * (dt / 6.0))));
    *q = axpy(q, &sum_q, dt / 6.0);
    *v = axpy(v, &sum_v, dt / 6.0);
}
