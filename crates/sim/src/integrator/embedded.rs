//! An error-controlled embedded Runge-Kutta-Munthe-Kaas pair on SE(3) × Rᵐ, without
//! allocation.
//!
//! The pair is Kutta's third-order method (nodes `0, ½, 1`, weights `⅙, ⅔, ⅙`) with the
//! explicit midpoint rule as its second-order companion on the same three stages: three
//! evaluations of the dynamics per step, and the difference of the two solutions,
//! `h Σ eᵢ kᵢ = h/6 (k₁ − 2k₂ + k₃)`, estimates the local error (of the second-order
//! solution, hence a conservative bound for the third-order one that is kept). On the group
//! the stages are `gᵢ = g₀ exp(ξᵢ)` with `ξᵢ = h Σⱼ aᵢⱼ dexp⁻¹_{−ξⱼ} Vⱼ` and the step
//! `g₁ = g₀ exp(h Σ bᵢ dexp⁻¹_{−ξᵢ} Vᵢ)`, as in [`super::Rkmk4`] (the third-order truncation
//! of `dexp⁻¹` is exact to the method's order), so the base stays on SE(3).
//!
//! Each control period is first tried as one step. A step whose estimate (max-norm over the
//! state and the Lie-algebra increment) exceeds the tolerance is halved and retried from the
//! same state; after an accepted step the step doubles again where the estimate is small and
//! the position lies on the doubled grid. Steps are dyadic fractions `dt / 2ᵏ` of the period,
//! so the last one ends exactly on its boundary, `k ≤` [`MAX_HALVINGS`]. A step of the
//! smallest size is accepted whatever its (finite) estimate, and counted in
//! [`IntegratorStats::forced`]: a discontinuity of the field within the step (the damping
//! force at the onset of a contact, a push's constant profile switching on) gives an
//! estimate proportional to the step, which no halving brings below the tolerance, and the
//! step that straddles it is as short as the bound allows. A non-finite estimate at that
//! bound is an error ([`SimError::Tolerance`]). The next period
//! starts one halving coarser than the last step of this one (where a contact lasts, the
//! period is not tried as one step every time). Nothing depends on the wall clock.

use orbhls_core::spatial::exp_se3;
use orbhls_core::{Motion, Se3};

use super::rkmk4::dexp_inv;
use super::{IntegratorStats, LieField};
use crate::error::{Result, SimError};

/// The most halvings of a control period: steps down to `dt / 1024`.
pub const MAX_HALVINGS: u32 = 10;

/// The default tolerance of the local error estimate (the scenario key `tolerance`).
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// Stages of the pair.
const S: usize = 3;
/// Nodes `cᵢ`.
const C: [f64; S] = [0.0, 0.5, 1.0];
/// Coefficients `aᵢⱼ`.
const A: [[f64; S]; S] = [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [-1.0, 2.0, 0.0]];
/// Weights of the third-order solution.
const B: [f64; S] = [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0];
/// Weights of the error estimate, `b − b̂` with the midpoint rule's `b̂ = (0, 1, 0)`.
const E: [f64; S] = [1.0 / 6.0, -1.0 / 3.0, 1.0 / 6.0];
/// The estimate scales as `h³`: doubling the step multiplies it by 8. A step doubles when
/// the estimate is below `tolerance / GROW` (a margin of 2).
const GROW: f64 = 16.0;

/// The embedded pair with its stage buffers, allocated once.
#[derive(Clone, Debug)]
pub struct Embedded {
    tolerance: f64,
    /// Stage derivatives `kᵢ`, `S × m`.
    k: Vec<f64>,
    /// Stage state.
    zs: Vec<f64>,
    /// Candidate state.
    zn: Vec<f64>,
    /// Stage algebra rates `dexp⁻¹_{−ξᵢ} Vᵢ`.
    kxi: [Motion; S],
    /// Stage integrands.
    p: [f64; S],
    /// Whether stage 0 holds the field at the current step's start.
    first_valid: bool,
    /// Halvings the next period starts with.
    start_level: u32,
    stats: IntegratorStats,
}

impl Embedded {
    /// A stepper for states with `m` vector components and the given tolerance.
    pub fn new(m: usize, tolerance: f64) -> Self {
        Self {
            tolerance,
            k: vec![0.0; S * m],
            zs: vec![0.0; m],
            zn: vec![0.0; m],
            kxi: [Motion::zero(); S],
            p: [0.0; S],
            first_valid: false,
            start_level: 0,
            stats: IntegratorStats::default(),
        }
    }

    /// The work done so far.
    pub fn stats(&self) -> IntegratorStats {
        self.stats
    }

