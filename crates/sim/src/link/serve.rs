//! The facility end of the arm link: the simulated facility as the clock master, in real
//! time at the scenario's period, as a robot controller runs its FRI-like interface.
//!
//! It waits for the HLS's hello, then every cycle `k` (at `start + k dt`): samples its
//! sensors, sends the reading (sequence `k`), waits for the answer echoing `k` for
//! [`ServeOptions::answer_window`] of a period after the send, applies it (or holds the last
//! command: a missed answer) and integrates the plant over the period. After the last cycle,
//! or when the HLS has not answered [`ServeOptions::watchdog`] cycles in a row, it says
//! goodbye. Seeded network faults ([`NetFaults`]) act on the readings it sends (loss,
//! duplication, reordering, jitter) and on the commands it receives (loss).
//!
//! A vehicle facility serves the vehicle link too ([`VehicleServe`]): at the arm cycles that
//! start an interface cycle it sends the vehicle's `<Rob>` before the arm's reading, and
//! waits for the `<Sen>` after the arm's answer, within the same window.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use serde::Serialize;

use super::codec::{
    encode_control, peek_header, ArmCommand, ArmState, Arrival, Kind, LinkCounters, SeqTracker,
};
use super::netem::{Impairer, NetFaultCounts, NetFaults};
use super::socket::{nonblocking, recv_from_until, sleep_until, RECV_BUFFER};
use super::timing::{LinkSummary, LinkTiming};
use super::vehicle_serve::VehicleServe;
use crate::error::{Result, SimError};
use crate::facility::{Facility, SimulatedFacility};
use crate::plant::{Actuation, PlantStats};
use crate::run::Runner;
use crate::scenario::Scenario;

/// How the facility serves.
#[derive(Clone, Copy, Debug)]
pub struct ServeOptions {
    /// Seed of the sensor noise (default: the scenario's).
    pub seed: Option<u64>,
    /// Faults injected on the link.
    pub faults: NetFaults,
    /// Seed of the injected faults.
    pub fault_seed: u64,
    /// Cycles in a row without an answer after which the facility stops.
    pub watchdog: usize,
    /// How long the facility waits for an answer, as a fraction of the period.
    pub answer_window: f64,
    /// How long to wait for the HLS's hello.
    pub wait: Duration,
}

impl Default for ServeOptions {
    fn default() -> Self {
        Self {
            seed: None,
            faults: NetFaults::default(),
            fault_seed: 0,
            watchdog: 100,
            answer_window: 0.8,
            wait: Duration::from_secs(30),
        }
    }
}

/// What a facility session did (JSON).
#[derive(Clone, Debug, Serialize)]
pub struct FacilitySummary {
    /// The scenario.
    pub scenario: String,
    /// Cycles run.
    pub cycles: usize,
    /// Cycles of the scenario.
    pub steps: usize,
    /// Why the session ended: `complete`, `hls_goodbye` or `watchdog`.
    pub end: String,
    /// The facility end of the arm link.
    pub link: LinkSummary,
    /// The facility end of the vehicle link (a vehicle facility).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle_link: Option<LinkSummary>,
    /// What the injected faults did on the arm link.
    pub injected: NetFaultCounts,
    /// What the injected faults did on the vehicle link.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle_injected: Option<NetFaultCounts>,
    /// The limits the plant hit.
    pub torque_saturated_steps: usize,
    /// The real-time settings of the loop.
    pub realtime: crate::realtime::RealtimeReport,
}

/// The facility end's state for one session.
struct Session {
    sock: UdpSocket,
    peer: SocketAddr,
    reading: ArmState,
    cmd: ArmCommand,
    act: Actuation,
    buf: Vec<u8>,
    tx: Vec<u8>,
    tracker: SeqTracker,
    counters: LinkCounters,
    timing: LinkTiming,
    impair: Impairer,
    missed_cycles: u64,
    vehicle: Option<VehicleServe>,
}

/// Control periods per interface cycle of the vehicle link: `None` for a fixed-base
/// facility; 1 for the impedance vehicle, whose wrench the facility takes every period; for
/// the admittance vehicle its interface period `1 / interface_hz` (4 at 250 Hz and 1 kHz),
/// an error unless that is a whole number of periods.
pub fn vehicle_ratio(s: &Scenario) -> Result<Option<usize>> {
    use crate::scenario::config::FacilityKind;
    let c = &s.config;
    match c.facility.kind {
        FacilityKind::FixedBase => return Ok(None),
        FacilityKind::ImpedanceVehicle => return Ok(Some(1)),
        FacilityKind::AdmittanceVehicle => {}
    }
    let x = 1.0 / (c.facility.vehicle.interface_hz * c.dt);
    let r = x.round();
    if r < 1.0 || (x - r).abs() > 1e-6 {
        return Err(SimError::config(
            "facility.vehicle.interface_hz",
            format!(
                "the vehicle link's period 1/interface_hz must be a whole number of control \
                 periods dt = {} s (it is {x} periods)",
                c.dt
            ),
        ));
    }
    Ok(Some(r as usize))
}

