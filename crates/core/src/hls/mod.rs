//! The HLS steps: one struct per modality (paper Sec. V-B and VI), built from an orbital-robot
//! model and a facility model, with all memory allocated at construction.
//!
//! Each control period the user calls [`Hls::observe`] with the measurements to get the
//! orbital robot's state for the OBSW, then [`Hls::step`] with the measurements and the OBSW
//! command `(F̂_b, τ̂)`: it returns the facility command for the period starting now and
//! advances the simulated spacecraft by `dt`. Inputs are checked first; on an error the HLS
//! state is left as it was. A returned command is always finite.
//!
//! - [`M1`]: fixed-base OGFM; spacecraft integrated in software from (5) and (8).
//! - [`M2`]: vehicle with a wrench interface; Theorem 2 (paper) or the general map.
//! - [`M3`]: position-controlled vehicle; (9), (8) integrated to give its set-points.
//! - [`Baseline`] P0 and P1: the Hamel-form baselines of Sec. VI.
//!
//! The orbital robot is simulated in free fall: its model's gravity is ignored.

mod baselines;
mod facility;
mod m1;
mod m2;
mod m3;
mod orbital;

pub use baselines::{Baseline, BaselineKind};
pub use m1::M1;
pub use m2::M2;
pub use m3::M3;

use nalgebra::DVector;

use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::spatial::{Force, Motion, Se3};

/// The HLS modality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Fixed-base OGFM, spacecraft in software (Fig. 4).
    M1,
    /// Vehicle in impedance causality (Fig. 5).
    M2,
    /// Vehicle in admittance causality (Fig. 6).
    M3,
    /// Baseline: the full Hamel equations (3) integrated with the OBSW torques.
    P0,
    /// Baseline: the first row of (3) with numerically differentiated joint velocities.
    P1,
}

impl Method {
    /// Lower-case name (`"m1"`, …, `"p1"`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::M1 => "m1",
            Method::M2 => "m2",
            Method::M3 => "m3",
            Method::P0 => "p0",
            Method::P1 => "p1",
        }
    }
    /// Parses a lower- or upper-case name.
    pub fn parse(s: &str) -> Option<Method> {
        match s.to_ascii_lowercase().as_str() {
            "m1" => Some(Method::M1),
            "m2" => Some(Method::M2),
            "m3" => Some(Method::M3),
            "p0" => Some(Method::P0),
            "p1" => Some(Method::P1),
            _ => None,
        }
    }
}

/// Which vehicle map M2 uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VehicleMap {
    /// Theorem 2 of the paper (eq. 14): matches `μ`, and `g_b` only when `Ā_l = Â_l`.
    Paper,
    /// The general map of NOTES.md (our extension): matches `g_b`, `V_b` and `q` for any vehicle.
    General,
}

/// Parameters of an HLS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HlsConfig {
    /// How far a measured joint position may lie outside its limits (rad or m).
    pub limit_tolerance: f64,
    /// P1: cut-off of the first-order low-pass on the differentiated joint velocities (Hz).
    pub p1_cutoff_hz: f64,
    /// M2: the vehicle map.
    pub vehicle_map: VehicleMap,
}

impl Default for HlsConfig {
    fn default() -> Self {
        Self {
            limit_tolerance: 0.02,
            p1_cutoff_hz: 10.0,
            vehicle_map: VehicleMap::General,
        }
    }
}

/// The measured pose and body twist of the vehicle (M2, M3).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct VehicleMeasurement {
    /// Pose of the vehicle flange `{B}` in the inertial (lab) frame.
    pub pose: Se3,
    /// Its body twist, linear first, in `{B}`.
    pub twist: Motion,
}

/// One control period's measurements.
#[derive(Clone, Copy, Debug)]
pub struct Measurement<'a> {
    /// Joint positions (length n).
    pub q: &'a [f64],
    /// Joint velocities (length n).
    pub qd: &'a [f64],
    /// The external wrench at the end-effector frame, in that frame (F/T sensor).
    pub f_e: Force,
    /// The vehicle's pose and twist (M2, M3).
    pub vehicle: Option<VehicleMeasurement>,
}

/// The OBSW command.
#[derive(Clone, Copy, Debug)]
pub struct ObswCommand<'a> {
    /// Joint torques `τ̂` (length n).
    pub tau_hat: &'a [f64],
    /// Spacecraft wrench `F̂_b` (in `{B}`, force first).
    pub f_b_hat: Force,
}

