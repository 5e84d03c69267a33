//! Fused scalar kernels of the hot loops: products written out entry by entry, with one
//! fused multiply-add per term where the target has it.

use super::{Mat3, Mat6, Vec3};

/// `a b + c`: one fused instruction where the target has FMA (a build with
/// `-C target-cpu=native` on a recent x86-64 or any aarch64), the plain expression otherwise
/// (without the instruction, `f64::mul_add` would be a slow library call).
#[inline(always)]
pub(crate) fn mul_add(a: f64, b: f64, c: f64) -> f64 {
    if cfg!(target_feature = "fma") {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// `a b + c d`.
#[inline(always)]
pub(super) fn dot2(a: f64, b: f64, c: f64, d: f64) -> f64 {
    mul_add(a, b, c * d)
}

/// `a × b`.
#[inline(always)]
pub(crate) fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    Vec3::new(
        dot2(a.y, b.z, -a.z, b.y),
        dot2(a.z, b.x, -a.x, b.z),
        dot2(a.x, b.y, -a.y, b.x),
    )
}

/// `R x`, written out with fused products.
#[inline(always)]
pub(crate) fn mul3(r: &Mat3, x: &Vec3) -> Vec3 {
    Vec3::new(
        mul_add(r.m11, x.x, dot2(r.m12, x.y, r.m13, x.z)),
        mul_add(r.m21, x.x, dot2(r.m22, x.y, r.m23, x.z)),
        mul_add(r.m31, x.x, dot2(r.m32, x.y, r.m33, x.z)),
    )
}

/// `Rᵀ x`, written out with fused products.
#[inline(always)]
pub(crate) fn tr_mul3(r: &Mat3, x: &Vec3) -> Vec3 {
    Vec3::new(
        mul_add(r.m11, x.x, dot2(r.m21, x.y, r.m31, x.z)),
        mul_add(r.m12, x.x, dot2(r.m22, x.y, r.m32, x.z)),
        mul_add(r.m13, x.x, dot2(r.m23, x.y, r.m33, x.z)),
    )
}

/// `M p̂`, column by column: `p̂ e_0 = (0, p_z, −p_y)` and its cyclic shifts.
#[inline]
pub(super) fn mul_hat(m: &Mat3, p: &Vec3) -> Mat3 {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    Mat3::from_columns(&[
        c1 * p.z - c2 * p.y,
        c2 * p.x - c0 * p.z,
        c0 * p.y - c1 * p.x,
    ])
}

/// `p̂ M`: `p ×` every column of `M`.
#[inline]
pub(super) fn hat_mul(p: &Vec3, m: &Mat3) -> Mat3 {
    Mat3::from_columns(&[
        cross(p, &m.column(0).into_owned()),
        cross(p, &m.column(1).into_owned()),
        cross(p, &m.column(2).into_owned()),
    ])
}

/// The 6x6 inertia `[[A, B], [Bᵀ, C]]`, already rotated into the parent's axes, moved to the
/// parent's origin (the child's origin at `p`): `[[A, B − A p̂], [·, C + p̂ B − Bᵀ p̂ − p̂ A p̂]]`.
#[inline]
pub(crate) fn shift_inertia_blocks(p: &Vec3, a: &Mat3, b: &Mat3, c: &Mat3) -> Mat6 {
    let ap = mul_hat(a, p);
    let b2 = b - ap;
    let pb = hat_mul(p, b);
    let c2 = c + pb + pb.transpose() - hat_mul(p, &ap);
    let mut out = Mat6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(a);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b2);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&b2.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&c2);
    out
}
