//! Spatial algebra on SE(3): poses, twists, wrenches and spatial inertias.
//!
//! Conventions (NOTES.md): a twist is `V = [v; ω]` (linear first), a wrench `F = [f; n]`
//! (force first). For a pose `g = (R, p)` mapping child coordinates to parent coordinates,
//! `Ad_g = [[R, p̂R], [0, R]]` and `ad_V = [[ω̂, v̂], [0, ω̂]]` (paper, eq. 17 with the
//! linear-first ordering). Wrenches map from child to parent with `Ad_g^{-T}`.
//!
//! Everything here is fixed-size and allocation-free.

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

/// 3-vector of `f64`.
pub type Vec3 = Vector3<f64>;
/// 3x3 matrix of `f64`.
pub type Mat3 = Matrix3<f64>;
/// 6-vector of `f64` (a twist or a wrench in array form).
pub type Vec6 = Vector6<f64>;
/// 6x6 matrix of `f64`.
pub type Mat6 = Matrix6<f64>;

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
fn dot2(a: f64, b: f64, c: f64, d: f64) -> f64 {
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

/// Skew-symmetric matrix `â` with `â b = a × b`.
#[inline]
pub fn hat3(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// `M p̂`, column by column: `p̂ e_0 = (0, p_z, −p_y)` and its cyclic shifts.
#[inline]
fn mul_hat(m: &Mat3, p: &Vec3) -> Mat3 {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    Mat3::from_columns(&[
        c1 * p.z - c2 * p.y,
        c2 * p.x - c0 * p.z,
        c0 * p.y - c1 * p.x,
    ])
}

/// `p̂ M`: `p ×` every column of `M`.
#[inline]
fn hat_mul(p: &Vec3, m: &Mat3) -> Mat3 {
    Mat3::from_columns(&[
        cross(p, &m.column(0).into_owned()),
        cross(p, &m.column(1).into_owned()),
        cross(p, &m.column(2).into_owned()),
    ])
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

/// A twist (spatial velocity or acceleration) `[v; ω]`, linear part first.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// Linear part `v`.
    pub lin: Vec3,
    /// Angular part `ω`.
    pub ang: Vec3,
}

/// A wrench (or a spatial momentum) `[f; n]`, force first.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    /// Force (or linear momentum).
    pub lin: Vec3,
    /// Moment about the frame origin (or angular momentum).
    pub ang: Vec3,
}

impl Motion {
    /// The zero twist.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }
    /// A twist from its linear and angular parts.
    #[inline]
    pub fn new(lin: Vec3, ang: Vec3) -> Self {
        Self { lin, ang }
    }
    /// A twist from a 6-vector `[v; ω]`.
    #[inline]
    pub fn from_vec6(x: &Vec6) -> Self {
        Self::new(x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into())
    }
    /// A twist from a slice of length 6 `[v; ω]` (caller checks the length).
    #[inline]
    pub fn from_slice(x: &[f64]) -> Self {
        Self::new(Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]))
    }
    /// The 6-vector `[v; ω]`.
    #[inline]
    pub fn to_vec6(&self) -> Vec6 {
        Vec6::new(
            self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z,
        )
    }
    /// Writes `[v; ω]` into a slice of length 6.
    #[inline]
    pub fn write_to(&self, out: &mut [f64]) {
        out[..3].copy_from_slice(self.lin.as_slice());
        out[3..6].copy_from_slice(self.ang.as_slice());
    }
    /// `ad_self m = [ω × v_m + v × ω_m; ω × ω_m]`, the Lie bracket `[self, m]`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            cross(&self.ang, &m.lin) + cross(&self.lin, &m.ang),
            cross(&self.ang, &m.ang),
        )
    }
    /// `ad*_self f = −ad_selfᵀ f = [ω × f; ω × n + v × f]`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(
            cross(&self.ang, &f.lin),
            cross(&self.ang, &f.ang) + cross(&self.lin, &f.lin),
        )
    }
    /// `ad_selfᵀ f`, the coadjoint term of the Euler-Poincaré equation (5).
    #[inline]
    pub fn ad_transpose(&self, f: &Force) -> Force {
        -self.cross_force(f)
    }
    /// Dual pairing `⟨F, V⟩ = fᵀv + nᵀω` (power).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.lin.dot(&f.lin) + self.ang.dot(&f.ang)
    }
    /// `ad_V` as a 6x6 matrix `[[ω̂, v̂], [0, ω̂]]`.
    pub fn ad_matrix(&self) -> Mat6 {
        let w = hat3(&self.ang);
        let v = hat3(&self.lin);
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m
    }
    /// `V^` as a 4x4 element of se(3).
    pub fn hat(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat3(&self.ang));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.lin);
        m
    }
    /// Inverse of [`Motion::hat`]: `(V^)^∨ = V`.
    pub fn vee(m: &Matrix4<f64>) -> Motion {
        let w: Mat3 = m.fixed_view::<3, 3>(0, 0).into();
        Motion::new(m.fixed_view::<3, 1>(0, 3).into(), vee3(&w))
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.lin
            .iter()
            .chain(self.ang.iter())
            .all(|x| x.is_finite())
    }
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

