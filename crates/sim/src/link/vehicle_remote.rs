//! The HLS end of the vehicle link (RSI-like XML, every interface cycle, e.g. 4 ms): it
//! receives the vehicle's measured pose (`<Rob>`), answers with the set-point (`<Sen>`)
//! echoing the `IPOC`, and estimates the vehicle's pose and body twist for every control
//! period in between.
//!
//! The estimate, as a lab's HLS makes it from an RSI-like interface that reports poses only:
//! the body twist is the pose difference over one interface period, `log(g_{j−1}⁻¹ g_j) / T`,
//! through a first-order low-pass (the scenario's `vehicle_twist_cutoff_hz`); between two
//! interface cycles the pose is extrapolated along it, `g_j exp(V (t − t_j))`. A missed
//! `<Rob>` keeps extrapolating and is a watchdog event of the control loop.

use std::net::{SocketAddr, UdpSocket};
use std::time::Instant;

use orbhls_core::hls::{LowPass, VehicleMeasurement};
use orbhls_core::spatial::{exp_se3, log_se3};
use orbhls_core::{Motion, Se3};

use super::codec::{
    Arrival, LinkCounters, SeqTracker, VehicleCommand, VehicleSetpoint, VehicleState,
};
use super::serve::vehicle_ratio;
use super::socket::{nonblocking, recv_until, RECV_BUFFER};
use super::timing::{LinkPeriod, LinkSummary, LinkTiming};
use crate::error::{Result, SimError};
use crate::plant::Actuation;
use crate::scenario::config::FacilityKind;
use crate::scenario::{build, Scenario};

/// What the HLS commands the vehicle with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VehicleCommandKind {
    /// A pose set-point with its twist (the admittance vehicle: M3, P1).
    Pose,
    /// An actuation wrench (the impedance vehicle: M2).
    Wrench,
}

/// How the HLS end of the vehicle link connects.
#[derive(Clone, Copy, Debug)]
pub struct VehicleLinkOptions {
    /// The facility's vehicle address.
    pub facility: SocketAddr,
    /// The local address to bind (port 0: any).
    pub bind: SocketAddr,
    /// The set-point the vehicle takes.
    pub kind: VehicleCommandKind,
    /// Control periods per interface cycle.
    pub ratio: usize,
    /// The cut-off of the twist estimate's low-pass (Hz).
    pub twist_cutoff_hz: f64,
    /// The vehicle's initial pose (the opening `<Sen>` and the estimate until the first
    /// `<Rob>`).
    pub pose0: Se3,
    /// The vehicle's initial body twist (the twist estimate's start).
    pub twist0: Motion,
}

impl VehicleLinkOptions {
    /// The options of scenario `s`'s vehicle link to the facility at `facility`, bound at
    /// `bind`: `None` for a fixed-base facility; an error when the address is missing for a
    /// vehicle facility, or given for a fixed-base one.
    pub fn for_scenario(
        s: &Scenario,
        facility: Option<SocketAddr>,
        bind: SocketAddr,
    ) -> Result<Option<Self>> {
        let c = &s.config;
        let kind = match c.facility.kind {
            FacilityKind::FixedBase if facility.is_some() => {
                return Err(SimError::config(
                    "--vehicle",
                    "the scenario's facility is fixed-base: it has no vehicle link",
                ))
            }
            FacilityKind::FixedBase => return Ok(None),
            FacilityKind::AdmittanceVehicle => VehicleCommandKind::Pose,
            FacilityKind::ImpedanceVehicle => VehicleCommandKind::Wrench,
        };
        let facility = facility.ok_or_else(|| {
            SimError::config(
                "--vehicle",
                "the scenario's facility has a vehicle: give its vehicle link's address",
            )
        })?;
        let (pose0, twist0) = build::initial_base(c);
        Ok(Some(Self {
            facility,
            bind,
            kind,
            ratio: vehicle_ratio(s)?.unwrap_or(1),
            twist_cutoff_hz: c.sensors.vehicle_twist_cutoff_hz,
            pose0,
            twist0,
        }))
    }
}

