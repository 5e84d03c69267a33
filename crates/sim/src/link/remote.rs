//! The HLS end of the arm link: a [`Facility`] whose readings arrive over UDP from the
//! facility's controller (the clock master) and whose commands go back in the same cycle,
//! echoing the reading's sequence number.
//!
//! Period `k` waits for the reading of cycle `k` until its deadline: the arrival of the last
//! accepted reading plus the cycles since and a slack (a fraction of the period). A reading
//! that does not come by then is a missed cycle (the control loop answers it with the safe
//! command; [`ArmLinkOptions::watchdog`] in a row stop the run). A reading of a later cycle
//! is kept for its period (reordering); one of an earlier cycle is counted (late, duplicate
//! or out of order) and dropped; a packet that does not decode is counted by its class.
//!
//! On a vehicle facility the vehicle link ([`VehicleLink`]) joins it: at the periods that
//! start an interface cycle the vehicle's state is waited for until the same deadline (a
//! missed one is a watchdog event too) and answered after the arm's command; every period's
//! reading carries the link's estimate of the vehicle's pose and twist.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use orbhls_core::Force;

use super::codec::{
    encode_control, peek_header, ArmCommand, ArmState, Arrival, Kind, LinkCounters, SeqTracker,
};
use super::socket::{nonblocking, recv_until, RECV_BUFFER};
use super::timing::{LinkPeriod, LinkSummary, LinkTiming};
use super::vehicle_remote::VehicleLink;
use crate::contact::ContactStatus;
use crate::error::{Result, SimError};
use crate::facility::{Facility, Sensed, Truth};
use crate::integrator::IntegratorStats;
use crate::plant::{Actuation, PlantStats};
use crate::sensors::Reading;

/// How the HLS end of the arm link connects and waits.
#[derive(Clone, Copy, Debug)]
pub struct ArmLinkOptions {
    /// The facility's address.
    pub facility: SocketAddr,
    /// The local address to bind (port 0: any).
    pub bind: SocketAddr,
    /// Cycles in a row without a reading that stop the run.
    pub watchdog: usize,
    /// How long a reading may come after its expected arrival, as a fraction of the period.
    pub slack: f64,
    /// How long to wait for the facility's first reading.
    pub connect_timeout: Duration,
}

/// A received reading kept for its period.
struct Kept {
    seq: u32,
    stamp_ns: u64,
    at: Instant,
}

/// The HLS end of the arm link.
pub struct RemoteFacility {
    sock: UdpSocket,
    peer: SocketAddr,
    opts: ArmLinkOptions,
    dt: f64,
    steps: usize,
    rx: ArmState,
    state: ArmState,
    kept_state: ArmState,
    kept: Option<Kept>,
    cmd: ArmCommand,
    reading: Reading,
    stamp: f64,
    buf: Vec<u8>,
    out: Vec<u8>,
    seq: SeqTracker,
    counters: LinkCounters,
    timing: LinkTiming,
    last: Option<(u32, Instant)>,
    answer_for: Option<(u32, Instant)>,
    ended: bool,
    connected: bool,
    used: usize,
    missed_cycles: u64,
    period: LinkPeriod,
    vehicle: Option<VehicleLink>,
}

impl RemoteFacility {
    /// Connects to the facility for `steps` cycles of `n` joints at period `dt`: sends hello
    /// packets until the first reading arrives (within `connect_timeout`).
    pub fn connect(n: usize, dt: f64, steps: usize, opts: ArmLinkOptions) -> Result<Self> {
        let mut f = Self::new(n, dt, steps, opts)?;
        f.handshake()?;
        Ok(f)
    }

    /// As [`RemoteFacility::connect`], the hello deferred to the first period (so that the
    /// control loop is built before the facility's clock starts).
    pub fn new(n: usize, dt: f64, steps: usize, opts: ArmLinkOptions) -> Result<Self> {
        let sock = UdpSocket::bind(opts.bind)
            .map_err(|e| SimError::link("arm", format!("cannot bind {}: {e}", opts.bind)))?;
        nonblocking(&sock, "arm")?;
        Ok(Self {
            sock,
            peer: opts.facility,
            opts,
            dt,
            steps,
            rx: ArmState::new(n),
            state: ArmState::new(n),
            kept_state: ArmState::new(n),
            kept: None,
            cmd: ArmCommand::new(n),
            reading: Reading::new(n, false),
            stamp: 0.0,
            buf: vec![0; RECV_BUFFER],
            out: vec![0; RECV_BUFFER],
            seq: SeqTracker::new(),
            counters: LinkCounters::default(),
            timing: LinkTiming::new(dt),
            last: None,
            answer_for: None,
            ended: false,
            connected: false,
            used: 0,
            missed_cycles: 0,
            period: LinkPeriod::default(),
            vehicle: None,
        })
    }

    /// Joins the vehicle link (a vehicle facility): the readings carry the vehicle's
    /// estimated pose and twist, and the commands go to the vehicle too.
    pub fn with_vehicle(mut self, mut link: VehicleLink) -> Self {
        let n = self.reading.q.len();
        self.reading = Reading::new(n, true);
        self.reading.vehicle = Some(link.measurement(0));
        self.vehicle = Some(link);
        self
    }