macro_rules! impl_linear_ops {
    ($t:ident) => {
        impl std::ops::Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                $t::new(self.lin + o.lin, self.ang + o.ang)
            }
        }
        impl std::ops::AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.lin += o.lin;
                self.ang += o.ang;
            }
        }
        impl std::ops::Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                $t::new(self.lin - o.lin, self.ang - o.ang)
            }
        }
        impl std::ops::SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: $t) {
                self.lin -= o.lin;
                self.ang -= o.ang;
            }
        }
        impl std::ops::Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                $t::new(-self.lin, -self.ang)
            }
        }
        impl std::ops::Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                $t::new(self.lin * s, self.ang * s)
            }
        }
    };
}
impl_linear_ops!(Motion);
impl_linear_ops!(Force);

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
    /// Maps a point from child to parent coordinates.
    #[inline]
    pub fn act_point(&self, x: &Vec3) -> Vec3 {
        mul3(&self.rot, x) + self.trans
    }
    /// `Ad_g V`: a twist in child coordinates expressed in parent coordinates.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = mul3(&self.rot, &m.ang);
        Motion::new(mul3(&self.rot, &m.lin) + cross(&self.trans, &w), w)
    }
    /// `Ad_g⁻¹ V`: a twist in parent coordinates expressed in child coordinates.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion::new(
            tr_mul3(&self.rot, &(m.lin - cross(&self.trans, &m.ang))),
            tr_mul3(&self.rot, &m.ang),
        )
    }
    /// `Ad_g^{-T} F`: a wrench in child coordinates expressed in parent coordinates.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let fl = mul3(&self.rot, &f.lin);
        Force::new(fl, mul3(&self.rot, &f.ang) + cross(&self.trans, &fl))
    }
    /// `Ad_gᵀ F`: a wrench in parent coordinates expressed in child coordinates.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force::new(
            tr_mul3(&self.rot, &f.lin),
            tr_mul3(&self.rot, &(f.ang - cross(&self.trans, &f.lin))),
        )
    }
    /// `Ad_g` as a 6x6 matrix `[[R, p̂R], [0, R]]`.
    pub fn ad_matrix(&self) -> Mat6 {
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(hat3(&self.trans) * self.rot));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        m
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.rot
            .iter()
            .chain(self.trans.iter())
            .all(|x| x.is_finite())
    }
    /// `Ad_g^{-T} I Ad_g⁻¹`: a 6x6 (articulated) inertia in child coordinates expressed in
    /// parent coordinates, by 3x3 blocks: rotate `[[A, B], [Bᵀ, C]]` by `R`, then shift by `p`
    /// (`B' − A' p̂` and `C' + p̂ B' − B'ᵀ p̂ − p̂ A' p̂`).
    pub fn act_inertia_matrix(&self, i: &Mat6) -> Mat6 {
        let r = &self.rot;
        let rt = r.transpose();
        let a = r * i.fixed_view::<3, 3>(0, 0) * rt;
        let b = r * i.fixed_view::<3, 3>(0, 3) * rt;
        let c = r * i.fixed_view::<3, 3>(3, 3) * rt;
        shift_inertia_blocks(&self.trans, &a, &b, &c)
    }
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

