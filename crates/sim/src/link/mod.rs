//! The HLS on the wire: the facility and OBSW links over UDP, as labs wire them.
//!
//! - [`codec`]: the packets of the arm link (FRI-like, binary), the vehicle link (RSI-like,
//!   XML) and the OBSW link, specified in `docs/protocol.md`; no allocation, no panic;
//! - [`RemoteFacility`]: the HLS end of the arm link, a [`Facility`](crate::facility::Facility)
//!   for the control loop; [`serve`]: the simulated facility's end, the clock master in
//!   real time; the vehicle link's two ends, [`VehicleLink`] (joined to a
//!   [`RemoteFacility`]) and [`VehicleServe`];
//! - [`RemoteObsw`]: the HLS end of the OBSW link, an [`Obsw`](crate::obsw::Obsw);
//!   [`serve_obsw`]: a scenario's example OBSW as its own process;
//! - [`NetFaults`]: seeded loss, duplication, reordering and jitter for tests;
//! - [`LinkSummary`]: answer rate, latency, jitter and packet counts of a session.
//!
//! The links carry no authentication: run them on an isolated lab network.

pub mod codec;
mod netem;
mod obsw_link;
mod remote;
mod serve;
mod socket;
mod timing;
mod vehicle_remote;
mod vehicle_serve;

pub use netem::{Impairer, NetFaultCounts, NetFaults};
pub use obsw_link::{serve_obsw, ObswLinkOptions, ObswServeSummary, RemoteObsw};
pub use remote::{ArmLinkOptions, RemoteFacility};
pub use serve::{serve, vehicle_ratio, FacilitySummary, ServeOptions};
pub use socket::{nonblocking, recv_from_until, recv_until, sleep_until, RECV_BUFFER};
pub use timing::{LinkPeriod, LinkSummary, LinkTiming, Spread};
pub use vehicle_remote::{VehicleCommandKind, VehicleLink, VehicleLinkOptions};
pub use vehicle_serve::VehicleServe;
