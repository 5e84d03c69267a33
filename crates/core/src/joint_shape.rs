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
use crate::spatial::{
    cross, mul3, mul_add, rotate_symmetric, ArticulatedInertia, Force, Mat3, Motion, Se3, Vec3,
};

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

    /// The axis `k` and the sign of an axis rotation (`None` for a general joint): its motion
    /// subspace is `S = sign · e_{3+k}` (linear first).
    #[inline(always)]
    pub(crate) fn axis(self) -> Option<(usize, f64)> {
        match self {
            JointShape::AxisRotation { k, sign } => Some((k, sign)),
            JointShape::General => None,
        }
    }

    /// `X_T ∘ R_k(±q)` for an axis rotation (`None` for a general joint).
    #[inline(always)]
    pub(crate) fn pose(self, placement: &Se3, q: f64) -> Option<Se3> {
        let JointShape::AxisRotation { k, sign } = self else {
            return None;
        };
        let (s, c) = sin_cos(q);
        let s = sign * s;
        let t = placement.trans;
        Some(match k {
            0 => Axis::<0>::pose(c, s, t),
            1 => Axis::<1>::pose(c, s, t),
            _ => Axis::<2>::pose(c, s, t),
        })
    }

    /// `(X, g ∘ X)` with `X = X_T ∘ R_k(±q)`: the pose in the parent and, from the parent's
    /// root-frame pose `g`, in the root frame (`None` for a general joint).
    #[inline(always)]
    pub(crate) fn pose_and_compose(self, placement: &Se3, q: f64, g: &Se3) -> Option<(Se3, Se3)> {
        let JointShape::AxisRotation { k, sign } = self else {
            return None;
        };
        let (s, c) = sin_cos(q);
        let s = sign * s;
        let t = placement.trans;
        Some(match k {
            0 => (Axis::<0>::pose(c, s, t), Axis::<0>::compose(g, c, s, &t)),
            1 => (Axis::<1>::pose(c, s, t), Axis::<1>::compose(g, c, s, &t)),
            _ => (Axis::<2>::pose(c, s, t), Axis::<2>::compose(g, c, s, &t)),
        })
    }

    /// `Ad_X⁻¹ m` (a twist of the parent expressed in the child).
    #[inline(always)]
    pub(crate) fn act_inv_motion(self, x: &Se3, m: &Motion) -> Motion {
        match self {
            JointShape::AxisRotation { k: 0, .. } => Axis::<0>::act_inv_motion(x, m),
            JointShape::AxisRotation { k: 1, .. } => Axis::<1>::act_inv_motion(x, m),
            JointShape::AxisRotation { .. } => Axis::<2>::act_inv_motion(x, m),
            JointShape::General => x.act_inv_motion(m),
        }
    }

    /// `Ad_X^{-T} f` (a wrench of the child expressed in the parent).
    #[inline(always)]
    pub(crate) fn act_force(self, x: &Se3, f: &Force) -> Force {
        match self {
            JointShape::AxisRotation { k: 0, .. } => Axis::<0>::act_force(x, f),
            JointShape::AxisRotation { k: 1, .. } => Axis::<1>::act_force(x, f),
            JointShape::AxisRotation { .. } => Axis::<2>::act_force(x, f),
            JointShape::General => x.act_force(f),
        }
    }

    /// `m + S q̇`: for an axis rotation one addition, not six (five of them of zeros).
    #[inline(always)]
    pub(crate) fn add_motion(self, joint: &JointKind, m: Motion, qd: f64) -> Motion {
        match self {
            JointShape::AxisRotation { k: 0, sign } => Axis::<0>::add_motion(m, sign * qd),
            JointShape::AxisRotation { k: 1, sign } => Axis::<1>::add_motion(m, sign * qd),
            JointShape::AxisRotation { sign, .. } => Axis::<2>::add_motion(m, sign * qd),
            JointShape::General => m + joint.motion(qd),
        }
    }

    /// `m + V × S q̇`: for an axis rotation only the four non-zero entries are added.
    #[inline(always)]
    pub(crate) fn add_velocity_product(
        self,
        joint: &JointKind,
        m: Motion,
        v: &Motion,
        qd: f64,
    ) -> Motion {
        match self {
            JointShape::AxisRotation { k: 0, sign } => {
                Axis::<0>::add_velocity_product(m, v, sign * qd)
            }
            JointShape::AxisRotation { k: 1, sign } => {
                Axis::<1>::add_velocity_product(m, v, sign * qd)
            }
            JointShape::AxisRotation { sign, .. } => {
                Axis::<2>::add_velocity_product(m, v, sign * qd)
            }
            JointShape::General => m + joint.velocity_product(v, qd),
        }
    }

    /// `Ad_X^{-T} I Ad_X⁻¹` by blocks: an articulated inertia of the child expressed in the
    /// parent (the symmetric blocks by six entries each for an axis rotation).
    #[inline(always)]
    pub(crate) fn act_articulated(self, x: &Se3, i: &ArticulatedInertia) -> ArticulatedInertia {
        let rotated = match self {
            JointShape::AxisRotation { k: 0, .. } => Axis::<0>::rotate_articulated(x, i),
            JointShape::AxisRotation { k: 1, .. } => Axis::<1>::rotate_articulated(x, i),
            JointShape::AxisRotation { .. } => Axis::<2>::rotate_articulated(x, i),
            JointShape::General => i.rotated(&x.rot),
        };
        rotated.shifted(&x.trans)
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
        let w = match (self, joint) {
            (JointShape::AxisRotation { k: 0, sign }, _) => g.rot.column(0) * sign,
            (JointShape::AxisRotation { k: 1, sign }, _) => g.rot.column(1) * sign,
            (JointShape::AxisRotation { sign, .. }, _) => g.rot.column(2) * sign,
            (JointShape::General, JointKind::Revolute { axis }) => g.rot * axis,
            (JointShape::General, JointKind::Prismatic { axis }) => {
                return Motion::new(g.rot * axis, Vec3::zeros());
            }
        };
        Motion::new(cross(&g.trans, &w), w)
    }
}

