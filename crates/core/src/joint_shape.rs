//! Sparse forms of the parent-relative pose `X_i = X_T(i) ∘ exp(S_i q_i)` for the common joint:
//! a revolute joint about a coordinate axis `±e_k` behind a pure-translation placement (every
//! joint of the LWR-4, and of most URDFs). Its pose is `X = (R_k(θ), p)` with `θ = ±q`, and
//! `R_k(θ)` only mixes the two coordinates `i = k+1`, `j = k+2` (mod 3):
//! `R e_i = c e_i + s e_j`, `R e_j = −s e_i + c e_j`, `R e_k = e_k`.
//!
//! The recursive passes keep the dense [`Se3`] in `Data::li_m_i` as the single source of truth;
//! the shape only says which of its entries are structurally zero or one, so that applying
//! `X` costs four products per 3-vector instead of nine, and no Rodrigues formula is needed.

use crate::model::JointKind;
use crate::sincos::sin_cos;
use crate::spatial::{cross, mul_add, Force, Mat3, Motion, Se3, Vec3};

/// How the pose of a body in its parent is formed and applied (derived by the model builder
/// from the joint and its placement).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum JointShape {
    /// Revolute about `sign · e_k` behind a pure-translation placement.
    AxisRotation {
        /// The coordinate axis, 0, 1 or 2.
        k: usize,
        /// +1 or −1.
        sign: f64,
    },
    /// Any other joint: dense formulas.
    General,
}

impl JointShape {
    /// The shape of `joint` behind `placement`.
    pub(crate) fn of(joint: &JointKind, placement: &Se3) -> JointShape {
        let JointKind::Revolute { axis } = joint else {
            return JointShape::General;
        };
        if placement.rot != Mat3::identity() {
            return JointShape::General;
        }
        for k in 0..3 {
            let mut e = Vec3::zeros();
            e[k] = 1.0;
            if *axis == e {
                return JointShape::AxisRotation { k, sign: 1.0 };
            }
            if *axis == -e {
                return JointShape::AxisRotation { k, sign: -1.0 };
            }
        }
        JointShape::General
    }

    /// `X_T ∘ R_k(±q)` for an axis rotation (`None` for a general joint).
    #[inline(always)]
    pub(crate) fn pose(self, placement: &Se3, q: f64) -> Option<Se3> {
        let JointShape::AxisRotation { k, sign } = self else {
            return None;
        };
        let (s, c) = sin_cos(q);
        Some(Se3::new(axis_rotation(k, c, sign * s), placement.trans))
    }

    /// `Ad_X⁻¹ m` (a twist of the parent expressed in the child).
    #[inline(always)]
    pub(crate) fn act_inv_motion(self, x: &Se3, m: &Motion) -> Motion {
        match self {
            JointShape::AxisRotation { k, .. } => {
                let (c, s) = cos_sin(k, &x.rot);
                Motion::new(
                    rot_t(k, c, s, &(m.lin - cross(&x.trans, &m.ang))),
                    rot_t(k, c, s, &m.ang),
                )
            }
            JointShape::General => x.act_inv_motion(m),
        }
    }

    /// `Ad_X^{-T} f` (a wrench of the child expressed in the parent).
    #[inline(always)]
    pub(crate) fn act_force(self, x: &Se3, f: &Force) -> Force {
        match self {
            JointShape::AxisRotation { k, .. } => {
                let (c, s) = cos_sin(k, &x.rot);
                let fl = rot(k, c, s, &f.lin);
                Force::new(fl, rot(k, c, s, &f.ang) + cross(&x.trans, &fl))
            }
            JointShape::General => x.act_force(f),
        }
    }

    /// `S q̇`, the joint's contribution to the body twist.
    #[inline(always)]
    pub(crate) fn motion(self, joint: &JointKind, qd: f64) -> Motion {
        match self {
            JointShape::AxisRotation { k, sign } => {
                Motion::new(Vec3::zeros(), Vec3::ith(k, sign * qd))
            }
            JointShape::General => joint.motion(qd),
        }
    }

    /// `V × S q̇`, the velocity-product acceleration.
    #[inline(always)]
    pub(crate) fn velocity_product(self, joint: &JointKind, v: &Motion, qd: f64) -> Motion {
        match self {
            JointShape::AxisRotation { k, sign } => {
                let w = sign * qd;
                Motion::new(cross_axis(k, &v.lin) * w, cross_axis(k, &v.ang) * w)
            }
            JointShape::General => joint.velocity_product(v, qd),
        }
    }

    /// `Sᵀ F`, the wrench's component along the joint.
    #[inline(always)]
    pub(crate) fn project(self, joint: &JointKind, f: &Force) -> f64 {
        match self {
            JointShape::AxisRotation { k, sign } => sign * f.ang[k],
            JointShape::General => joint.project(f),
        }
    }

    /// `Ad_g S`: the joint's unit twist `S` expressed by the body's pose `g` (for example in
    /// the root frame, at its origin).
    #[inline(always)]
    pub(crate) fn act_subspace(self, joint: &JointKind, g: &Se3) -> Motion {
        match (self, joint) {
            (JointShape::AxisRotation { k, sign }, _) => {
                let w = g.rot.column(k) * sign;
                Motion::new(cross(&g.trans, &w), w)
            }
            (JointShape::General, JointKind::Revolute { axis }) => {
                let w = g.rot * axis;
                Motion::new(cross(&g.trans, &w), w)
            }
            (JointShape::General, JointKind::Prismatic { axis }) => {
                Motion::new(g.rot * axis, Vec3::zeros())
            }
        }
    }

