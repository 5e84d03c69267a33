//! Spatial inertias: construction, properties, the momentum map `V ↦ I V` and matrix forms.

use super::kernels::{cross, mul3};
use super::skew::hat3;
use super::{Force, Mat3, Mat6, Motion, Vec3};

/// A spatial inertia in a body frame, stored as mass `m`, first moment `h = m c` and
/// rotational inertia `I_o` about the frame origin: the 6x6 matrix `[[m 1, −ĥ], [ĥ, I_o]]`.
///
/// ```
/// use orbhls_core::spatial::{Inertia, Mat3, Vec3};
/// let rod = Inertia::from_com(2.0, Vec3::new(0.0, 0.0, 0.5), Mat3::identity() * 0.1);
/// assert_eq!(rod.com(), Vec3::new(0.0, 0.0, 0.5));
/// assert!((rod.inertia_at_com() - Mat3::identity() * 0.1).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Inertia {
    /// Mass `m` (kg).
    pub mass: f64,
    /// First moment of mass `h = m c` (kg m).
    pub h: Vec3,
    /// Rotational inertia about the frame origin (kg m²), symmetric.
    pub i_o: Mat3,
}

/// `S(d) = (dᵀd) 1 − d dᵀ = −d̂ d̂`, the parallel-axis tensor of a unit mass at `d`.
#[inline]
pub(super) fn parallel_axis(d: &Vec3) -> Mat3 {
    Mat3::identity() * d.norm_squared() - d * d.transpose()
}

impl Inertia {
    /// The zero inertia (a massless body).
    pub fn zero() -> Self {
        Self::default()
    }
    /// From mass, centre of mass `c` and the rotational inertia `I_c` about the centre of
    /// mass (axes parallel to the frame).
    pub fn from_com(mass: f64, com: Vec3, i_c: Mat3) -> Self {
        let i_o = i_c + parallel_axis(&com) * mass;
        Self {
            mass,
            h: com * mass,
            i_o: (i_o + i_o.transpose()) * 0.5,
        }
    }
    /// Centre of mass (the origin for a massless inertia).
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vec3::zeros()
        }
    }
    /// Rotational inertia about the centre of mass.
    pub fn inertia_at_com(&self) -> Mat3 {
        if self.mass > 0.0 {
            self.i_o - parallel_axis(&self.com()) * self.mass
        } else {
            self.i_o
        }
    }
    /// `I V`: the momentum of a body moving with twist `V`.
    #[inline]
    pub fn apply(&self, m: &Motion) -> Force {
        Force::new(
            m.lin * self.mass + cross(&m.ang, &self.h),
            cross(&self.h, &m.lin) + mul3(&self.i_o, &m.ang),
        )
    }
    /// The 6x6 matrix `[[m 1, −ĥ], [ĥ, I_o]]`.
    pub fn to_matrix(&self) -> Mat6 {
        let mut m = Mat6::zeros();
        let hh = hat3(&self.h);
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hh));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hh);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.i_o);
        m
    }
    /// The 6x6 product `I ad_V` by 3x3 blocks, with `V = [v; ω]`:
    /// `[[m ω̂, m v̂ − ĥ ω̂], [ĥ ω̂, ĥ v̂ + I_o ω̂]]`, using `â b̂ = b aᵀ − (a·b) 1` and
    /// `I_o ω̂ = −(ω̂ I_o)ᵀ` (`I_o` symmetric).
    pub fn mul_ad(&self, m: &Motion) -> Mat6 {
        let (v, w, h) = (&m.lin, &m.ang, &self.h);
        let hat_hat = |a: &Vec3, b: &Vec3| b * a.transpose() - Mat3::identity() * a.dot(b);
        let wi = Mat3::from_columns(&[
            cross(w, &self.i_o.column(0).into_owned()),
            cross(w, &self.i_o.column(1).into_owned()),
            cross(w, &self.i_o.column(2).into_owned()),
        ]);
        let hw = hat_hat(h, w);
        let mut out = Mat6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(hat3(w) * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(hat3(v) * self.mass - hw));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hw);
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(hat_hat(h, v) - wi.transpose()));
        out
    }
    /// Kinetic energy `½ Vᵀ I V`.
    #[inline]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.apply(m))
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i_o: self.i_o + o.i_o,
        }
    }
}

impl std::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mul_ad_equals_the_matrix_product() {
        let i = Inertia::from_com(
            2.5,
            Vec3::new(0.1, -0.3, 0.2),
            Mat3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25),
        );
        let m = Motion::new(Vec3::new(0.7, -1.1, 0.4), Vec3::new(-0.2, 0.5, 1.3));
        let d = i.mul_ad(&m) - i.to_matrix() * m.ad_matrix();
        assert!(d.norm() < 1e-14, "{d}");
    }
}
