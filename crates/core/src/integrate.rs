//! Lie-group integration of the simulated spacecraft state on SE(3).

use crate::spatial::{exp_se3, Force, Motion, Se3};

/// The simulated spacecraft state of the momentum-consistent modalities: pose `g_b` and
/// momentum map `𝒥` (inertial frame, force first).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpacecraftState {
    /// Pose of `{B}` in the inertial frame.
    pub g_b: Se3,
    /// Momentum map `𝒥 = Ad_{g_b}^{-T} p`.
    pub momentum_map: Force,
}

/// One step of the momentum-consistent integrator over `dt` with the base twist `v_b` and the
/// wrench `w_b = F̂_b + J_bᵀ F_e` (in `{B}`) held constant over the step:
/// `𝒥 ← 𝒥 + dt · Ad_{g_mid}^{-T} w_b` (inertial form of eq. 5) and `g_b ← g_b exp(dt V_b)`
/// (eq. 8), with `g_mid = g_b exp(dt V_b / 2)`. With no wrench `𝒥` is left exactly as it was.
pub fn integrate_momentum_map(state: &mut SpacecraftState, v_b: &Motion, w_b: &Force, dt: f64) {
    let half = exp_se3(&(*v_b * (0.5 * dt)));
    let g_mid = state.g_b.compose(&half);
    if *w_b != Force::zero() {
        state.momentum_map += g_mid.act_force(w_b) * dt;
    }
    state.g_b = g_mid.compose(&half);
}

/// One explicit Lie-Euler step of `(g_b, V_b)` (the Hamel-form baselines P0 and P1):
/// `g_b ← g_b exp(dt V_b)`, `V_b ← V_b + dt V̇_b`.
pub fn integrate_base_twist(g_b: &mut Se3, v_b: &mut Motion, vdot_b: &Motion, dt: f64) {
    *g_b = g_b.compose(&exp_se3(&(*v_b * dt)));
    *v_b += *vdot_b * dt;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::Vec3;

    #[test]
    fn momentum_map_is_exactly_constant_without_wrench() {
        let jm = Force::new(Vec3::new(0.1, -0.2, 0.3), Vec3::new(1.0, 2.0, -3.0));
        let mut s = SpacecraftState {
            g_b: Se3::identity(),
            momentum_map: jm,
        };
        let v = Motion::new(Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.4, -0.5, 0.6));
        for _ in 0..1000 {
            integrate_momentum_map(&mut s, &v, &Force::zero(), 1e-3);
        }
        assert_eq!(s.momentum_map, jm);
        // Constant twist: the pose is the exact exponential.
        let exact = exp_se3(&v);
        assert!((s.g_b.to_homogeneous() - exact.to_homogeneous()).norm() < 1e-12);
    }
}
