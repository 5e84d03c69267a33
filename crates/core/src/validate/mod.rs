//! The input checks, written once: every HLS step, the safety supervisor and the algorithms
//! check their inputs here.
//!
//! A check returns a [`Violation`] (quantity, index, value, limit), which converts into the
//! core's [`Error`](crate::Error) with `?` and into the supervisor's
//! [`Fault`](crate::safety::Fault). [`Validator`] holds what one facility's checks need (its
//! joint count and limits); [`check_len`] and [`check_finite`] check one argument.

mod quantity;
mod violation;

pub use quantity::Quantity;
pub use violation::Violation;

use nalgebra::DVector;

use crate::hls::{FacilityCommand, Measurement, ObswCommand};
use crate::model::Model;
use crate::spatial::{Force, Motion, Se3};

/// Result of a check.
pub type Check = std::result::Result<(), Violation>;

/// Checks that `x` has length `expected`.
#[inline]
pub fn check_len(quantity: impl Into<Quantity>, x: &[f64], expected: usize) -> Check {
    if x.len() == expected {
        Ok(())
    } else {
        Err(Violation::Dimension {
            quantity: quantity.into(),
            expected,
            got: x.len(),
        })
    }
}

/// Checks that every entry of `x` is finite.
#[inline]
pub fn check_finite(quantity: impl Into<Quantity>, x: &[f64]) -> Check {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Violation::NonFinite {
            quantity: quantity.into(),
            index,
            value: x[index],
        }),
    }
}

/// Checks that the rotation and translation of `g` are finite (index: 9 rotation entries
/// column by column, then 3 translation entries).
pub fn check_pose(quantity: Quantity, g: &Se3) -> Check {
    check_finite(quantity, g.rot.as_slice())?;
    check_finite(quantity, g.trans.as_slice()).map_err(|v| match v {
        Violation::NonFinite {
            quantity,
            index,
            value,
        } => Violation::NonFinite {
            quantity,
            index: index + 9,
            value,
        },
        v => v,
    })
}

/// Checks that a wrench is finite (index: force first).
pub fn check_force(quantity: Quantity, f: &Force) -> Check {
    let mut c = [0.0; 6];
    f.write_to(&mut c);
    check_finite(quantity, &c)
}

/// Checks that a twist is finite (index: linear first).
pub fn check_motion(quantity: Quantity, m: &Motion) -> Check {
    let mut c = [0.0; 6];
    m.write_to(&mut c);
    check_finite(quantity, &c)
}

/// Checks that every part of a facility command is finite.
pub fn check_facility_command(cmd: &FacilityCommand) -> Check {
    check_finite(Quantity::Torque, cmd.tau.as_slice())?;
    check_force(Quantity::VehicleWrench, &cmd.vehicle_wrench)?;
    check_pose(Quantity::VehicleSetpointPosition, &cmd.vehicle_pose)?;
    check_motion(Quantity::VehicleSetpointSpeed, &cmd.vehicle_twist)
}

/// The input checks of one facility: the measured joints against its URDF limits (within a
/// band), the OBSW command and the time step, the initial state of a reset.
#[derive(Clone, Debug)]
pub struct Validator {
    lower: DVector<f64>,
    upper: DVector<f64>,
    band_lower: DVector<f64>,
    band_upper: DVector<f64>,
    velocity: Option<DVector<f64>>,
    needs_vehicle: bool,
}

impl Validator {
    /// The checks for `facility`'s joints, with the allowed band of each measured joint
    /// position `[lower − widen, upper + widen]` (a negative `widen` narrows it); a vehicle
    /// measurement is required when `needs_vehicle`.
    pub fn new(facility: &Model, widen: f64, needs_vehicle: bool) -> Self {
        let limits = facility.limits();
        let n = limits.len();
        let lower = DVector::from_iterator(n, limits.iter().map(|l| l.lower));
        let upper = DVector::from_iterator(n, limits.iter().map(|l| l.upper));
        Self {
            band_lower: lower.add_scalar(-widen),
            band_upper: upper.add_scalar(widen),
            lower,
            upper,
            velocity: None,
            needs_vehicle,
        }
    }

    /// Also checks `|q̇|` against these limits (one per joint).
    pub fn with_velocity_limits(mut self, velocity: DVector<f64>) -> Self {
        self.velocity = Some(velocity);
        self
    }

    /// Number of joints.
    #[inline]
    pub fn nq(&self) -> usize {
        self.lower.len()
    }

    /// Whether a vehicle measurement is required.
    #[inline]
    pub fn needs_vehicle(&self) -> bool {
        self.needs_vehicle
    }