impl Se3 {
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

/// Coefficients `(sin θ/θ, (1 − cos θ)/θ², (θ − sin θ)/θ³)` with series near zero.
fn so3_coefficients(theta2: f64) -> (f64, f64, f64) {
    if theta2 < 1e-8 {
        let t4 = theta2 * theta2;
        (
            1.0 - theta2 / 6.0 + t4 / 120.0,
            0.5 - theta2 / 24.0 + t4 / 720.0,
            1.0 / 6.0 - theta2 / 120.0 + t4 / 5040.0,
        )
    } else {
        let theta = theta2.sqrt();
        let (s, c) = theta.sin_cos();
        (
            s / theta,
            (1.0 - c) / theta2,
            (theta - s) / (theta2 * theta),
        )
    }
}

/// Exponential map of so(3): the rotation `exp(ω̂)` (Rodrigues, with a series near zero).
pub fn exp_so3(w: &Vec3) -> Mat3 {
    let (a, b, _) = so3_coefficients(w.norm_squared());
    let k = hat3(w);
    Mat3::identity() + k * a + k * k * b
}

/// Logarithm of SO(3): the rotation vector `ω` with `exp(ω̂) = R`, `|ω| ≤ π`.
/// Stable near the identity (series) and near `π` (axis from the symmetric part).
pub fn log_so3(r: &Mat3) -> Vec3 {
    let cos_t = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let skew = vee3(r); // = sin θ · axis
    if cos_t > 0.999_999 {
        // θ small: ω = (θ / sin θ) · skew, θ/sinθ ≈ 1 + θ²/6 + 7θ⁴/360.
        let s2 = skew.norm_squared();
        return skew * (1.0 + s2 / 6.0 + 7.0 * s2 * s2 / 360.0);
    }
    let theta = cos_t.acos();
    if cos_t > -0.99 {
        return skew * (theta / theta.sin());
    }
    // Near π: B = (R + Rᵀ)/2 = cos θ I + (1 − cos θ) a aᵀ.
    let b = (r + r.transpose()) * 0.5;
    let d = Vec3::new(b[(0, 0)], b[(1, 1)], b[(2, 2)]);
    let k = d.imax();
    let mut axis: Vec3 = b.column(k) - Mat3::identity().column(k) * cos_t;
    axis /= axis.norm();
    if axis.dot(&skew) < 0.0 {
        axis = -axis;
    }
    axis * theta
}

/// Exponential map of se(3): the pose `exp(V^)` for a twist `V = [v; ω]` (unit time).
pub fn exp_se3(m: &Motion) -> Se3 {
    let (a, b, c) = so3_coefficients(m.ang.norm_squared());
    let k = hat3(&m.ang);
    let k2 = k * k;
    let rot = Mat3::identity() + k * a + k2 * b;
    let vl = Mat3::identity() + k * b + k2 * c;
    Se3::new(rot, vl * m.lin)
}

/// Logarithm of SE(3): the twist `V` with `exp(V^) = g`.
pub fn log_se3(g: &Se3) -> Motion {
    let w = log_so3(&g.rot);
    let t2 = w.norm_squared();
    let k = hat3(&w);
    // V⁻¹ = I − ½ ω̂ + e ω̂², e = (1 − θ sinθ / (2(1 − cosθ))) / θ².
    let e = if t2 < 1e-6 {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let t = t2.sqrt();
        (1.0 - t * t.sin() / (2.0 * (1.0 - t.cos()))) / t2
    };
    let vinv = Mat3::identity() - k * 0.5 + k * k * e;
    Motion::new(vinv * g.trans, w)
}

/// A spatial inertia in a body frame, stored as mass `m`, first moment `h = m c` and
/// rotational inertia `I_o` about the frame origin: the 6x6 matrix `[[m 1, −ĥ], [ĥ, I_o]]`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Inertia {
    /// Mass `m` (kg).
    pub mass: f64,
    /// First moment of mass `h = m c` (kg m).
    pub h: Vec3,
    /// Rotational inertia about the frame origin (kg m²), symmetric.
    pub i_o: Mat3,
}

