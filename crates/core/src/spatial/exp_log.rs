//! The exponential maps of SO(3) and SE(3) and their logarithms.

use super::skew::{hat3, vee3};
use super::{Mat3, Motion, Se3, Vec3};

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
///
/// ```
/// use orbhls_core::spatial::{exp_so3, log_so3, Vec3};
/// let w = Vec3::new(0.3, -0.7, 1.1);
/// assert!((log_so3(&exp_so3(&w)) - w).norm() < 1e-12);
/// ```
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

#[cfg(test)]
mod tests {
    use nalgebra::Matrix4;

    use super::*;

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
}
