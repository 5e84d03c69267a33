//! The typed faults of the [`Supervisor`](super::Supervisor).

use std::fmt;

use crate::error::Error;
use crate::validate::Quantity;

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
