//! The actions of a pose: on points, on twists (`Ad_g`), on wrenches (`Ad_g^{-T}`) and on
//! 6x6 inertias.

use super::kernels::{cross, mul3, shift_inertia_blocks, tr_mul3};
use super::skew::hat3;
use super::{Force, Mat6, Motion, Se3, Vec3};

impl Se3 {
    /// Maps a point from child to parent coordinates.
    #[inline]
    pub fn act_point(&self, x: &Vec3) -> Vec3 {
        mul3(&self.rot, x) + self.trans
    }
    /// `Ad_g V`: a twist in child coordinates expressed in parent coordinates.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = mul3(&self.rot, &m.ang);
        Motion::new(mul3(&self.rot, &m.lin) + cross(&self.trans, &w), w)
    }
    /// `Ad_g⁻¹ V`: a twist in parent coordinates expressed in child coordinates.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            tr_mul3(&self.rot, &(m.lin - cross(&self.trans, &m.ang))),
            tr_mul3(&self.rot, &m.ang),
        )
    }
    /// `Ad_g^{-T} F`: a wrench in child coordinates expressed in parent coordinates.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let fl = mul3(&self.rot, &f.lin);
        Force::new(fl, mul3(&self.rot, &f.ang) + cross(&self.trans, &fl))
    }
    /// `Ad_gᵀ F`: a wrench in parent coordinates expressed in child coordinates.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force::new(
            tr_mul3(&self.rot, &f.lin),
            tr_mul3(&self.rot, &(f.ang - cross(&self.trans, &f.lin))),
        )
    }
    /// `Ad_g` as a 6x6 matrix `[[R, p̂R], [0, R]]`.
    pub fn ad_matrix(&self) -> Mat6 {
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(hat3(&self.trans) * self.rot));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        m
    }
    /// `Ad_g^{-T} I Ad_g⁻¹`: a 6x6 (articulated) inertia in child coordinates expressed in
    /// parent coordinates, by 3x3 blocks: rotate `[[A, B], [Bᵀ, C]]` by `R`, then shift by `p`
    /// (`B' − A' p̂` and `C' + p̂ B' − B'ᵀ p̂ − p̂ A' p̂`).
    pub fn act_inertia_matrix(&self, i: &Mat6) -> Mat6 {
        let r = &self.rot;
        let rt = r.transpose();
        let a = r * i.fixed_view::<3, 3>(0, 0) * rt;
        let b = r * i.fixed_view::<3, 3>(0, 3) * rt;
        let c = r * i.fixed_view::<3, 3>(3, 3) * rt;
        shift_inertia_blocks(&self.trans, &a, &b, &c)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_pose as pose;
    use super::*;

    #[test]
    fn adjoint_matches_matrix_form() {
        let g = pose();
        let v = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.1, 0.7));
        let a = g.ad_matrix() * v.to_vec6();
        assert!((g.act_motion(&v).to_vec6() - a).norm() < 1e-14);
        let back = g.act_inv_motion(&g.act_motion(&v));
        assert!((back.to_vec6() - v.to_vec6()).norm() < 1e-14);
        let f = Force::new(Vec3::new(0.3, -1.0, 2.0), Vec3::new(0.4, 0.5, -0.6));
        let ft = g.ad_matrix().try_inverse().unwrap().transpose() * f.to_vec6();
        assert!((g.act_force(&f).to_vec6() - ft).norm() < 1e-13);
        // Power is invariant: ⟨Ad^{-T} F, Ad V⟩ = ⟨F, V⟩.
        assert!((g.act_motion(&v).dot(&g.act_force(&f)) - v.dot(&f)).abs() < 1e-13);
    }

    #[test]
    fn act_inertia_matrix_matches_matrix_form() {
        let g = pose();
        let mut i = Mat6::zeros();
        for r in 0..6 {
            for c in 0..6 {
                i[(r, c)] = 1.0 / (1.0 + r as f64 + c as f64) + if r == c { 2.0 } else { 0.0 };
            }
        }
        let ad_inv = g.inverse().ad_matrix();
        let want = ad_inv.transpose() * i * ad_inv;
        assert!((g.act_inertia_matrix(&i) - want).norm() < 1e-13);
    }
}
