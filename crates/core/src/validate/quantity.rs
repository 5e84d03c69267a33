//! What an input check is about: the supervised and checked quantities.

use std::fmt;

/// The quantity an input check (or a supervisor fault) is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// An argument of an algorithm, by its name (`"q"`, `"v"`, `"tau"`, …).
    Argument(&'static str),
    /// The initial spacecraft pose `g_b` given to a reset.
    BasePose,
    /// The initial spacecraft body twist `V_b` given to a reset.
    BaseTwist,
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
            Quantity::Argument(name) => name,
            Quantity::BasePose => "g_b",
            Quantity::BaseTwist => "v_b",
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
            Quantity::Argument(name) => name,
            Quantity::BasePose => "initial base pose",
            Quantity::BaseTwist => "initial base twist",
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
            Quantity::Argument(_) => "",
            Quantity::BasePose => "m",
            Quantity::BaseTwist => "m/s, rad/s",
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

impl From<&'static str> for Quantity {
    /// An algorithm's argument by its name.
    fn from(name: &'static str) -> Self {
        Quantity::Argument(name)
    }
}
