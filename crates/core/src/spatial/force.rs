//! Wrenches (and spatial momenta): construction and conversion.

use super::{Vec3, Vec6};

/// A wrench (or a spatial momentum) `[f; n]`, force first.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Force (or linear momentum).
    pub lin: Vec3,
    /// Moment about the frame origin (or angular momentum).
    pub ang: Vec3,
}

impl Force {
    /// The zero wrench.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }
    /// A wrench from force and moment.
    #[inline]
    pub fn new(lin: Vec3, ang: Vec3) -> Self {
        Self { lin, ang }
    }
    /// A wrench from a 6-vector `[f; n]`.
    #[inline]
    pub fn from_vec6(x: &Vec6) -> Self {
        Self::new(x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into())
    }
    /// A wrench from a slice of length 6 `[f; n]` (caller checks the length).
    #[inline]
    pub fn from_slice(x: &[f64]) -> Self {
        Self::new(Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]))
    }
    /// The 6-vector `[f; n]`.
    #[inline]
    pub fn to_vec6(&self) -> Vec6 {
        Vec6::new(
            self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z,
        )
    }
    /// Writes `[f; n]` into a slice of length 6.
    #[inline]
    pub fn write_to(&self, out: &mut [f64]) {
        out[..3].copy_from_slice(self.lin.as_slice());
        out[3..6].copy_from_slice(self.ang.as_slice());
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.lin
            .iter()
            .chain(self.ang.iter())
            .all(|x| x.is_finite())
    }
}
