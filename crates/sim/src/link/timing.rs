//! Link statistics in the words FRI users know: answer rate, latency, jitter, missed packets.

use std::time::{Duration, Instant};

use serde::Serialize;

use super::codec::LinkCounters;
use crate::realtime::LatencyHistogram;

/// Percentiles of a set of durations (µs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// 99.9th percentile.
    pub p999: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// The spread of the histogram `h`; zeros when it is empty.
    pub fn of(h: &LatencyHistogram) -> Self {
        if h.count() == 0 {
            return Self::default();
        }
        Self {
            mean: h.mean_us(),
            p50: h.percentile_us(0.5),
            p99: h.percentile_us(0.99),
            p999: h.percentile_us(0.999),
            max: h.max_us(),
        }
    }
}

/// One period of the arm link as the HLS end saw it (the log's `/link/arm`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LinkPeriod {
    /// The cycle.
    pub seq: u32,
    /// No reading came in time: the period was answered with the safe command.
    pub missed: bool,
    /// The reading's arrival after the previous one's (µs; 0 when missed).
    pub interval_us: f64,
    /// From the reading's arrival to the answer (µs; 0 when missed).
    pub answer_us: f64,
}

/// One link's statistics over a session (JSON in the summary).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LinkSummary {
    /// The link (`arm`, `obsw`, `reference_obsw`).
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
    /// Cycles without their packet in time: the HLS end answered them with the safe
    /// command (a watchdog event), the facility end held its last command.
    pub missed_cycles: u64,
    /// Packet counts (their `missed` are the gaps of the sequence numbers).
    pub packets: LinkCounters,
}

/// The timing records of a session, in preallocated histograms.
pub struct LinkTiming {
    latency: LatencyHistogram,
    jitter: LatencyHistogram,
    last_arrival: Option<Instant>,
    period_ns: f64,
}

impl LinkTiming {
    /// Records for cycles of period `dt` (s).
    pub fn new(dt: f64) -> Self {
        Self {
            latency: LatencyHistogram::new(),
            jitter: LatencyHistogram::new(),
            last_arrival: None,
            period_ns: dt * 1e9,
        }
    }

    /// A packet arrived at `at`, the next of the cycle sequence (`gap` cycles after the last).
    pub fn arrival(&mut self, at: Instant, gap: u32) {
        if let Some(last) = self.last_arrival {
            let ns = at.duration_since(last).as_nanos() as f64;
            let dev = ns - self.period_ns * f64::from(gap.max(1));
            self.jitter.record_ns(dev.abs() as u64);
        }
        self.last_arrival = Some(at);
    }

    /// An answer `elapsed` after its request.
    pub fn answered(&mut self, elapsed: Duration) {
        self.latency.record_ns(elapsed.as_nanos() as u64);
    }

    /// The summary, with the packet counts and the number of cycles.
    pub fn summary(
        &self,
        link: &str,
        peer: String,
        cycles: u64,
        missed_cycles: u64,
        packets: LinkCounters,
    ) -> LinkSummary {
        let answered = self.latency.count() as f64;
        LinkSummary {
            link: link.to_string(),
            peer,
            rate_hz: 1e9 / self.period_ns,
            cycles,
            answer_rate: if cycles == 0 {
                0.0
            } else {
                answered / cycles as f64
            },
            latency_us: Spread::of(&self.latency),
            jitter_us: Spread::of(&self.jitter),
            missed_cycles,
            packets,
        }
    }
}