/// The facility command for one period.
#[derive(Clone, Debug, PartialEq)]
pub struct FacilityCommand {
    /// Arm joint torques (N m).
    pub tau: DVector<f64>,
    /// M2: vehicle actuation wrench (in `{B}`); zero otherwise.
    pub vehicle_wrench: Force,
    /// M3: vehicle pose set-point; identity otherwise.
    pub vehicle_pose: Se3,
    /// M3: vehicle twist set-point; zero otherwise.
    pub vehicle_twist: Motion,
}

impl FacilityCommand {
    fn new(n: usize) -> Self {
        Self {
            tau: DVector::zeros(n),
            vehicle_wrench: Force::zero(),
            vehicle_pose: Se3::identity(),
            vehicle_twist: Motion::zero(),
        }
    }
    fn check_finite(&self) -> Result<()> {
        check_finite("facility command tau", self.tau.as_slice())?;
        if !(self.vehicle_wrench.is_finite()
            && self.vehicle_pose.is_finite()
            && self.vehicle_twist.is_finite())
        {
            return Err(Error::NonFinite {
                what: "facility vehicle command",
                index: 0,
            });
        }
        Ok(())
    }
}

/// The orbital robot's state, as the OBSW sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitalState {
    /// Spacecraft pose `g_b`.
    pub g_b: Se3,
    /// Spacecraft body twist `V_b`.
    pub v_b: Motion,
    /// Locked velocity `μ`.
    pub mu: Motion,
    /// Momentum map `𝒥` (inertial frame).
    pub momentum_map: Force,
    /// Joint positions.
    pub q: DVector<f64>,
    /// Joint velocities.
    pub qd: DVector<f64>,
}

impl OrbitalState {
    fn new(n: usize) -> Self {
        Self {
            g_b: Se3::identity(),
            v_b: Motion::zero(),
            mu: Motion::zero(),
            momentum_map: Force::zero(),
            q: DVector::zeros(n),
            qd: DVector::zeros(n),
        }
    }
}

/// The interface every modality shares.
pub trait Hls {
    /// The modality.
    fn method(&self) -> Method;
    /// Number of arm joints.
    fn nq(&self) -> usize;
    /// Sets the orbital robot's state (Assumption 1: both systems start identical).
    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()>;
    /// The orbital robot's state at these measurements, for the OBSW (does not advance).
    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState>;
    /// The facility command for the period starting now; then advances the spacecraft by `dt`.
    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand>;
    /// The state of the last observation (or reset).
    fn state(&self) -> &OrbitalState;
}

/// `x = [base; joints]`, the generalized vector of a floating model.
fn stack(x: &mut DVector<f64>, base: &Motion, joints: &[f64]) {
    base.write_to(&mut x.as_mut_slice()[..6]);
    x.as_mut_slice()[6..].copy_from_slice(joints);
}

/// Checks one period's inputs against the facility's model (lengths, finiteness, joint limits).
fn check_measurement(model: &Model, m: &Measurement, tol: f64, needs_vehicle: bool) -> Result<()> {
    let n = model.nq();
    check_len("q", m.q, n)?;
    check_len("qd", m.qd, n)?;
    check_finite("q", m.q)?;
    check_finite("qd", m.qd)?;
    if !m.f_e.is_finite() {
        return Err(Error::NonFinite {
            what: "f_e",
            index: 0,
        });
    }
    for (i, (&q, l)) in m.q.iter().zip(model.limits()).enumerate() {
        if q < l.lower - tol || q > l.upper + tol {
            return Err(Error::JointLimit {
                index: i,
                value: q,
                lower: l.lower,
                upper: l.upper,
            });
        }
    }
    match (&m.vehicle, needs_vehicle) {
        (None, true) => Err(Error::Missing("vehicle pose and twist")),
        (Some(v), _) if !(v.pose.is_finite() && v.twist.is_finite()) => Err(Error::NonFinite {
            what: "vehicle pose/twist",
            index: 0,
        }),
        _ => Ok(()),
    }
}

/// Checks the OBSW command and the time step.
fn check_command(n: usize, c: &ObswCommand, dt: f64) -> Result<()> {
    check_len("tau_hat", c.tau_hat, n)?;
    check_finite("tau_hat", c.tau_hat)?;
    if !c.f_b_hat.is_finite() {
        return Err(Error::NonFinite {
            what: "f_b_hat",
            index: 0,
        });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::OutOfRange {
            what: "dt",
            value: dt,
            reason: "the time step must be positive and finite",
        });
    }
    Ok(())
}

/// Checks the initial state given to `reset`.
fn check_reset(n: usize, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
    check_len("q", q, n)?;
    check_len("qd", qd, n)?;
    check_finite("q", q)?;
    check_finite("qd", qd)?;
    if !(g_b.is_finite() && v_b.is_finite()) {
        return Err(Error::NonFinite {
            what: "base pose/twist",
            index: 0,
        });
    }
    Ok(())
}
