//! The typed faults of the [`Supervisor`](super::Supervisor).

use std::fmt;

use crate::error::Error;

/// The supervised quantity a fault is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Measured joint positions `q` (rad or m).
    JointPosition,
    /// Measured joint velocities `q̇` (rad/s or m/s).
    JointVelocity,
    /// Measured external wrench `F_e` at the F/T sensor.
    MeasuredWrench,
    /// Measured vehicle pose.
    VehiclePose,
    /// Measured vehicle twist.
    VehicleTwist,
    /// Measured vehicle position against the workspace box (index: axis x, y, z).
    VehiclePosition,
    /// Measured vehicle linear speed.
    VehicleSpeed,
    /// Measured vehicle angular speed.
    VehicleAngularSpeed,
    /// OBSW joint torques `τ̂`.
    ObswTorque,
    /// OBSW spacecraft wrench `F̂_b`.
    ObswWrench,
    /// Commanded joint torques `τ`.
    Torque,
    /// Rate of change of the commanded joint torques.
    TorqueRate,
    /// Commanded vehicle wrench.
    VehicleWrench,
    /// Vehicle pose set-point against the workspace box (index: axis x, y, z).
    VehicleSetpointPosition,
    /// Linear speed of the vehicle twist set-point.
    VehicleSetpointSpeed,
    /// Angular speed of the vehicle twist set-point.
    VehicleSetpointAngularSpeed,
    /// How fast the vehicle pose set-point moves between two periods.
    VehicleSetpointRate,
    /// How fast the vehicle pose set-point turns between two periods.
    VehicleSetpointAngularRate,
    /// Momentum-map jump not explained by the wrench on the spacecraft.
    MomentumJump,
    /// The control period (`dt`, or the time between two measurement timestamps).
    Period,
    /// The measurement timestamp.
    Timestamp,
    /// An error of the supervised HLS step.
    Hls,
}

impl Quantity {
    /// A short name: `"q"`, `"qd"`, `"tau"`, `"momentum_jump"`, …
    pub fn name(&self) -> &'static str {
        match self {
            Quantity::JointPosition => "q",
            Quantity::JointVelocity => "qd",
            Quantity::MeasuredWrench => "f_e",
            Quantity::VehiclePose => "vehicle_pose",
            Quantity::VehicleTwist => "vehicle_twist",
            Quantity::VehiclePosition => "vehicle_position",
            Quantity::VehicleSpeed => "vehicle_speed",
            Quantity::VehicleAngularSpeed => "vehicle_angular_speed",
            Quantity::ObswTorque => "tau_hat",
            Quantity::ObswWrench => "f_b_hat",
            Quantity::Torque => "tau",
            Quantity::TorqueRate => "tau_rate",
            Quantity::VehicleWrench => "vehicle_wrench",
            Quantity::VehicleSetpointPosition => "vehicle_setpoint_position",
            Quantity::VehicleSetpointSpeed => "vehicle_setpoint_speed",
            Quantity::VehicleSetpointAngularSpeed => "vehicle_setpoint_angular_speed",
            Quantity::VehicleSetpointRate => "vehicle_setpoint_rate",
            Quantity::VehicleSetpointAngularRate => "vehicle_setpoint_angular_rate",
            Quantity::MomentumJump => "momentum_jump",
            Quantity::Period => "period",
            Quantity::Timestamp => "timestamp",
            Quantity::Hls => "hls",
        }
    }

    /// A description for messages: "measured joint position", …
    pub fn description(&self) -> &'static str {
        match self {
            Quantity::JointPosition => "measured joint position",
            Quantity::JointVelocity => "measured joint velocity",
            Quantity::MeasuredWrench => "measured external wrench",
            Quantity::VehiclePose => "measured vehicle pose",
            Quantity::VehicleTwist => "measured vehicle twist",
            Quantity::VehiclePosition => "measured vehicle position",
            Quantity::VehicleSpeed => "measured vehicle linear speed",
            Quantity::VehicleAngularSpeed => "measured vehicle angular speed",
            Quantity::ObswTorque => "OBSW joint torque",
            Quantity::ObswWrench => "OBSW spacecraft wrench",
            Quantity::Torque => "commanded joint torque",
            Quantity::TorqueRate => "commanded joint torque rate",
            Quantity::VehicleWrench => "commanded vehicle wrench",
            Quantity::VehicleSetpointPosition => "vehicle set-point position",
            Quantity::VehicleSetpointSpeed => "vehicle set-point linear speed",
            Quantity::VehicleSetpointAngularSpeed => "vehicle set-point angular speed",
            Quantity::VehicleSetpointRate => "vehicle set-point rate",
            Quantity::VehicleSetpointAngularRate => "vehicle set-point angular rate",
            Quantity::MomentumJump => "momentum-map jump beyond the applied wrench",
            Quantity::Period => "control period",
            Quantity::Timestamp => "measurement timestamp",
            Quantity::Hls => "HLS step",
        }
    }

    /// The unit of its values.
    pub fn unit(&self) -> &'static str {
        match self {
            Quantity::JointPosition => "rad",
            Quantity::JointVelocity => "rad/s",
            Quantity::MeasuredWrench | Quantity::ObswWrench | Quantity::VehicleWrench => "N, N m",
            Quantity::VehiclePose | Quantity::VehiclePosition => "m",
            Quantity::VehicleSetpointPosition => "m",
            Quantity::VehicleTwist => "m/s, rad/s",
            Quantity::VehicleSpeed | Quantity::VehicleSetpointSpeed => "m/s",
            Quantity::VehicleSetpointRate => "m/s",
            Quantity::VehicleSetpointAngularRate => "rad/s",
            Quantity::VehicleAngularSpeed | Quantity::VehicleSetpointAngularSpeed => "rad/s",
            Quantity::ObswTorque | Quantity::Torque => "N m",
            Quantity::TorqueRate => "N m/s",
            Quantity::MomentumJump => "N s, N m s",
            Quantity::Period | Quantity::Timestamp => "s",
            Quantity::Hls => "",
        }
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.description())
    }
}