    /// The local address.
    pub fn local_addr(&self) -> Option<SocketAddr> {
        self.sock.local_addr().ok()
    }

    /// The link's statistics so far.
    pub fn summary(&mut self) -> LinkSummary {
        let cycles = self.steps.min(self.used + self.missed_cycles as usize);
        self.timing.summary(
            "arm",
            self.peer.to_string(),
            cycles as u64,
            self.missed_cycles,
            self.counters,
        )
    }

    /// Hello packets every 20 ms until a reading arrives; the first is kept for its period.
    fn handshake(&mut self) -> Result<()> {
        self.connected = true;
        let until = Instant::now() + self.opts.connect_timeout;
        let n = self.rx.q.len() as u16;
        while Instant::now() < until {
            let len = encode_control(Kind::Hello, 0, n, 0, &mut self.out)
                .map_err(|e| SimError::link("arm", e.to_string()))?;
            self.sock
                .send_to(&self.out[..len], self.peer)
                .map_err(|e| SimError::link("arm", format!("cannot send to {}: {e}", self.peer)))?;
            if let Some(v) = self.vehicle.as_mut() {
                v.hello()?;
            }
            let step = (Instant::now() + Duration::from_millis(20)).min(until);
            while let Some(len) = recv_until(&self.sock, &mut self.buf, step) {
                let at = Instant::now();
                if let Some((0, stamp_ns)) = self.take(len, 0, at) {
                    self.kept = Some(Kept {
                        seq: 0,
                        stamp_ns,
                        at,
                    });
                    std::mem::swap(&mut self.state, &mut self.kept_state);
                    return Ok(());
                }
            }
        }
        Err(SimError::link(
            "arm",
            format!(
                "no reading from the facility at {} within {:.1} s",
                self.peer,
                self.opts.connect_timeout.as_secs_f64()
            ),
        ))
    }

    /// Decodes the packet of `len` bytes received at `at` while waiting for cycle `k`;
    /// returns the cycle and timestamp of a reading now held for its period (`state` for
    /// `k`, `kept_state` for a later one).
    fn take(&mut self, len: usize, k: u32, at: Instant) -> Option<(u32, u64)> {
        let bytes = self.buf.get(..len)?;
        let h = match self.rx.decode(bytes) {
            Ok(h) => h,
            Err(e) => {
                if matches!(peek_header(bytes), Ok(h) if h.kind == Kind::Bye) {
                    self.ended = true;
                } else {
                    self.counters.bad(&e);
                }
                return None;
            }
        };
        let arrival = self.seq.classify(h.seq);
        self.counters.arrival(arrival);
        if matches!(arrival, Arrival::Duplicate | Arrival::Stale) {
            return None;
        }
        if h.seq < k {
            // A cycle already given up.
            self.counters.late += 1;
            return None;
        }
        if h.seq == k {
            std::mem::swap(&mut self.rx, &mut self.state);
        } else {
            std::mem::swap(&mut self.rx, &mut self.kept_state);
            self.kept = Some(Kept {
                seq: h.seq,
                stamp_ns: h.stamp_ns,
                at,
            });
        }
        Some((h.seq, h.stamp_ns))
    }

    /// Waits for the reading of cycle `k`; true when it is in `state`. A reading of a later
    /// cycle gives this one up at once (it is kept for its own period), so that the HLS
    /// keeps up with the facility.
    fn wait_for(&mut self, k: u32) -> bool {
        if let Some(kept) = self.kept.take() {
            if kept.seq == k {
                std::mem::swap(&mut self.kept_state, &mut self.state);
                self.accept(k, kept.at, kept.stamp_ns);
                return true;
            }
            if kept.seq > k {
                self.kept = Some(kept);
                return false;
            }
            self.counters.late += 1;
        }
        let deadline = self.deadline(k);
        while let Some(len) = recv_until(&self.sock, &mut self.buf, deadline) {
            let at = Instant::now();
            match self.take(len, k, at) {
                Some((seq, stamp_ns)) if seq == k => {
                    self.accept(k, at, stamp_ns);
                    return true;
                }
                Some(_) => return false,
                None if self.ended => return false,
                None => {}
            }
        }
        false
    }

    /// The latest time the reading of cycle `k` is waited for: its expected arrival (the
    /// last accepted reading's plus the cycles since) and the slack, and never less than the
    /// slack from now, so that after a stall of the facility the HLS does not run through its
    /// cycles ahead of it.
    fn deadline(&self, k: u32) -> Instant {
        let slack = Duration::from_secs_f64(self.opts.slack * self.dt);
        let now = Instant::now();
        match self.last {
            Some((j, at)) => {
                let cycles = f64::from(k.saturating_sub(j));
                let expected = at + Duration::from_secs_f64(cycles * self.dt) + slack;
                expected.max(now + slack)
            }
            None => now + self.opts.connect_timeout,
        }
    }

