//! The HLS steps: one struct per modality (paper Sec. V-B and VI), built from an orbital-robot
//! model and a facility model, with all memory allocated at construction.
//!
//! Each control period the user calls [`Hls::observe`] with the measurements to get the
//! orbital robot's state for the OBSW, then [`Hls::step`] with the measurements and the OBSW
//! command `(F̂_b, τ̂)`: it returns the facility command for the period starting now and
//! advances the simulated spacecraft by `dt`. The trait's provided methods check every input
//! first ([`Validator`]) and only then call the modality's own step with the checked inputs, so
//! no modality can skip a check; on an error the HLS state is left as it was. A returned
//! command is always finite.
//!
//! - [`M1`]: fixed-base OGFM; spacecraft integrated in software from (5) and (8).
//! - [`M2`]: vehicle with a wrench interface; Theorem 2 (paper) or the general map.
//! - [`M3`]: position-controlled vehicle; (9), (8) integrated to give its set-points.
//! - [`Baseline`] P0 and P1: the Hamel-form baselines of Sec. VI, on a fixed-base arm or (P1)
//!   on a position-controlled vehicle.
//!
//! The orbital robot is simulated in free fall ([`OrbitalRobot`]): its model's gravity is
//! ignored.

mod baselines;
mod checked;
mod compensation;
mod facility;
mod low_pass;
mod m1;
mod m2;
mod m3;
mod spacecraft;

pub use baselines::{Baseline, BaselineKind};
pub use checked::{CheckedMeasurement, CheckedPeriod, CheckedReset};
pub use compensation::{Compensation, Passivity, PassivityState, Predictor, MAX_LOOP_DELAY};
pub use low_pass::LowPass;
pub use m1::M1;
pub use m2::M2;
pub use m3::M3;

pub use crate::orbital::{OrbitalRobot, OrbitalState};
pub use crate::validate::Validator;

use nalgebra::DVector;

use crate::error::{Error, Result};
use crate::lp::LpData;
use crate::model::Model;
use crate::spatial::{Force, Motion, Se3};
use crate::validate::check_facility_command;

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
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum VehicleMap {
    /// Theorem 2 of the paper (eq. 14): matches `μ`, and `g_b` only when `Ā_l = Â_l`.
    Paper,
    /// The general map of `docs/method.md` § The general vehicle map (our extension): matches `g_b`, `V_b` and `q` for any vehicle.
    General,
}

/// Parameters of an HLS (a scenario's `[hls]` table).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct HlsConfig {
    /// How far a measured joint position may lie outside its limits (rad or m).
    pub limit_tolerance: f64,
    /// P1: cut-off of the first-order low-pass on the differentiated joint velocities (Hz).
    pub p1_cutoff_hz: f64,
    /// M2: the vehicle map.
    pub vehicle_map: VehicleMap,
    /// M1, M3: the delay compensation.
    pub compensation: Compensation,
    /// The known loop delay (control periods): how old a measurement is when the command
    /// computed from it reaches the facility, measurement and command delays together. The
    /// predictor propagates over it; the passivity controller waits that long for its damping to
    /// show in the measurements.
    pub loop_delay: usize,
    /// The passivity controller's largest joint damping `β_max` (1/s).
    pub max_damping: f64,
    /// M3 with prediction: the known set-point delay of the vehicle (s), by which the pose and
    /// twist set-points are sent ahead.
    pub vehicle_delay: f64,
}

impl HlsConfig {
    /// Checks every parameter.
    pub fn check(&self) -> Result<()> {
        if !(self.limit_tolerance.is_finite() && self.limit_tolerance >= 0.0) {
            return Err(Error::OutOfRange {
                what: "limit_tolerance",
                value: self.limit_tolerance,
                reason: "must be finite and non-negative",
            });
        }
        if !(self.p1_cutoff_hz.is_finite() && self.p1_cutoff_hz > 0.0) {
            return Err(Error::OutOfRange {
                what: "p1_cutoff_hz",
                value: self.p1_cutoff_hz,
                reason: "must be positive",
            });
        }
        compensation::check(self.loop_delay, self.max_damping, self.vehicle_delay)
    }

    /// The input checks of an HLS on `facility` with these parameters.
    fn validator(&self, facility: &Model, needs_vehicle: bool) -> Validator {
        Validator::new(facility, self.limit_tolerance, needs_vehicle)
    }
}