    /// `g ∘ X` for a parent pose `g` (the root-frame pose of the child).
    #[inline(always)]
    pub(crate) fn compose_onto(self, g: &Se3, x: &Se3) -> Se3 {
        match self {
            JointShape::AxisRotation { k, .. } => {
                let (c, s) = cos_sin(k, &x.rot);
                let (i, j) = plane(k);
                let (gi, gj) = (g.rot.column(i), g.rot.column(j));
                let mut r = g.rot;
                r.set_column(i, &(gi * c + gj * s));
                r.set_column(j, &(gj * c - gi * s));
                Se3::new(r, g.rot * x.trans + g.trans)
            }
            JointShape::General => g.compose(x),
        }
    }
}

/// The plane `(i, j)` of a rotation about `e_k`, oriented so that `e_i × e_j = e_k`.
#[inline]
fn plane(k: usize) -> (usize, usize) {
    match k {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    }
}

/// `x × e_k`.
#[inline]
fn cross_axis(k: usize, x: &Vec3) -> Vec3 {
    match k {
        0 => Vec3::new(0.0, x.z, -x.y),
        1 => Vec3::new(-x.z, 0.0, x.x),
        _ => Vec3::new(x.y, -x.x, 0.0),
    }
}

/// `(cos θ, sin θ)` of a rotation about `e_k`, read off its matrix.
#[inline]
fn cos_sin(k: usize, r: &Mat3) -> (f64, f64) {
    let (i, j) = plane(k);
    (r[(i, i)], r[(j, i)])
}

/// The rotation about `e_k` with cosine `c` and sine `s`.
#[inline]
fn axis_rotation(k: usize, c: f64, s: f64) -> Mat3 {
    match k {
        0 => Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
        1 => Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        _ => Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
    }
}

/// `R_k x`.
#[inline]
fn rot(k: usize, c: f64, s: f64, x: &Vec3) -> Vec3 {
    match k {
        0 => Vec3::new(x.x, mul_add(c, x.y, -s * x.z), mul_add(s, x.y, c * x.z)),
        1 => Vec3::new(mul_add(c, x.x, s * x.z), x.y, mul_add(c, x.z, -s * x.x)),
        _ => Vec3::new(mul_add(c, x.x, -s * x.y), mul_add(s, x.x, c * x.y), x.z),
    }
}

/// `R_kᵀ x`.
#[inline]
fn rot_t(k: usize, c: f64, s: f64, x: &Vec3) -> Vec3 {
    rot(k, c, -s, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn placement() -> Se3 {
        Se3::from_translation(Vec3::new(0.1, -0.2, 0.3))
    }

    #[test]
    fn sparse_forms_equal_the_dense_ones_for_every_axis_and_sign() {
        let m = Motion::new(Vec3::new(0.3, -1.2, 0.7), Vec3::new(-0.4, 0.9, 1.1));
        let f = Force::new(Vec3::new(1.3, 0.2, -0.7), Vec3::new(0.5, -0.6, 0.8));
        let g = Se3::new(
            crate::spatial::exp_so3(&Vec3::new(0.3, -0.5, 0.9)),
            Vec3::new(1.0, 2.0, -0.5),
        );
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let mut axis = Vec3::zeros();
                axis[k] = sign;
                let joint = JointKind::Revolute { axis };
                let shape = JointShape::of(&joint, &placement());
                assert_eq!(shape, JointShape::AxisRotation { k, sign });
                let q = 0.83;
                let x = shape.pose(&placement(), q).unwrap();
                let dense = placement().compose(&joint.transform(q));
                assert!((x.rot - dense.rot).norm() < 1e-15);
                assert!((x.trans - dense.trans).norm() < 1e-15);
                let d = shape.act_inv_motion(&x, &m).to_vec6() - x.act_inv_motion(&m).to_vec6();
                assert!(d.norm() < 1e-15);
                let d = shape.act_force(&x, &f).to_vec6() - x.act_force(&f).to_vec6();
                assert!(d.norm() < 1e-15);
                let (a, b) = (shape.compose_onto(&g, &x), g.compose(&x));
                assert!((a.rot - b.rot).norm() < 1e-15 && (a.trans - b.trans).norm() < 1e-15);
                let d = shape.act_subspace(&joint, &g).to_vec6()
                    - g.act_motion(&joint.subspace()).to_vec6();
                assert!(d.norm() < 1e-15);
                let qd = -1.7;
                let d = shape.motion(&joint, qd).to_vec6() - joint.motion(qd).to_vec6();
                assert!(d.norm() < 1e-15);
                let d = shape.velocity_product(&joint, &m, qd).to_vec6()
                    - joint.velocity_product(&m, qd).to_vec6();
                assert!(d.norm() < 1e-15);
                assert!((shape.project(&joint, &f) - joint.project(&f)).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn other_joints_are_general() {
        let tilted = JointKind::Revolute {
            axis: Vec3::new(0.0, 0.6, 0.8),
        };
        assert_eq!(JointShape::of(&tilted, &placement()), JointShape::General);
        let slide = JointKind::Prismatic { axis: Vec3::z() };
        assert_eq!(JointShape::of(&slide, &placement()), JointShape::General);
        let g = Se3::new(
            crate::spatial::exp_so3(&Vec3::new(0.3, 0.1, -0.2)),
            Vec3::x(),
        );
        for joint in [tilted, slide] {
            let d = JointShape::General.act_subspace(&joint, &g).to_vec6()
                - g.act_motion(&joint.subspace()).to_vec6();
            assert!(d.norm() < 1e-15);
        }
        let rotated = Se3::new(
            crate::spatial::exp_so3(&Vec3::new(0.0, 0.0, 0.5)),
            Vec3::zeros(),
        );
        let z = JointKind::Revolute { axis: Vec3::z() };
        assert_eq!(JointShape::of(&z, &rotated), JointShape::General);
    }
}