    /// One period's measurement: lengths, NaN/∞ (joints, F/T wrench, vehicle), the vehicle's
    /// presence where needed, and the joints against their band (and speed limits).
    pub fn measurement(&self, m: &Measurement) -> Check {
        let n = self.nq();
        check_len(Quantity::JointPosition, m.q, n)?;
        check_len(Quantity::JointVelocity, m.qd, n)?;
        check_finite(Quantity::JointPosition, m.q)?;
        check_finite(Quantity::JointVelocity, m.qd)?;
        check_force(Quantity::MeasuredWrench, &m.f_e)?;
        match &m.vehicle {
            Some(v) => {
                check_pose(Quantity::VehiclePose, &v.pose)?;
                check_motion(Quantity::VehicleTwist, &v.twist)?;
            }
            None if self.needs_vehicle => return Err(Violation::Missing(Quantity::VehiclePose)),
            None => {}
        }
        self.joints(m.q, m.qd)
    }

    /// Joint positions against their band, and velocities against their limits where set
    /// (lengths already checked).
    pub fn joints(&self, q: &[f64], qd: &[f64]) -> Check {
        for i in 0..self.nq() {
            let (lo, hi) = (self.band_lower[i], self.band_upper[i]);
            if q[i] < lo || q[i] > hi {
                return Err(Violation::JointRange {
                    index: i,
                    value: q[i],
                    lower: self.lower[i],
                    upper: self.upper[i],
                    allowed: if q[i] < lo { lo } else { hi },
                });
            }
        }
        let Some(velocity) = &self.velocity else {
            return Ok(());
        };
        for i in 0..self.nq() {
            if qd[i].abs() > velocity[i] {
                return Err(Violation::Limit {
                    quantity: Quantity::JointVelocity,
                    index: i,
                    value: qd[i],
                    limit: velocity[i].copysign(qd[i]),
                });
            }
        }
        Ok(())
    }

    /// The OBSW command and the time step (`dt` positive and finite).
    pub fn command(&self, c: &ObswCommand, dt: f64) -> Check {
        check_len(Quantity::ObswTorque, c.tau_hat, self.nq())?;
        check_finite(Quantity::ObswTorque, c.tau_hat)?;
        check_force(Quantity::ObswWrench, &c.f_b_hat)?;
        check_period(dt)
    }

    /// The initial state of a reset: lengths and NaN/∞ (its joints are not held to their
    /// limits: the orbital robot may start anywhere the facility can).
    pub fn initial_state(&self, q: &[f64], qd: &[f64], g_b: &Se3, v_b: &Motion) -> Check {
        let n = self.nq();
        check_len(Quantity::JointPosition, q, n)?;
        check_len(Quantity::JointVelocity, qd, n)?;
        check_finite(Quantity::JointPosition, q)?;
        check_finite(Quantity::JointVelocity, qd)?;
        check_pose(Quantity::BasePose, g_b)?;
        check_motion(Quantity::BaseTwist, v_b)
    }
}

/// A control period `dt`: finite and positive.
pub fn check_period(dt: f64) -> Check {
    if !dt.is_finite() {
        return Err(Violation::NonFinite {
            quantity: Quantity::Period,
            index: 0,
            value: dt,
        });
    }
    if dt <= 0.0 {
        return Err(Violation::Limit {
            quantity: Quantity::Period,
            index: 0,
            value: dt,
            limit: 0.0,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use crate::safety::Fault;

    #[test]
    fn one_violation_reads_as_an_error_and_as_a_fault() {
        let v = check_len(Quantity::JointPosition, &[0.0; 6], 7).unwrap_err();
        assert_eq!(
            Error::from(v),
            Error::Dimension {
                what: "q",
                expected: 7,
                got: 6
            }
        );
        assert_eq!(
            Fault::from(v),
            Fault::Dimension {
                quantity: Quantity::JointPosition,
                expected: 7,
                got: 6
            }
        );
        let v = check_finite("v", &[0.0, f64::INFINITY]).unwrap_err();
        assert_eq!(
            Error::from(v),
            Error::NonFinite {
                what: "v",
                index: 1
            }
        );
        assert!(matches!(
            Error::from(check_period(-1e-3).unwrap_err()),
            Error::OutOfRange { what: "dt", .. }
        ));
        assert!(matches!(
            Fault::from(check_period(f64::NAN).unwrap_err()),
            Fault::NonFinite {
                quantity: Quantity::Period,
                ..
            }
        ));
        let mut g = Se3::identity();
        g.trans.y = f64::NAN;
        assert!(matches!(
            check_pose(Quantity::VehiclePose, &g),
            Err(Violation::NonFinite { index: 10, .. })
        ));
    }
}