/// Why the supervisor stopped the HLS.
///
/// Every variant names the [`Quantity`]; [`Fault::value`] and [`Fault::limit`] give the
/// offending value and the limit it crossed (NaN where there is none).
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// A NaN or infinite number.
    NonFinite {
        /// The quantity.
        quantity: Quantity,
        /// Its index (joint, axis or wrench component).
        index: usize,
        /// The value (NaN or ±∞).
        value: f64,
    },
    /// A value beyond its limit. `limit` is the bound crossed (signed, for a lower bound).
    Limit {
        /// The quantity.
        quantity: Quantity,
        /// Its index (joint or axis; 0 for a norm).
        index: usize,
        /// The value.
        value: f64,
        /// The limit it crossed.
        limit: f64,
    },
    /// An input of the wrong length.
    Dimension {
        /// The quantity.
        quantity: Quantity,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A measurement timestamp equal to the previous one: the measurement did not advance.
    Stale {
        /// The timestamp.
        t: f64,
        /// The previous one.
        previous: f64,
    },
    /// A measurement timestamp before the previous one.
    OutOfOrder {
        /// The timestamp.
        t: f64,
        /// The previous one.
        previous: f64,
    },
    /// The supervised HLS step returned an error.
    Hls(Error),
}

impl Fault {
    /// The quantity the fault is about.
    pub fn quantity(&self) -> Quantity {
        match self {
            Fault::NonFinite { quantity, .. }
            | Fault::Limit { quantity, .. }
            | Fault::Dimension { quantity, .. } => *quantity,
            Fault::Stale { .. } | Fault::OutOfOrder { .. } => Quantity::Timestamp,
            Fault::Hls(_) => Quantity::Hls,
        }
    }

    /// The index, where one is relevant.
    pub fn index(&self) -> Option<usize> {
        match self {
            Fault::NonFinite { index, .. } | Fault::Limit { index, .. } => Some(*index),
            _ => None,
        }
    }

    /// The offending value (the length for a dimension fault, the timestamp for a timing
    /// fault; NaN for an HLS error).
    pub fn value(&self) -> f64 {
        match self {
            Fault::NonFinite { value, .. } | Fault::Limit { value, .. } => *value,
            Fault::Dimension { got, .. } => *got as f64,
            Fault::Stale { t, .. } | Fault::OutOfOrder { t, .. } => *t,
            Fault::Hls(_) => f64::NAN,
        }
    }

    /// The limit crossed (the expected length, the previous timestamp; NaN where none).
    pub fn limit(&self) -> f64 {
        match self {
            Fault::Limit { limit, .. } => *limit,
            Fault::Dimension { expected, .. } => *expected as f64,
            Fault::Stale { previous, .. } | Fault::OutOfOrder { previous, .. } => *previous,
            Fault::NonFinite { .. } | Fault::Hls(_) => f64::NAN,
        }
    }

    /// The fault as the error of a refused `clear_fault` or `reset` (the condition persists).
    pub(crate) fn persists(&self) -> Error {
        Error::SafetyFaultPersists {
            quantity: self.quantity().description(),
            index: self.index().unwrap_or(0),
            value: self.value(),
            limit: self.limit(),
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::NonFinite {
                quantity,
                index,
                value,
            } => write!(
                f,
                "{} [{}] ({}) is not finite: {value}",
                quantity.description(),
                index,
                quantity.name()
            ),
            Fault::Limit {
                quantity,
                index,
                value,
                limit,
            } => write!(
                f,
                "{} [{}] ({}) = {value} {unit} is beyond its limit {limit} {unit}",
                quantity.description(),
                index,
                quantity.name(),
                unit = quantity.unit()
            ),
            Fault::Dimension {
                quantity,
                expected,
                got,
            } => write!(
                f,
                "{} ({}) has length {got}, expected {expected}",
                quantity.description(),
                quantity.name()
            ),
            Fault::Stale { t, previous } => write!(
                f,
                "stale measurement: timestamp {t} s does not advance past the previous {previous} s"
            ),
            Fault::OutOfOrder { t, previous } => write!(
                f,
                "out-of-order measurement: timestamp {t} s is before the previous {previous} s"
            ),
            Fault::Hls(e) => write!(f, "the HLS step failed: {e}"),
        }
    }
}
