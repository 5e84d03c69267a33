//! Recursive rigid-body algorithms, one per file, as free functions
//! `algorithm(&model, &mut data, inputs…)` that write their results into [`Data`](crate::Data),
//! each into its own field (RNEA into `data.tau`, the bias into `data.nle`, gravity into
//! `data.g`, ABA into `data.ddq`, CRBA into `data.m`, ...).
//!
//! Every one of them first checks that `data` was allocated for `model`
//! ([`Model::check`](crate::Model::check), [`Error::DataMismatch`](crate::Error::DataMismatch)
//! otherwise) and that a [`FrameId`](crate::FrameId) it is given names a frame of `model`
//! ([`Error::ForeignFrame`](crate::Error::ForeignFrame) otherwise).
//!
//! Inputs are slices: `q` of length `nq`, `v`, `a`, `tau` of length `nv`. For a floating base
//! the base pose `g_b` enters only through gravity and is passed where gravity matters.

pub mod aba;
pub mod crba;
pub mod energy;
pub mod jacobian;
pub mod kinematics;
pub mod momentum;
pub mod rnea;

pub use aba::aba;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use jacobian::{
    frame_jacobian, frame_jacobian_time_derivative, frame_jacobian_transpose_mul,
    spatial_frame_jacobian,
};
pub use kinematics::{
    forward_kinematics, forward_kinematics_acceleration, forward_kinematics_velocity,
    frame_acceleration, frame_pose, frame_twist, update_frames,
};
pub use momentum::{locked_inertia, locked_inertia_derivative, momentum};
pub use rnea::{bias_forces, generalized_gravity, rnea};

use crate::error::Result;
use crate::model::Model;
use crate::spatial::{Motion, Se3, Vec3};
use crate::validate::check_len;

/// Checks `q` (length `nq`).
#[inline]
pub(crate) fn check_q(model: &Model, q: &[f64]) -> Result<()> {
    Ok(check_len("q", q, model.nq())?)
}

/// Checks a velocity-sized vector (length `nv`).
#[inline]
pub(crate) fn check_v(model: &Model, what: &'static str, v: &[f64]) -> Result<()> {
    Ok(check_len(what, v, model.nv())?)
}

/// Gravity as a root-frame acceleration offset `[-Rᵀ g; 0]`: the root's acceleration in the
/// gravity-offset trick of Featherstone (RNEA, ABA).
#[inline]
pub(crate) fn gravity_offset(model: &Model, base: &Se3) -> Motion {
    Motion::new(-(base.rot.tr_mul(model.gravity())), Vec3::zeros())
}
