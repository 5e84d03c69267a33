//! A preallocated latency histogram with log-linear buckets.
//!
//! Values are recorded in nanoseconds. Below `2^S` ns (`S` = [`SUB_BITS`]) every nanosecond has
//! its bucket; each octave `[2^e, 2^(e+1))` above is split into `2^S` equal buckets, so a
//! bucket is at most `2^-S` (0.78 %) of its values wide. A percentile is reported at the
//! midpoint of its bucket (clamped to the recorded minimum and maximum), within half a
//! bucket (0.39 %, or 0.5 ns) of the exact order statistic. The maximum is exact. Recording
//! neither allocates nor panics; values beyond the top octave (`2^MAX_BITS` ns, 18 minutes)
//! fall in the last bucket.

/// Bits of the linear subdivision of an octave.
pub const SUB_BITS: u32 = 7;
/// Values up to `2^MAX_BITS` ns are bucketed.
pub const MAX_BITS: u32 = 40;
const SUB: u64 = 1 << SUB_BITS;
const BUCKETS: usize = (SUB as usize) * (MAX_BITS - SUB_BITS + 1) as usize;

/// A latency histogram (see the module documentation).
#[derive(Clone, Debug)]
pub struct LatencyHistogram {
    counts: Vec<u64>,
    count: u64,
    min_ns: u64,
    max_ns: u64,
    sum_ns: u128,
}

impl Default for LatencyHistogram {
    fn default() -> Self {
        Self::new()
    }
}

/// The bucket of `v` ns.
fn bucket(v: u64) -> usize {
    if v < SUB {
        return v as usize;
    }
    let e = 63 - v.leading_zeros();
    if e >= MAX_BITS {
        return BUCKETS - 1;
    }
    let octave = (e - SUB_BITS + 1) as usize;
    let sub = ((v >> (e - SUB_BITS)) - SUB) as usize;
    octave * SUB as usize + sub
}

/// The lowest value of bucket `i` and its width (ns).
fn bucket_range(i: usize) -> (u64, u64) {
    let sub = SUB as usize;
    if i < sub {
        return (i as u64, 1);
    }
    let octave = (i / sub) as u32;
    let e = octave + SUB_BITS - 1;
    let width = 1u64 << (e - SUB_BITS);
    ((1u64 << e) + (i % sub) as u64 * width, width)
}

impl LatencyHistogram {
    /// An empty histogram, its buckets allocated and touched.
    pub fn new() -> Self {
        let mut counts = vec![0u64; BUCKETS];
        // Write every bucket so that its pages are mapped before a loop records into them.
        for c in counts.iter_mut() {
            *c = std::hint::black_box(0);
        }
        Self {
            counts,
            count: 0,
            min_ns: u64::MAX,
            max_ns: 0,
            sum_ns: 0,
        }
    }

    /// Empties the histogram, keeping its buckets.
    pub fn clear(&mut self) {
        self.counts.fill(0);
        self.count = 0;
        self.min_ns = u64::MAX;
        self.max_ns = 0;
        self.sum_ns = 0;
    }

    /// Records one value (ns).
    pub fn record_ns(&mut self, v: u64) {
        if let Some(c) = self.counts.get_mut(bucket(v)) {
            *c += 1;
        }
        self.count += 1;
        self.min_ns = self.min_ns.min(v);
        self.max_ns = self.max_ns.max(v);
        self.sum_ns += u128::from(v);
    }

    /// Number of values recorded.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The largest value (µs; 0 when empty).
    pub fn max_us(&self) -> f64 {
        self.max_ns as f64 / 1e3
    }

    /// The mean (µs; 0 when empty).
    pub fn mean_us(&self) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        self.sum_ns as f64 / self.count as f64 / 1e3
    }

    /// The `p`-quantile (`p` in `[0, 1]`, e.g. 0.999) in µs: the value of rank `⌈p n⌉`
    /// (at least 1) of the `n` recorded, at its bucket's midpoint; 0 when empty.
    pub fn percentile_us(&self, p: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let rank = ((p.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                let (lo, width) = bucket_range(i);
                let mid = lo as f64 + (width as f64 - 1.0) / 2.0;
                return mid.clamp(self.min_ns as f64, self.max_ns as f64) / 1e3;
            }
        }
        self.max_us()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_tile_the_range() {
        let mut next = 0;
        for i in 0..BUCKETS {
            let (lo, width) = bucket_range(i);
            assert_eq!(lo, next, "bucket {i}");
            assert_eq!(bucket(lo), i);
            assert_eq!(bucket(lo + width - 1), i);
            assert!(width == 1 || width as f64 / lo as f64 <= 1.0 / SUB as f64);
            next = lo + width;
        }
        assert_eq!(next, 1u64 << MAX_BITS);
        assert_eq!(bucket(u64::MAX), BUCKETS - 1);
    }

    /// The percentiles against the order statistics of a sorted array of known values:
    /// within 1 % or 0.1 µs (the histogram's own bound is half a bucket).
    #[test]
    fn percentiles_match_the_sorted_values() {
        // A deterministic spread from 0.2 µs to about 3 ms: a body of microseconds and a tail.
        let mut values: Vec<u64> = (0..100_000u64)
            .map(|i| {
                let x = (i.wrapping_mul(2_654_435_761) % 100_000) as f64 / 100_000.0;
                (200.0 + 5_000.0 * x * x + if i % 997 == 0 { 3e6 * x } else { 0.0 }) as u64
            })
            .collect();
        let mut h = LatencyHistogram::new();
        for &v in &values {
            h.record_ns(v);
        }
        values.sort_unstable();
        let n = values.len();
        for p in [0.0, 0.01, 0.5, 0.9, 0.99, 0.999, 0.9999, 1.0] {
            let rank = ((p * n as f64).ceil() as usize).clamp(1, n);
            let exact = values[rank - 1] as f64 / 1e3;
            let got = h.percentile_us(p);
            let tol = (0.01 * exact).max(0.1);
            assert!(
                (got - exact).abs() <= tol,
                "p{p}: {got} µs against {exact} µs"
            );
        }
        assert_eq!(h.max_us(), values[n - 1] as f64 / 1e3);
        assert_eq!(h.count(), n as u64);
        let mean = values.iter().sum::<u64>() as f64 / n as f64 / 1e3;
        assert!((h.mean_us() - mean).abs() <= 1e-9 * mean);
    }

    #[test]
    fn small_exact_values_and_empty() {
        let h = LatencyHistogram::new();
        assert_eq!(h.percentile_us(0.5), 0.0);
        let mut h = LatencyHistogram::new();
        for v in [5, 7, 9, 100] {
            h.record_ns(v);
        }
        assert_eq!(h.percentile_us(0.5), 0.007);
        assert_eq!(h.percentile_us(0.75), 0.009);
        assert_eq!(h.percentile_us(1.0), 0.1);
    }
}
