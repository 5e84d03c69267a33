//! A symmetric 6x6 (articulated-body) inertia stored by its 3x3 blocks.
//!
//! `I = [[A, B], [Bᵀ, C]]` (linear first) with `A` and `C` symmetric: 21 distinct entries
//! instead of 36. The articulated-body algorithm keeps one per body; the operations it needs
//! (the product with a 6-vector, a column, the rank-one update `I − U Uᵀ / D`, the change of
//! frame `Ad^{-T} I Ad⁻¹`) are written on the blocks, and the symmetric blocks are formed
//! once and mirrored, so the matrix stays symmetric to the bit.

use std::ops::AddAssign;

use super::kernels::{hat_mul, mul_add, mul_hat};
use super::{Inertia, Mat3, Mat6, Vec3, Vec6};

/// A symmetric 6x6 inertia `[[A, B], [Bᵀ, C]]` by blocks (`A`, `C` symmetric).
///
/// ```
/// use orbhls_core::spatial::{ArticulatedInertia, Inertia, Mat3, Vec3, Vec6};
/// let body = Inertia::from_com(2.0, Vec3::new(0.1, 0.0, 0.2), Mat3::identity() * 0.05);
/// let ia = ArticulatedInertia::from_inertia(&body);
/// assert_eq!(ia.to_matrix(), body.to_matrix());
/// let x = Vec6::new(1.0, -2.0, 0.5, 0.3, 0.0, 1.0);
/// assert!((ia.mul_vec(&x) - body.to_matrix() * x).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia {
    /// The linear block `A` (symmetric).
    pub a: Mat3,
    /// The coupling block `B`.
    pub b: Mat3,
    /// The angular block `C` (symmetric).
    pub c: Mat3,
}

impl ArticulatedInertia {
    /// The zero inertia.
    pub fn zero() -> Self {
        Self {
            a: Mat3::zeros(),
            b: Mat3::zeros(),
            c: Mat3::zeros(),
        }
    }

    /// A rigid body's inertia `[[m 1, −ĥ], [ĥ, I_o]]` (as [`Inertia::to_matrix`]).
    #[inline]
    pub fn from_inertia(i: &Inertia) -> Self {
        Self {
            a: Mat3::identity() * i.mass,
            b: -super::hat3(&i.h),
            c: i.i_o,
        }
    }

    /// The dense 6x6 matrix.
    pub fn to_matrix(&self) -> Mat6 {
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.b);
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&self.b.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.c);
        m
    }

    /// `I x = (A x_l + B x_a, Bᵀ x_l + C x_a)`.
    #[inline(always)]
    pub fn mul_vec(&self, x: &Vec6) -> Vec6 {
        let (l, w) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
        let top = self.a * l + self.b * w;
        let bottom = self.b.tr_mul(&l) + self.c * w;
        Vec6::new(top.x, top.y, top.z, bottom.x, bottom.y, bottom.z)
    }

    /// Column `3 + k` (an angular one): `(B e_k, C e_k)`.
    #[inline(always)]
    pub fn angular_column(&self, k: usize) -> Vec6 {
        let (b, c) = (self.b.column(k), self.c.column(k));
        Vec6::new(b.x, b.y, b.z, c.x, c.y, c.z)
    }

    /// `I − U Uᵀ / D`, with `U / D` formed once; the symmetric blocks by their lower
    /// triangles, mirrored.
    #[inline(always)]
    pub fn less_rank_one(&self, u: &Vec6, d: f64) -> Self {
        let ud = u / d;
        let (ul, ua) = (Vec3::new(u[0], u[1], u[2]), Vec3::new(u[3], u[4], u[5]));
        let (dl, da) = (
            Vec3::new(ud[0], ud[1], ud[2]),
            Vec3::new(ud[3], ud[4], ud[5]),
        );
        let mut out = *self;
        for c in 0..3 {
            for r in c..3 {
                let a = self.a[(r, c)] - dl[r] * ul[c];
                let cc = self.c[(r, c)] - da[r] * ua[c];
                out.a[(r, c)] = a;
                out.a[(c, r)] = a;
                out.c[(r, c)] = cc;
                out.c[(c, r)] = cc;
            }
            for r in 0..3 {
                out.b[(r, c)] = self.b[(r, c)] - dl[r] * ua[c];
            }
        }
        out
    }

    /// `R I Rᵀ` blockwise for any rotation `R`.
    pub fn rotated(&self, r: &Mat3) -> Self {
        let rt = r.transpose();
        Self {
            a: symmetrized(&(r * self.a * rt)),
            b: r * self.b * rt,
            c: symmetrized(&(r * self.c * rt)),
        }
    }

    /// The inertia, already in the parent's axes, moved to the parent's origin (the child's
    /// origin at `p`): `[[A, B − A p̂], [·, C + p̂ B − Bᵀ p̂ − p̂ A p̂]]`.
    #[inline(always)]
    pub fn shifted(&self, p: &Vec3) -> Self {
        let ap = mul_hat(&self.a, p);
        let pb = hat_mul(p, &self.b);
        let pap = hat_mul(p, &ap);
        let mut c = self.c;
        for col in 0..3 {
            for r in col..3 {
                let x = self.c[(r, col)] + (pb[(r, col)] + pb[(col, r)]) - pap[(r, col)];
                c[(r, col)] = x;
                c[(col, r)] = x;
            }
        }
        Self {
            a: self.a,
            b: self.b - ap,
            c,
        }
    }
}

