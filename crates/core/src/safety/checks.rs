//! The supervisor's checks beyond an HLS's own: timing, the vehicle's workspace and speeds,
//! and the wrapped HLS's command (limits, rates, set-points). Measurement and OBSW command go
//! through the same [`Validator`] as every HLS.

use nalgebra::DVector;

use crate::hls::{FacilityCommand, Measurement, ObswCommand};
use crate::model::Model;
use crate::safety::{Fault, SafetyConfig};
use crate::spatial::{log_so3, Motion, Se3};
use crate::validate::{check_facility_command, check_len, Quantity, Validator, Violation};

pub(super) type Check = std::result::Result<(), Fault>;

fn limit(quantity: Quantity, index: usize, value: f64, limit: f64) -> Fault {
    Fault::Limit {
        quantity,
        index,
        value,
        limit,
    }
}

/// The limits, per joint, and the state of the rate checks.
#[derive(Clone, Debug)]
pub(super) struct Checker {
    pub config: SafetyConfig,
    pub validator: Validator,
    pub effort: DVector<f64>,
    /// The facility is a vehicle-manipulator (its pose is measured).
    pub vehicle: bool,
    /// The vehicle takes pose set-points (M3, P1): they are checked.
    pub setpoints: bool,
    pub prev_tau: DVector<f64>,
    pub has_prev_tau: bool,
    pub prev_setpoint: Option<Se3>,
    pub last_t: Option<f64>,
}

impl Checker {
    /// The checks of `facility` (its URDF limits scaled by `config`).
    pub fn new(facility: &Model, config: SafetyConfig, setpoints: bool) -> Self {
        let n = facility.limits().len();
        let velocity = config.velocity_limits(facility);
        let effort = config.torque_limits(facility);
        let vehicle = facility.is_floating();
        let validator = Validator::new(facility, -config.position_margin, vehicle)
            .with_velocity_limits(velocity);
        Self {
            config,
            validator,
            effort,
            vehicle,
            setpoints: vehicle && setpoints,
            prev_tau: DVector::zeros(n),
            has_prev_tau: false,
            prev_setpoint: None,
            last_t: None,
        }
    }

    pub fn n(&self) -> usize {
        self.validator.nq()
    }

    pub fn timing(&self, t: Option<f64>, dt: f64) -> Check {
        let max = self.config.max_period;
        crate::validate::check_period(dt)?;
        if dt > max {
            return Err(limit(Quantity::Period, 0, dt, max));
        }
        let Some(t) = t else { return Ok(()) };
        if !t.is_finite() {
            return Err(Violation::NonFinite {
                quantity: Quantity::Timestamp,
                index: 0,
                value: t,
            }
            .into());
        }
        if let Some(previous) = self.last_t {
            if t < previous {
                return Err(Fault::OutOfOrder { t, previous });
            }
            if t == previous {
                return Err(Fault::Stale { t, previous });
            }
            if t - previous > max {
                return Err(limit(Quantity::Period, 0, t - previous, max));
            }
        }
        Ok(())
    }

    pub fn workspace(&self, quantity: Quantity, p: &[f64]) -> Check {
        let c = &self.config;
        for i in 0..3 {
            if p[i] < c.workspace_min[i] {
                return Err(limit(quantity, i, p[i], c.workspace_min[i]));
            }
            if p[i] > c.workspace_max[i] {
                return Err(limit(quantity, i, p[i], c.workspace_max[i]));
            }
        }
        Ok(())
    }

    fn speeds(&self, lin: Quantity, ang: Quantity, m: &Motion) -> Check {
        let c = &self.config;
        let (v, w) = (m.lin.norm(), m.ang.norm());
        if v > c.vehicle_speed_limit {
            return Err(limit(lin, 0, v, c.vehicle_speed_limit));
        }
        if w > c.vehicle_angular_speed_limit {
            return Err(limit(ang, 0, w, c.vehicle_angular_speed_limit));
        }
        Ok(())
    }

    /// The measured joints and vehicle.
    pub fn measurement(&self, m: &Measurement) -> Check {
        self.validator.measurement(m)?;
        if let (true, Some(v)) = (self.vehicle, &m.vehicle) {
            self.workspace(Quantity::VehiclePosition, v.pose.trans.as_slice())?;
            self.speeds(
                Quantity::VehicleSpeed,
                Quantity::VehicleAngularSpeed,
                &v.twist,
            )?;
        }
        Ok(())
    }

    /// The OBSW command.
    pub fn command(&self, c: &ObswCommand, dt: f64) -> Check {
        Ok(self.validator.command(c, dt)?)
    }

    /// The facility command of the wrapped HLS.
    pub fn output(&self, cmd: &FacilityCommand, dt: f64) -> Check {
        let n = self.n();
        let tau = cmd.tau.as_slice();
        check_len(Quantity::Torque, tau, n)?;
        check_facility_command(cmd)?;
        for i in 0..n {
            if tau[i].abs() > self.effort[i] {
                return Err(limit(
                    Quantity::Torque,
                    i,
                    tau[i],
                    self.effort[i].copysign(tau[i]),
                ));
            }
        }
        if self.has_prev_tau {
            let max = self.config.torque_rate_limit;
            for i in 0..n {
                let rate = (tau[i] - self.prev_tau[i]) / dt;
                if rate.abs() > max {
                    return Err(limit(Quantity::TorqueRate, i, rate, max.copysign(rate)));
                }
            }
        }
        if self.setpoints {
            self.setpoint(&cmd.vehicle_pose, &cmd.vehicle_twist, dt)?;
        }
        Ok(())
    }

    /// A vehicle set-point: workspace, speeds, and its rates from the previous one.
    fn setpoint(&self, pose: &Se3, twist: &Motion, dt: f64) -> Check {
        let p = pose.trans;
        self.workspace(Quantity::VehicleSetpointPosition, p.as_slice())?;
        self.speeds(
            Quantity::VehicleSetpointSpeed,
            Quantity::VehicleSetpointAngularSpeed,
            twist,
        )?;
        let Some(prev) = &self.prev_setpoint else {
            return Ok(());
        };
        let rate = (p - prev.trans).norm() / dt;
        let max = self.config.vehicle_setpoint_rate_limit;
        if rate > max {
            return Err(limit(Quantity::VehicleSetpointRate, 0, rate, max));
        }
        let turn = log_so3(&(prev.rot.transpose() * pose.rot)).norm();
        let rate = turn / dt;
        let max = self.config.vehicle_setpoint_angular_rate_limit;
        if rate > max {
            return Err(limit(Quantity::VehicleSetpointAngularRate, 0, rate, max));
        }
        Ok(())
    }

    /// The initial state of a reset: lengths, finiteness, the joints' limits, and for a
    /// vehicle facility `g_b` in the workspace.
    pub fn initial_state(&self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Check {
        self.validator.initial_state(q, qd, g_b, v_b)?;
        self.validator.joints(q, qd)?;
        if self.vehicle {
            self.workspace(Quantity::VehiclePosition, g_b.trans.as_slice())?;
        }
        Ok(())
    }
}
