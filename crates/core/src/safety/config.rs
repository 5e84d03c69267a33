//! The limits and the safe command of a [`Supervisor`](super::Supervisor).

use nalgebra::DVector;

use crate::error::{Error, Result};
use crate::model::Model;

/// Joint damping of the safe hold when none is given (N m s/rad).
pub const DEFAULT_DAMPING: f64 = 5.0;

/// The limits and the safe command of a [`Supervisor`](super::Supervisor) (a scenario's
/// `[safety]` table).
///
/// The defaults suit a torque-controlled arm at 1 kHz whose own controller enforces its URDF
/// limits: the measured joints may reach the HLS's tolerance past their URDF limits, the HLS
/// may command up to 1.5 times the URDF effort (the arm saturates at its limits itself), and
/// the watchdog allows 5 periods of 1 ms. Every shipped scenario, the validation report and
/// the fuzz targets run with them; a real facility sets its own.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct SafetyConfig {
    /// Inward margin on the URDF joint position limits (rad or m): the allowed band is
    /// `[lower + margin, upper − margin]` (a negative margin widens it; default −0.02, the
    /// HLS's default `limit_tolerance`).
    pub position_margin: f64,
    /// Fraction of the URDF velocity limit allowed for the measured `|q̇|` (default 1).
    pub velocity_scale: f64,
    /// Fraction of the URDF effort limit allowed for the commanded `|τ|` (the safe hold is
    /// clamped to it too; default 1.5).
    pub torque_scale: f64,
    /// Largest `|τ_k − τ_{k−1}| / dt` of any joint (N m/s; default 1e5).
    pub torque_rate_limit: f64,
    /// Lower corner of the vehicle workspace box in the lab frame (m; default −1000 each).
    pub workspace_min: [f64; 3],
    /// Upper corner of the vehicle workspace box in the lab frame (m; default 1000 each).
    pub workspace_max: [f64; 3],
    /// Largest linear speed of the vehicle, measured or commanded (m/s; default 2).
    pub vehicle_speed_limit: f64,
    /// Largest angular speed of the vehicle, measured or commanded (rad/s; default 2).
    pub vehicle_angular_speed_limit: f64,
    /// Largest speed of the vehicle pose set-point between two periods, `|Δp| / dt` (m/s;
    /// default 4).
    pub vehicle_setpoint_rate_limit: f64,
    /// Largest angular speed of the vehicle pose set-point between two periods, the angle of
    /// the rotation `R_{k−1}ᵀ R_k` over `dt` (rad/s; default 4).
    pub vehicle_setpoint_angular_rate_limit: f64,
    /// Largest momentum-map jump per period beyond the applied wrench (N s, N m s; 6-vector
    /// norm; default 5).
    pub momentum_jump_tol: f64,
    /// Watchdog: the longest control period, `dt` or the time between two timestamps (s;
    /// default 0.005, five periods at 1 kHz).
    pub max_period: f64,
    /// Joint damping `D` of the safe hold (N m s/rad), one per joint; empty: every joint
    /// [`DEFAULT_DAMPING`].
    pub damping: Vec<f64>,
    /// Damping of the safe hold of a wrench-controlled vehicle, linear (N s/m) and angular
    /// (N m s/rad).
    pub vehicle_damping: [f64; 2],
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            position_margin: -0.02,
            velocity_scale: 1.0,
            torque_scale: 1.5,
            torque_rate_limit: 1.0e5,
            workspace_min: [-1.0e3; 3],
            workspace_max: [1.0e3; 3],
            vehicle_speed_limit: 2.0,
            vehicle_angular_speed_limit: 2.0,
            vehicle_setpoint_rate_limit: 4.0,
            vehicle_setpoint_angular_rate_limit: 4.0,
            momentum_jump_tol: 5.0,
            max_period: 0.005,
            damping: Vec::new(),
            vehicle_damping: [200.0, 50.0],
        }
    }
}

fn positive(what: &'static str, value: f64) -> Result<()> {
    if value > 0.0 && !value.is_nan() {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            what,
            value,
            reason: "must be positive (infinity disables the check)",
        })
    }
}

impl SafetyConfig {
    /// The limits of the measured `|q̇ᵢ|` on `facility`: its URDF velocities times
    /// `velocity_scale`.
    pub fn velocity_limits(&self, facility: &Model) -> DVector<f64> {
        let limits = facility.limits();
        DVector::from_iterator(
            limits.len(),
            limits.iter().map(|l| l.velocity * self.velocity_scale),
        )
    }

    /// The limits of the commanded `|τᵢ|` on `facility`: its URDF efforts times
    /// `torque_scale`.
    pub fn torque_limits(&self, facility: &Model) -> DVector<f64> {
        let limits = facility.limits();
        DVector::from_iterator(
            limits.len(),
            limits.iter().map(|l| l.effort * self.torque_scale),
        )
    }

    /// Checks every parameter.
    pub fn check(&self, nq: usize) -> Result<()> {
        if self.position_margin.is_nan() || self.position_margin == f64::INFINITY {
            return Err(Error::OutOfRange {
                what: "position_margin",
                value: self.position_margin,
                reason: "must be a number below infinity",
            });
        }
        positive("velocity_scale", self.velocity_scale)?;
        positive("torque_scale", self.torque_scale)?;
        positive("torque_rate_limit", self.torque_rate_limit)?;
        positive("vehicle_speed_limit", self.vehicle_speed_limit)?;
        positive(
            "vehicle_angular_speed_limit",
            self.vehicle_angular_speed_limit,
        )?;
        positive(
            "vehicle_setpoint_rate_limit",
            self.vehicle_setpoint_rate_limit,
        )?;
        positive(
            "vehicle_setpoint_angular_rate_limit",
            self.vehicle_setpoint_angular_rate_limit,
        )?;
        positive("momentum_jump_tol", self.momentum_jump_tol)?;
        positive("max_period", self.max_period)?;
        for i in 0..3 {
            if self.workspace_min[i].is_nan()
                || self.workspace_max[i].is_nan()
                || self.workspace_min[i] > self.workspace_max[i]
            {
                return Err(Error::OutOfRange {
                    what: "workspace_min",
                    value: self.workspace_min[i],
                    reason: "each workspace_min must be at most workspace_max",
                });
            }
        }
        if !(self.damping.is_empty() || self.damping.len() == nq) {
            return Err(Error::Dimension {
                what: "damping",
                expected: nq,
                got: self.damping.len(),
            });
        }
        for &d in self.damping.iter().chain(&self.vehicle_damping) {
            if !(d.is_finite() && d >= 0.0) {
                return Err(Error::OutOfRange {
                    what: "damping",
                    value: d,
                    reason: "must be finite and non-negative",
                });
            }
        }
        Ok(())
    }
}
