//! Link statistics in the words FRI users know: answer rate, latency, jitter, missed packets.

use std::time::Instant;

use serde::Serialize;

use super::codec::LinkCounters;

/// Percentiles of a set of durations (µs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// The spread of `x` (sorted in place); zeros when empty.
    pub fn of(x: &mut [f64]) -> Self {
        if x.is_empty() {
            return Self::default();
        }
        x.sort_by(f64::total_cmp);
        let at = |p: f64| x[((p * (x.len() - 1) as f64).round() as usize).min(x.len() - 1)];
        Self {
            mean: x.iter().sum::<f64>() / x.len() as f64,
            p50: at(0.5),
            p99: at(0.99),
            max: x[x.len() - 1],
        }
    }
}

/// One link's statistics over a session (JSON in the summary).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LinkSummary {
    /// The link (`arm`, `obsw`).
    pub link: String,
    /// The peer's address.
    pub peer: String,
    /// The cycle rate (Hz).
    pub rate_hz: f64,
    /// Cycles of the session.
    pub cycles: u64,
    /// Share of the cycles answered in time.
    pub answer_rate: f64,
    /// Answer latency (µs): the HLS end, from a packet's arrival to its answer; the
    /// facility end, the round trip from its packet to the answer.
    pub latency_us: Spread,
    /// Jitter (µs): the deviation of the arrival intervals from the cycle period.
    pub jitter_us: Spread,
    /// Packet counts.
    pub packets: LinkCounters,
}

/// Preallocated timing records of a session.
pub struct LinkTiming {
    latency: Vec<f64>,
    jitter: Vec<f64>,
    last_arrival: Option<Instant>,
    period_us: f64,
}

impl LinkTiming {
    /// Records for up to `cycles` cycles of period `dt` (s).
    pub fn new(cycles: usize, dt: f64) -> Self {
        Self {
            latency: Vec::with_capacity(cycles),
            jitter: Vec::with_capacity(cycles),
            last_arrival: None,
            period_us: dt * 1e6,
        }
    }

    /// A packet arrived at `at`, the next of the cycle sequence (`gap` cycles after the last).
    pub fn arrival(&mut self, at: Instant, gap: u32) {
        if let Some(last) = self.last_arrival {
            let us = at.duration_since(last).as_secs_f64() * 1e6;
            let dev = us - self.period_us * f64::from(gap.max(1));
            if self.jitter.len() < self.jitter.capacity() {
                self.jitter.push(dev.abs());
            }
        }
        self.last_arrival = Some(at);
    }

    /// An answer `us` microseconds after its request.
    pub fn answered(&mut self, us: f64) {
        if self.latency.len() < self.latency.capacity() {
            self.latency.push(us);
        }
    }

    /// The summary, with the packet counts and the number of cycles.
    pub fn summary(
        &mut self,
        link: &str,
        peer: String,
        cycles: u64,
        packets: LinkCounters,
    ) -> LinkSummary {
        let answered = self.latency.len() as f64;
        LinkSummary {
            link: link.to_string(),
            peer,
            rate_hz: 1e6 / self.period_us,
            cycles,
            answer_rate: if cycles == 0 {
                0.0
            } else {
                answered / cycles as f64
            },
            latency_us: Spread::of(&mut self.latency),
            jitter_us: Spread::of(&mut self.jitter),
            packets,
        }
    }
}