impl AddAssign for ArticulatedInertia {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

/// `R_K(θ) M R_K(θ)ᵀ` for a symmetric `M` and the rotation about `e_k` that mixes the
/// coordinates `i`, `j` (`R e_i = c e_i + s e_j`, `R e_j = −s e_i + c e_j`): six entries,
/// mirrored.
#[inline(always)]
pub(crate) fn rotate_symmetric(k: usize, i: usize, j: usize, c: f64, s: f64, m: &Mat3) -> Mat3 {
    let (mii, mjj, mij) = (m[(i, i)], m[(j, j)], m[(i, j)]);
    let (mik, mjk) = (m[(i, k)], m[(j, k)]);
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let mut z = Mat3::zeros();
    z[(k, k)] = m[(k, k)];
    let zik = mul_add(c, mik, -s * mjk);
    let zjk = mul_add(s, mik, c * mjk);
    let zii = mul_add(cc, mii, mul_add(-2.0 * cs, mij, ss * mjj));
    let zjj = mul_add(ss, mii, mul_add(2.0 * cs, mij, cc * mjj));
    let zij = mul_add(cs, mii - mjj, (cc - ss) * mij);
    z[(i, k)] = zik;
    z[(k, i)] = zik;
    z[(j, k)] = zjk;
    z[(k, j)] = zjk;
    z[(i, i)] = zii;
    z[(j, j)] = zjj;
    z[(i, j)] = zij;
    z[(j, i)] = zij;
    z
}

/// `(M + Mᵀ) / 2`.
fn symmetrized(m: &Mat3) -> Mat3 {
    (m + m.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::exp_so3;

    fn sample() -> (ArticulatedInertia, Mat6) {
        let mut m = Mat6::from_fn(|r, c| ((r * 7 + c * 3) as f64).sin());
        m = m * m.transpose() + Mat6::identity();
        let ia = ArticulatedInertia {
            a: m.fixed_view::<3, 3>(0, 0).into_owned(),
            b: m.fixed_view::<3, 3>(0, 3).into_owned(),
            c: m.fixed_view::<3, 3>(3, 3).into_owned(),
        };
        assert_eq!(ia.to_matrix(), m);
        (ia, m)
    }

    #[test]
    fn block_operations_equal_the_dense_ones() {
        let (ia, m) = sample();
        let x = Vec6::new(0.3, -1.0, 2.0, 0.7, -0.2, 0.4);
        assert!((ia.mul_vec(&x) - m * x).norm() < 1e-14);
        for k in 0..3 {
            assert_eq!(ia.angular_column(k), m.column(3 + k).into_owned());
        }
        let u = m.column(4).into_owned();
        let d = m[(4, 4)];
        let want = m - u * u.transpose() / d;
        let got = ia.less_rank_one(&u, d).to_matrix();
        assert!((got - want).norm() < 1e-14 * m.norm());
        assert_eq!(got, got.transpose(), "symmetric to the bit");
        let r = exp_so3(&Vec3::new(0.3, -0.5, 0.9));
        let p = Vec3::new(0.1, -0.2, 0.3);
        // Ad_X^{-T} I Ad_X⁻¹ for X = (R, p).
        let x = crate::spatial::Se3::new(r, p);
        let want = x.act_inertia_matrix(&m);
        let got = ia.rotated(&r).shifted(&p).to_matrix();
        assert!((got - want).norm() < 1e-14 * m.norm(), "{}", got - want);
        assert_eq!(got, got.transpose(), "symmetric to the bit");
    }

    #[test]
    fn the_symmetric_axis_rotation_equals_the_dense_one() {
        let (ia, _) = sample();
        let (c, s) = (0.83f64.cos(), 0.83f64.sin());
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let mut axis = Vec3::zeros();
            axis[k] = 0.83;
            let r = exp_so3(&axis);
            let z = rotate_symmetric(k, i, j, c, s, &ia.c);
            assert!((z - r * ia.c * r.transpose()).norm() < 1e-15 * ia.c.norm());
            assert_eq!(z, z.transpose());
        }
    }
}
