//! The OBSW link: the HLS sends the simulated orbital state each period, the OBSW (its own
//! process, possibly on its own computer) answers with `(F̂_b, τ̂)` echoing the sequence
//! number. [`RemoteObsw`] is the HLS end (an [`Obsw`]); [`serve_obsw`] runs a scenario's
//! example OBSW as the other end.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use orbhls_core::{Force, OrbitalState};

use super::codec::{
    encode_control, peek_header, Arrival, Kind, LinkCounters, ObswAnswer, ObswState, SeqTracker,
};
use super::socket::{nonblocking, recv_from_until, recv_until, RECV_BUFFER};
use super::timing::{LinkSummary, LinkTiming};
use crate::error::{Result, SimError};
use crate::obsw::{Obsw, ObswOutput};

/// How the HLS end of the OBSW link waits.
#[derive(Clone, Copy, Debug)]
pub struct ObswLinkOptions {
    /// The OBSW's address.
    pub obsw: SocketAddr,
    /// The local address to bind (port 0: any).
    pub bind: SocketAddr,
    /// How long an answer is waited for, as a fraction of the period.
    pub timeout: f64,
    /// Periods in a row without an answer after which the command is zero (no OBSW).
    pub watchdog: usize,
}

/// The HLS end of the OBSW link.
pub struct RemoteObsw {
    sock: UdpSocket,
    opts: ObswLinkOptions,
    dt: f64,
    msg: ObswState,
    answer: ObswAnswer,
    buf: Vec<u8>,
    out: Vec<u8>,
    seq: u32,
    tracker: SeqTracker,
    counters: LinkCounters,
    timing: LinkTiming,
    in_row: usize,
    cycles: u64,
    missed_cycles: u64,
}

impl RemoteObsw {
    /// The HLS end for `n` joints at period `dt`.
    pub fn new(n: usize, dt: f64, opts: ObswLinkOptions) -> Result<Self> {
        let sock = UdpSocket::bind(opts.bind)
            .map_err(|e| SimError::link("obsw", format!("cannot bind {}: {e}", opts.bind)))?;
        nonblocking(&sock, "obsw")?;
        Ok(Self {
            sock,
            opts,
            dt,
            msg: ObswState::new(n),
            answer: ObswAnswer::new(n),
            buf: vec![0; RECV_BUFFER],
            out: vec![0; RECV_BUFFER],
            seq: 0,
            tracker: SeqTracker::new(),
            counters: LinkCounters::default(),
            timing: LinkTiming::new(dt),
            in_row: 0,
            cycles: 0,
            missed_cycles: 0,
        })
    }

    /// Sends the state and waits for the answer to this sequence number; true if it came.
    fn exchange(&mut self) -> bool {
        let stamp_ns = (self.msg.t * 1e9) as u64;
        let Ok(len) = self.msg.encode(self.seq, stamp_ns, &mut self.out) else {
            return false;
        };
        let sent = Instant::now();
        let _ = self.sock.send_to(&self.out[..len], self.opts.obsw);
        let deadline = sent + Duration::from_secs_f64(self.opts.timeout * self.dt);
        while let Some(len) = recv_until(&self.sock, &mut self.buf, deadline) {
            let Some(bytes) = self.buf.get(..len) else {
                continue;
            };
            match self.answer.decode(bytes) {
                Err(e) => self.counters.bad(&e),
                Ok(h) if h.seq == self.seq => {
                    let a = self.tracker.classify(h.seq);
                    self.counters.arrival(a);
                    self.timing.arrival(Instant::now(), 1);
                    self.timing.answered(sent.elapsed());
                    return true;
                }
                Ok(h) => {
                    let a = self.tracker.classify(h.seq);
                    self.counters.arrival(a);
                    if !matches!(a, Arrival::Duplicate | Arrival::Stale) {
                        self.counters.late += 1;
                    }
                }
            }
        }
        false
    }
}

