//! Poses `g ∈ SE(3)`: construction, conversion and the group operations.

use nalgebra::Matrix4;

use super::exp_log::exp_so3;
use super::kernels::mul3;
use super::{Mat3, Vec3};

/// A rigid transformation `g = (R, p) ∈ SE(3)`: maps child coordinates to parent ones,
/// `x_parent = R x_child + p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Rotation `R` (orthonormal, det +1).
    pub rot: Mat3,
    /// Translation `p`.
    pub trans: Vec3,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self {
            rot: Mat3::identity(),
            trans: Vec3::zeros(),
        }
    }
    /// A pose from rotation and translation.
    #[inline]
    pub fn new(rot: Mat3, trans: Vec3) -> Self {
        Self { rot, trans }
    }
    /// A pure translation.
    #[inline]
    pub fn from_translation(trans: Vec3) -> Self {
        Self {
            rot: Mat3::identity(),
            trans,
        }
    }
    /// A pose from a 4x4 homogeneous matrix (the bottom row is not checked).
    pub fn from_homogeneous(m: &Matrix4<f64>) -> Self {
        Self {
            rot: m.fixed_view::<3, 3>(0, 0).into(),
            trans: m.fixed_view::<3, 1>(0, 3).into(),
        }
    }
    /// The 4x4 homogeneous matrix.
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }
    /// URDF-style pose from `xyz` and roll-pitch-yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let rx = exp_so3(&Vec3::new(rpy[0], 0.0, 0.0));
        let ry = exp_so3(&Vec3::new(0.0, rpy[1], 0.0));
        let rz = exp_so3(&Vec3::new(0.0, 0.0, rpy[2]));
        Self::new(rz * ry * rx, Vec3::new(xyz[0], xyz[1], xyz[2]))
    }
    /// Composition `self ∘ o`.
    ///
    /// ```
    /// use orbhls_core::spatial::{exp_so3, Se3, Vec3};
    /// let g = Se3::new(exp_so3(&Vec3::new(0.1, -0.2, 0.3)), Vec3::new(1.0, 2.0, 3.0));
    /// let e = g.compose(&g.inverse());
    /// assert!((e.rot - Se3::identity().rot).norm() < 1e-14);
    /// assert!(e.trans.norm() < 1e-14);
    /// ```
    #[inline]
    pub fn compose(&self, o: &Se3) -> Se3 {
        Se3::new(self.rot * o.rot, mul3(&self.rot, &o.trans) + self.trans)
    }
    /// `self⁻¹ ∘ o`, without forming the inverse.
    #[inline]
    pub fn inv_compose(&self, o: &Se3) -> Se3 {
        let rt = self.rot.transpose();
        Se3::new(rt * o.rot, rt * (o.trans - self.trans))
    }
    /// The inverse `(Rᵀ, −Rᵀp)`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rot.transpose();
        Se3::new(rt, -(rt * self.trans))
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.rot
            .iter()
            .chain(self.trans.iter())
            .all(|x| x.is_finite())
    }
    /// Re-orthonormalizes the rotation (polar projection by a few Newton steps), used by
    /// integrators to stop rounding from accumulating over long runs.
    pub fn normalized(&self) -> Se3 {
        let mut r = self.rot;
        for _ in 0..2 {
            let rinv_t = match r.try_inverse() {
                Some(inv) => inv.transpose(),
                None => return *self,
            };
            r = (r + rinv_t) * 0.5;
        }
        Se3::new(r, self.trans)
    }
}
