//! Joints: the motion a joint allows and its limits.

use crate::spatial::{Force, Mat3, Motion, Se3, Vec3};

/// The motion a joint allows, about or along a unit axis in the joint frame.
///
/// A revolute joint about a coordinate axis `±e_k` behind a pure-translation placement is
/// recognized when the model is built, and the recursive passes then use sparse formulas for
/// its pose (no Rodrigues formula, four products per rotated 3-vector instead of nine).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Revolute about a unit axis `a`: motion subspace `S = [0; a]`.
    Revolute {
        /// Unit axis in the joint frame.
        axis: Vec3,
    },
    /// Prismatic along a unit axis `a`: motion subspace `S = [a; 0]`.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vec3,
    },
}

impl JointKind {
    /// The motion subspace `S` (a unit twist in the body frame).
    #[inline]
    pub fn subspace(&self) -> Motion {
        match self {
            JointKind::Revolute { axis } => Motion::new(Vec3::zeros(), *axis),
            JointKind::Prismatic { axis } => Motion::new(*axis, Vec3::zeros()),
        }
    }

    /// `S q̇`, the joint's contribution to the body twist.
    #[inline]
    pub fn motion(&self, qd: f64) -> Motion {
        match self {
            JointKind::Revolute { axis } => Motion::new(Vec3::zeros(), axis * qd),
            JointKind::Prismatic { axis } => Motion::new(axis * qd, Vec3::zeros()),
        }
    }

    /// `V × S q̇` (the velocity-product acceleration), without the products by zero.
    #[inline]
    pub fn velocity_product(&self, v: &Motion, qd: f64) -> Motion {
        match self {
            JointKind::Revolute { axis } => {
                let w = axis * qd;
                Motion::new(v.lin.cross(&w), v.ang.cross(&w))
            }
            JointKind::Prismatic { axis } => Motion::new(v.ang.cross(&(axis * qd)), Vec3::zeros()),
        }
    }

    /// `Sᵀ F`, the wrench's component along the joint.
    #[inline]
    pub fn project(&self, f: &Force) -> f64 {
        match self {
            JointKind::Revolute { axis } => axis.dot(&f.ang),
            JointKind::Prismatic { axis } => axis.dot(&f.lin),
        }
    }

    /// The joint's displacement `exp(S q)` from the joint frame to the body frame.
    #[inline]
    pub fn transform(&self, q: f64) -> Se3 {
        match self {
            JointKind::Revolute { axis } => Se3::new(axis_rotation(axis, q), Vec3::zeros()),
            JointKind::Prismatic { axis } => Se3::from_translation(axis * q),
        }
    }
}

/// Rotation by angle `q` about the unit axis `a`: `R = c 1 + s â + (1 − c) a aᵀ` (Rodrigues),
/// written out so that no matrix product is formed.
#[inline]
pub(super) fn axis_rotation(a: &Vec3, q: f64) -> Mat3 {
    let (s, c) = crate::sincos::sin_cos(q);
    let t = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Mat3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// Joint limits as given in the URDF; `±∞` where none is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
    /// Effort limit (N m or N).
    pub effort: f64,
}

impl Default for JointLimits {
    fn default() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}