/// Serves scenario `s` on the bound socket `sock` (and a vehicle facility's vehicle link on
/// `vehicle`) until the session ends.
pub fn serve(
    s: &Scenario,
    sock: UdpSocket,
    vehicle: Option<UdpSocket>,
    opts: &ServeOptions,
) -> Result<FacilitySummary> {
    let c = &s.config;
    let ratio = vehicle_ratio(s)?;
    if ratio.is_some() != vehicle.is_some() {
        let m = if ratio.is_some() {
            "the scenario's facility has a vehicle: serve its vehicle link too (--vehicle-bind)"
        } else {
            "the scenario's facility is fixed-base: it has no vehicle link"
        };
        return Err(SimError::link("vehicle", m));
    }
    nonblocking(&sock, "arm")?;
    let n = c.orbital.q0.len();
    let mut facility = Runner::simulated_facility(s, opts.seed.unwrap_or(c.seed))?;
    let peer = wait_for_hello(&sock, opts.wait)?;
    let vehicle = match (vehicle, ratio) {
        (Some(v), Some(r)) => Some(VehicleServe::open(
            v,
            r,
            c.dt,
            opts.faults,
            opts.fault_seed,
            opts.wait,
        )?),
        _ => None,
    };
    let pose0 = facility
        .truth()
        .and_then(|x| x.base)
        .map_or(orbhls_core::Se3::identity(), |b| b.pose);
    let mut session = Session {
        sock,
        peer,
        reading: ArmState::new(n),
        cmd: ArmCommand::new(n),
        act: Actuation::new(n, pose0),
        buf: vec![0; RECV_BUFFER],
        tx: vec![0; RECV_BUFFER],
        tracker: SeqTracker::new(),
        counters: LinkCounters::default(),
        timing: LinkTiming::new(c.dt),
        impair: Impairer::new(opts.faults, opts.fault_seed),
        missed_cycles: 0,
        vehicle,
    };
    session.reading.has_qd = true;
    let (cycles, end) = session.run(&mut facility, s.steps(), c.dt, opts)?;
    session.goodbye(n);
    let stats: PlantStats = facility.stats();
    let cycles_u = cycles as u64;
    Ok(FacilitySummary {
        scenario: s.name.clone(),
        cycles,
        steps: s.steps(),
        end: end.to_string(),
        injected: session.impair.counts(),
        vehicle_link: session.vehicle.as_ref().map(VehicleServe::summary),
        vehicle_injected: session.vehicle.as_ref().map(VehicleServe::injected),
        link: session.timing.summary(
            "arm",
            session.peer.to_string(),
            cycles_u,
            session.missed_cycles,
            session.counters,
        ),
        torque_saturated_steps: stats.torque_saturated,
        realtime: Default::default(),
    })
}

/// The first hello's sender.
fn wait_for_hello(sock: &UdpSocket, wait: Duration) -> Result<SocketAddr> {
    let until = Instant::now() + wait;
    let mut buf = vec![0; RECV_BUFFER];
    while let Some((len, from)) = recv_from_until(sock, &mut buf, until) {
        if matches!(peek_header(&buf[..len]), Ok(h) if h.kind == Kind::Hello) {
            return Ok(from);
        }
    }
    Err(SimError::link(
        "arm",
        format!("no HLS said hello within {:.1} s", wait.as_secs_f64()),
    ))
}