    /// Advances `(g, z)` over the control period `[t, t + dt]`; returns the integral of the
    /// integrand by the accepted steps' quadrature `h Σ bᵢ pᵢ`.
    pub fn advance<F: LieField>(
        &mut self,
        field: &mut F,
        t: f64,
        dt: f64,
        g: &mut Se3,
        z: &mut [f64],
    ) -> Result<f64> {
        let end = 1u64 << MAX_HALVINGS;
        let unit = dt / end as f64;
        let (mut pos, mut level) = (0u64, self.start_level);
        let mut integral = 0.0;
        // The command changed: no stage of the last period is valid.
        self.first_valid = false;
        while pos < end {
            let span = 1u64 << (MAX_HALVINGS - level);
            let ts = t + pos as f64 * unit;
            if field.begin_step(ts) {
                self.first_valid = false;
            }
            let (gn, err) = self.attempt(field, ts, span as f64 * unit, g, z)?;
            let forced = level == MAX_HALVINGS && err.is_finite() && err > self.tolerance;
            if err <= self.tolerance || forced {
                self.stats.forced += u64::from(forced);
                *g = gn;
                z.copy_from_slice(&self.zn);
                integral += span as f64 * unit * dot(&B, &self.p);
                pos += span;
                self.stats.steps += 1;
                // The next step starts from a new state.
                self.first_valid = false;
                if level > 0 && (pos / span) & 1 == 0 && err * GROW <= self.tolerance {
                    level -= 1;
                }
            } else if level == MAX_HALVINGS {
                return Err(SimError::Tolerance {
                    t: ts,
                    tolerance: self.tolerance,
                    estimate: err,
                    halvings: MAX_HALVINGS,
                });
            } else {
                self.stats.rejected += 1;
                level += 1;
            }
        }
        self.start_level = level.saturating_sub(1);
        self.stats.periods += 1;
        Ok(integral)
    }

    /// One step of size `h` from `(ts, g, z)`: the candidate state in `zn`, its pose and the
    /// error estimate.
    fn attempt<F: LieField>(
        &mut self,
        field: &mut F,
        ts: f64,
        h: f64,
        g: &Se3,
        z: &[f64],
    ) -> Result<(Se3, f64)> {
        let m = z.len();
        for i in 0..S {
            let mut xi = Motion::zero();
            if i > 0 {
                for j in 0..i {
                    xi += self.kxi[j] * (h * A[i][j]);
                }
                for (r, zs) in self.zs.iter_mut().enumerate() {
                    let inc: f64 = (0..i).map(|j| A[i][j] * self.k[j * m + r]).sum();
                    *zs = z[r] + h * inc;
                }
            } else if self.first_valid {
                continue;
            } else {
                self.zs.copy_from_slice(z);
            }
            let gs = if i == 0 { *g } else { moved(g, &xi) };
            let (ki, _) = self.k[i * m..].split_at_mut(m);
            let v = field.eval(ts + C[i] * h, &gs, &self.zs, ki)?;
            self.p[i] = field.integrand();
            self.kxi[i] = dexp_inv(&xi, &v);
            self.stats.evaluations += 1;
            if i == 0 {
                self.first_valid = true;
            }
        }
        let (mut xi_n, mut err_xi) = (Motion::zero(), Motion::zero());
        for i in 0..S {
            xi_n += self.kxi[i] * (h * B[i]);
            err_xi += self.kxi[i] * (h * E[i]);
        }
        // A plant without a moving base (zero twists) keeps its pose as it is.
        let gn = if xi_n == Motion::zero() {
            *g
        } else {
            moved(g, &xi_n).normalized()
        };
        for (r, zn) in self.zn.iter_mut().enumerate() {
            let inc: f64 = (0..S).map(|i| B[i] * self.k[i * m + r]).sum();
            *zn = z[r] + h * inc;
        }
        let mut err = worse(err_xi.lin.amax(), err_xi.ang.amax());
        for r in 0..m {
            let e: f64 = (0..S).map(|i| E[i] * self.k[i * m + r]).sum();
            err = worse(err, h * e);
        }
        // A non-finite estimate is never accepted.
        Ok((gn, if err.is_nan() { f64::INFINITY } else { err }))
    }
}

/// `g exp(ξ)`, and `g` itself for `ξ = 0` (no exponential to form).
fn moved(g: &Se3, xi: &Motion) -> Se3 {
    if *xi == Motion::zero() {
        *g
    } else {
        g.compose(&exp_se3(xi))
    }
}

/// The larger of `err` and `|x|`, NaN if either is.
fn worse(err: f64, x: f64) -> f64 {
    if x.is_nan() || x.abs() > err {
        x.abs()
    } else {
        err
    }
}

