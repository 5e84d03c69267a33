//! The facility end of the vehicle link: every interface cycle (e.g. 4 ms, every few arm
//! cycles), the simulated vehicle's measured pose goes out as `<Rob>` and the HLS's `<Sen>`
//! echoing its `IPOC` is the vehicle's set-point, as a KR 120 under RSI takes it.
//!
//! The facility learns the HLS's address from its opening `<Sen>` (`IPOC` 0); the states
//! count `IPOC` from 1. A cycle without its answer holds the last set-point: a pose moves on
//! along its twist (what the vehicle's interface does with a held sample), a wrench stays.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use orbhls_core::spatial::exp_se3;
use orbhls_core::Se3;

use super::codec::{
    Arrival, LinkCounters, SeqTracker, VehicleCommand, VehicleSetpoint, VehicleState,
};
use super::netem::{Impairer, NetFaultCounts, NetFaults};
use super::socket::{nonblocking, recv_from_until, recv_until, RECV_BUFFER};
use super::timing::{LinkSummary, LinkTiming};
use crate::error::{Result, SimError};
use crate::plant::Actuation;

/// The facility end of the vehicle link for one session.
pub struct VehicleServe {
    sock: UdpSocket,
    peer: SocketAddr,
    period: f64,
    ratio: usize,
    buf: Vec<u8>,
    tx: Vec<u8>,
    tracker: SeqTracker,
    counters: LinkCounters,
    timing: LinkTiming,
    impair: Impairer,
    cycles: u64,
    missed_cycles: u64,
    in_row: usize,
}

impl VehicleServe {
    /// Waits on the bound `sock` for the HLS's opening `<Sen>` (within `wait`), for interface
    /// cycles of `ratio` control periods of `dt`. The faults act on the states sent and the
    /// answers received (jitter on the arm link only).
    pub fn open(
        sock: UdpSocket,
        ratio: usize,
        dt: f64,
        faults: NetFaults,
        fault_seed: u64,
        wait: Duration,
    ) -> Result<Self> {
        nonblocking(&sock, "vehicle")?;
        let mut buf = vec![0; RECV_BUFFER];
        let until = Instant::now() + wait;
        let peer = loop {
            let Some((len, from)) = recv_from_until(&sock, &mut buf, until) else {
                return Err(SimError::link(
                    "vehicle",
                    format!(
                        "no opening <Sen> from the HLS within {:.1} s",
                        wait.as_secs_f64()
                    ),
                ));
            };
            if matches!(VehicleCommand::decode(&buf[..len]), Ok(c) if c.ipoc == 0) {
                break from;
            }
        };
        let period = dt * ratio as f64;
        Ok(Self {
            sock,
            peer,
            period,
            ratio,
            buf,
            tx: vec![0; RECV_BUFFER],
            tracker: SeqTracker::new(),
            counters: LinkCounters::default(),
            timing: LinkTiming::new(period),
            impair: Impairer::new(
                NetFaults {
                    jitter_us: 0,
                    ..faults
                },
                fault_seed ^ 0x0056_4548_4943_4c45,
            ),
            cycles: 0,
            missed_cycles: 0,
            in_row: 0,
        })
    }

    /// The `IPOC` of the interface cycle that starts at arm cycle `k`, if one does.
    pub fn ipoc_at(&self, k: usize) -> Option<u64> {
        ipoc_at(k, self.ratio)
    }

    /// Sends the state of cycle `ipoc`: the measured pose, stamped `stamp_ns`.
    pub fn send_state(&mut self, ipoc: u64, stamp_ns: u64, pose: Se3) -> Result<Instant> {
        let m = VehicleState {
            ipoc,
            stamp_ns,
            pose,
        };
        let len = m
            .encode(&mut self.tx)
            .map_err(|e| SimError::link("vehicle", e.to_string()))?;
        self.impair.send(&self.sock, self.peer, &self.tx[..len]);
        self.cycles += 1;
        Ok(Instant::now())
    }

    /// Waits until `window` for the answer to `ipoc` (sent at `sent`) and applies it to
    /// `act`, or holds the last set-point; returns the interface cycles missed in a row.
    pub fn take_answer(
        &mut self,
        ipoc: u64,
        sent: Instant,
        window: Instant,
        act: &mut Actuation,
    ) -> usize {
        while let Some(len) = recv_until(&self.sock, &mut self.buf, window) {
            if self.impair.drop_incoming() {
                continue;
            }
            let c = match VehicleCommand::decode(&self.buf[..len]) {
                Ok(c) => c,
                Err(e) => {
                    self.counters.bad(&e);
                    continue;
                }
            };
            let a = self.tracker.classify(c.ipoc as u32);
            self.counters.arrival(a);
            match a {
                Arrival::Duplicate | Arrival::Stale => {}
                _ if c.ipoc == ipoc => {
                    self.timing.answered(sent.elapsed());
                    self.counters.answered += 1;
                    apply(&c.setpoint, act);
                    self.in_row = 0;
                    return 0;
                }
                _ => self.counters.late += 1,
            }
        }
        self.hold(act);
        self.missed_cycles += 1;
        self.in_row += 1;
        self.in_row
    }

    /// A missed answer: the held pose set-point moves on along its twist.
    fn hold(&self, act: &mut Actuation) {
        let step = exp_se3(&(act.vehicle_twist * self.period));
        act.vehicle_pose = act.vehicle_pose.compose(&step);
    }

    /// What the injected faults did.
    pub fn injected(&self) -> NetFaultCounts {
        self.impair.counts()
    }

    /// The link's statistics.
    pub fn summary(&self) -> LinkSummary {
        self.timing.summary(
            "vehicle",
            self.peer.to_string(),
            self.cycles,
            self.missed_cycles,
            self.counters,
        )
    }
}

/// The `IPOC` of the interface cycle of `ratio` arm cycles that starts at arm cycle `k`, if
/// one does: `k / ratio + 1` (0 is the HLS's opening `<Sen>`).
pub(crate) fn ipoc_at(k: usize, ratio: usize) -> Option<u64> {
    let j = k.checked_div(ratio)?;
    (j * ratio == k).then_some(j as u64 + 1)
}

/// Writes a received set-point into the vehicle's part of `act`.
fn apply(s: &VehicleSetpoint, act: &mut Actuation) {
    match *s {
        VehicleSetpoint::Pose(g) => {
            act.vehicle_pose = g;
            act.vehicle_twist = Default::default();
        }
        VehicleSetpoint::PoseTwist(g, v) => {
            act.vehicle_pose = g;
            act.vehicle_twist = v;
        }
        VehicleSetpoint::Wrench(f) => act.vehicle_wrench = f,
    }
}