/// `S(d) = (dᵀd) 1 − d dᵀ = −d̂ d̂`, the parallel-axis tensor of a unit mass at `d`.
#[inline]
fn parallel_axis(d: &Vec3) -> Mat3 {
    Mat3::identity() * d.norm_squared() - d * d.transpose()
}

impl Inertia {
    /// The zero inertia (a massless body).
    pub fn zero() -> Self {
        Self::default()
    }
    /// From mass, centre of mass `c` and the rotational inertia `I_c` about the centre of
    /// mass (axes parallel to the frame).
    pub fn from_com(mass: f64, com: Vec3, i_c: Mat3) -> Self {
        let i_o = i_c + parallel_axis(&com) * mass;
        Self {
            mass,
            h: com * mass,
            i_o: (i_o + i_o.transpose()) * 0.5,
        }
    }
    /// Centre of mass (the origin for a massless inertia).
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vec3::zeros()
        }
    }
    /// Rotational inertia about the centre of mass.
    pub fn inertia_at_com(&self) -> Mat3 {
        if self.mass > 0.0 {
            self.i_o - parallel_axis(&self.com()) * self.mass
        } else {
            self.i_o
        }
    }
    /// `I V`: the momentum of a body moving with twist `V`.
    #[inline]
    pub fn apply(&self, m: &Motion) -> Force {
        Force::new(
            m.lin * self.mass + cross(&m.ang, &self.h),
            cross(&self.h, &m.lin) + mul3(&self.i_o, &m.ang),
        )
    }
    /// The inertia expressed in the parent frame of `g` (`Ad_g^{-T} I Ad_g⁻¹`).
    #[inline]
    pub fn transformed(&self, g: &Se3) -> Inertia {
        // Rotated: I_o' = R I_o Rᵀ, h' = R h (upper triangle computed and mirrored, so that
        // I_o' is exactly symmetric and M = Mᵀ holds exactly, not only to rounding).
        // Column b of I_o Rᵀ is I_o r_b, with r_b the row b of R; then (R I_o Rᵀ)_ab = r_a · I_o r_b.
        let r = &g.rot;
        let rows = [
            Vec3::new(r.m11, r.m12, r.m13),
            Vec3::new(r.m21, r.m22, r.m23),
            Vec3::new(r.m31, r.m32, r.m33),
        ];
        let ir = rows.map(|rb| mul3(&self.i_o, &rb));
        let dot = |a: &Vec3, b: &Vec3| mul_add(a.x, b.x, dot2(a.y, b.y, a.z, b.z));
        let mut rir = Mat3::zeros();
        for a in 0..3 {
            for b in a..3 {
                let x = dot(&rows[a], &ir[b]);
                rir[(a, b)] = x;
                rir[(b, a)] = x;
            }
        }
        let rotated = Inertia {
            mass: self.mass,
            h: mul3(r, &self.h),
            i_o: rir,
        };
        rotated.translated(&g.trans)
    }
    /// The inertia in a frame whose origin is at `−p` from this one, axes parallel (the
    /// parent frame of a pure translation `p`): `h' = h + m p`,
    /// `I_o' = I_o + m S(p) − (ĥ p̂ + p̂ ĥ)` with `ĥ p̂ + p̂ ĥ = p hᵀ + h pᵀ − 2 (h·p) 1`.
    #[inline]
    pub(crate) fn translated(&self, p: &Vec3) -> Inertia {
        // Entry by entry: I_ab − p_a (m p_b + h_b) − h_a p_b, plus 2 h·p + m |p|² on the
        // diagonal.
        let (m, h, i) = (self.mass, &self.h, &self.i_o);
        let g = p * m + h;
        let d = 2.0 * h.dot(p) + m * p.norm_squared();
        let off = |a: usize, b: usize| i[(a, b)] - p[a] * g[b] - h[a] * p[b];
        let (i01, i02, i12) = (off(0, 1), off(0, 2), off(1, 2));
        let i_o = Mat3::new(
            off(0, 0) + d,
            i01,
            i02,
            i01,
            off(1, 1) + d,
            i12,
            i02,
            i12,
            off(2, 2) + d,
        );
        Inertia { mass: m, h: g, i_o }
    }
    /// The inertia in a child frame `g` given in this (parent) frame: `Ad_gᵀ I Ad_g`.
    #[inline]
    pub fn transformed_inv(&self, g: &Se3) -> Inertia {
        self.transformed(&g.inverse())
    }
    /// The 6x6 matrix `[[m 1, −ĥ], [ĥ, I_o]]`.
    pub fn to_matrix(&self) -> Mat6 {
        let mut m = Mat6::zeros();
        let hh = hat3(&self.h);
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Mat3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hh));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hh);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.i_o);
        m
    }
    /// The 6x6 product `I ad_V` by 3x3 blocks, with `V = [v; ω]`:
    /// `[[m ω̂, m v̂ − ĥ ω̂], [ĥ ω̂, ĥ v̂ + I_o ω̂]]`, using `â b̂ = b aᵀ − (a·b) 1` and
    /// `I_o ω̂ = −(ω̂ I_o)ᵀ` (`I_o` symmetric).
    pub fn mul_ad(&self, m: &Motion) -> Mat6 {
        let (v, w, h) = (&m.lin, &m.ang, &self.h);
        let hat_hat = |a: &Vec3, b: &Vec3| b * a.transpose() - Mat3::identity() * a.dot(b);
        let wi = Mat3::from_columns(&[
            cross(w, &self.i_o.column(0).into_owned()),
            cross(w, &self.i_o.column(1).into_owned()),
            cross(w, &self.i_o.column(2).into_owned()),
        ]);
        let hw = hat_hat(h, w);
        let mut out = Mat6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(hat3(w) * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(hat3(v) * self.mass - hw));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hw);
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(hat_hat(h, v) - wi.transpose()));
        out
    }
    /// Kinetic energy `½ Vᵀ I V`.
    #[inline]
    pub fn kinetic_energy(&self, m: &Motion) -> f64 {
        0.5 * m.dot(&self.apply(m))
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i_o: self.i_o + o.i_o,
        }
    }
}

