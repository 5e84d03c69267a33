//! Spatial inertias in another frame: `Ad_g^{-T} I Ad_g⁻¹`, written out so that the result is
//! exactly symmetric.

use super::kernels::{dot2, mul3, mul_add};
use super::{Inertia, Mat3, Se3, Vec3};

impl Inertia {
    /// The inertia expressed in the parent frame of `g` (`Ad_g^{-T} I Ad_g⁻¹`).
    #[inline]
    pub fn transformed(&self, g: &Se3) -> Inertia {
        // Rotated: I_o' = R I_o Rᵀ, h' = R h (upper triangle computed and mirrored, so that
        // I_o' is exactly symmetric and M = Mᵀ holds exactly, not only to rounding).
        // Column b of I_o Rᵀ is I_o r_b, with r_b the row b of R; then (R I_o Rᵀ)_ab = r_a · I_o r_b.
        let r = &g.rot;
        let rows = [
            Vec3::new(r.m11, r.m12, r.m13),
            Vec3::new(r.m21, r.m22, r.m23),
            Vec3::new(r.m31, r.m32, r.m33),
        ];
        let ir = rows.map(|rb| mul3(&self.i_o, &rb));
        let dot = |a: &Vec3, b: &Vec3| mul_add(a.x, b.x, dot2(a.y, b.y, a.z, b.z));
        let mut rir = Mat3::zeros();
        for a in 0..3 {
            for b in a..3 {
                let x = dot(&rows[a], &ir[b]);
                rir[(a, b)] = x;
                rir[(b, a)] = x;
            }
        }
        let rotated = Inertia {
            mass: self.mass,
            h: mul3(r, &self.h),
            i_o: rir,
        };
        rotated.translated(&g.trans)
    }
    /// The inertia in a frame whose origin is at `−p` from this one, axes parallel (the
    /// parent frame of a pure translation `p`): `h' = h + m p`,
    /// `I_o' = I_o + m S(p) − (ĥ p̂ + p̂ ĥ)` with `ĥ p̂ + p̂ ĥ = p hᵀ + h pᵀ − 2 (h·p) 1`.
    #[inline]
    pub(crate) fn translated(&self, p: &Vec3) -> Inertia {
        // Entry by entry: I_ab − p_a (m p_b + h_b) − h_a p_b, plus 2 h·p + m |p|² on the
        // diagonal.
        let (m, h, i) = (self.mass, &self.h, &self.i_o);
        let g = p * m + h;
        let d = 2.0 * h.dot(p) + m * p.norm_squared();
        let off = |a: usize, b: usize| i[(a, b)] - p[a] * g[b] - h[a] * p[b];
        let (i01, i02, i12) = (off(0, 1), off(0, 2), off(1, 2));
        let i_o = Mat3::new(
            off(0, 0) + d,
            i01,
            i02,
            i01,
            off(1, 1) + d,
            i12,
            i02,
            i12,
            off(2, 2) + d,
        );
        Inertia { mass: m, h: g, i_o }
    }
    /// The inertia in a child frame `g` given in this (parent) frame: `Ad_gᵀ I Ad_g`.
    #[inline]
    pub fn transformed_inv(&self, g: &Se3) -> Inertia {
        self.transformed(&g.inverse())
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_pose as pose;
    use super::super::Motion;
    use super::*;

    #[test]
    fn inertia_transform_matches_matrix_form() {
        let i = Inertia::from_com(
            2.5,
            Vec3::new(0.1, -0.2, 0.3),
            Mat3::new(0.2, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.25),
        );
        let g = pose();
        let ad_inv = g.inverse().ad_matrix();
        let m = ad_inv.transpose() * i.to_matrix() * ad_inv;
        assert!((i.transformed(&g).to_matrix() - m).norm() < 1e-13);
        let v = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.1, 0.7));
        assert!((i.apply(&v).to_vec6() - i.to_matrix() * v.to_vec6()).norm() < 1e-14);
        assert!(
            (i.inertia_at_com() - Mat3::new(0.2, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.25))
                .norm()
                < 1e-14
        );
    }
}