impl Obsw for RemoteObsw {
    fn name(&self) -> &'static str {
        "remote"
    }

    fn external_wrench(&mut self, f_e: &Force) {
        self.msg.f_e = *f_e;
    }

    fn command(
        &mut self,
        t: f64,
        s: &OrbitalState,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()> {
        self.msg.t = t;
        copy_state(&mut self.msg.state, s);
        self.cycles += 1;
        if self.exchange() {
            self.in_row = 0;
            out.f_b_hat = self.answer.f_b_hat;
            out.tau_hat.copy_from_slice(&self.answer.tau_hat);
        } else {
            // No answer in time: the last command is held, then none.
            self.missed_cycles += 1;
            self.in_row += 1;
            if self.in_row >= self.opts.watchdog {
                out.f_b_hat = Force::zero();
                out.tau_hat.fill(0.0);
            }
        }
        self.seq = self.seq.wrapping_add(1);
        Ok(())
    }

    fn link_summary(&mut self) -> Option<LinkSummary> {
        let n = self.msg.state.q.len() as u16;
        if let Ok(len) = encode_control(Kind::Bye, self.seq, n, 0, &mut self.out) {
            let _ = self.sock.send_to(&self.out[..len], self.opts.obsw);
        }
        Some(self.timing.summary(
            "obsw",
            self.opts.obsw.to_string(),
            self.cycles,
            self.missed_cycles,
            self.counters,
        ))
    }
}

/// Copies `s` into `into` in place (no allocation; the same joint count).
fn copy_state(into: &mut OrbitalState, s: &OrbitalState) {
    into.g_b = s.g_b;
    into.v_b = s.v_b;
    into.mu = s.mu;
    into.momentum_map = s.momentum_map;
    into.q.copy_from(&s.q);
    into.qd.copy_from(&s.qd);
}

/// What an OBSW server did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ObswServeSummary {
    /// Where it listened.
    pub bind: String,
    /// States answered.
    pub answered: u64,
    /// Packet counts.
    pub packets: LinkCounters,
}

/// Serves `obsw` for `n` joints on `sock` until the HLS says goodbye, or nothing arrives for
/// `idle` after the first state (or before it, for `wait`).
pub fn serve_obsw(
    sock: &UdpSocket,
    obsw: &mut dyn Obsw,
    n: usize,
    wait: Duration,
    idle: Duration,
) -> Result<ObswServeSummary> {
    nonblocking(sock, "obsw")?;
    let mut msg = ObswState::new(n);
    let mut answer = ObswAnswer::new(n);
    let mut out = ObswOutput::new(n);
    let (mut buf, mut tx) = (vec![0; RECV_BUFFER], vec![0; RECV_BUFFER]);
    let mut counters = LinkCounters::default();
    let mut tracker = SeqTracker::new();
    let mut deadline = Instant::now() + wait;
    while let Some((len, from)) = recv_from_until(sock, &mut buf, deadline) {
        let bytes = &buf[..len];
        let h = match msg.decode(bytes) {
            Ok(h) => h,
            Err(e) => {
                if matches!(peek_header(bytes), Ok(h) if h.kind == Kind::Bye) {
                    break;
                }
                counters.bad(&e);
                continue;
            }
        };
        deadline = Instant::now() + idle;
        let arrival = tracker.classify(h.seq);
        counters.arrival(arrival);
        if matches!(arrival, Arrival::Duplicate | Arrival::Stale) {
            continue;
        }
        obsw.command(msg.t, &msg.state, &mut out)
            .map_err(|e| SimError::core(msg.t, e))?;
        answer.f_b_hat = out.f_b_hat;
        answer.tau_hat.copy_from_slice(&out.tau_hat);
        let len = answer
            .encode(h.seq, h.stamp_ns, &mut tx)
            .map_err(|e| SimError::link("obsw", e.to_string()))?;
        let _ = sock.send_to(&tx[..len], from);
        counters.answered += 1;
    }
    Ok(ObswServeSummary {
        bind: sock.local_addr().map(|a| a.to_string()).unwrap_or_default(),
        answered: counters.answered,
        packets: counters,
    })
}
