//! Twists: construction, conversion, and the Lie algebra se(3) (brackets, dual action,
//! matrix forms).

use nalgebra::Matrix4;

use super::kernels::cross;
use super::skew::{hat3, vee3};
use super::{Force, Mat3, Mat6, Vec3, Vec6};

/// A twist (spatial velocity or acceleration) `[v; ω]`, linear part first.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Linear part `v`.
    pub lin: Vec3,
    /// Angular part `ω`.
    pub ang: Vec3,
}

impl Motion {
    /// The zero twist.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }
    /// A twist from its linear and angular parts.
    #[inline]
    pub fn new(lin: Vec3, ang: Vec3) -> Self {
        Self { lin, ang }
    }
    /// A twist from a 6-vector `[v; ω]`.
    #[inline]
    pub fn from_vec6(x: &Vec6) -> Self {
        Self::new(x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into())
    }
    /// A twist from a slice of length 6 `[v; ω]` (caller checks the length).
    #[inline]
    pub fn from_slice(x: &[f64]) -> Self {
        Self::new(Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]))
    }
    /// The 6-vector `[v; ω]`.
    #[inline]
    pub fn to_vec6(&self) -> Vec6 {
        Vec6::new(
            self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z,
        )
    }
    /// Writes `[v; ω]` into a slice of length 6.
    #[inline]
    pub fn write_to(&self, out: &mut [f64]) {
        out[..3].copy_from_slice(self.lin.as_slice());
        out[3..6].copy_from_slice(self.ang.as_slice());
    }
}

/// The Lie algebra se(3).
impl Motion {
    /// `ad_self m = [ω × v_m + v × ω_m; ω × ω_m]`, the Lie bracket `[self, m]`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            cross(&self.ang, &m.lin) + cross(&self.lin, &m.ang),
            cross(&self.ang, &m.ang),
        )
    }
    /// `ad*_self f = −ad_selfᵀ f = [ω × f; ω × n + v × f]`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            cross(&self.ang, &f.lin),
            cross(&self.ang, &f.ang) + cross(&self.lin, &f.lin),
        )
    }
    /// `ad_selfᵀ f`, the coadjoint term of the Euler-Poincaré equation (5).
    #[inline]
    pub fn ad_transpose(&self, f: &Force) -> Force {
        -self.cross_force(f)
    }
    /// Dual pairing `⟨F, V⟩ = fᵀv + nᵀω` (power).
    ///
    /// ```
    /// use orbhls_core::spatial::{Force, Motion, Vec3};
    /// let v = Motion::new(Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 2.0));
    /// let f = Force::new(Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.5));
    /// assert_eq!(v.dot(&f), 4.0);
    /// // A twist does no work against the bracket with itself: ⟨ad*_V F, V⟩ = 0.
    /// assert_eq!(v.dot(&v.cross_force(&f)), 0.0);
    /// ```
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.lin.dot(&f.lin) + self.ang.dot(&f.ang)
    }
    /// `ad_V` as a 6x6 matrix `[[ω̂, v̂], [0, ω̂]]`.
    pub fn ad_matrix(&self) -> Mat6 {
        let w = hat3(&self.ang);
        let v = hat3(&self.lin);
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m
    }
    /// `V^` as a 4x4 element of se(3).
    pub fn hat(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat3(&self.ang));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.lin);
        m
    }
    /// Inverse of [`Motion::hat`]: `(V^)^∨ = V`.
    pub fn vee(m: &Matrix4<f64>) -> Motion {
        let w: Mat3 = m.fixed_view::<3, 3>(0, 0).into();
        Motion::new(m.fixed_view::<3, 1>(0, 3).into(), vee3(&w))
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.lin
            .iter()
            .chain(self.ang.iter())
            .all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ad_matches_matrix_and_bracket() {
        let v = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.1, 0.7));
        let u = Motion::new(Vec3::new(-0.2, 0.4, 0.1), Vec3::new(0.9, -0.3, 0.2));
        let m = v.ad_matrix() * u.to_vec6();
        assert!((v.cross_motion(&u).to_vec6() - m).norm() < 1e-14);
        let br = v.hat() * u.hat() - u.hat() * v.hat();
        assert!((Motion::vee(&br).to_vec6() - m).norm() < 1e-14);
        let f = Force::new(Vec3::new(0.3, -1.0, 2.0), Vec3::new(0.4, 0.5, -0.6));
        let adt = v.ad_matrix().transpose() * f.to_vec6();
        assert!((v.ad_transpose(&f).to_vec6() - adt).norm() < 1e-14);
    }
}
