//! Fourth-order Runge-Kutta-Munthe-Kaas integration on SE(3) × Rᵐ, without allocation.
//!
//! For `ġ = g V(t, g, z)^` and `ż = f(t, g, z)`, the stages live in the Lie algebra: with
//! `g = g₀ exp(ξ)`, `ξ̇ = dexp⁻¹_{−ξ} V ≈ V + ½ [ξ, V] + 1/12 [ξ, [ξ, V]]` (exact to the order
//! of the method). A plant without a moving base returns a zero twist and the scheme reduces to
//! the classical RK4.

use orbhls_core::spatial::exp_se3;
use orbhls_core::{Motion, Se3};

use super::LieField;
use crate::error::Result;

/// The RKMK4 stepper with its stage buffers, allocated once.
#[derive(Clone, Debug)]
pub struct Rkmk4 {
    zs: Vec<f64>,
    kz: Vec<f64>,
    sum: Vec<f64>,
}

const WEIGHTS: [f64; 4] = [1.0, 2.0, 2.0, 1.0];
const NODES: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

impl Rkmk4 {
    /// A stepper for states with `m` vector components.
    pub fn new(m: usize) -> Self {
        Self {
            zs: vec![0.0; m],
            kz: vec![0.0; m],
            sum: vec![0.0; m],
        }
    }

    /// Advances `(g, z)` from `t` by `h`; returns the integral over the step of the field's
    /// [`LieField::integrand`] by the method's quadrature `h/6 (k₁ + 2k₂ + 2k₃ + k₄)`.
    pub fn step<F: LieField>(
        &mut self,
        field: &mut F,
        t: f64,
        g: &mut Se3,
        z: &mut [f64],
        h: f64,
    ) -> Result<f64> {
        let (mut xi, mut gs) = (Motion::zero(), *g);
        let mut integral = 0.0;
        let mut sum_xi = Motion::zero();
        self.zs.copy_from_slice(z);
        self.sum.fill(0.0);
        for stage in 0..4 {
            let v = field.eval(t + NODES[stage] * h, &gs, &self.zs, &mut self.kz)?;
            integral += WEIGHTS[stage] * field.integrand();
            let kxi = dexp_inv(&xi, &v);
            sum_xi += kxi * WEIGHTS[stage];
            for (s, k) in self.sum.iter_mut().zip(&self.kz) {
                *s += WEIGHTS[stage] * k;
            }
            if stage < 3 {
                let c = NODES[stage + 1] * h;
                xi = kxi * c;
                gs = g.compose(&exp_se3(&xi));
                for ((zs, z0), k) in self.zs.iter_mut().zip(z.iter()).zip(&self.kz) {
                    *zs = z0 + c * k;
                }
            }
        }
        *g = g.compose(&exp_se3(&(sum_xi * (h / 6.0)))).normalized();
        for (z0, s) in z.iter_mut().zip(&self.sum) {
            *z0 += h / 6.0 * s;
        }
        Ok(h / 6.0 * integral)
    }
}

/// `dexp⁻¹_{−ξ} V` to third order.
#[inline]
pub(super) fn dexp_inv(xi: &Motion, v: &Motion) -> Motion {
    let b = xi.cross_motion(v);
    *v + b * 0.5 + xi.cross_motion(&b) * (1.0 / 12.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use orbhls_core::spatial::Vec3;

    /// A free rigid body's constant-twist motion and a harmonic oscillator at once; the
    /// integrand is the rate of the oscillator's kinetic energy, `z₁ ż₁`.
    struct Test(f64);
    impl LieField for Test {
        fn eval(&mut self, _t: f64, _g: &Se3, z: &[f64], dz: &mut [f64]) -> Result<Motion> {
            dz[0] = z[1];
            dz[1] = -z[0];
            self.0 = z[1] * dz[1];
            Ok(Motion::new(
                Vec3::new(0.3, -0.1, 0.2),
                Vec3::new(0.5, 0.4, -0.7),
            ))
        }
        fn integrand(&self) -> f64 {
            self.0
        }
    }

    #[test]
    fn fourth_order_on_oscillator_and_exact_on_constant_twist() {
        let mut rk = Rkmk4::new(2);
        let (mut g, mut z) = (Se3::identity(), [1.0, 0.0]);
        let h = 0.01;
        let mut work = 0.0;
        for k in 0..100 {
            work += rk
                .step(&mut Test(0.0), k as f64 * h, &mut g, &mut z, h)
                .unwrap();
        }
        // The quadrature of the stages integrates the kinetic-energy rate to ½ z₁(1)² = ½ sin² 1
        // to the same order (observed ~1e-11).
        assert!((work - 0.5 * 1f64.sin().powi(2)).abs() < 1e-9, "{work}");
        // RK4 global error ~ h⁴: 1e-8 at t = 1 with h = 0.01 (observed ~3e-11).
        assert!((z[0] - 1f64.cos()).abs() < 1e-9, "{}", z[0]);
        assert!((z[1] + 1f64.sin()).abs() < 1e-9, "{}", z[1]);
        let exact = exp_se3(&Motion::new(
            Vec3::new(0.3, -0.1, 0.2),
            Vec3::new(0.5, 0.4, -0.7),
        ));
        assert!((g.to_homogeneous() - exact.to_homogeneous()).norm() < 1e-12);
    }
}
