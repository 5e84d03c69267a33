//! Conversions between the orbhls conventions (those of the shared states and of the reference
//! file) and dynibo's, for a floating base at the identity pose.
//!
//! orbhls (and Pinocchio): the base twist is the body twist of `{B}`, linear first, its
//! acceleration the spatial (body) one, base wrenches force first, frame Jacobians in the
//! frame's own axes with linear rows first. dynibo: base velocity and acceleration are the
//! classical (angular first) motion of the root origin in world axes, base wrenches torque
//! first in world axes, Jacobians world-aligned at the link origin with angular rows first.
//! With the base at the identity, world and `{B}` axes coincide, so the velocities differ only
//! in the order of their halves; the accelerations differ also by `ω × v` (the classical
//! acceleration of the origin is the spatial one plus `ω × v`).

use dynibo::{BaseState, Frame, Twist};
use nalgebra::{Matrix3, Vector3};

/// The first three entries of `x` as a vector.
pub fn vec3(x: &[f64]) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

/// Swaps the two base halves of a generalized vector (`[lin; ang; q]` ↔ `[ang; lin; q]`,
/// `[f; n; τ]` ↔ `[n; f; τ]`): the map is its own inverse.
pub fn swap_base(x: &[f64], out: &mut [f64]) {
    out[..3].copy_from_slice(&x[3..6]);
    out[3..6].copy_from_slice(&x[..3]);
    out[6..].copy_from_slice(&x[6..]);
}

/// Index in dynibo's generalized ordering of entry `i` in orbhls's, for a floating base.
pub fn dynibo_index(i: usize, floating: bool) -> usize {
    match (floating, i) {
        (true, 0..=2) => i + 3,
        (true, 3..=5) => i - 3,
        _ => i,
    }
}

/// dynibo's base state for an orbhls base twist `v[0..6]` and base acceleration `a[0..6]`
/// (body, linear first), base at the identity.
pub fn base_state(v: &[f64], a: &[f64]) -> BaseState {
    let (lin, ang) = (vec3(&v[..3]), vec3(&v[3..6]));
    let classical = vec3(&a[..3]) + ang.cross(&lin);
    BaseState::new(
        Frame::identity(),
        Twist::new(ang, lin),
        Twist::new(vec3(&a[3..6]), classical),
    )
    .expect("finite base state")
}

/// orbhls's ABA output from dynibo's forward dynamics `out` (base acceleration classical,
/// angular first) at the base twist `v[0..6]`.
pub fn aba_to_orbhls(out: &[f64], v: &[f64], floating: bool) -> Vec<f64> {
    if !floating {
        return out.to_vec();
    }
    let (lin, ang) = (vec3(&v[..3]), vec3(&v[3..6]));
    let spatial = vec3(&out[3..6]) - ang.cross(&lin);
    let mut r = Vec::with_capacity(out.len());
    r.extend_from_slice(spatial.as_slice());
    r.extend_from_slice(&out[..3]);
    r.extend_from_slice(&out[6..]);
    r
}

/// orbhls's mass matrix (column-major, `nv x nv`) from dynibo's.
pub fn mass_matrix_to_orbhls(m: &[f64], nv: usize, floating: bool) -> Vec<f64> {
    let mut r = vec![0.0; nv * nv];
    for c in 0..nv {
        for row in 0..nv {
            r[row + c * nv] = m[dynibo_index(row, floating) + dynibo_index(c, floating) * nv];
        }
    }
    r
}

/// orbhls's body frame Jacobian (6 x nv, column-major, linear rows first) from dynibo's
/// world-aligned one `j` and the frame's rotation `rot` in the world.
pub fn jacobian_to_orbhls(j: &[f64], rot: &Matrix3<f64>, nv: usize, floating: bool) -> Vec<f64> {
    let mut r = vec![0.0; 6 * nv];
    for c in 0..nv {
        let col = &j[6 * dynibo_index(c, floating)..];
        let ang = rot.transpose() * vec3(&col[..3]);
        let lin = rot.transpose() * vec3(&col[3..6]);
        r[6 * c..6 * c + 3].copy_from_slice(lin.as_slice());
        r[6 * c + 3..6 * c + 6].copy_from_slice(ang.as_slice());
    }
    r
}

/// orbhls's velocity bias `c(q, v)` (zero *spatial* base acceleration, force first) from
/// dynibo's velocity-product forces `vpf` (zero *classical* base acceleration, torque first),
/// with dynibo's mass matrix `m` at the same state: zero classical acceleration is the spatial
/// linear acceleration `−ω × v`, so `c = vpf + M[:, linear base] (ω × v)`.
pub fn bias_to_orbhls(vpf: &[f64], m: &[f64], v: &[f64], nv: usize) -> Vec<f64> {
    let (lin, ang) = (vec3(&v[..3]), vec3(&v[3..6]));
    let d = ang.cross(&lin);
    let mut c = vpf.to_vec();
    for (row, c) in c.iter_mut().enumerate() {
        *c += (0..3).map(|k| m[row + (3 + k) * nv] * d[k]).sum::<f64>();
    }
    let mut r = vec![0.0; nv];
    swap_base(&c, &mut r);
    r
}
