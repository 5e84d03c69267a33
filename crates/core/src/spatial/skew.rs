//! The skew-symmetric ("hat") map of R³ and its inverse.

use super::{Mat3, Vec3};

/// Skew-symmetric matrix `â` with `â b = a × b`.
///
/// ```
/// use orbhls_core::spatial::{hat3, vee3, Vec3};
/// let (a, b) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.25, 2.0));
/// assert_eq!(hat3(&a) * b, a.cross(&b));
/// assert_eq!(vee3(&hat3(&a)), a);
/// ```
#[inline]
pub fn hat3(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Inverse of [`hat3`]: the vector of a skew-symmetric matrix (its skew part if it is not one).
#[inline]
pub fn vee3(m: &Mat3) -> Vec3 {
    Vec3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}