/// The HLS end of the vehicle link.
pub struct VehicleLink {
    sock: UdpSocket,
    opts: VehicleLinkOptions,
    dt: f64,
    buf: Vec<u8>,
    out: Vec<u8>,
    tracker: SeqTracker,
    counters: LinkCounters,
    timing: LinkTiming,
    /// The last received pose, its control period and the twist estimate.
    pose: Se3,
    at_period: usize,
    estimate: VehicleMeasurement,
    received_any: bool,
    /// The `<Rob>` of a later cycle, kept for it.
    kept: Option<(u64, Se3, Instant)>,
    answer_for: Option<(u64, Instant)>,
    cycles: u64,
    missed_cycles: u64,
    /// The interface cycle of the last period, if one started in it (for the log).
    period: Option<LinkPeriod>,
    last_arrival: Option<Instant>,
}

impl VehicleLink {
    /// Binds the HLS end for control periods of `dt`.
    pub fn new(dt: f64, opts: VehicleLinkOptions) -> Result<Self> {
        let sock = UdpSocket::bind(opts.bind)
            .map_err(|e| SimError::link("vehicle", format!("cannot bind {}: {e}", opts.bind)))?;
        nonblocking(&sock, "vehicle")?;
        if opts.ratio == 0 {
            return Err(SimError::link(
                "vehicle",
                "the interface period is shorter than dt",
            ));
        }
        Ok(Self {
            sock,
            dt,
            buf: vec![0; RECV_BUFFER],
            out: vec![0; RECV_BUFFER],
            tracker: SeqTracker::new(),
            counters: LinkCounters::default(),
            timing: LinkTiming::new(dt * opts.ratio as f64),
            pose: opts.pose0,
            at_period: 0,
            estimate: VehicleMeasurement {
                pose: opts.pose0,
                twist: opts.twist0,
            },
            received_any: false,
            kept: None,
            answer_for: None,
            cycles: 0,
            missed_cycles: 0,
            period: None,
            last_arrival: None,
            opts,
        })
    }

    /// Control periods per interface cycle.
    pub fn ratio(&self) -> usize {
        self.opts.ratio
    }

    /// The `IPOC` of the interface cycle that starts at control period `k`, if one does.
    pub fn ipoc_at(&self, k: usize) -> Option<u64> {
        super::vehicle_serve::ipoc_at(k, self.opts.ratio)
    }

    /// Sends the opening `<Sen>` (`IPOC` 0, the initial pose at rest), by which the facility
    /// learns where to send.
    pub fn hello(&mut self) -> Result<()> {
        let c = VehicleCommand {
            ipoc: 0,
            stamp_ns: 0,
            setpoint: match self.opts.kind {
                VehicleCommandKind::Pose => VehicleSetpoint::Pose(self.opts.pose0),
                VehicleCommandKind::Wrench => VehicleSetpoint::Wrench(Default::default()),
            },
        };
        self.send(&c)
    }

    fn send(&mut self, c: &VehicleCommand) -> Result<()> {
        let len = c
            .encode(&mut self.out)
            .map_err(|e| SimError::link("vehicle", e.to_string()))?;
        // A send error (the peer gone) shows as missed states, which the watchdog handles.
        let _ = self.sock.send_to(&self.out[..len], self.opts.facility);
        Ok(())
    }

    /// Waits until `deadline` for the `<Rob>` of `ipoc` (control period `k`); true when it
    /// came and the estimate is updated.
    pub fn wait_for(&mut self, ipoc: u64, k: usize, deadline: Instant) -> bool {
        self.cycles += 1;
        self.period = Some(LinkPeriod {
            seq: ipoc as u32,
            missed: true,
            ..LinkPeriod::default()
        });
        if let Some((i, pose, at)) = self.kept.take() {
            if i == ipoc {
                self.accept(ipoc, k, pose, at);
                return true;
            }
            if i > ipoc {
                self.kept = Some((i, pose, at));
                return self.missed();
            }
            self.counters.late += 1;
        }
        while let Some(len) = recv_until(&self.sock, &mut self.buf, deadline) {
            let at = Instant::now();
            let Some((i, pose)) = self.take(len, ipoc) else {
                continue;
            };
            if i == ipoc {
                self.accept(ipoc, k, pose, at);
                return true;
            }
            self.kept = Some((i, pose, at));
            break;
        }
        self.missed()
    }