/// The rotation `R_K(θ)` about `e_K`, with the axis and its plane `(I, J) = (K+1, K+2)`
/// (mod 3, so that `e_I × e_J = e_K`) known at compile time: every index below is a constant.
/// `R e_I = c e_I + s e_J`, `R e_J = −s e_I + c e_J`, `R e_K = e_K`.
struct Axis<const K: usize>;

impl<const K: usize> Axis<K> {
    const I: usize = (K + 1) % 3;
    const J: usize = (K + 2) % 3;

    /// `(R_K(θ), t)` from `c = cos θ`, `s = sin θ`.
    #[inline(always)]
    fn pose(c: f64, s: f64, t: Vec3) -> Se3 {
        let mut r = Mat3::zeros();
        r[(K, K)] = 1.0;
        r[(Self::I, Self::I)] = c;
        r[(Self::J, Self::J)] = c;
        r[(Self::J, Self::I)] = s;
        r[(Self::I, Self::J)] = -s;
        Se3::new(r, t)
    }

    /// `(cos θ, sin θ)` read off `R_K(θ)`.
    #[inline(always)]
    fn cos_sin(r: &Mat3) -> (f64, f64) {
        (r[(Self::I, Self::I)], r[(Self::J, Self::I)])
    }

    /// `R_K x`.
    #[inline(always)]
    fn rot(c: f64, s: f64, x: &Vec3) -> Vec3 {
        let (xi, xj) = (x[Self::I], x[Self::J]);
        let mut y = *x;
        y[Self::I] = mul_add(c, xi, -s * xj);
        y[Self::J] = mul_add(s, xi, c * xj);
        y
    }

    /// `Ad_X⁻¹ m = (R_Kᵀ (v − t × ω), R_Kᵀ ω)`.
    #[inline(always)]
    fn act_inv_motion(x: &Se3, m: &Motion) -> Motion {
        let (c, s) = Self::cos_sin(&x.rot);
        Motion::new(
            Self::rot(c, -s, &(m.lin - cross(&x.trans, &m.ang))),
            Self::rot(c, -s, &m.ang),
        )
    }

    /// `Ad_X^{-T} f = (R_K f, R_K n + t × R_K f)`.
    #[inline(always)]
    fn act_force(x: &Se3, f: &Force) -> Force {
        let (c, s) = Self::cos_sin(&x.rot);
        let fl = Self::rot(c, s, &f.lin);
        Force::new(fl, Self::rot(c, s, &f.ang) + cross(&x.trans, &fl))
    }

