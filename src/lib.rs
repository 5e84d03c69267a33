//! # orbhls
//!
//! Hardware-in-the-loop simulation of orbital robots on on-ground facility manipulators,
//! after Mishra et al., "Inertia-decoupled equations for hardware-in-the-loop simulation of an
//! orbital robot with external forces". This facade re-exports the dynamics core
//! ([`orbhls_core`], at the top level) and the simulated facility ([`sim`]).
#![warn(missing_docs)]

pub use orbhls_core::*;
pub use orbhls_sim as sim;
