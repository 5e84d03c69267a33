//! Seeded network faults on a link's outgoing packets, for tests of the wiring: loss,
//! duplication, reordering (a packet held back until after the next one) and jitter (a
//! packet sent up to `jitter_us` late). Preallocated; nothing allocates per packet.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use super::codec::MAX_PACKET;

/// The probabilities and the jitter of the injected faults.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NetFaults {
    /// Probability that a packet is dropped.
    pub loss: f64,
    /// Probability that a packet is sent twice.
    pub duplicate: f64,
    /// Probability that a packet is held back and sent after the next one.
    pub reorder: f64,
    /// Largest extra delay of a packet (µs, uniform).
    pub jitter_us: u64,
}

impl NetFaults {
    /// True when no fault is injected.
    pub fn is_none(&self) -> bool {
        self.loss == 0.0 && self.duplicate == 0.0 && self.reorder == 0.0 && self.jitter_us == 0
    }

    /// Checks that every probability is in `[0, 1]`.
    pub fn check(&self) -> Result<(), String> {
        for (name, p) in [
            ("loss", self.loss),
            ("duplicate", self.duplicate),
            ("reorder", self.reorder),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(format!(
                    "`--{name}` must be a probability in [0, 1], got {p}"
                ));
            }
        }
        Ok(())
    }
}

/// A packet waiting to be sent.
struct Pending {
    len: usize,
    due: Instant,
    bytes: [u8; MAX_PACKET],
    /// Held back by a reorder: sent after the next packet.
    held: bool,
}

/// Counts of what the faults did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct NetFaultCounts {
    /// Packets dropped.
    pub dropped: u64,
    /// Packets sent twice.
    pub duplicated: u64,
    /// Packets held back behind the next one.
    pub reordered: u64,
    /// Packets delayed by jitter.
    pub delayed: u64,
}

/// The outgoing side of a link with seeded faults.
pub struct Impairer {
    faults: NetFaults,
    rng: Xoshiro256PlusPlus,
    queue: Vec<Pending>,
    counts: NetFaultCounts,
}

/// Packets at most queued at once (a burst beyond it is sent at once).
const QUEUE: usize = 8;

impl Impairer {
    /// The faults `faults`, seeded with `seed`.
    pub fn new(faults: NetFaults, seed: u64) -> Self {
        let queue = (0..QUEUE)
            .map(|_| Pending {
                len: 0,
                due: Instant::now(),
                bytes: [0; MAX_PACKET],
                held: false,
            })
            .collect();
        Self {
            faults,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            queue,
            counts: NetFaultCounts::default(),
        }
    }

    /// What the faults did so far.
    pub fn counts(&self) -> NetFaultCounts {
        self.counts
    }

    /// Whether an incoming packet is dropped (the loss probability).
    pub fn drop_incoming(&mut self) -> bool {
        let drop = self.faults.loss > 0.0 && self.rng.random::<f64>() < self.faults.loss;
        if drop {
            self.counts.dropped += 1;
        }
        drop
    }

    /// Sends `bytes` to `to` through the faults (now, later or never).
    pub fn send(&mut self, sock: &UdpSocket, to: SocketAddr, bytes: &[u8]) {
        if self.faults.is_none() {
            let _ = sock.send_to(bytes, to);
            return;
        }
        if self.rng.random::<f64>() < self.faults.loss {
            self.counts.dropped += 1;
            return;
        }
        let copies = if self.rng.random::<f64>() < self.faults.duplicate {
            self.counts.duplicated += 1;
            2
        } else {
            1
        };
        let held = self.rng.random::<f64>() < self.faults.reorder;
        if held {
            self.counts.reordered += 1;
        }
        let now = Instant::now();
        // Packets held back by an earlier reorder go out right after this one.
        let release_held = !held;
        for _ in 0..copies {
            let jitter = self.jitter();
            if held || jitter > Duration::ZERO {
                self.enqueue(sock, to, bytes, now + jitter, held);
            } else {
                let _ = sock.send_to(bytes, to);
            }
        }
        if release_held {
            for p in self.queue.iter_mut().filter(|p| p.len > 0 && p.held) {
                p.held = false;
                p.due = now;
            }
        }
        self.flush(sock, to);
    }

    fn jitter(&mut self) -> Duration {
        if self.faults.jitter_us == 0 {
            return Duration::ZERO;
        }
        let us = self.rng.random_range(0..=self.faults.jitter_us);
        if us > 0 {
            self.counts.delayed += 1;
        }
        Duration::from_micros(us)
    }

    fn enqueue(
        &mut self,
        sock: &UdpSocket,
        to: SocketAddr,
        bytes: &[u8],
        due: Instant,
        held: bool,
    ) {
        let n = bytes.len().min(MAX_PACKET);
        match self.queue.iter_mut().find(|p| p.len == 0) {
            Some(p) => {
                p.bytes[..n].copy_from_slice(&bytes[..n]);
                p.len = n;
                p.due = due;
                p.held = held;
            }
            None => {
                let _ = sock.send_to(bytes, to);
            }
        }
    }

    /// Sends every queued packet that is due; call it while waiting.
    pub fn flush(&mut self, sock: &UdpSocket, to: SocketAddr) {
        let now = Instant::now();
        for p in self.queue.iter_mut() {
            if p.len > 0 && !p.held && p.due <= now {
                let _ = sock.send_to(&p.bytes[..p.len], to);
                p.len = 0;
            }
        }
    }

    /// The earliest time a queued packet is due (none held back).
    pub fn next_due(&self) -> Option<Instant> {
        self.queue
            .iter()
            .filter(|p| p.len > 0 && !p.held)
            .map(|p| p.due)
            .min()
    }
}
