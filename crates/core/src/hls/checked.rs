//! Inputs that the modality's [`Validator`](crate::validate::Validator) has passed: made only
//! by the provided methods of [`Hls`](super::Hls), so a modality's own step cannot receive an
//! unchecked input:
//!
//! ```compile_fail
//! use orbhls_core::hls::{CheckedPeriod, Measurement, ObswCommand};
//! use orbhls_core::Force;
//! let m = Measurement { q: &[0.0], qd: &[0.0], f_e: Force::zero(), vehicle: None };
//! let c = ObswCommand { tau_hat: &[0.0], f_b_hat: Force::zero() };
//! let p = CheckedPeriod::new(&m, &c, -1.0); // private: only `Hls::step` makes one
//! ```
//!
//! ```compile_fail
//! use orbhls_core::hls::CheckedReset;
//! use orbhls_core::{Motion, Se3};
//! let r = CheckedReset { q: &[0.0], qd: &[0.0], g_b: &Se3::identity(), v_b: &Motion::zero() };
//! ```

use crate::hls::{Measurement, ObswCommand};
use crate::spatial::{Motion, Se3};

/// A checked measurement (see [`Hls::observe`](super::Hls::observe)).
#[derive(Clone, Copy, Debug)]
pub struct CheckedMeasurement<'a> {
    m: &'a Measurement<'a>,
}

impl<'a> CheckedMeasurement<'a> {
    pub(crate) fn new(m: &'a Measurement<'a>) -> Self {
        Self { m }
    }
    /// The measurement.
    pub fn get(&self) -> &'a Measurement<'a> {
        self.m
    }
}

/// One checked control period: measurement, OBSW command and time step (see
/// [`Hls::step`](super::Hls::step)).
#[derive(Clone, Copy, Debug)]
pub struct CheckedPeriod<'a> {
    m: &'a Measurement<'a>,
    c: &'a ObswCommand<'a>,
    dt: f64,
}

impl<'a> CheckedPeriod<'a> {
    pub(crate) fn new(m: &'a Measurement<'a>, c: &'a ObswCommand<'a>, dt: f64) -> Self {
        Self { m, c, dt }
    }
    /// The measurement.
    pub fn measurement(&self) -> CheckedMeasurement<'a> {
        CheckedMeasurement { m: self.m }
    }
    /// The OBSW command.
    pub fn command(&self) -> &'a ObswCommand<'a> {
        self.c
    }
    /// The time step (positive, finite).
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

/// A checked initial state (see [`Hls::reset`](super::Hls::reset)).
#[derive(Clone, Copy, Debug)]
#[non_exhaustive]
pub struct CheckedReset<'a> {
    /// Joint positions.
    pub q: &'a [f64],
    /// Joint velocities.
    pub qd: &'a [f64],
    /// Spacecraft pose.
    pub g_b: &'a Se3,
    /// Spacecraft body twist.
    pub v_b: &'a Motion,
}

impl<'a> CheckedReset<'a> {
    pub(crate) fn new(q: &'a [f64], qd: &'a [f64], g_b: &'a Se3, v_b: &'a Motion) -> Self {
        Self { q, qd, g_b, v_b }
    }
}