    /// `R_K M R_Kᵀ`: rows `I`, `J` of `M` turn, then its columns `I`, `J`.
    #[inline(always)]
    fn rotate_block(c: f64, s: f64, m: &Mat3) -> Mat3 {
        let (i, j) = (Self::I, Self::J);
        let mut y = *m;
        for col in 0..3 {
            let (a, b) = (m[(i, col)], m[(j, col)]);
            y[(i, col)] = mul_add(c, a, -s * b);
            y[(j, col)] = mul_add(s, a, c * b);
        }
        let mut z = y;
        for row in 0..3 {
            let (a, b) = (y[(row, i)], y[(row, j)]);
            z[(row, i)] = mul_add(c, a, -s * b);
            z[(row, j)] = mul_add(s, a, c * b);
        }
        z
    }

    /// The blocks of an articulated inertia rotated by `R_K` (the rotation of `x`).
    #[inline(always)]
    fn rotate_articulated(x: &Se3, i: &ArticulatedInertia) -> ArticulatedInertia {
        let (cs, sn) = Self::cos_sin(&x.rot);
        ArticulatedInertia {
            a: rotate_symmetric(K, Self::I, Self::J, cs, sn, &i.a),
            b: Self::rotate_block(cs, sn, &i.b),
            c: rotate_symmetric(K, Self::I, Self::J, cs, sn, &i.c),
        }
    }

    /// `m + (0, w e_K)` (a constant index: the twist can stay in registers).
    #[inline(always)]
    fn add_motion(mut m: Motion, w: f64) -> Motion {
        m.ang[K] += w;
        m
    }

    /// `m + V × (0, w e_K)`: `x × e_K` has `(x_J, −x_I)` in the plane and nothing along `e_K`.
    #[inline(always)]
    fn add_velocity_product(mut m: Motion, v: &Motion, w: f64) -> Motion {
        let (i, j) = (Self::I, Self::J);
        m.lin[i] = mul_add(v.lin[j], w, m.lin[i]);
        m.lin[j] = mul_add(-v.lin[i], w, m.lin[j]);
        m.ang[i] = mul_add(v.ang[j], w, m.ang[i]);
        m.ang[j] = mul_add(-v.ang[i], w, m.ang[j]);
        m
    }

    /// `g ∘ (R_K(θ), t)`: columns `I`, `J` of `g.rot` turn by `θ`, column `K` is kept.
    #[inline(always)]
    fn compose(g: &Se3, c: f64, s: f64, t: &Vec3) -> Se3 {
        let mut r = g.rot;
        for row in 0..3 {
            let (gi, gj) = (g.rot[(row, Self::I)], g.rot[(row, Self::J)]);
            r[(row, Self::I)] = mul_add(gi, c, gj * s);
            r[(row, Self::J)] = mul_add(gj, c, -(gi * s));
        }
        Se3::new(r, mul3(&g.rot, t) + g.trans)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Mat6;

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
                let (li, a) = shape.pose_and_compose(&placement(), q, &g).unwrap();
                let b = g.compose(&x);
                assert_eq!((li.rot, li.trans), (x.rot, x.trans));
                assert!((a.rot - b.rot).norm() < 1e-15 && (a.trans - b.trans).norm() < 1e-15);
                let d = shape.act_subspace(&joint, &g).to_vec6()
                    - g.act_motion(&joint.subspace()).to_vec6();
                assert!(d.norm() < 1e-15);
                let qd = -1.7;
                let u = Motion::new(Vec3::new(0.2, 0.1, -0.3), Vec3::new(-0.5, 0.4, 0.6));
                let d =
                    shape.add_motion(&joint, u, qd).to_vec6() - (u + joint.motion(qd)).to_vec6();
                assert!(d.norm() < 1e-15);
                let d = shape.add_velocity_product(&joint, u, &m, qd).to_vec6()
                    - (u + joint.velocity_product(&m, qd)).to_vec6();
                assert!(d.norm() < 1e-15);
                assert!((shape.project(&joint, &f) - joint.project(&f)).abs() < 1e-15);
                let mut i6 = Mat6::from_fn(|r, c| ((r * 7 + c * 3) as f64).sin());
                i6 = i6 * i6.transpose() + Mat6::identity();
                let blocks = ArticulatedInertia {
                    a: i6.fixed_view::<3, 3>(0, 0).into_owned(),
                    b: i6.fixed_view::<3, 3>(0, 3).into_owned(),
                    c: i6.fixed_view::<3, 3>(3, 3).into_owned(),
                };
                let moved = shape.act_articulated(&x, &blocks).to_matrix();
                let d = moved - x.act_inertia_matrix(&i6);
                assert!(d.norm() < 1e-14 * i6.norm(), "{d}");
                assert_eq!(moved, moved.transpose(), "symmetric to the bit");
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
