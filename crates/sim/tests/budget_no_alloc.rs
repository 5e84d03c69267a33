//! Proves with a counting global allocator that the budget's timed loop (the ticker, the
//! observation, the supervised step, the histogram, the reset when the recorded stretch is
//! reused) allocates nothing once it is built.

mod common;
// The counting allocator of the workspace's own allocation tests.
#[path = "../../core/tests/counting_alloc/mod.rs"]
mod counting_alloc;

use common::scenario_path;
use counting_alloc::{allocations, Counting};
use orbhls_core::hls::Method;
use orbhls_sim::budget::{BudgetLoop, BudgetOptions};
use orbhls_sim::realtime::RealtimeConfig;
use orbhls_sim::scenario;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_timed_loop_does_not_allocate() {
    let s = scenario::load(scenario_path("scenario1_lwr4.toml")).unwrap();
    let opts = BudgetOptions {
        method: Some(Method::M1),
        rate_hz: 4000.0,
        seconds: 0.05,
        realtime: RealtimeConfig::default(),
        // 40 recorded periods for 200 steps: the stretch is reused, with its resets.
        stretch_seconds: Some(0.04),
    };
    let mut l = BudgetLoop::new(&s, &opts).unwrap();
    let mut counts = None;
    let n = allocations(|| counts = Some(l.run().unwrap()));
    assert_eq!(n, 0, "{n} allocations in the timed loop");
    let counts = counts.unwrap();
    assert_eq!((counts.steps, counts.safety_faults), (200, 0));
    assert_eq!(l.histogram().count(), 200);
    assert_eq!(l.wakeup().count(), 200);
}