impl Session {
    /// The real-time cycles; returns the cycles run and why they ended.
    fn run(
        &mut self,
        facility: &mut SimulatedFacility,
        steps: usize,
        dt: f64,
        opts: &ServeOptions,
    ) -> Result<(usize, &'static str)> {
        let start = Instant::now();
        let mut in_row = 0;
        for k in 0..steps {
            let t = k as f64 * dt;
            let due = start + Duration::from_secs_f64(t);
            self.idle_until(due);
            let (sent, rob) = self.send_reading(facility, k, t)?;
            // From the send: a late wake-up of this loop does not take the HLS's time.
            let window = sent + Duration::from_secs_f64(opts.answer_window * dt);
            let answer = self.wait_answer(k as u32, window);
            if let (Some(v), Some((ipoc, v_sent))) = (self.vehicle.as_mut(), rob) {
                // The vehicle's own watchdog, in interface cycles.
                if v.take_answer(ipoc, v_sent, window, &mut self.act) >= opts.watchdog {
                    return Ok((k, "watchdog"));
                }
            }
            match answer {
                Answer::Command => {
                    in_row = 0;
                    self.timing.answered(sent.elapsed());
                    self.act.tau.copy_from_slice(&self.cmd.tau);
                }
                Answer::Missed => {
                    // The last command is held.
                    self.missed_cycles += 1;
                    in_row += 1;
                }
                Answer::Goodbye => return Ok((k, "hls_goodbye")),
            }
            facility.command(k, &self.act, false)?;
            facility.advance(t, dt)?;
            if in_row >= opts.watchdog {
                return Ok((k + 1, "watchdog"));
            }
        }
        Ok((steps, "complete"))
    }

    /// Sends the queued (delayed) packets until `t`.
    fn idle_until(&mut self, t: Instant) {
        while let Some(due) = self.impair.next_due().filter(|d| *d < t) {
            sleep_until(due);
            self.impair.flush(&self.sock, self.peer);
        }
        sleep_until(t);
    }

    /// Samples the facility and sends reading `k` (after the vehicle's state, at the start
    /// of an interface cycle); returns when it was sent, and the vehicle state's `IPOC` and
    /// when it was sent.
    fn send_reading(
        &mut self,
        f: &mut SimulatedFacility,
        k: usize,
        t: f64,
    ) -> Result<(Instant, Option<(u64, Instant)>)> {
        let stamp_ns = (t * 1e9).round() as u64;
        let sensed = f.sense(k, t)?;
        let mut rob = None;
        if let (Some(v), Some(m)) = (self.vehicle.as_mut(), sensed.reading.vehicle) {
            if let Some(ipoc) = v.ipoc_at(k) {
                rob = Some((ipoc, v.send_state(ipoc, stamp_ns, m.pose)?));
            }
        }
        self.reading.q.copy_from_slice(&sensed.reading.q);
        self.reading.qd.copy_from_slice(&sensed.reading.qd);
        self.reading.wrench = sensed.reading.f_e;
        // The cycle's time on the facility's clock (the reading may be older: the scenario's
        // measurement delay); the HLS checks that it advances.
        let _ = sensed.stamp;
        self.reading.tau_measured.copy_from_slice(&f.applied().tau);
        let len = self
            .reading
            .encode(k as u32, stamp_ns, &mut self.tx)
            .map_err(|e| SimError::link("arm", e.to_string()))?;
        self.impair.send(&self.sock, self.peer, &self.tx[..len]);
        Ok((Instant::now(), rob))
    }

    /// Waits for the command echoing `k` until `window`.
    fn wait_answer(&mut self, k: u32, window: Instant) -> Answer {
        loop {
            let until = self.impair.next_due().map_or(window, |d| d.min(window));
            match recv_from_until(&self.sock, &mut self.buf, until) {
                Some((len, _)) => {
                    if let Some(a) = self.take(len, k) {
                        return a;
                    }
                }
                None if Instant::now() >= window => return Answer::Missed,
                None => self.impair.flush(&self.sock, self.peer),
            }
        }
    }

    /// One received packet while waiting for the answer to `k`.
    fn take(&mut self, len: usize, k: u32) -> Option<Answer> {
        if self.impair.drop_incoming() {
            return None;
        }
        let bytes = &self.buf[..len];
        match self.cmd.decode(bytes) {
            Ok(h) => {
                let a = self.tracker.classify(h.seq);
                self.counters.arrival(a);
                match a {
                    Arrival::Duplicate | Arrival::Stale => {}
                    _ if h.seq == k => return Some(Answer::Command),
                    _ => self.counters.late += 1,
                }
            }
            Err(e) => match peek_header(bytes) {
                Ok(h) if h.kind == Kind::Bye => return Some(Answer::Goodbye),
                Ok(h) if h.kind == Kind::Hello => {}
                _ => self.counters.bad(&e),
            },
        }
        None
    }

    fn goodbye(&mut self, n: usize) {
        if let Ok(len) = encode_control(Kind::Bye, 0, n as u16, 0, &mut self.tx) {
            for _ in 0..3 {
                let _ = self.sock.send_to(&self.tx[..len], self.peer);
            }
        }
    }
}

/// The outcome of waiting for an answer.
enum Answer {
    Command,
    Missed,
    Goodbye,
}
