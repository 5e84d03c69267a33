//! A failed input check, and how it reads as the core's [`Error`] or the supervisor's
//! [`Fault`].

use std::fmt;

use crate::error::Error;
use crate::safety::Fault;
use crate::validate::Quantity;

/// What an input check found: the quantity, the index, the value and the limit.
///
/// Converts into the core's [`Error`] (an HLS step refuses the input) and into the supervisor's
/// [`Fault`] (the supervisor latches it), so that every check is written once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Violation {
    /// An input of the wrong length.
    Dimension {
        /// The quantity.
        quantity: Quantity,
        /// The expected length.
        expected: usize,
        /// The given length.
        got: usize,
    },
    /// A NaN or infinite number.
    NonFinite {
        /// The quantity.
        quantity: Quantity,
        /// The first offending component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A value beyond its limit (`limit` signed, for a lower bound).
    Limit {
        /// The quantity.
        quantity: Quantity,
        /// Its index (joint or axis; 0 for a norm or a scalar).
        index: usize,
        /// The value.
        value: f64,
        /// The limit crossed.
        limit: f64,
    },
    /// A measured joint position outside its allowed band: the URDF limits `[lower, upper]`
    /// widened by the HLS's tolerance, or narrowed by the supervisor's margin.
    JointRange {
        /// The joint's index in `q`.
        index: usize,
        /// The measured value.
        value: f64,
        /// The URDF lower limit.
        lower: f64,
        /// The URDF upper limit.
        upper: f64,
        /// The edge of the allowed band that the value crosses.
        allowed: f64,
    },
    /// An input the check needs was not given (the vehicle measurement of M2, M3, P1 on a
    /// vehicle).
    Missing(Quantity),
}

impl Violation {
    /// The quantity the violation is about.
    pub fn quantity(&self) -> Quantity {
        match self {
            Violation::Dimension { quantity, .. }
            | Violation::NonFinite { quantity, .. }
            | Violation::Limit { quantity, .. }
            | Violation::Missing(quantity) => *quantity,
            Violation::JointRange { .. } => Quantity::JointPosition,
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", Error::from(*self))
    }
}

impl From<Violation> for Error {
    fn from(v: Violation) -> Self {
        match v {
            Violation::Dimension {
                quantity,
                expected,
                got,
            } => Error::Dimension {
                what: quantity.name(),
                expected,
                got,
            },
            Violation::NonFinite {
                quantity: Quantity::Period,
                value,
                ..
            }
            | Violation::Limit {
                quantity: Quantity::Period,
                value,
                ..
            } => Error::OutOfRange {
                what: "dt",
                value,
                reason: "the time step must be positive and finite",
            },
            Violation::NonFinite {
                quantity, index, ..
            } => Error::NonFinite {
                what: quantity.name(),
                index,
            },
            Violation::Limit {
                quantity, value, ..
            } => Error::OutOfRange {
                what: quantity.name(),
                value,
                reason: "beyond its limit",
            },
            Violation::JointRange {
                index,
                value,
                lower,
                upper,
                ..
            } => Error::JointLimit {
                index,
                value,
                lower,
                upper,
            },
            Violation::Missing(Quantity::VehiclePose | Quantity::VehicleTwist) => {
                Error::Missing("vehicle pose and twist")
            }
            Violation::Missing(quantity) => Error::Missing(quantity.name()),
        }
    }
}

impl From<Violation> for Fault {
    fn from(v: Violation) -> Self {
        match v {
            Violation::Dimension {
                quantity,
                expected,
                got,
            } => Fault::Dimension {
                quantity,
                expected,
                got,
            },
            Violation::NonFinite {
                quantity,
                index,
                value,
            } => Fault::NonFinite {
                quantity,
                index,
                value,
            },
            Violation::Limit {
                quantity,
                index,
                value,
                limit,
            } => Fault::Limit {
                quantity,
                index,
                value,
                limit,
            },
            Violation::JointRange {
                index,
                value,
                allowed,
                ..
            } => Fault::Limit {
                quantity: Quantity::JointPosition,
                index,
                value,
                limit: allowed,
            },
            Violation::Missing(quantity) => Fault::Dimension {
                quantity,
                expected: 1,
                got: 0,
            },
        }
    }
}
