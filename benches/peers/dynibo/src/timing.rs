//! The timing loop shared by every harness of the peer comparison: one warm-up batch, then
//! the median over 31 batches of the mean time per call, cycling through the states.
//! benches/peers.rs includes this file.

use std::time::Instant;

use crate::states::STATES;

const BATCHES: usize = 31;

/// Median nanoseconds per call of `f(state index)` over batches of `per_batch` calls.
pub fn median_ns(per_batch: usize, mut f: impl FnMut(usize)) -> f64 {
    for i in 0..per_batch {
        f(i % STATES);
    }
    let mut t: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t0 = Instant::now();
            for i in 0..per_batch {
                f(i % STATES);
            }
            t0.elapsed().as_nanos() as f64 / per_batch as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[BATCHES / 2]
}