    /// A period in which no interface cycle starts.
    pub fn no_cycle(&mut self) {
        self.period = None;
    }

    /// The interface cycle that started in the last period, if one did: its `IPOC` (low 32
    /// bits), whether its state was missed, the interval since the last state's arrival and
    /// the time to the answer (µs).
    pub fn period(&self) -> Option<LinkPeriod> {
        self.period
    }

    fn missed(&mut self) -> bool {
        self.missed_cycles += 1;
        self.answer_for = None;
        false
    }

    /// Decodes a datagram; the `IPOC` and pose of a `<Rob>` not older than `ipoc`.
    fn take(&mut self, len: usize, ipoc: u64) -> Option<(u64, Se3)> {
        let m = match VehicleState::decode(self.buf.get(..len)?) {
            Ok(m) => m,
            Err(e) => {
                self.counters.bad(&e);
                return None;
            }
        };
        // The counter's low 32 bits order the packets (serial-number arithmetic).
        let a = self.tracker.classify(m.ipoc as u32);
        self.counters.arrival(a);
        if matches!(a, Arrival::Duplicate | Arrival::Stale) {
            return None;
        }
        if m.ipoc < ipoc {
            self.counters.late += 1;
            return None;
        }
        Some((m.ipoc, m.pose))
    }

    /// The `<Rob>` of `ipoc`, received at `at`, is period `k`'s.
    fn accept(&mut self, ipoc: u64, k: usize, pose: Se3, at: Instant) {
        let periods = k.saturating_sub(self.at_period);
        let gap = if self.received_any {
            (periods / self.opts.ratio).max(1) as u32
        } else {
            1
        };
        self.timing.arrival(at, gap);
        let interval = self
            .last_arrival
            .map_or(0.0, |l| at.duration_since(l).as_secs_f64());
        self.last_arrival = Some(at);
        if let Some(p) = self.period.as_mut() {
            p.missed = false;
            p.interval_us = interval * 1e6;
        }
        if self.received_any {
            let span = periods as f64 * self.dt;
            if span > 0.0 {
                let raw = log_se3(&self.pose.inv_compose(&pose)) * (1.0 / span);
                let a = LowPass::gain(self.opts.twist_cutoff_hz, span);
                let v = &mut self.estimate.twist;
                *v = *v + (raw - *v) * a;
            }
        }
        self.received_any = true;
        self.pose = pose;
        self.at_period = k;
        self.answer_for = Some((ipoc, at));
    }

    /// The estimate at control period `k`: the last pose extrapolated along the twist.
    pub fn measurement(&mut self, k: usize) -> VehicleMeasurement {
        let ahead = k.saturating_sub(self.at_period) as f64 * self.dt;
        self.estimate.pose = if ahead > 0.0 {
            self.pose.compose(&exp_se3(&(self.estimate.twist * ahead)))
        } else {
            self.pose
        };
        self.estimate
    }

    /// Answers the interface cycle `ipoc` with the command's set-point.
    pub fn answer(&mut self, ipoc: u64, act: &Actuation, stamp_ns: u64) -> Result<()> {
        let setpoint = match self.opts.kind {
            VehicleCommandKind::Pose => {
                VehicleSetpoint::PoseTwist(act.vehicle_pose, act.vehicle_twist)
            }
            VehicleCommandKind::Wrench => VehicleSetpoint::Wrench(act.vehicle_wrench),
        };
        let c = VehicleCommand {
            ipoc,
            stamp_ns,
            setpoint,
        };
        self.send(&c)?;
        self.counters.answered += 1;
        if let Some((_, at)) = self.answer_for.take() {
            let elapsed = at.elapsed();
            self.timing.answered(elapsed);
            if let Some(p) = self.period.as_mut() {
                p.answer_us = elapsed.as_secs_f64() * 1e6;
            }
        }
        Ok(())
    }

    /// The link's statistics so far.
    pub fn summary(&self) -> LinkSummary {
        self.timing.summary(
            "vehicle",
            self.opts.facility.to_string(),
            self.cycles,
            self.missed_cycles,
            self.counters,
        )
    }
}