    /// Reading `k`, received at `at` with timestamp `stamp_ns`, becomes the period's.
    fn accept(&mut self, k: u32, at: Instant, stamp_ns: u64) {
        let gap = self.last.map_or(1, |(j, _)| k.saturating_sub(j));
        let interval = self
            .last
            .map_or(0.0, |(_, t)| at.duration_since(t).as_secs_f64());
        self.period = LinkPeriod {
            seq: k,
            missed: false,
            interval_us: interval * 1e6,
            answer_us: 0.0,
        };
        self.timing.arrival(at, gap);
        self.last = Some((k, at));
        self.answer_for = Some((k, at));
        self.used += 1;
        let s = &self.state;
        self.reading.q.copy_from_slice(&s.q);
        if s.has_qd {
            self.reading.qd.copy_from_slice(&s.qd);
        }
        self.reading.f_e = s.wrench;
        self.stamp = stamp_ns as f64 * 1e-9;
    }
}

impl Facility for RemoteFacility {
    fn sense(&mut self, k: usize, _t: f64) -> Result<Sensed<'_>> {
        if self.ended {
            return Err(ended(k));
        }
        let k32 = u32::try_from(k).map_err(|_| SimError::link("arm", "cycle counter overflow"))?;
        if !self.connected {
            self.handshake()?;
        }
        let got = self.wait_for(k32);
        if self.ended {
            return Err(ended(k));
        }
        let deadline = self.deadline(k32);
        let mut vehicle_got = true;
        if let Some(v) = self.vehicle.as_mut() {
            match v.ipoc_at(k) {
                Some(ipoc) => vehicle_got = v.wait_for(ipoc, k, deadline),
                None => v.no_cycle(),
            }
            self.reading.vehicle = Some(v.measurement(k));
        }
        if !got {
            self.period = LinkPeriod {
                seq: k32,
                missed: true,
                ..LinkPeriod::default()
            };
            self.missed_cycles += 1;
            self.answer_for = None;
        }
        let contact = (self.reading.f_e, measured_contact(&self.reading.f_e));
        Ok(Sensed {
            reading: &self.reading,
            current: &self.reading,
            stamp: self.stamp,
            contact,
            missed: !got || !vehicle_got,
        })
    }

    fn command(&mut self, k: usize, act: &Actuation, safe: bool) -> Result<()> {
        self.cmd.tau.copy_from_slice(&act.tau);
        self.cmd.safe = safe;
        let stamp_ns = (k as f64 * self.dt * 1e9) as u64;
        let len = self
            .cmd
            .encode(k as u32, stamp_ns, &mut self.out)
            .map_err(|e| SimError::link("arm", e.to_string()))?;
        // A send error (the peer gone) shows as missed readings, which the watchdog handles.
        let _ = self.sock.send_to(&self.out[..len], self.peer);
        self.counters.answered += 1;
        if let Some((_, at)) = self.answer_for.take() {
            let elapsed = at.elapsed();
            self.timing.answered(elapsed);
            self.period.answer_us = elapsed.as_secs_f64() * 1e6;
        }
        if let Some(v) = self.vehicle.as_mut() {
            if let Some(ipoc) = v.ipoc_at(k) {
                v.answer(ipoc, act, stamp_ns)?;
            }
        }
        Ok(())
    }

    fn advance(&mut self, _t: f64, _dt: f64) -> Result<()> {
        Ok(())
    }

    fn truth(&self) -> Option<Truth<'_>> {
        None
    }

    fn stats(&self) -> PlantStats {
        PlantStats::default()
    }

    fn integrator_stats(&self) -> IntegratorStats {
        IntegratorStats::default()
    }

    fn watchdog(&self) -> usize {
        self.opts.watchdog
    }

    fn finish(&mut self) -> Result<()> {
        let n = self.rx.q.len() as u16;
        if let Ok(len) = encode_control(Kind::Bye, 0, n, 0, &mut self.out) {
            for _ in 0..3 {
                let _ = self.sock.send_to(&self.out[..len], self.peer);
            }
        }
        Ok(())
    }

    fn link_period(&self) -> Option<LinkPeriod> {
        Some(self.period)
    }

    fn link_summary(&mut self) -> Option<LinkSummary> {
        Some(self.summary())
    }

    fn vehicle_link_period(&self) -> Option<LinkPeriod> {
        self.vehicle.as_ref().and_then(VehicleLink::period)
    }

    fn vehicle_link_summary(&mut self) -> Option<LinkSummary> {
        self.vehicle.as_ref().map(VehicleLink::summary)
    }
}

fn ended(k: usize) -> SimError {
    SimError::link(
        "arm",
        format!("the facility ended the session before cycle {k}"),
    )
}

/// What the HLS end knows of the contact: the measured wrench, in contact when not zero
/// (the F/T sensor's threshold gate zeroes it otherwise).
fn measured_contact(f_e: &Force) -> ContactStatus {
    let touching = f_e.lin.norm() > 0.0 || f_e.ang.norm() > 0.0;
    ContactStatus {
        touching,
        ..ContactStatus::default()
    }
}