impl Default for HlsConfig {
    fn default() -> Self {
        Self {
            limit_tolerance: 0.02,
            p1_cutoff_hz: 10.0,
            vehicle_map: VehicleMap::General,
            compensation: Compensation::None,
            loop_delay: 1,
            max_damping: 200.0,
            vehicle_delay: 0.0,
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
    /// A zero command for `n` joints.
    pub fn new(n: usize) -> Self {
        Self {
            tau: DVector::zeros(n),
            vehicle_wrench: Force::zero(),
            vehicle_pose: Se3::identity(),
            vehicle_twist: Motion::zero(),
        }
    }
}

/// The interface every modality shares.
///
/// A modality implements the `*_checked` methods, which receive inputs that its
/// [`Validator`] has passed; callers use the provided [`Hls::reset`], [`Hls::observe`] and
/// [`Hls::step`], which run the checks first. The checked inputs can only be made by those
/// provided methods, so a modality's own step never sees an unchecked input.
pub trait Hls {
    /// The modality.
    fn method(&self) -> Method;
    /// The input checks of this modality's facility.
    fn validator(&self) -> &Validator;
    /// The state of the last observation (or reset).
    fn state(&self) -> &OrbitalState;
    /// [`Hls::reset`] on checked inputs.
    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()>;
    /// [`Hls::observe`] on a checked measurement.
    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState>;
    /// [`Hls::step`] on checked inputs.
    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand>;

    /// The passivity observer's report of the last step, for the modalities that run one (M1,
    /// M3).
    fn passivity(&self) -> Option<&PassivityState> {
        None
    }
    /// The orbital robot's joints and decoupled quantities of its last configuration, while
    /// current (see [`OrbitalRobot::last_configuration`]), for callers that need the same
    /// quantities at the same joints; `None` where the modality does not expose them.
    fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        None
    }
    /// Number of arm joints.
    fn nq(&self) -> usize {
        self.validator().nq()
    }
    /// Sets the orbital robot's state (Assumption 1: both systems start identical), after
    /// checking the lengths and finiteness of the inputs.
    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        self.validator().initial_state(q, qd, g_b, v_b)?;
        self.reset_checked(CheckedReset::new(q, qd, g_b, v_b))
    }
    /// The orbital robot's state at these measurements, for the OBSW (does not advance),
    /// after checking the measurement.
    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        self.validator().measurement(m)?;
        self.observe_checked(CheckedMeasurement::new(m))
    }
    /// The facility command for the period starting now; then advances the spacecraft by
    /// `dt`. Checks the OBSW command, `dt` and the measurement first, and the command it
    /// returns (always finite).
    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        self.validator().command(c, dt)?;
        self.validator().measurement(m)?;
        let cmd = self.step_checked(CheckedPeriod::new(m, c, dt))?;
        check_facility_command(cmd)?;
        Ok(cmd)
    }
}

impl<H: Hls + ?Sized> Hls for Box<H> {
    fn method(&self) -> Method {
        (**self).method()
    }
    fn validator(&self) -> &Validator {
        (**self).validator()
    }
    fn state(&self) -> &OrbitalState {
        (**self).state()
    }
    fn passivity(&self) -> Option<&PassivityState> {
        (**self).passivity()
    }
    fn last_configuration(&self) -> Option<(&[f64], &LpData)> {
        (**self).last_configuration()
    }
    fn reset_checked(&mut self, r: CheckedReset<'_>) -> Result<()> {
        (**self).reset_checked(r)
    }
    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> Result<&OrbitalState> {
        (**self).observe_checked(m)
    }
    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> Result<&FacilityCommand> {
        (**self).step_checked(p)
    }
    fn reset(&mut self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Result<()> {
        (**self).reset(q, qd, g_b, v_b)
    }
    fn observe(&mut self, m: &Measurement) -> Result<&OrbitalState> {
        (**self).observe(m)
    }
    fn step(&mut self, m: &Measurement, c: &ObswCommand, dt: f64) -> Result<&FacilityCommand> {
        (**self).step(m, c, dt)
    }
}

/// `x = [base; joints]`, the generalized vector of a floating model.
fn stack(x: &mut DVector<f64>, base: &Motion, joints: &[f64]) {
    base.write_to(&mut x.as_mut_slice()[..6]);
    x.as_mut_slice()[6..].copy_from_slice(joints);
}

/// The orbital robot of an HLS on `facility`, after checking that both have the same joints
/// and name the frame `ee_frame`.
fn orbital_robot(orbital: &Model, facility: &Model, ee_frame: &str) -> Result<OrbitalRobot> {
    if !orbital.is_floating() {
        return Err(Error::NeedsFloatingBase("the orbital robot model"));
    }
    if orbital.nq() != facility.nq() {
        return Err(Error::ModelMismatch(
            "the orbital robot and the facility arm have different joint counts",
        ));
    }
    facility.frame_id(ee_frame)?;
    OrbitalRobot::new(orbital, ee_frame)
}
