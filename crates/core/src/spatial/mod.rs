//! Spatial algebra on SE(3): poses, twists, wrenches and spatial inertias.
//!
//! Conventions (`docs/method.md` § Conventions): a twist is `V = [v; ω]` (linear first), a wrench `F = [f; n]`
//! (force first). For a pose `g = (R, p)` mapping child coordinates to parent coordinates,
//! `Ad_g = [[R, p̂R], [0, R]]` and `ad_V = [[ω̂, v̂], [0, ω̂]]` (paper, eq. 17 with the
//! linear-first ordering). Wrenches map from child to parent with `Ad_g^{-T}`.
//!
//! Everything here is fixed-size and allocation-free.
//!
//! One type per file, split by concern: [`Se3`] (`se3`: construction and group operations;
//! `se3_act`: its actions on points, twists, wrenches and inertias), [`Motion`] and [`Force`]
//! (`motion`, `force`, and `ops` for their linear operations), [`Inertia`] (`inertia`, and
//! `inertia_transform` for its change of frame), the exponential maps (`exp_log`), the
//! skew-symmetric maps (`skew`) and the fused arithmetic every hot loop shares (`kernels`).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// 3-vector of `f64`.
pub type Vec3 = Vector3<f64>;
/// 3x3 matrix of `f64`.
pub type Mat3 = Matrix3<f64>;
/// 6-vector of `f64` (a twist or a wrench in array form).
pub type Vec6 = Vector6<f64>;
/// 6x6 matrix of `f64`.
pub type Mat6 = Matrix6<f64>;

mod articulated;
mod exp_log;
mod force;
mod inertia;
mod inertia_transform;
mod kernels;
mod motion;
mod ops;
mod se3;
mod se3_act;
mod skew;

pub(crate) use articulated::rotate_symmetric;
pub use articulated::ArticulatedInertia;
pub use exp_log::{exp_se3, exp_so3, log_se3, log_so3};
pub use force::Force;
pub use inertia::Inertia;
pub(crate) use kernels::{cross, mul3, mul_add};
pub use motion::Motion;
pub use se3::Se3;
pub use skew::{hat3, vee3};

/// A pose with a non-trivial rotation and translation, shared by the tests of this module.
#[cfg(test)]
pub(crate) fn test_pose() -> Se3 {
    Se3::new(
        exp_so3(&Vec3::new(0.3, -0.7, 1.1)),
        Vec3::new(0.2, -0.4, 0.9),
    )
}