/// `Σ aᵢ bᵢ`.
fn dot(a: &[f64; S], b: &[f64; S]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use orbhls_core::spatial::Vec3;

    /// `ż = A z` (a harmonic oscillator, or a stiff relaxation to `cos t`) and a constant body
    /// twist.
    struct Linear {
        stiffness: f64,
        twist: Motion,
    }
    impl LieField for Linear {
        fn eval(&mut self, t: f64, _g: &Se3, z: &[f64], dz: &mut [f64]) -> Result<Motion> {
            if self.stiffness > 0.0 {
                dz[0] = -self.stiffness * (z[0] - t.cos());
                dz[1] = 0.0;
            } else {
                dz[0] = z[1];
                dz[1] = -z[0];
            }
            Ok(self.twist)
        }
    }

    fn twist() -> Motion {
        Motion::new(Vec3::new(0.3, -0.1, 0.2), Vec3::new(0.5, 0.4, -0.7))
    }

    /// Integrates over `[0, 1]` in periods of `dt`; the state and the stats.
    fn run(field: &mut Linear, dt: f64, tolerance: f64) -> (Se3, [f64; 2], IntegratorStats) {
        let mut e = Embedded::new(2, tolerance);
        let (mut g, mut z) = (Se3::identity(), [1.0, 0.0]);
        let n = (1.0 / dt).round() as usize;
        for k in 0..n {
            e.advance(field, k as f64 * dt, dt, &mut g, &mut z).unwrap();
        }
        (g, z, e.stats())
    }

    #[test]
    fn third_order_and_exact_on_constant_twist() {
        let mut f = Linear {
            stiffness: 0.0,
            twist: twist(),
        };
        // No tolerance: one step per period, the plain third-order method.
        let mut err = |dt| {
            let (g, z, s) = run(&mut f, dt, f64::INFINITY);
            assert_eq!((s.evaluations, s.rejected), (3 * s.periods, 0));
            let exact = orbhls_core::spatial::exp_se3(&twist());
            assert!((g.to_homogeneous() - exact.to_homogeneous()).norm() < 1e-12);
            (z[0] - 1f64.cos()).hypot(z[1] + 1f64.sin())
        };
        let (coarse, fine) = (err(0.02), err(0.01));
        // Global error ~ h³: halving the step divides it by 8 (observed 7.9).
        let ratio = coarse / fine;
        assert!(
            (7.0..9.0).contains(&ratio),
            "{coarse:e} / {fine:e} = {ratio}"
        );
    }

    #[test]
    fn the_estimate_subdivides_a_stiff_step() {
        // λ = 1e4 /s: one explicit step of 1 ms is unstable (hλ = 10); the estimate halves it
        // until hλ is small, and the solution follows cos t.
        let mut f = Linear {
            stiffness: 1e4,
            twist: Motion::zero(),
        };
        let (_, z, s) = run(&mut f, 1e-3, 1e-6);
        // Observed: about 4 steps per period (3956 in 1000), 1065 rejected.
        assert!(s.rejected > 0 && s.steps >= 3 * s.periods, "{s:?}");
        assert_eq!(s.forced, 0);
        // Relaxed to cos t within the lag sin t / λ (~1e-4) and the tolerance.
        assert!((z[0] - 1f64.cos()).abs() < 2e-4, "{}", z[0]);
        // No tolerance: the same steps of 1 ms blow up.
        let (_, z, _) = run(&mut f, 1e-3, f64::INFINITY);
        assert!(z[0].is_nan() || z[0].abs() >= 10.0, "{}", z[0]);
    }

    /// A field that jumps at `t = 0.5` (within a period), or is not finite.
    struct Jump(bool);
    impl LieField for Jump {
        fn eval(&mut self, t: f64, _g: &Se3, _z: &[f64], dz: &mut [f64]) -> Result<Motion> {
            dz[0] = if self.0 {
                f64::NAN
            } else if t < 0.5003 {
                0.0
            } else {
                1.0
            };
            dz[1] = 0.0;
            Ok(Motion::zero())
        }
    }

    #[test]
    fn a_jump_is_stepped_over_at_the_smallest_step_and_nan_is_an_error() {
        let mut e = Embedded::new(2, 1e-9);
        let (mut g, mut z) = (Se3::identity(), [0.0, 0.0]);
        e.advance(&mut Jump(false), 0.5, 1e-3, &mut g, &mut z)
            .unwrap();
        let s = e.stats();
        assert_eq!(s.forced, 1, "{s:?}");
        // ∫ over [0.5, 0.501] of the step at 0.5003: 0.7 ms, within one smallest step.
        assert!((z[0] - 7e-4).abs() <= 1e-3 / 1024.0, "{}", z[0]);
        let err = e.advance(&mut Jump(true), 0.501, 1e-3, &mut g, &mut z);
        assert!(matches!(
            err,
            Err(SimError::Tolerance {
                halvings: MAX_HALVINGS,
                ..
            })
        ));
    }
}