impl std::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mul_ad_equals_the_matrix_product() {
        let i = Inertia::from_com(
            2.5,
            Vec3::new(0.1, -0.3, 0.2),
            Mat3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25),
        );
        let m = Motion::new(Vec3::new(0.7, -1.1, 0.4), Vec3::new(-0.2, 0.5, 1.3));
        let d = i.mul_ad(&m) - i.to_matrix() * m.ad_matrix();
        assert!(d.norm() < 1e-14, "{d}");
    }

    fn pose() -> Se3 {
        Se3::new(
            exp_so3(&Vec3::new(0.3, -0.7, 1.1)),
            Vec3::new(0.2, -0.4, 0.9),
        )
    }

    #[test]
    fn adjoint_matches_matrix_form() {
        let g = pose();
        let v = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.1, 0.7));
        let a = g.ad_matrix() * v.to_vec6();
        assert!((g.act_motion(&v).to_vec6() - a).norm() < 1e-14);
        let back = g.act_inv_motion(&g.act_motion(&v));
        assert!((back.to_vec6() - v.to_vec6()).norm() < 1e-14);
        let f = Force::new(Vec3::new(0.3, -1.0, 2.0), Vec3::new(0.4, 0.5, -0.6));
        let ft = g.ad_matrix().try_inverse().unwrap().transpose() * f.to_vec6();
        assert!((g.act_force(&f).to_vec6() - ft).norm() < 1e-13);
        // Power is invariant: ⟨Ad^{-T} F, Ad V⟩ = ⟨F, V⟩.
        assert!((g.act_motion(&v).dot(&g.act_force(&f)) - v.dot(&f)).abs() < 1e-13);
    }

    #[test]
    fn ad_matches_matrix_and_bracket() {
        let v = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.1, 0.7));
        let u = Motion::new(Vec3::new(-0.2, 0.4, 0.1), Vec3::new(0.9, -0.3, 0.2));
        let m = v.ad_matrix() * u.to_vec6();
        assert!((v.cross_motion(&u).to_vec6() - m).norm() < 1e-14);
        let br = v.hat() * u.hat() - u.hat() * v.hat();
        assert!((Motion::vee(&br).to_vec6() - m).norm() < 1e-14);
        let f = Force::new(Vec3::new(0.3, -1.0, 2.0), Vec3::new(0.4, 0.5, -0.6));
        let adt = v.ad_matrix().transpose() * f.to_vec6();
        assert!((v.ad_transpose(&f).to_vec6() - adt).norm() < 1e-14);
    }

    #[test]
    fn exp_log_roundtrip_including_small_and_near_pi() {
        for w in [
            Vec3::new(1e-9, -2e-9, 3e-10),
            Vec3::new(1e-4, 2e-4, -1e-4),
            Vec3::new(0.3, -0.7, 1.1),
            Vec3::new(0.0, 0.0, std::f64::consts::PI - 1e-7),
            Vec3::new(1.0, 1.0, 1.0).normalize() * (std::f64::consts::PI - 1e-3),
        ] {
            let r = exp_so3(&w);
            assert!((r.transpose() * r - Mat3::identity()).norm() < 1e-14);
            let w2 = log_so3(&r);
            assert!((w2 - w).norm() < 1e-9 * (1.0 + w.norm()), "{w} vs {w2}");
            let m = Motion::new(Vec3::new(0.5, -1.0, 0.25), w);
            let g = exp_se3(&m);
            let m2 = log_se3(&g);
            assert!(
                (m2.to_vec6() - m.to_vec6()).norm() < 1e-8,
                "{m:?} vs {m2:?}"
            );
        }
    }

    #[test]
    fn exp_se3_matches_matrix_exponential_series() {
        let m = Motion::new(Vec3::new(0.5, -1.0, 0.25), Vec3::new(0.3, -0.7, 1.1));
        let x = m.hat();
        let mut term = Matrix4::identity();
        let mut sum = Matrix4::identity();
        for k in 1..40 {
            term = term * x / k as f64;
            sum += term;
        }
        assert!((exp_se3(&m).to_homogeneous() - sum).norm() < 1e-13);
    }

    #[test]
    fn act_inertia_matrix_matches_matrix_form() {
        let g = pose();
        let mut i = Mat6::zeros();
        for r in 0..6 {
            for c in 0..6 {
                i[(r, c)] = 1.0 / (1.0 + r as f64 + c as f64) + if r == c { 2.0 } else { 0.0 };
            }
        }
        let ad_inv = g.inverse().ad_matrix();
        let want = ad_inv.transpose() * i * ad_inv;
        assert!((g.act_inertia_matrix(&i) - want).norm() < 1e-13);
    }

    #[test]
    fn inertia_transform_matches_matrix_form() {
        let i = Inertia::from_com(
            2.5,
            Vec3::new(0.1, -0.2, 0.3),
            Mat3::new(0.2, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.25),
        );
        let g = pose();
        let ad_inv = g.inverse().ad_matrix();
        let m = ad_inv.transpose() * i.to_matrix() * ad_inv;
        assert!((i.transformed(&g).to_matrix() - m).norm() < 1e-13);
        let v = Motion::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-0.5, 0.1, 0.7));
        assert!((i.apply(&v).to_vec6() - i.to_matrix() * v.to_vec6()).norm() < 1e-14);
        assert!(
            (i.inertia_at_com() - Mat3::new(0.2, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.25))
                .norm()
                < 1e-14
        );
    }
}
