//! Integration of the plants on SE(3) × Rᵐ over one control period, without allocation.
//!
//! A plant's state is a pose `g` (the moving base; the identity for a fixed base) and a vector
//! `z`, with `ġ = g V(t, g, z)^` and `ż = f(t, g, z)` ([`LieField`]). The command is held over
//! the control period (zero-order hold), so no step spans a period boundary. Two schemes, both
//! Runge-Kutta-Munthe-Kaas (the stages live in the Lie algebra, `g = g₀ exp(ξ)`, so that the
//! base stays on the group):
//!
//! - [`Scheme::Rkmk4`]: the classical fourth-order method with a fixed number of sub-steps per
//!   period ([`Rkmk4`]);
//! - [`Scheme::Adaptive`]: an embedded third/second-order pair with error control
//!   ([`Embedded`]): one step per period where the motion is smooth, halved where the error
//!   estimate exceeds the tolerance (contacts, friction near zero velocity, pushes).

mod embedded;
mod rkmk4;

pub use embedded::{Embedded, DEFAULT_TOLERANCE, MAX_HALVINGS};
pub use rkmk4::Rkmk4;

use orbhls_core::{Motion, Se3};

use crate::error::Result;

/// A vector field on SE(3) × Rᵐ.
pub trait LieField {
    /// Writes `ż` into `dz` and returns the body twist `V` of `g`.
    fn eval(&mut self, t: f64, g: &Se3, z: &[f64], dz: &mut [f64]) -> Result<Motion>;
    /// A scalar rate computed by the last `eval` (a power), integrated by the same stages
    /// (the integrators return its integral); zero unless a field defines it.
    fn integrand(&self) -> f64 {
        0.0
    }
    /// Called before each (attempted) step starting at `t`, e.g. to sample a set-point that
    /// is then held over the step; returns true when the field changed at `t` (a stage
    /// evaluated at `t` before the call is then stale). Nothing by default.
    fn begin_step(&mut self, _t: f64) -> bool {
        false
    }
}

/// The integration scheme of a plant (the scenario's `integrator`, `substeps` and
/// `tolerance` keys).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    /// Fourth-order RKMK with `substeps` equal steps per control period.
    Rkmk4 {
        /// Steps per control period (at least 1).
        substeps: usize,
    },
    /// The error-controlled embedded pair of [`Embedded`] with an absolute `tolerance` on the
    /// local error estimate of each step.
    Adaptive {
        /// Largest accepted local error estimate (max-norm over the state, in its units:
        /// rad, rad/s, m, m/s).
        tolerance: f64,
    },
}

impl Default for Scheme {
    fn default() -> Self {
        Scheme::Adaptive {
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Counters of the integration work.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct IntegratorStats {
    /// Control periods integrated.
    pub periods: u64,
    /// Evaluations of the vector field (forward dynamics).
    pub evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (the error estimate above the tolerance).
    pub rejected: u64,
    /// Steps of the smallest size accepted with the estimate above the tolerance (see
    /// [`Embedded`]).
    pub forced: u64,
}

impl IntegratorStats {
    /// Mean evaluations per control period.
    pub fn evaluations_per_period(&self) -> f64 {
        self.evaluations as f64 / self.periods.max(1) as f64
    }
}

/// A plant's integrator: the scheme with its buffers, allocated once.
#[derive(Clone, Debug)]
pub enum Integrator {
    /// See [`Scheme::Rkmk4`].
    Rkmk4(Rkmk4, usize, IntegratorStats),
    /// See [`Scheme::Adaptive`].
    Adaptive(Embedded),
}

impl Integrator {
    /// The integrator of `scheme` for states with `m` vector components.
    pub fn new(scheme: Scheme, m: usize) -> Self {
        match scheme {
            Scheme::Rkmk4 { substeps } => {
                Integrator::Rkmk4(Rkmk4::new(m), substeps.max(1), IntegratorStats::default())
            }
            Scheme::Adaptive { tolerance } => Integrator::Adaptive(Embedded::new(m, tolerance)),
        }
    }

    /// Advances `(g, z)` over the control period `[t, t + dt]`; returns the integral of the
    /// field's [`LieField::integrand`] over it.
    pub fn advance<F: LieField>(
        &mut self,
        field: &mut F,
        t: f64,
        dt: f64,
        g: &mut Se3,
        z: &mut [f64],
    ) -> Result<f64> {
        match self {
            Integrator::Rkmk4(rk, substeps, stats) => {
                let h = dt / *substeps as f64;
                let mut integral = 0.0;
                for k in 0..*substeps {
                    let tk = t + k as f64 * h;
                    field.begin_step(tk);
                    integral += rk.step(field, tk, g, z, h)?;
                }
                stats.periods += 1;
                stats.steps += *substeps as u64;
                stats.evaluations += 4 * *substeps as u64;
                Ok(integral)
            }
            Integrator::Adaptive(e) => e.advance(field, t, dt, g, z),
        }
    }

    /// The work done so far.
    pub fn stats(&self) -> IntegratorStats {
        match self {
            Integrator::Rkmk4(_, _, s) => *s,
            Integrator::Adaptive(e) => e.stats(),
        }
    }
}
