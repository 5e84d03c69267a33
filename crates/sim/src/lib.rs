//! # orbhls-sim
//!
//! A simulated on-ground facility for the HLS modalities of `orbhls-core`, and the scenarios
//! that exercise them:
//!
//! - [`plant`]: the facility manipulators (the fixed-base KUKA LWR-4, and the LWR-4 carried by
//!   a position-controlled or a wrench-controlled vehicle), whose true parameters differ from
//!   the HLS's models;
//! - [`sensors`]: encoders, velocity estimation, the F/T sensor, the vehicle's twist estimate
//!   and delays, all seeded;
//! - [`facility`]: the facility as the control loop drives it (the simulated one, or the
//!   HLS end of a facility link);
//! - [`contact`]: a compliant client structure and scripted pushes at the end-effector;
//! - [`energy`]: the orbital robot's kinetic energy and the work done on it;
//! - [`obsw`]: example on-board software controllers;
//! - [`reference`](mod@reference): the orbital robot alone, the truth every run is scored against;
//! - [`link`]: the wire codecs of the network links to the facility and the OBSW;
//! - [`analysis`]: the fixed-base M1 loop linearized at rest, its spectrum against the loop
//!   delay;
//! - [`scenario`]: TOML scenarios; [`run`]: the control loop; [`metrics`]: the summary;
//!   [`passivity`]: the passivity observer over a run; [`log`]: MCAP logs;
//! - [`realtime`]: real-time settings of a loop thread and its timing; [`budget`]: the step
//!   time of a modality at a control rate under those settings.
//!
//! Conventions are the core's: twists `[v; ω]` linear first, wrenches `[f; n]` force first,
//! body frames. The lab frame of a vehicle facility is the inertial frame of the orbital robot;
//! the fixed-base facility has no lab-fixed client (the spacecraft exists only in software).
// Unsafe code only in `realtime`, where it calls the C library (each block with its SAFETY).
#![deny(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the subscripts of the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod budget;
pub mod contact;
pub mod energy;
pub mod error;
pub mod facility;
pub mod integrator;
pub mod link;
pub mod log;
pub mod metrics;
pub mod obsw;
pub mod passivity;
pub mod plant;
pub mod realtime;
pub mod reference;
pub mod run;
pub mod scenario;
pub mod sensors;

pub use error::{Result, SimError};
